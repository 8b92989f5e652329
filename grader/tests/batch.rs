//! `grade batch` on a hostile class folder: every submission gets a row, the honest copy
//! gets full marks, the hang is cut off, the symlink's target is never read, and a killed
//! batch resumes.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

mod common;
#[path = "../../tests/common/fresh_checkout.rs"]
mod fresh_checkout;
use common::{copy_shaders, root};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadergrade-batch-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The class of the issue: an honest copy of the reference, the untouched skeletons, an
/// empty folder, a hanging shader, a garbage file, a symlink to a file outside, a 40 MB
/// file, a macro bomb, and an odd folder name.
fn hostile_class(base: &Path) -> (PathBuf, PathBuf) {
    let class = base.join("class");
    let reference =
        std::fs::read_to_string(root().join("reference_shaders/reflection_fragment.glsl")).unwrap();
    copy_shaders(&root().join("reference_shaders"), &class.join("honest"));
    copy_shaders(&root().join("student_shaders"), &class.join("skeleton"));
    std::fs::create_dir_all(class.join("empty")).unwrap();
    let hang = reference.replace(
        "    vec3 R = reflect(I, N);",
        "    vec3 R = reflect(I, N);\n    for (int i = 0; i < 2000000000; i++) {\n        R = normalize(R + vec3(1.0e-7) * float(i & 1));\n    }",
    );
    assert_ne!(hang, reference);
    std::fs::create_dir_all(class.join("hang")).unwrap();
    std::fs::write(class.join("hang/reflection_fragment.glsl"), hang).unwrap();
    std::fs::create_dir_all(class.join("garbage")).unwrap();
    let garbage: Vec<u8> = (0..3000u32)
        .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
        .collect();
    std::fs::write(class.join("garbage/reflection_fragment.glsl"), garbage).unwrap();
    std::fs::write(class.join("garbage/notes.txt"), "not a shader").unwrap();
    // The symlink's target is a correct solution: were it read, the task would pass.
    let outside = base.join("outside");
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("secret_fragment.glsl"), &reference).unwrap();
    std::fs::create_dir_all(class.join("symlink")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(
        outside.join("secret_fragment.glsl"),
        class.join("symlink/reflection_fragment.glsl"),
    )
    .unwrap();
    std::fs::create_dir_all(class.join("huge")).unwrap();
    std::fs::write(
        class.join("huge/reflection_fragment.glsl"),
        vec![b' '; 40 << 20],
    )
    .unwrap();
    let mut bomb = String::from("#version 450 core\n#define A0 1.0\n");
    for level in 1..=40 {
        bomb.push_str(&format!(
            "#define A{level} A{} + A{}\n",
            level - 1,
            level - 1
        ));
    }
    bomb.push_str("out vec4 final_color;\nvoid main() { final_color = vec4(A40); }\n");
    std::fs::create_dir_all(class.join("bomb")).unwrap();
    std::fs::write(class.join("bomb/reflection_fragment.glsl"), bomb).unwrap();
    std::fs::create_dir_all(class.join("Odd Name é")).unwrap();
    std::fs::write(
        class.join("Odd Name é/reflection_fragment.glsl"),
        &reference,
    )
    .unwrap();
    (class, outside)
}

fn batch(class: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grade"))
        .current_dir(root())
        .args(["batch"])
        .arg(class)
        .arg("--out")
        .arg(out)
        .args(["--tasks", "task1", "--timeout", "2", "--jobs", "2"])
        .args(extra)
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap()
}

#[derive(serde::Deserialize)]
struct Line {
    submission: String,
    status: String,
    points: f32,
    reason: String,
}

