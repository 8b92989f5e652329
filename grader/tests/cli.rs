//! The `grade` binary's exit codes and output: 0 passed, 1 failed, 2 could not grade.

use std::process::{Command, Output};

mod common;
use common::root;

fn grade(args: &[&str]) -> Output {
    let out = std::env::temp_dir().join(format!("shadergrade-cli-{}", std::process::id()));
    let mut command = Command::new(env!("CARGO_BIN_EXE_grade"));
    command.current_dir(root()).args(args);
    if args.first().is_some_and(|a| a.starts_with("task")) {
        command.arg("--out").arg(&out);
    }
    command
        .env_remove("WGPU_BACKEND")
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn validate_exit_codes() {
    let valid = grade(&["validate", "reference_shaders/reflection_fragment.glsl"]);
    assert_eq!(valid.status.code(), Some(0), "{}", stdout(&valid));
    let invalid = grade(&[
        "validate",
        "tests/corpus/invalid/02_undeclared_identifier_fragment.glsl",
    ]);
    assert_eq!(invalid.status.code(), Some(1));
    assert!(
        stdout(&invalid).contains("02_undeclared_identifier_fragment.glsl:12:24"),
        "{}",
        stdout(&invalid)
    );
    let unreadable = grade(&["validate", "no/such/file_fragment.glsl"]);
    assert_eq!(unreadable.status.code(), Some(2));
    let unnamed = grade(&["validate", "README.md"]);
    assert_eq!(unnamed.status.code(), Some(1));
    assert!(
        stdout(&unnamed).contains("_fragment.glsl"),
        "{}",
        stdout(&unnamed)
    );
}

#[test]
fn task_exit_codes() {
    let passed = grade(&["task1", "--shaders", "reference_shaders"]);
    assert_eq!(passed.status.code(), Some(0), "{}", stdout(&passed));
    assert!(stdout(&passed).starts_with("PASSED task1"));
    // A passing task is one line, and prints nothing else, driver noise included (run
    // here without a desktop session, as in CI).
    assert_eq!(stdout(&passed).lines().count(), 1, "{}", stdout(&passed));
    assert_eq!(String::from_utf8_lossy(&passed.stderr), "");
    let skeleton = grade(&["task2"]);
    assert_eq!(skeleton.status.code(), Some(1));
    assert!(
        stdout(&skeleton).contains("still the lab's skeleton"),
        "{}",
        stdout(&skeleton)
    );
    assert_eq!(
        stdout(&skeleton).lines().count(),
        1,
        "{}",
        stdout(&skeleton)
    );
    // A first `grade all` on the skeletons: one line per task, then how to see a pass.
    let all = grade(&["all"]);
    let lines: Vec<String> = stdout(&all).lines().map(str::to_owned).collect();
    let tasks = std::fs::read_dir(root().join("grader/tasks"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "toml"))
        })
        .count();
    assert_eq!(lines.len(), tasks + 2, "{lines:#?}");
    assert!(
        lines
            .last()
            .unwrap()
            .ends_with("grade all --shaders reference_shaders"),
        "{lines:#?}"
    );
    let verbose = grade(&["task2", "-v", "--shaders", "reference_shaders"]);
    assert!(
        stdout(&verbose).contains("ok   probe +X"),
        "{}",
        stdout(&verbose)
    );
    let bug = grade(&[
        "task1",
        "--shaders",
        "tests/task1/bug_reflect_arguments_swapped",
        "--goldens",
    ]);
    assert_eq!(bug.status.code(), Some(1));
    let unknown = grade(&["task99"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("no task named `task99`"));
}

/// `--message-format short` is gcc's `FILE:LINE:COL: error: MESSAGE`, which editors' problem
/// matchers read; `json` is one object per line.
#[test]
fn diagnostics_in_editor_formats() {
    let file = "tests/task1/bad_compile_error/reflection_fragment.glsl";
    let short = grade(&["validate", file, "--message-format", "short"]);
    assert_eq!(short.status.code(), Some(1));
    assert_eq!(
        stdout(&short),
        format!("{file}:27:19: error: cannot assign `vec3` to `vec4`\n")
    );
    let graded = grade(&[
        "task1",
        "--shaders",
        "tests/task1/bad_compile_error",
        "--goldens",
        "--message-format",
        "short",
    ]);
    assert_eq!(graded.status.code(), Some(1));
    let lines: Vec<String> = stdout(&graded).lines().map(str::to_owned).collect();
    assert_eq!(
        lines[0],
        format!("{file}:27:19: error: cannot assign `vec3` to `vec4`")
    );
    assert!(lines[1].starts_with("FAILED task1"), "{lines:?}");
    let json = grade(&[
        "task1",
        "--shaders",
        "tests/task1/bad_compile_error",
        "--goldens",
        "--message-format",
        "json",
    ]);
    let messages: Vec<serde_json::Value> = stdout(&json)
        .lines()
        .map(|line| serde_json::from_str(line).unwrap())
        .collect();
    assert_eq!(messages.len(), 2, "{messages:?}");
    assert_eq!(messages[0]["reason"], "diagnostic");
    assert_eq!(messages[0]["file"], file);
    assert_eq!(messages[0]["line"], 27);
    assert_eq!(messages[0]["column"], 19);
    assert_eq!(messages[1]["reason"], "verdict");
    assert_eq!(messages[1]["status"], "failed");
}

