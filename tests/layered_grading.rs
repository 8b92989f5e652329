//! Tasks 2 to 5 (and their skybox variants) graded per face through the emulated stages, on
//! lavapipe (Vulkan) and llvmpipe (GL).

use std::path::PathBuf;

use shadergrade::compare;
use shadergrade::grading::{Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const LAYERED: [&str; 8] = [
    "task2",
    "task2-skybox",
    "task3",
    "task3-skybox",
    "task4",
    "task4-skybox",
    "task5",
    "task5-skybox",
];

fn grade_backend(backend: BackendChoice) {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(backend, data).unwrap();
    let adapter = grader.gpu.adapter.to_string();
    let reference = Expected::Reference(root().join("reference_shaders"));
    for name in LAYERED {
        let task = grader.data.task(name).unwrap();
        // The reference passes, matches the goldens, and its faces agree with the
        // six-pass update of the same draws.
        let result = grader.grade(&task, &root().join("reference_shaders"), &reference);
        assert_eq!(
            result.status,
            Status::Passed,
            "{adapter}: {name}: {}",
            result.summary
        );
        assert!(
            result.golden_check.iter().all(|c| c.passed),
            "{adapter}: {name}: {:?}",
            result.golden_check
        );
        assert!(
            result.notes.is_empty(),
            "{adapter}: {name}: {:?}",
            result.notes
        );
        let six_passes = grader.six_pass_faces(&task).unwrap();
        let expected = grader.load_goldens(&task).unwrap();
        for (face, (six, golden)) in six_passes.iter().zip(&expected).enumerate() {
            let check = compare::compare(&golden.image, six, &task.thresholds);
            assert!(
                check.verdict.passed,
                "{adapter}: {name} face {face} vs six passes: {}",
                check.verdict.reason
            );
        }
        // The untouched skeleton fails.
        let skeleton = grader.grade(&task, &root().join("student_shaders"), &reference);
        assert_eq!(
            skeleton.status,
            Status::Failed,
            "{adapter}: {name} skeleton"
        );
    }

    // Seeded bugs fail; solutions written differently pass.
    for (task_name, case, passes) in [
        ("task2", "bug_constant_layer", false),
        ("task2", "bug_missing_end_primitive", false),
        ("task2", "bug_wrong_face_matrix", false),
        ("task2", "bug_layer_out_of_range", false),
        ("task2", "ok_reversed_face_order", true),
        ("task3", "bug_invocation_ignored", false),
        ("task3", "bug_swapped_faces", false),
        ("task4", "bug_instance_ignored", false),
        ("task5", "bug_layer_constant", false),
        ("task5", "bug_point_at_infinity", false),
    ] {
        let task = grader.data.task(task_name).unwrap();
        let dir = root().join("tests/layered").join(task_name).join(case);
        let result = grader.grade(&task, &dir, &reference);
        let expected = if passes {
            Status::Passed
        } else {
            Status::Failed
        };
        assert_eq!(
            result.status, expected,
            "{adapter}: {task_name}/{case}: {}",
            result.summary
        );
        if case == "bug_layer_out_of_range" {
            let note = result
                .notes
                .iter()
                .find(|n| n.message.contains("outside 0..5"))
                .expect("an out-of-range note");
            assert_eq!(note.line, Some(35), "the student's `gl_Layer =` line");
        }
        if case == "bug_missing_end_primitive" {
            // The joining triangles of one long strip span two faces: undefined in GL.
            assert!(
                result
                    .problems
                    .iter()
                    .any(|p| p.message.contains("different values to gl_Layer")),
                "{:?}",
                result.problems
            );
        }
    }
}

#[test]
fn layered_tasks_on_vulkan() {
    grade_backend(BackendChoice::Vulkan);
}

#[test]
fn layered_tasks_on_gl() {
    grade_backend(BackendChoice::Gl);
}

/// A primitive whose vertices write different layers is undefined in OpenGL (Mesa reports
/// `GL_LAYER_PROVOKING_VERTEX = GL_UNDEFINED_VERTEX`): it fails by name, pointing at the
/// student's `gl_Layer` assignment, and earns nothing.
#[test]
fn a_primitive_with_mixed_layers_fails_on_the_students_line() {
    use shadergrade::grading::outcome::ProblemKind;
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
    let task = grader.data.task("task2").unwrap();
    let case = root().join("tests/fidelity/task2/bug_layer_from_vertex_index");
    let result = grader.grade(
        &task,
        &case,
        &Expected::Reference(root().join("reference_shaders")),
    );
    assert_eq!(result.status, Status::Failed, "{}", result.summary);
    assert_eq!(result.points, 0.0);
    let problem = result
        .problems
        .iter()
        .find(|p| p.kind == ProblemKind::Undefined)
        .unwrap_or_else(|| panic!("no undefined-layer problem: {:?}", result.problems));
    assert!(
        problem.message.contains("different values to gl_Layer"),
        "{}",
        problem.message
    );
    let rendered = problem.rendered.as_deref().unwrap_or_default();
    assert!(
        rendered.contains("texture_to_cube_geometry.glsl:35:13"),
        "{rendered}"
    );
    // The reference itself never mixes layers.
    let reference = grader.grade(
        &task,
        &root().join("reference_shaders"),
        &Expected::Reference(root().join("reference_shaders")),
    );
    assert!(reference
        .problems
        .iter()
        .all(|p| p.kind != ProblemKind::Undefined));
}

/// A grading that does not time the method (a batch's workers) builds only the inspected
/// variants of the student's stages, and still draws every image as a timed grading does:
/// the same verdicts and the same error of every image, on the reference and on a bug.
#[test]
fn an_untimed_grading_sees_what_a_timed_one_sees() {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let timed = Grader::new(BackendChoice::Vulkan, data.clone()).unwrap();
    let mut untimed = Grader::new(BackendChoice::Vulkan, data).unwrap();
    untimed.time_methods = false;
    let reference = Expected::Reference(root().join("reference_shaders"));
    for (name, dir) in [
        ("task2", root().join("reference_shaders")),
        ("task4", root().join("reference_shaders")),
        ("task5-skybox", root().join("reference_shaders")),
        (
            "task2",
            root().join("tests/layered/task2/bug_wrong_face_matrix"),
        ),
        (
            "task5",
            root().join("tests/layered/task5/bug_layer_constant"),
        ),
    ] {
        let task = timed.data.task(name).unwrap();
        let a = timed.grade(&task, &dir, &reference);
        let b = untimed.grade(&task, &dir, &reference);
        assert_eq!(a.status, b.status, "{name} {}", dir.display());
        assert!(
            a.timings.method_ms.is_some(),
            "{name}: the timed grading times"
        );
        assert!(
            b.timings.method_ms.is_none(),
            "{name}: the untimed one does not"
        );
        let errors = |r: &shadergrade::grading::TaskResult| -> Vec<(String, bool, f32)> {
            r.images
                .iter()
                .map(|i| (i.name.clone(), i.verdict.passed, i.stats.max_abs_error))
                .collect()
        };
        assert_eq!(errors(&a), errors(&b), "{name} {}", dir.display());
    }
}