fn records(out: &Path) -> Vec<Line> {
    std::fs::read_to_string(out.join("results.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn a_hostile_class_is_graded_to_the_end() {
    let base = scratch("class");
    let (class, _outside) = hostile_class(&base);
    let out = base.join("out");
    let started = Instant::now();
    let output = batch(&class, &out, &[]);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // Nine submissions, two at a time, one of them cut off after 2 s.
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());

    let lines = records(&out);
    let by = |name: &str| {
        lines
            .iter()
            .find(|l| l.submission == name)
            .unwrap_or_else(|| panic!("no record for {name}"))
    };
    assert_eq!(lines.len(), 9);
    assert_eq!(
        (by("honest").status.as_str(), by("honest").points),
        ("passed", 10.0)
    );
    assert_eq!(by("Odd Name é").points, 10.0);
    assert_eq!(by("hang").status, "timed_out", "{}", by("hang").reason);
    assert_eq!(by("empty").status, "missing");
    assert_eq!(by("skeleton").status, "failed");
    assert!(by("skeleton").reason.contains("skeleton"));
    assert_eq!(by("garbage").status, "failed");
    assert!(by("bomb").reason.contains("macro"), "{}", by("bomb").reason);
    assert!(
        by("huge").reason.contains("refused"),
        "{}",
        by("huge").reason
    );
    let symlink = by("symlink");
    assert_eq!((symlink.status.as_str(), symlink.points), ("missing", 0.0));
    assert!(
        symlink.reason.contains("symbolic link"),
        "{}",
        symlink.reason
    );
    assert!(
        !out.join(".work/staging/symlink/reflection_fragment.glsl")
            .exists(),
        "the target was copied"
    );

    // Every submission has a row; the exports are there and well formed.
    let grades = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    assert!(
        grades.starts_with("submission,total,max_total,task1,reason\n"),
        "{grades}"
    );
    assert_eq!(grades.lines().count(), 10);
    assert!(grades.contains("honest,10.00,10.00,10.00,"));
    let long = std::fs::read_to_string(out.join("grades-long.csv")).unwrap();
    assert!(
        long.lines()
            .any(|l| l.starts_with("honest,task1,front,passed,")),
        "{long}"
    );
    let gradescope: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("gradescope/honest/results.json")).unwrap(),
    )
    .unwrap();
    // One test per graded image: task 1's three lab views and the probe scene's two.
    assert_eq!(gradescope["tests"].as_array().unwrap().len(), 5);
    let prairielearn =
        std::fs::read_to_string(out.join("prairielearn/honest/results.json")).unwrap();
    assert!(prairielearn.len() < 1_000_000);
    let prairielearn: serde_json::Value = serde_json::from_str(&prairielearn).unwrap();
    assert_eq!(prairielearn["gradable"], true);
    assert_eq!(prairielearn["score"], 1.0);
    assert!(prairielearn["images"][0]["url"]
        .as_str()
        .unwrap()
        .starts_with("data:image/png;base64,"));
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(
        junit.contains("<testsuite name=\"hang\"") && junit.contains("<failure"),
        "{junit}"
    );
    let overview = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        overview.contains("reports&#x2f;honest&#x2f;task1&#x2f;index.html")
            || overview.contains("reports/honest/task1/index.html")
    );
    assert!(out.join("reports/honest/task1/index.html").is_file());

    // A killed batch resumes: a torn last line is dropped and the missing work redone.
    let journal = std::fs::read_to_string(out.join("results.jsonl")).unwrap();
    let kept: Vec<&str> = journal
        .lines()
        .filter(|l| !l.contains("\"submission\":\"honest\""))
        .collect();
    std::fs::write(
        out.join("results.jsonl"),
        format!("{}\n{{\"submission\":\"tor", kept.join("\n")),
    )
    .unwrap();
    let output = batch(&class, &out, &["--resume"]);
    assert_eq!(output.status.code(), Some(0));
    let lines = records(&out);
    assert_eq!(lines.iter().filter(|l| l.submission == "honest").count(), 1);
    assert!(std::fs::read_to_string(out.join("grades.csv"))
        .unwrap()
        .contains("honest,10.00"));
}

