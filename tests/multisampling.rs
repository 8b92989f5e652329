//! Four samples per pixel, on lavapipe (Vulkan) and llvmpipe (GL): every face is drawn (the
//! resolve lands in its own layer), the emulated methods agree with the six-pass update at
//! four samples as they do at one, and four samples change only the edges.

use std::path::PathBuf;

use shadergrade::compare::{self, FloatImage};
use shadergrade::grading::{Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The mean absolute difference over all channels, and the share of pixels that differ.
fn difference(a: &FloatImage, b: &FloatImage) -> (f32, f32) {
    let mut sum = 0.0;
    let mut differing = 0usize;
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        let d: f32 = p.iter().zip(q).map(|(x, y)| (x - y).abs()).sum();
        sum += d / 4.0;
        if d > 0.0 {
            differing += 1;
        }
    }
    let n = a.pixels.len() as f32;
    (sum / n, differing as f32 / n)
}

fn four_samples(backend: BackendChoice) {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(backend, data).unwrap();
    let adapter = grader.gpu.adapter.to_string();
    let reference_dir = root().join("reference_shaders");
    let reference = Expected::Reference(reference_dir.clone());
    // A geometry-shader method and the vertex-shader layer drawing objects, whose edges four
    // samples smooth, and the skybox, which fills every face edge to edge and has none.
    for (name, has_edges) in [("task2", true), ("task5", true), ("task3-skybox", false)] {
        let mut one = grader.data.task(name).unwrap();
        one.render.cube_size = 64;
        let mut four = one.clone();
        four.render.samples = 4;

        let result = grader.grade(&four, &reference_dir, &reference);
        assert_eq!(
            result.status,
            Status::Passed,
            "{adapter}: {name}: {}",
            result.summary
        );
        let six_four = grader.six_pass_faces(&four).unwrap();
        let six_one = grader.six_pass_faces(&one).unwrap();
        // The lab scene's six colour faces come first; the six passes draw that scene.
        for (face, picture) in result.pictures.iter().take(6).enumerate() {
            let layered = picture.actual.as_ref().expect("a rendered face");
            let check = compare::compare(&six_four[face], layered, &four.thresholds);
            assert!(
                check.verdict.passed,
                "{adapter}: {name} face {face}, 4 samples, layered vs six passes: {}",
                check.verdict.reason
            );
            // Antialiasing moves edge pixels part of the way, no more: a face that came back
            // empty or from another face would differ everywhere.
            let (mean, share) = difference(&six_four[face], &six_one[face]);
            assert!(
                mean < 0.01 && share < 0.25,
                "{adapter}: {name} face {face}: 4 vs 1 samples differ by {mean} on average, {share} of the pixels"
            );
            assert_eq!(
                share > 0.0,
                has_edges,
                "{adapter}: {name} face {face}: 4 samples changed {share} of the pixels"
            );
        }
    }
}

#[test]
fn four_samples_on_vulkan() {
    four_samples(BackendChoice::Vulkan);
}

#[test]
fn four_samples_on_gl() {
    four_samples(BackendChoice::Gl);
}
