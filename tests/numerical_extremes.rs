//! Numerical extremes, each with its expected behaviour stated and checked.

mod common;

use std::path::{Path, PathBuf};

use glam::Vec3;
use shadergrade::compare::Criterion;
use shadergrade::grading::{Expected, Grader, GraderData, Status};
use shadergrade::render::cube::{direction_to_face, face_direction};
use shadergrade::render::passes::six_pass_update;
use shadergrade::render::textures::skybox_texel;
use shadergrade::render::{BackendChoice, Gpu};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// NaN and Inf written by a shader are seen (float targets, read back as f32), counted,
/// and never pass: the deciding criterion is `non_finite`.
#[test]
fn nan_and_inf_from_a_shader_are_reported_and_fail() {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
    let task = grader.data.task("task1").unwrap();
    let reference = Expected::Reference(root().join("reference_shaders"));
    for case in ["nan", "inf"] {
        let result = grader.grade(&task, &root().join("tests/extremes").join(case), &reference);
        assert_eq!(result.status, Status::Failed, "{case}");
        for image in &result.images {
            let counted = if case == "nan" {
                image.stats.nan_count
            } else {
                image.stats.inf_count
            };
            assert!(counted > 0, "{case} {}: none counted", image.name);
            assert_eq!(
                image.verdict.deciding,
                Some(Criterion::NonFinite),
                "{}",
                image.verdict.reason
            );
        }
    }
}

/// Directions exactly on a cube edge or corner tie between faces; the convention is GL's
/// table with ties going to the first major axis in the order x, y, z, the same choice on
/// every call.
#[test]
fn face_ties_are_decided_the_same_way_every_time() {
    let ties = [
        (Vec3::new(1.0, 1.0, 0.0), 0),
        (Vec3::new(-1.0, 1.0, 0.0), 1),
        (Vec3::new(0.0, 1.0, 1.0), 2),
        (Vec3::new(0.0, -1.0, -1.0), 3),
        (Vec3::new(1.0, 1.0, 1.0), 0),
        (Vec3::new(-1.0, -1.0, -1.0), 1),
    ];
    for (direction, face) in ties {
        let (chosen, s, t) = direction_to_face(direction);
        assert_eq!(chosen, face, "{direction}");
        assert!((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t));
        assert_eq!(direction_to_face(direction), (chosen, s, t));
    }
}

/// The smallest and a large face size both render with the convention intact: a 1x1 face
/// is the skybox's colour in the face's direction (filtered), a 2048x2048 face shows the
/// skybox texel of each sampled direction.
#[test]
fn one_pixel_and_2048_pixel_faces() {
    let gpu = Gpu::open(BackendChoice::Vulkan).unwrap();
    let (scene, programs) = common::skybox_only(&gpu, 64);
    for size in [1u32, 2048] {
        let faces = six_pass_update(&gpu, &scene, &programs, size)
            .unwrap()
            .read(&gpu);
        for (face, image) in faces.iter().enumerate() {
            assert_eq!((image.width, image.height), (size, size));
            // Sample points in the middle of a stripe (face f has f + 2 stripe pairs along
            // t), away from the marker, where filtering changes nothing; a 1x1 face has only
            // its centre.
            let stripe = 1.0 / (2.0 * (face as f32 + 2.0));
            let points = if size == 1 {
                vec![(0.5, 0.5)]
            } else {
                vec![
                    (0.6, 2.5 * stripe),
                    (0.85, 1.5 * stripe),
                    (0.45, 0.5 * stripe),
                ]
            };
            for (s, t) in points {
                let x = ((s * size as f32) as u32).min(size - 1);
                let y = ((t * size as f32) as u32).min(size - 1);
                let (cs, ct) = (
                    (x as f32 + 0.5) / size as f32,
                    (y as f32 + 0.5) / size as f32,
                );
                let (f, fs, ft) = direction_to_face(face_direction(face, cs, ct));
                assert_eq!(f, face);
                let expected = skybox_texel(f, fs, ft);
                let actual = image.get(x, y);
                let tolerance = if size == 1 { 0.35 } else { 0.06 };
                for c in 0..3 {
                    assert!(
                        (actual[c] - expected[c]).abs() < tolerance,
                        "size {size} face {face} at ({s}, {t}): {actual:?} vs {expected:?}"
                    );
                }
            }
        }
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// Extreme cameras (very far with a narrow lens, very near the surface, grazing) and extreme
/// object scales (tiny, huge, non-uniform). Expected: the reference is deterministic and
/// finite everywhere (it passes against itself with no NaN), and the seeded bugs are still
/// caught wherever the sphere covers pixels.
#[test]
fn task1_at_extreme_cameras_and_scales() {
    let data_dir =
        std::env::temp_dir().join(format!("shadergrade-extremes-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&data_dir);
    copy_dir(&root().join("grader"), &data_dir);
    let scene = std::fs::read_to_string(data_dir.join("scenes/lab.toml")).unwrap();
    let base = &scene[..scene.find("[central]").unwrap()];
    let cameras = r#"
[[cameras]]
name = "far"
eye = [0.0, 0.0, 400.0]
target = [0.0, 0.0, 0.0]
fov_degrees = 0.5

[[cameras]]
name = "near"
eye = [0.0, 0.0, SURFACE]
target = [0.0, 0.0, 0.0]
fov_degrees = 90.0

[[cameras]]
name = "grazing"
eye = [3.0, TOP, 0.0]
target = [0.0, TOP, 0.0]
fov_degrees = 30.0
"#;
    for (label, scale, surface, top) in [
        ("non-uniform", "[1.6, 0.7, 1.0]", 1.08, 0.69),
        ("tiny", "[0.01, 0.01, 0.01]", 0.012, 0.0099),
        ("huge", "[2.5, 2.5, 2.5]", 2.55, 2.49),
    ] {
        let central = format!(
            "[central]\nname = \"reflective sphere\"\nmesh = {{ kind = \"sphere\", segments = 32, rings = 16 }}\nscale = {scale}\nmaterial_color = [0.85, 0.85, 0.9]\nreflectivity = 0.75\n"
        );
        let text = format!(
            "{base}{central}{}",
            cameras
                .replace("SURFACE", &surface.to_string())
                .replace("TOP", &top.to_string())
        );
        std::fs::write(data_dir.join("scenes/lab.toml"), text).unwrap();
        let data = GraderData::locate(Some(&data_dir)).unwrap();
        let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
        let task = grader.data.task("task1").unwrap();
        let reference = Expected::Reference(root().join("reference_shaders"));
        let result = grader.grade(&task, &root().join("reference_shaders"), &reference);
        assert_eq!(result.status, Status::Passed, "{label}: {}", result.summary);
        for image in &result.images {
            assert_eq!(
                (image.stats.nan_count, image.stats.inf_count),
                (0, 0),
                "{label} {}",
                image.name
            );
        }
        if label != "tiny" {
            let bug = grader.grade(
                &task,
                &root().join("tests/task1/bug_mix_reversed"),
                &reference,
            );
            assert_eq!(bug.status, Status::Failed, "{label}: the seeded bug passed");
        }
        if label == "non-uniform" {
            // The normal matrix shortens normals unevenly: forgetting normalize() shows.
            let bug = grader.grade(
                &task,
                &root().join("tests/task1/bug_normal_not_normalised"),
                &reference,
            );
            assert_eq!(
                bug.status,
                Status::Failed,
                "non-uniform scale hides the missing normalize()"
            );
        }
    }
}
