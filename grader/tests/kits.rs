//! The Gradescope bundle and the PrairieLearn grader, run locally against fake
//! `/autograder` and `/grade` folders: their results are those of `grade batch` on the same
//! submission.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::root;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadergrade-kits-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn grade(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grade"))
        .current_dir(dir)
        .args(args)
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap()
}

/// A submission: the reference solution, except task 1's, which has a seeded bug.
fn submission(into: &Path) {
    std::fs::create_dir_all(into).unwrap();
    for entry in std::fs::read_dir(root().join("reference_shaders")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "glsl") {
            std::fs::copy(&path, into.join(path.file_name().unwrap())).unwrap();
        }
    }
    std::fs::copy(
        root().join("tests/task1/bug_mix_reversed/reflection_fragment.glsl"),
        into.join("reflection_fragment.glsl"),
    )
    .unwrap();
}

/// What `grade batch` says of the same submission, with the committed goldens.
fn batch_results(base: &Path, export: &str) -> serde_json::Value {
    submission(&base.join("class/submission"));
    let out = base.join("batch");
    let output = grade(
        &[
            "batch",
            base.join("class").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--goldens",
        ],
        &root(),
    );
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_str(
        &std::fs::read_to_string(out.join(export).join("submission/results.json")).unwrap(),
    )
    .unwrap()
}

fn tests_of(value: &serde_json::Value, fields: &[&str]) -> Vec<Vec<serde_json::Value>> {
    value["tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| fields.iter().map(|f| t[*f].clone()).collect())
        .collect()
}

#[test]
fn gradescope_bundle_grades_as_the_batch_does() {
    let base = scratch("gradescope");
    let zip_path = base.join("autograder.zip");
    let output = grade(
        &["kit", "--gradescope", zip_path.to_str().unwrap()],
        &root(),
    );
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    // Unpack as Gradescope does, into /autograder/source.
    let autograder = base.join("autograder");
    let source = autograder.join("source");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&zip_path).unwrap()).unwrap();
    archive.extract(&source).unwrap();
    for name in [
        "setup.sh",
        "run_autograder",
        "bin/grade",
        "grader/goldens/task1/front.png",
    ] {
        assert!(
            source.join(name).is_file(),
            "{name} is missing from the bundle"
        );
    }
    assert!(!source.join("reference_shaders").exists());
    submission(&autograder.join("submission"));
    let run = Command::new("bash")
        .arg(source.join("run_autograder"))
        .env("AUTOGRADER_ROOT", &autograder)
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(autograder.join("results/results.json")).unwrap(),
    )
    .unwrap();
    let local = batch_results(&base, "gradescope");
    let fields = ["name", "score", "max_score", "status"];
    assert_eq!(tests_of(&results, &fields), tests_of(&local, &fields));
    // Task 1 has the seeded bug, the rest is the reference.
    let tests = results["tests"].as_array().unwrap();
    assert!(tests
        .iter()
        .any(|t| t["name"] == "task1: front" && t["status"] == "failed"));
    assert!(tests
        .iter()
        .any(|t| t["name"] == "task2: +X" && t["status"] == "passed"));
    assert_eq!(results["output_format"], "html");
    assert!(results["output"]
        .as_str()
        .unwrap()
        .contains("data:image/png;base64,"));

    // A grader that cannot run, and says so with a tab, quotes, a backslash and a control
    // character: the fallback results.json is still JSON Gradescope reads.
    let broken = base.join("broken-kit");
    std::fs::create_dir_all(broken.join("bin")).unwrap();
    std::fs::write(
        broken.join("bin/grade"),
        "#!/usr/bin/env bash\nprintf 'error:\\tcannot open \"the\" device \\\\ \\001 here\\n'\nexit 2\n",
    )
    .unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(
            broken.join("bin/grade"),
            std::fs::Permissions::from_mode(0o755),
        )
        .unwrap();
    }
    std::fs::remove_file(autograder.join("results/results.json")).unwrap();
    let fallback = Command::new("bash")
        .arg(source.join("run_autograder"))
        .env("AUTOGRADER_ROOT", &autograder)
        .env("GRADE_KIT", &broken)
        .output()
        .unwrap();
    assert!(
        fallback.status.success(),
        "{}",
        String::from_utf8_lossy(&fallback.stderr)
    );
    let text = std::fs::read_to_string(autograder.join("results/results.json")).unwrap();
    let said: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text:?}"));
    assert_eq!(said["score"], 0, "{said}");
    assert!(
        said["output"].as_str().unwrap().contains("cannot open"),
        "{said}"
    );
}

#[test]
fn prairielearn_grader_grades_as_the_batch_does() {
    let base = scratch("prairielearn");
    let kit = base.join("grader-image");
    let output = grade(&["kit", "--prairielearn", kit.to_str().unwrap()], &root());
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let dockerfile = std::fs::read_to_string(kit.join("Dockerfile")).unwrap();
    assert!(dockerfile.starts_with("# PrairieLearn") && dockerfile.contains("FROM debian:12-slim"));
    let grade_root = base.join("grade");
    submission(&grade_root.join("student"));
    let run = Command::new("bash")
        .arg(kit.join("entrypoint.sh"))
        .env("GRADE_ROOT", &grade_root)
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(grade_root.join("results/results.json")).unwrap();
    assert!(text.len() < 1_000_000);
    let results: serde_json::Value = serde_json::from_str(&text).unwrap();
    let local = batch_results(&base, "prairielearn");
    assert_eq!(results["gradable"], true);
    assert_eq!(results["score"], local["score"]);
    let fields = ["name", "points", "max_points"];
    assert_eq!(tests_of(&results, &fields), tests_of(&local, &fields));
    let score = results["score"].as_f64().unwrap();
    assert!(
        score > 0.8 && score < 1.0,
        "task 1 fails, the rest passes: {score}"
    );
}
