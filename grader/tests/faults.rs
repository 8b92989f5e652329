//! Faults around a batch lose no point (issue 16's fault injection): the batch killed with
//! SIGKILL at several points and resumed, a worker killed from outside (as the OOM killer
//! would), and the output on a full disk, then resumed once there is room: each time the
//! final grades are an uninterrupted run's. (Two batches on one output folder are refused:
//! `batch.rs`.)

#![cfg(all(target_os = "linux", target_env = "gnu"))]

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{copy_shaders, root};

/// Two correct submissions, the skeletons, and a mistake in task 1.
fn class(base: &Path) -> PathBuf {
    let class = base.join("class");
    copy_shaders(&root().join("reference_shaders"), &class.join("ada"));
    copy_shaders(&root().join("reference_shaders"), &class.join("boris"));
    copy_shaders(&root().join("student_shaders"), &class.join("cyril"));
    copy_shaders(&root().join("reference_shaders"), &class.join("dana"));
    std::fs::copy(
        root().join("tests/fidelity/task1/bug_mix_reversed/reflection_fragment.glsl"),
        class.join("dana/reflection_fragment.glsl"),
    )
    .unwrap();
    class
}

fn batch(class: &Path, out: &Path, resume: bool) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_grade"));
    command
        .current_dir(root())
        .arg("batch")
        .arg(class)
        .arg("--out")
        .arg(out)
        .args(["--tasks", "task1,task2", "--jobs", "2", "--goldens"])
        .env_remove("WGPU_BACKEND")
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if resume {
        command.arg("--resume");
    }
    command
}

/// Runs a batch to its end; whether it completed.
fn finish(class: &Path, out: &Path, resume: bool) -> bool {
    batch(class, out, resume).status().unwrap().success()
}

fn grades(out: &Path) -> String {
    std::fs::read_to_string(out.join("grades.csv")).unwrap()
}

/// The processes whose parent is `pid`.
fn children(pid: u32) -> Vec<u32> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: the name may hold spaces, so read after its ')'.
        let Some(after) = stat.rfind(')').map(|i| &stat[i + 1..]) else {
            continue;
        };
        let ppid = after.split_whitespace().nth(1).and_then(|p| p.parse().ok());
        if ppid == Some(pid) {
            found.extend(
                entry
                    .file_name()
                    .to_str()
                    .and_then(|p| p.parse::<u32>().ok()),
            );
        }
    }
    found
}

fn kill(pid: u32) {
    // SAFETY: kill(2) on a process of this test's own.
    unsafe { libc::kill(pid as i32, libc::SIGKILL) };
}

/// SIGKILLs the batch `after` it started, with its workers (a teacher's kill -9 of the
/// process group: the batch runs in a group of its own); whether it was still running.
fn kill_after(mut child: Child, after: Duration) -> bool {
    std::thread::sleep(after);
    let running = child.try_wait().unwrap().is_none();
    // SAFETY: kill(2) of this test's own process group.
    unsafe { libc::kill(-(child.id() as i32), libc::SIGKILL) };
    let _ = child.wait();
    running
}

/// Unmounts the test's tmpfs however the test ends.
struct Unmount(PathBuf);

impl Drop for Unmount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

fn mount_tmpfs(at: &Path, size: &str) -> std::process::Output {
    std::fs::create_dir_all(at).unwrap();
    Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(at)
        .output()
        .unwrap()
}

