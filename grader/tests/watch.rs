//! `grade watch`: a save (by rename, as editors save) brings a new verdict, and a report page
//! left open in a real browser on the old verdict moves to the new one.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

mod common;
use common::root;

/// Debian's `chromium` (installed by .ci/run), or another Chromium on the PATH.
fn chromium() -> PathBuf {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|dir| dir.join(name))
                    .find(|path| path.is_file())
            })
        })
        .expect("the report's reload is checked in a real browser: install Debian's `chromium`, as .ci/run does")
}

/// The lines the watcher prints until one starts with `until`, or a minute has passed.
fn lines_until(lines: &mpsc::Receiver<String>, until: &str) -> Vec<String> {
    let mut seen = Vec::new();
    while let Ok(line) = lines.recv_timeout(Duration::from_secs(60)) {
        let done = line.starts_with(until);
        seen.push(line);
        if done {
            return seen;
        }
    }
    panic!("no line starting with {until:?} within a minute: {seen:#?}");
}

#[test]
fn a_save_brings_a_new_verdict_and_the_open_report_follows() {
    let work = std::env::temp_dir().join(format!("shadergrade-watch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    let (shaders, out) = (work.join("shaders"), work.join("out"));
    std::fs::create_dir_all(&shaders).unwrap();
    let file = "reflection_fragment.glsl";
    std::fs::copy(
        root()
            .join("tests/fidelity/task1/bug_mix_reversed")
            .join(file),
        shaders.join(file),
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_grade"))
        .current_dir(root())
        .args(["watch", "task1", "--goldens", "--shaders"])
        .arg(&shaders)
        .arg("--out")
        .arg(&out)
        .env_remove("WGPU_BACKEND")
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let (sender, lines) = mpsc::channel();
    let stdout = child.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if sender.send(line).is_err() {
                break;
            }
        }
    });
    let first = lines_until(&lines, "watching");
    assert!(
        first.iter().any(|l| l.starts_with("FAILED task1")),
        "{first:#?}"
    );
    // The page as the first verdict left it, open in a browser while the student works.
    std::fs::copy(out.join("index.html"), out.join("open.html")).unwrap();

    // Saved as editors save: the new text written beside, then renamed over the old file.
    let written = shaders.join(".reflection_fragment.glsl.swp");
    std::fs::copy(root().join("reference_shaders").join(file), &written).unwrap();
    std::fs::rename(&written, shaders.join(file)).unwrap();
    let second = lines_until(&lines, "watching");
    child.kill().unwrap();
    let _ = child.wait();
    assert!(
        second[0].starts_with("── reflection_fragment.glsl saved, regraded in"),
        "{second:#?}"
    );
    assert!(
        second.iter().any(|l| l.starts_with("PASSED task1")),
        "{second:#?}"
    );

    // The open page sees the new stamp and moves to the new report.
    let dom = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--virtual-time-budget=5000",
            "--dump-dom",
        ])
        .arg(format!("file://{}", out.join("open.html").display()))
        .stderr(Stdio::null())
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("PASSED") && !dom.contains("FAILED"),
        "the open page did not reload to the new verdict: {dom}"
    );
    let _ = std::fs::remove_dir_all(&work);
}
