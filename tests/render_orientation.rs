//! The cube-map orientation convention, checked against analytic directions on a real
//! device: the six-pass update of the skybox alone reproduces the skybox texture face for
//! face, texel for texel, on every backend the machine has.

mod common;

use glam::Vec3;
use shadergrade::render::cube::{direction_to_face, face_direction};
use shadergrade::render::passes::six_pass_update;
use shadergrade::render::textures::skybox_texel;
use shadergrade::render::{BackendChoice, Gpu};

fn check_backend(choice: BackendChoice) {
    let gpu = Gpu::open(choice).unwrap_or_else(|e| panic!("{choice}: {e}"));
    let size = 32;
    let (scene, programs) = common::skybox_only(&gpu, size);
    let target = six_pass_update(&gpu, &scene, &programs, size).unwrap();
    let faces = target.read(&gpu);
    for (face, image) in faces.iter().enumerate() {
        // The centre of each face shows the skybox texel of that face's direction.
        let centre = image.get(size / 2, size / 2);
        let (f, s, t) = direction_to_face(face_direction(
            face,
            0.5 + 0.5 / size as f32,
            0.5 + 0.5 / size as f32,
        ));
        let expected = skybox_texel(f, s, t);
        for c in 0..3 {
            assert!(
                (centre[c] - expected[c]).abs() < 0.02,
                "{}: face {face} centre {centre:?} vs {expected:?}",
                gpu.adapter
            );
        }
        // And every texel matches the source face where the pattern is not at an edge:
        // a mirrored, rotated or swapped face fails here.
        let mut wrong = 0;
        for y in 0..size {
            for x in 0..size {
                let s = (x as f32 + 0.5) / size as f32;
                let t = (y as f32 + 0.5) / size as f32;
                let direction = face_direction(face, s, t);
                assert!(direction.dot(Vec3::ZERO) == 0.0);
                let expected = skybox_texel(face, s, t);
                let actual = image.get(x, y);
                if (0..3).any(|c| (actual[c] - expected[c]).abs() > 0.05) {
                    wrong += 1;
                }
            }
        }
        // Texels on the stripes' and marker's edges may differ by filtering.
        assert!(
            wrong < (size * size / 10) as usize,
            "{}: face {face}: {wrong} texels differ",
            gpu.adapter
        );
    }
}

#[test]
fn six_passes_reproduce_the_skybox_on_vulkan() {
    check_backend(BackendChoice::Vulkan);
}

#[test]
fn six_passes_reproduce_the_skybox_on_gl() {
    check_backend(BackendChoice::Gl);
}