#[test]
fn faults_around_a_batch_lose_no_point() {
    let base = std::env::temp_dir().join(format!("shadergrade-faults-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let class = class(&base);
    let uninterrupted = base.join("uninterrupted");
    assert!(finish(&class, &uninterrupted, false));
    let expected = grades(&uninterrupted);
    assert!(expected.contains("ada,20.00"), "{expected}");
    // A student's mistake is named in the reason a teacher's export and the student read.
    let journal = std::fs::read_to_string(uninterrupted.join("results.jsonl")).unwrap();
    let dana = journal
        .lines()
        .map(|line| serde_json::from_str::<serde_json::Value>(line).unwrap())
        .find(|r| r["submission"] == "dana" && r["task"] == "task1")
        .unwrap();
    let reason = dana["reason"].as_str().unwrap();
    assert!(
        reason.contains("exactly those of a known mistake: mix(x, y, a)"),
        "{reason}"
    );

    // The batch killed at several points, resumed each time, then to its end.
    let killed = base.join("killed");
    let started = Instant::now();
    let mut resume = false;
    let mut interrupted = 0;
    for after in [300, 900, 1600] {
        let child = batch(&class, &killed, resume)
            .process_group(0)
            .spawn()
            .unwrap();
        interrupted += usize::from(kill_after(child, Duration::from_millis(after)));
        resume = true;
    }
    assert!(interrupted > 0, "no kill found the batch still running");
    assert!(finish(&class, &killed, true));
    assert_eq!(grades(&killed), expected, "killed and resumed");
    eprintln!("killed three times: {:?}", started.elapsed());

    // A worker killed from outside: its job is graded again in a fresh worker.
    let worker_killed = base.join("worker-killed");
    let mut child = batch(&class, &worker_killed, false).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut killed_one = false;
    while !killed_one && Instant::now() < deadline && child.try_wait().unwrap().is_none() {
        if let Some(worker) = children(child.id()).first() {
            kill(*worker);
            killed_one = true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(killed_one, "no worker was seen");
    assert!(child.wait().unwrap().success());
    assert_eq!(grades(&worker_killed), expected, "a worker killed");

    // A full disk: the batch cannot write, and resumed once there is room, it loses nothing.
    let disk = base.join("disk");
    let mounted = mount_tmpfs(&disk, "300k");
    let _unmount = Unmount(disk.clone());
    assert!(
        mounted.status.success(),
        "mounting a small tmpfs needs root (CI runs as root): {}",
        String::from_utf8_lossy(&mounted.stderr)
    );
    let full = disk.join("out");
    let on_full = batch(&class, &full, false).output().unwrap();
    let grew = Command::new("mount")
        .args(["-o", "remount,size=256m"])
        .arg(&disk)
        .status()
        .unwrap();
    assert!(grew.success());
    let resumed = finish(&class, &full, true);
    let got = std::fs::read_to_string(full.join("grades.csv")).unwrap_or_default();
    assert!(
        !on_full.status.success(),
        "a batch on a full disk says it did not complete: {}",
        String::from_utf8_lossy(&on_full.stderr)
    );
    eprintln!(
        "on a full disk: {}",
        String::from_utf8_lossy(&on_full.stderr)
    );
    assert!(resumed);
    assert_eq!(got, expected, "a full disk, then room");
    let _ = std::fs::remove_dir_all(&base);
}

/// A worker killed while it renders the expected images from the reference (before any
/// student is graded): the preparation runs again in a fresh worker, and the grades are an
/// uninterrupted run's.
#[test]
fn a_worker_killed_while_preparing_loses_no_point() {
    let base =
        std::env::temp_dir().join(format!("shadergrade-faults-prepare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let class = class(&base);
    let from_reference = |out: &Path| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_grade"));
        command
            .current_dir(root())
            .arg("batch")
            .arg(&class)
            .arg("--out")
            .arg(out)
            .args(["--tasks", "task1,task2", "--jobs", "2"])
            .env_remove("WGPU_BACKEND")
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        command
    };
    let uninterrupted = base.join("uninterrupted");
    assert!(from_reference(&uninterrupted).status().unwrap().success());
    let expected = grades(&uninterrupted);
    assert!(expected.contains("ada,20.00"), "{expected}");

    let out = base.join("killed-preparing");
    let mut child = from_reference(&out).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut graded_before_the_kill = None;
    while graded_before_the_kill.is_none()
        && Instant::now() < deadline
        && child.try_wait().unwrap().is_none()
    {
        if let Some(worker) = children(child.id()).first() {
            let graded = std::fs::read_to_string(out.join("results.jsonl")).unwrap_or_default();
            kill(*worker);
            graded_before_the_kill = Some(graded.lines().count());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(
        graded_before_the_kill,
        Some(0),
        "a worker was killed before anything was graded"
    );
    let output = child.wait_with_output().unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(grades(&out), expected, "a worker killed while preparing");
    let _ = std::fs::remove_dir_all(&base);
}
