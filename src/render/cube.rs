//! The one cube-map orientation convention shadergrade uses, GL's.
//!
//! Faces are in GL order (+X, -X, +Y, -Y, +Z, -Z) and layer index = face index. Each face
//! is laid out in memory as GL lays out `GL_TEXTURE_CUBE_MAP_POSITIVE_X + i`: row 0 is
//! t = 0 and column 0 is s = 0, with (s, t) as in the GL specification's face-selection
//! table (for +X: s = -z, t = -y). Vulkan and WebGPU sample cube maps with the same table,
//! so a face rendered this way samples the same in every backend.
//!
//! The face cameras are the lab's: `lookAt(centre, centre + forward, up)` with up = -Y for
//! the side faces, +Z for +Y and -Z for -Y. GL's framebuffer origin is bottom-left and
//! wgpu's is top-left, so the face projection flips y: `cube_projection` in the
//! `CubeMapData` block already contains that flip, and a student's `cube_projection *
//! cube_views[face] * position` lands where GL would put it.

use glam::{Mat4, Vec3};

pub const FACE_COUNT: usize = 6;
/// Names of the cube faces in wgpu's layer order, for reports.
pub const FACE_NAMES: [&str; FACE_COUNT] = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"];
pub const NEAR: f32 = 0.05;
pub const FAR: f32 = 100.0;

/// Forward and up vectors of each face camera.
pub const FACE_CAMERAS: [(Vec3, Vec3); FACE_COUNT] = [
    (Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::NEG_Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_Y),
];

/// The view matrix of face `face` for a cube map centred at `centre`.
pub fn face_view(face: usize, centre: Vec3) -> Mat4 {
    let (forward, up) = FACE_CAMERAS[face];
    Mat4::look_at_rh(centre, centre + forward, up)
}

/// The 90-degree projection of every face, with the y flip described above and wgpu's
/// 0..1 depth range.
pub fn face_projection() -> Mat4 {
    Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0))
        * Mat4::perspective_rh(std::f32::consts::FRAC_PI_2, 1.0, NEAR, FAR)
}

/// The direction a cube-map lookup at (s, t) of `face` samples (GL's table, inverted).
pub fn face_direction(face: usize, s: f32, t: f32) -> Vec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    }
    .normalize()
}

/// The face and (s, t) a direction selects (GL's table), for CPU-side expectations.
pub fn direction_to_face(direction: Vec3) -> (usize, f32, f32) {
    let a = direction.abs();
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if direction.x > 0.0 {
            (0, -direction.z, -direction.y, a.x)
        } else {
            (1, direction.z, -direction.y, a.x)
        }
    } else if a.y >= a.z {
        if direction.y > 0.0 {
            (2, direction.x, direction.z, a.y)
        } else {
            (3, direction.x, -direction.z, a.y)
        }
    } else if direction.z > 0.0 {
        (4, direction.x, -direction.y, a.z)
    } else {
        (5, -direction.x, -direction.y, a.z)
    };
    (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_table_round_trips() {
        for face in 0..FACE_COUNT {
            for (s, t) in [(0.5, 0.5), (0.2, 0.7), (0.9, 0.1)] {
                let (f, s2, t2) = direction_to_face(face_direction(face, s, t));
                assert_eq!(f, face);
                assert!(
                    (s - s2).abs() < 1e-5 && (t - t2).abs() < 1e-5,
                    "{face} {s} {t} -> {s2} {t2}"
                );
            }
        }
    }

    #[test]
    fn the_face_camera_maps_a_direction_to_its_texel() {
        // A point in direction d from the centre lands, after the face projection and the
        // viewport transform with wgpu's top-left origin, on texel (s, t) of its face.
        for face in 0..FACE_COUNT {
            for (s, t) in [(0.25, 0.75), (0.8, 0.3)] {
                let d = face_direction(face, s, t);
                let clip = face_projection() * face_view(face, Vec3::ZERO) * d.extend(1.0);
                let ndc = clip.truncate() / clip.w;
                let column = 0.5 * (ndc.x + 1.0);
                let row = 0.5 * (1.0 - ndc.y);
                assert!(
                    (column - s).abs() < 1e-5 && (row - t).abs() < 1e-5,
                    "face {face}: {column} {row} vs {s} {t}"
                );
            }
        }
    }
}
