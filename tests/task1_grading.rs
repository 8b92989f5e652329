//! Task 1 graded end to end on real drivers: lavapipe (Vulkan) and llvmpipe (GL).

use std::path::{Path, PathBuf};

use shadergrade::grading::outcome::ProblemKind;
use shadergrade::grading::{Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn grader(backend: BackendChoice) -> Grader {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    Grader::new(backend, data).unwrap()
}

fn reference() -> Expected {
    Expected::Reference(root().join("reference_shaders"))
}

const SEEDED_BUGS: [&str; 5] = [
    "bug_normal_not_normalised",
    "bug_reflect_arguments_swapped",
    "bug_mix_reversed",
    "bug_sampled_with_normal",
    "bug_incident_negated",
];

fn grade_everything(backend: BackendChoice) {
    let grader = grader(backend);
    let task = grader.data.task("task1").unwrap();
    let adapter = grader.gpu.adapter.to_string();

    // The reference passes against itself and against the goldens, and the goldens
    // (rendered on lavapipe) agree with this backend's reference render.
    let result = grader.grade(&task, &root().join("reference_shaders"), &reference());
    assert_eq!(
        result.status,
        Status::Passed,
        "{adapter}: {}",
        result.summary
    );
    // The lab scene's three views and the probe scene's two.
    assert_eq!(result.golden_check.len(), 5);
    for check in &result.golden_check {
        assert!(
            check.passed,
            "{adapter}: reference vs golden {}: {}",
            check.name, check.max_abs_error
        );
    }
    let result = grader.grade(&task, &root().join("reference_shaders"), &Expected::Goldens);
    assert_eq!(
        result.status,
        Status::Passed,
        "{adapter}: against goldens: {}",
        result.summary
    );
    assert_eq!(result.points, 10.0);

    // A correct solution written differently passes.
    let result = grader.grade(
        &task,
        &root().join("tests/task1/ok_hand_written_reflect"),
        &reference(),
    );
    assert_eq!(
        result.status,
        Status::Passed,
        "{adapter}: {}",
        result.summary
    );

    // Every seeded bug fails, on every view.
    for bug in SEEDED_BUGS {
        let result = grader.grade(&task, &root().join("tests/task1").join(bug), &reference());
        assert_eq!(result.status, Status::Failed, "{adapter}: {bug} passed");
        assert!(
            result.images.iter().all(|i| !i.verdict.passed),
            "{adapter}: {bug}: {}",
            result.summary
        );
        assert_eq!(result.points, 0.0);
    }

    // The untouched skeleton fails and says so.
    let result = grader.grade(&task, &root().join("student_shaders"), &reference());
    assert_eq!(result.status, Status::Failed);
    assert!(
        result
            .problems
            .iter()
            .any(|p| p.kind == ProblemKind::Skeleton),
        "{:?}",
        result.problems
    );
    assert!(result.summary.contains("skeleton"), "{}", result.summary);
}

#[test]
fn task1_on_vulkan() {
    grade_everything(BackendChoice::Vulkan);
}

#[test]
fn task1_on_gl() {
    grade_everything(BackendChoice::Gl);
}

#[test]
fn compile_errors_and_missing_files_fail_with_the_students_line() {
    let grader = grader(BackendChoice::Vulkan);
    let task = grader.data.task("task1").unwrap();
    let result = grader.grade(
        &task,
        &root().join("tests/task1/bad_compile_error"),
        &reference(),
    );
    assert_eq!(result.status, Status::Failed);
    let problem = &result.problems[0];
    assert_eq!(problem.kind, ProblemKind::Compile);
    let rendered = problem.rendered.as_deref().unwrap();
    assert!(
        rendered.contains("bad_compile_error/reflection_fragment.glsl:27:"),
        "{rendered}"
    );
    insta::assert_snapshot!(
        "task1_compile_error",
        rendered.replace(&root().display().to_string(), "<root>")
    );

    let empty = tempdir("missing");
    let result = grader.grade(&task, &empty, &reference());
    assert_eq!(result.status, Status::Failed);
    assert_eq!(result.problems[0].kind, ProblemKind::MissingFile);
}

#[test]
fn no_reference_and_no_goldens_is_an_error_not_a_failure() {
    let data_copy = tempdir("data");
    copy_dir(&root().join("grader"), &data_copy, &|p| {
        !p.ends_with("goldens")
    });
    let data = GraderData::locate(Some(&data_copy)).unwrap();
    let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
    let task = grader.data.task("task1").unwrap();
    let result = grader.grade(&task, &root().join("reference_shaders"), &Expected::Goldens);
    assert_eq!(result.status, Status::Error, "{}", result.summary);
    assert!(result.summary.contains("grade bless"), "{}", result.summary);
}

#[test]
fn the_report_is_written_and_pinned() {
    let grader = grader(BackendChoice::Vulkan);
    let task = grader.data.task("task1").unwrap();
    let mut result = grader.grade(
        &task,
        &root().join("tests/task1/bug_mix_reversed"),
        &reference(),
    );
    let out = tempdir("report");
    let template = std::fs::read_to_string(grader.data.template("report.html")).unwrap();
    let page = shadergrade::report::write_task_report(
        &mut result,
        &out,
        &template,
        shadergrade::report::Pictures::All,
    )
    .unwrap();
    let html = std::fs::read_to_string(&page).unwrap();
    for image in &result.images {
        for file in [
            &image.files.expected,
            &image.files.actual,
            &image.files.difference,
        ] {
            assert!(out.join(file).is_file(), "{file}");
            // minijinja escapes `/` in attributes as `&#x2f;`, which browsers read as `/`.
            assert!(
                html.contains(&file.replace('/', "&#x2f;")),
                "{file} not linked"
            );
        }
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let mut pinned = json.clone();
    // What depends on the machine is left out of the snapshot; the statistics are not.
    pinned["timings"] = serde_json::Value::Null;
    pinned["adapter"] = serde_json::Value::Null;
    pinned["expected_from"] = serde_json::Value::Null;
    pinned["golden_check"] = serde_json::Value::Null;
    insta::assert_json_snapshot!("task1_report_mix_reversed", pinned);
    use shadergrade::report::terminal::{summary, Detail};
    // Short: the verdict and the known mistake, in words; no per-image numbers.
    let short = summary(&result, None, false, Detail::Short);
    assert!(short.starts_with("FAILED task1"), "{short}");
    assert!(short.contains("mix(x, y, a) returns x"), "{short}");
    assert!(!short.contains("max 0."), "{short}");
    assert!(short.lines().count() <= 3, "{short}");
    // Verbose: every image, with its numbers.
    let verbose = summary(&result, None, false, Detail::Verbose);
    assert!(verbose.contains("FAIL front"), "{verbose}");
    assert!(
        !verbose.contains("{\""),
        "no JSON in the terminal: {verbose}"
    );
}

fn tempdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadergrade-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn copy_dir(from: &Path, to: &Path, keep: &dyn Fn(&Path) -> bool) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        if !keep(&path) {
            continue;
        }
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target, keep);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}
