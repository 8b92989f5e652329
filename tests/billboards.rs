//! The billboards exercise, added as data on the `emulated_views` method: a geometry
//! shader that takes points. Its reference passes and matches the goldens on both
//! backends, its skeleton fails, and each point of the cloud reaches the picture.

use std::path::PathBuf;

use shadergrade::grading::{Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn grade_backend(backend: BackendChoice) {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(backend, data).unwrap();
    let adapter = grader.gpu.adapter.to_string();
    let task = grader.data.task("billboards").unwrap();
    let reference = Expected::Reference(root().join("reference_shaders"));
    let result = grader.grade(&task, &root().join("reference_shaders"), &reference);
    assert_eq!(
        result.status,
        Status::Passed,
        "{adapter}: {}",
        result.summary
    );
    assert_eq!(result.images.len(), 3, "{adapter}: the three views");
    assert!(
        !result.golden_check.is_empty() && result.golden_check.iter().all(|c| c.passed),
        "{adapter}: {:?}",
        result.golden_check
    );
    let skeleton = grader.grade(&task, &root().join("student_shaders"), &reference);
    assert_eq!(skeleton.status, Status::Failed, "{adapter}: the skeleton");
    // Against the goldens too, as a student without the reference grades: the skeleton's
    // quads lie in the world's XY plane, right from the front and wrong from above.
    let skeleton = grader.grade(&task, &root().join("student_shaders"), &Expected::Goldens);
    let failed: Vec<&str> = skeleton
        .images
        .iter()
        .filter(|i| !i.verdict.passed)
        .map(|i| i.name.as_str())
        .collect();
    assert_eq!(
        failed,
        ["above", "rolled"],
        "{adapter}: {}",
        skeleton.summary
    );
}

#[test]
fn billboards_on_vulkan() {
    grade_backend(BackendChoice::Vulkan);
}

#[test]
fn billboards_on_gl() {
    grade_backend(BackendChoice::Gl);
}

#[test]
fn every_particle_is_drawn() {
    // The reference's front view: 60 particles of about 10 px across; a cloud of fewer
    // drawn points (a points draw read as triangles would draw a third) covers far less.
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
    let task = grader.data.task("billboards").unwrap();
    let rendering = grader
        .render_dir(&task, &root().join("reference_shaders"))
        .unwrap();
    let front = &rendering.images[0];
    assert_eq!(front.name, "front");
    let lit = front
        .image
        .pixels
        .iter()
        .filter(|p| p[0] + p[1] + p[2] > 0.05)
        .count();
    let share = lit as f64 / front.image.pixels.len() as f64;
    assert!(
        share > 0.25,
        "only {:.1}% of the front view is drawn",
        share * 100.0
    );
}