#[cfg(unix)]
#[test]
fn the_kit_has_no_solutions() {
    let base = scratch("kit");
    let out = base.join("kit");
    // Goldens blessed on another device than this one's automatic choice still get their
    // known mistakes, rendered here.
    let checkout = fresh_checkout::fresh_checkout(&base, &root());
    let output = Command::new(env!("CARGO_BIN_EXE_grade"))
        .current_dir(&checkout)
        .env_remove("WGPU_BACKEND")
        .arg("kit")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    // The grader's own warnings (a driver may print lines of its own).
    assert!(
        !stderr.lines().any(|l| l.starts_with("warning:")),
        "{stderr}"
    );
    assert!(out
        .join("student_shaders/reflection_fragment.glsl")
        .is_file());
    assert!(out.join("grader/goldens/task1/front.png").is_file());
    assert!(out.join("grader/shaders/reflection_vertex.glsl").is_file());
    let skeleton =
        std::fs::read_to_string(out.join("student_shaders/reflection_fragment.glsl")).unwrap();
    let solution =
        std::fs::read_to_string(root().join("reference_shaders/reflection_fragment.glsl")).unwrap();
    assert_ne!(skeleton, solution);
    assert!(!out.join("reference_shaders").exists());
    // The known mistakes go with the goldens: those of the goldens, and no other.
    for task in std::fs::read_dir(out.join("grader/goldens")).unwrap() {
        let mistakes: Vec<_> = std::fs::read_dir(task.unwrap().path().join("mistakes"))
            .unwrap()
            .collect();
        assert_eq!(mistakes.len(), 1, "{mistakes:?}");
    }
    // The kit grades on its own, against its goldens.
    let graded = Command::new(env!("CARGO_BIN_EXE_grade"))
        .current_dir(&out)
        .args(["task1", "-v", "--data", "grader", "--out"])
        .arg(out.join("report"))
        .output()
        .unwrap();
    assert_eq!(
        graded.status.code(),
        Some(1),
        "the skeleton fails: {}",
        String::from_utf8_lossy(&graded.stdout)
    );
    assert!(String::from_utf8_lossy(&graded.stdout).contains("goldens"));
}

/// `grade batch` with explicit arguments (the class, `--out` and the rest).
fn batch_with(class: &Path, out: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grade"))
        .current_dir(root())
        .args(["batch"])
        .arg(class)
        .arg("--out")
        .arg(out)
        .args(["--timeout", "10", "--jobs", "2"])
        .args(args)
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap()
}

/// grades.csv as rows of cells (the writer quotes cells with commas or quotes).
fn grades(out: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    text.lines()
        .map(|line| {
            let mut cells = Vec::new();
            let mut cell = String::new();
            let mut quoted = false;
            let mut chars = line.chars().peekable();
            while let Some(c) = chars.next() {
                match (c, quoted) {
                    ('"', true) if chars.peek() == Some(&'"') => {
                        cell.push('"');
                        chars.next();
                    }
                    ('"', _) => quoted = !quoted,
                    (',', false) => cells.push(std::mem::take(&mut cell)),
                    (c, _) => cell.push(c),
                }
            }
            cells.push(cell);
            cells
        })
        .collect()
}

fn row<'a>(rows: &'a [Vec<String>], submission: &str) -> &'a Vec<String> {
    rows.iter()
        .find(|r| r[0] == submission)
        .unwrap_or_else(|| panic!("no row for {submission:?} in {rows:?}"))
}