#[test]
fn no_adapter_says_what_to_install() {
    // Linux has no Metal: asking for it is the same as a machine with no adapter at all.
    if !cfg!(target_os = "linux") {
        return;
    }
    let output = grade(&["task1", "--backend", "metal"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("mesa-vulkan-drivers"), "{stderr}");
}

#[test]
fn list_shows_the_tasks() {
    let output = grade(&["list"]);
    assert_eq!(output.status.code(), Some(0));
    assert!(stdout(&output).contains("task1"));
    assert!(stdout(&output).contains("reflection_fragment.glsl"));
}

/// `grade bench --format json` on a tiny scene (600 triangles, 16×16 faces, one run), with
/// `extra` arguments; the plot goes to a temporary file named after `name`.
fn bench_json(name: &str, extra: &[&str]) -> serde_json::Value {
    let plot = std::env::temp_dir().join(format!("shadergrade-{name}-{}.png", std::process::id()));
    let mut arguments = vec![
        "bench",
        "--triangles",
        "600",
        "--size",
        "16",
        "--runs",
        "1",
        "--format",
        "json",
        "--plot",
        plot.to_str().unwrap(),
    ];
    arguments.extend_from_slice(extra);
    let output = grade(&arguments);
    assert_eq!(output.status.code(), Some(0), "{}", stdout(&output));
    serde_json::from_str(&stdout(&output)).unwrap()
}

/// `grade bench` in its JSON form, on a tiny scene: every method at one and four samples,
/// each timed, the four layered ones marked emulated; and a sample count WebGPU does not
/// offer is refused before anything runs.
#[test]
fn bench_json_covers_the_methods_and_sample_counts() {
    let report = bench_json("samples", &["--samples", "1", "--samples", "4"]);
    let runs = report["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 10, "{report}");
    for samples in [1, 4] {
        for method in [
            "six_passes",
            "gs_18_vertices",
            "gs_invocations",
            "instancing_gs",
            "instancing_vs_layer",
        ] {
            let run = runs
                .iter()
                .find(|r| r["method"] == method && r["samples"] == samples)
                .unwrap_or_else(|| panic!("{method} at {samples} samples: {report}"));
            assert!(run["median_ms"].as_f64().unwrap() > 0.0, "{run}");
            assert_eq!(run["emulated"], method != "six_passes", "{run}");
        }
    }
    let refused = grade(&["bench", "--samples", "2", "--triangles", "600"]);
    assert_eq!(refused.status.code(), Some(2));
}

/// `grade bench --stages`: every run says how long each of its stages took, by the
/// stages its method has.
#[test]
fn bench_stages_name_each_methods_stages() {
    let report = bench_json("stages", &["--stages"]);
    for run in report["runs"].as_array().unwrap() {
        let stages: Vec<&str> = run["stages_ms"]
            .as_object()
            .unwrap_or_else(|| panic!("no stages: {run}"))
            .keys()
            .map(String::as_str)
            .collect();
        let expected: &[&str] = match run["method"].as_str().unwrap() {
            "six_passes" => &["raster"],
            // The reference geometry shader of instancing is a pass-through, which a
            // plain update leaves out (primitive assembly draws the vertex records).
            "instancing_vs_layer" | "instancing_gs" => {
                &["assembly", "compaction", "raster", "vertex"]
            }
            _ => &["compaction", "geometry", "raster", "vertex"],
        };
        assert_eq!(stages, expected, "{run}");
        assert_eq!(
            run["geometry_left_out"].as_bool(),
            (run["method"] == "instancing_gs").then_some(true),
            "{run}"
        );
        assert!(run["stages_ms"]["raster"].as_f64().unwrap() > 0.0, "{run}");
    }
}

/// `grade bench --against-native` compares one scene; several are refused before any work,
/// with exit 2 and the reason.
#[test]
fn against_native_takes_one_scene() {
    let output = grade(&[
        "bench",
        "--triangles",
        "600",
        "--triangles",
        "1200",
        "--against-native",
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("one --triangles"), "{stderr}");
}