/// Names that decode alike, a symlinked folder, a formula for a name, the output folder
/// inside the class, a crashed record resumed and a task subset: every student keeps their
/// own points, and only theirs.
#[cfg(unix)]
#[test]
fn no_point_is_lost_merged_or_misattributed() {
    use std::os::unix::ffi::OsStrExt;
    let base = scratch("points");
    let class = base.join("class");
    copy_shaders(&root().join("reference_shaders"), &class.join("honest"));
    // Latin-1 `Müller` (correct) and `Möller` (the skeletons): both decode as `M?ller`.
    let muller = class.join(std::ffi::OsStr::from_bytes(b"M\xFCller"));
    let moller = class.join(std::ffi::OsStr::from_bytes(b"M\xF6ller"));
    copy_shaders(&root().join("reference_shaders"), &muller);
    copy_shaders(&root().join("student_shaders"), &moller);
    copy_shaders(
        &root().join("student_shaders"),
        &class.join("=HYPERLINK(\"http:x\";\"y\")"),
    );
    std::os::unix::fs::symlink(class.join("honest"), class.join("linked")).unwrap();
    // Zipped as a folder (the shaders one folder down), and a name in other letter case.
    copy_shaders(
        &root().join("reference_shaders"),
        &class.join("zipped/lab8"),
    );
    copy_shaders(&root().join("reference_shaders"), &class.join("cased"));
    std::fs::rename(
        class.join("cased/reflection_fragment.glsl"),
        class.join("cased/Reflection_Fragment.glsl"),
    )
    .unwrap();
    // The output folder inside the class: never graded as a submission.
    let out = class.join("grades-out");
    let first = batch_with(&class, &out, &["--tasks", "task1,task2"]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let again = batch_with(&class, &out, &["--tasks", "task1,task2"]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let rows = grades(&out);
    assert_eq!(
        rows.len(),
        1 + 7,
        "a header and seven submissions: {rows:?}"
    );
    for found in ["zipped", "cased"] {
        assert_eq!(row(&rows, found)[1], "20.00", "{found}: {rows:?}");
        let noted = records(&out)
            .into_iter()
            .any(|r| r.submission == found && r.points > 0.0 && r.reason.contains("note:"));
        assert!(noted, "{found}: no note in the record's reason");
    }
    assert!(
        !rows.iter().any(|r| r[0].contains("grades-out")),
        "{rows:?}"
    );
    assert_eq!(
        row(&rows, "honest")[1..3],
        ["20.00".to_owned(), "20.00".to_owned()]
    );
    assert_eq!(row(&rows, "M\\xFCller")[1], "20.00");
    assert_eq!(row(&rows, "M\\xF6ller")[1], "0.00");
    let linked = row(&rows, "linked");
    assert_eq!(linked[1], "0.00");
    assert!(
        linked.last().unwrap().contains("symbolic link"),
        "{linked:?}"
    );
    // Gradescope: a top-level score, and per-test scores of two decimals that add up to it
    // (task 1's 10 points over three images are 3.33, 3.33 and 3.34).
    let gradescope: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("gradescope/honest/results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(gradescope["score"], 20.0, "{gradescope}");
    let scores: Vec<f64> = gradescope["tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["score"].as_f64().unwrap())
        .collect();
    assert!(
        scores
            .iter()
            .all(|s| ((s * 100.0).round() - s * 100.0).abs() < 1e-6),
        "{scores:?}"
    );
    assert!(
        (scores.iter().sum::<f64>() - 20.0).abs() < 1e-6,
        "{scores:?}"
    );
    // A spreadsheet would run this name as a formula; the CSV quotes it.
    assert!(
        rows.iter().any(|r| r[0] == "'=HYPERLINK(\"http:x\";\"y\")"),
        "{rows:?}"
    );

    // A record that ended for the machine's reasons is graded again on --resume.
    let journal = out.join("results.jsonl");
    let text = std::fs::read_to_string(&journal).unwrap();
    let mut lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for line in &mut lines {
        if line["submission"] == "honest" && line["task"] == "task1" {
            line["status"] = "crashed".into();
            line["points"] = 0.0.into();
            line["reason"] = "the grader process died".into();
        }
    }
    let crashed: String = lines.iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(&journal, crashed).unwrap();
    let resumed = batch_with(&class, &out, &["--tasks", "task1,task2", "--resume"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(row(&grades(&out), "honest")[1], "20.00");
    let honest_task1 = records(&out)
        .into_iter()
        .filter(|r| r.submission == "honest")
        .count();
    assert_eq!(honest_task1, 2, "one line per task, no duplicates");

    // A subset of the tasks: the totals and the maximum over the same tasks.
    let subset = batch_with(&class, &out, &["--tasks", "task1", "--resume"]);
    assert!(
        subset.status.success(),
        "{}",
        String::from_utf8_lossy(&subset.stderr)
    );
    let rows = grades(&out);
    assert_eq!(
        row(&rows, "honest")[1..3],
        ["10.00".to_owned(), "10.00".to_owned()]
    );
}

/// One batch at a time on an output folder: a live owner refuses the second, a dead
/// owner's lock is taken over, and a finished batch leaves no lock behind.
#[cfg(unix)]
#[test]
fn a_second_batch_on_the_same_output_is_refused() {
    let base = scratch("lock");
    let class = base.join("class");
    copy_shaders(&root().join("reference_shaders"), &class.join("honest"));
    let out = base.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // This test's own process stands for a batch that is still running.
    std::fs::write(
        out.join(".lock"),
        format!("{} started-at-unix-seconds 0\n", std::process::id()),
    )
    .unwrap();
    let refused = batch_with(&class, &out, &["--tasks", "task1"]);
    assert_eq!(refused.status.code(), Some(2));
    let said = String::from_utf8_lossy(&refused.stderr);
    assert!(
        said.contains(&format!("another batch (process {}", std::process::id())),
        "{said}"
    );
    assert!(
        !out.join("results.jsonl").exists(),
        "the refused batch wrote a journal"
    );
    // A process that has ended: its lock is stale.
    let mut ended = Command::new("true").spawn().unwrap();
    let pid = ended.id();
    ended.wait().unwrap();
    std::fs::write(
        out.join(".lock"),
        format!("{pid} started-at-unix-seconds 0\n"),
    )
    .unwrap();
    let taken = batch_with(&class, &out, &["--tasks", "task1"]);
    assert!(
        taken.status.success(),
        "{}",
        String::from_utf8_lossy(&taken.stderr)
    );
    assert!(
        !out.join(".lock").exists(),
        "a finished batch leaves no lock"
    );
}

/// An empty class, and a class folder that is one student's folder, are graded as given
/// (nothing, or nothing but its subfolders) with a warning that says what it looks like.
#[test]
fn an_empty_class_or_one_submission_given_as_the_class_is_warned_about() {
    let base = scratch("class-warnings");
    let empty = base.join("empty-class");
    std::fs::create_dir_all(&empty).unwrap();
    let output = batch(&empty, &base.join("out-empty"), &[]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("holds no submission folders"), "{stderr}");
    let one = base.join("one-student");
    copy_shaders(&root().join("reference_shaders"), &one);
    let output = batch(&one, &base.join("out-one"), &[]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("it looks like one submission")
            && stderr.contains("reflection_fragment.glsl"),
        "{stderr}"
    );
    let class = base.join("class");
    copy_shaders(&root().join("reference_shaders"), &class.join("alice"));
    let output = batch(&class, &base.join("out-class"), &[]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("warning:"), "{stderr}");
}

/// A worker that gets no job (a batch whose jobs the other workers took) exits cleanly:
/// it used to crash as the process exited while glslang still built its tables.
#[test]
fn a_worker_without_jobs_exits_cleanly() {
    for _ in 0..3 {
        let status = Command::new(env!("CARGO_BIN_EXE_grade"))
            .current_dir(root())
            .args(["worker", "--expected", "grader/goldens"])
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success(), "the worker ended with {status}");
    }
}

/// The workers render the expected images before they grade: a reference that does not
/// build stops the batch with exit 2, naming the task, before any student is graded.
#[test]
fn a_reference_that_does_not_build_stops_the_batch_before_any_grade() {
    let base = scratch("broken-reference");
    let class = base.join("class");
    copy_shaders(&root().join("reference_shaders"), &class.join("alice"));
    let reference = base.join("reference");
    copy_shaders(&root().join("reference_shaders"), &reference);
    std::fs::write(
        reference.join("reflection_fragment.glsl"),
        "#version 450 core\nvoid main() { this is not GLSL }\n",
    )
    .unwrap();
    let out = base.join("out");
    let output = batch_with(
        &class,
        &out,
        &[
            "--tasks",
            "task1,task2",
            "--reference",
            reference.to_str().unwrap(),
        ],
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("task1: the reference does not render"),
        "{stderr}"
    );
    let graded = std::fs::read_to_string(out.join("results.jsonl")).unwrap_or_default();
    assert!(graded.is_empty(), "graded before the reference: {graded}");
}
