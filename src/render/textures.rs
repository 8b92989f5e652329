//! Procedural textures: the skybox cube and the objects' 2D textures.
//!
//! The skybox differs on every face and is asymmetric within each face, so a swapped,
//! mirrored or rotated face is always visible: each face has its own hue, a brightness
//! ramp along s, stripes along t whose count is the face number plus two, and a white
//! marker square near the (s, t) = (0, 0) corner.

use crate::image::FloatImage;

/// Linear RGB base colours of the six faces, in GL order +X -X +Y -Y +Z -Z.
const FACE_HUES: [[f32; 3]; 6] = [
    [0.85, 0.20, 0.15],
    [0.15, 0.70, 0.80],
    [0.25, 0.80, 0.20],
    [0.80, 0.25, 0.75],
    [0.20, 0.30, 0.90],
    [0.90, 0.75, 0.15],
];

/// The skybox texel of `face` at texture coordinates (s, t) in 0..1.
pub fn skybox_texel(face: usize, s: f32, t: f32) -> [f32; 4] {
    let hue = FACE_HUES[face % 6];
    let ramp = 0.35 + 0.65 * s;
    let stripes = (face + 2) as f32;
    let stripe = if (t * stripes).fract() < 0.5 {
        1.0
    } else {
        0.6
    };
    let marker = (0.1..0.3).contains(&s) && (0.1..0.22).contains(&t);
    if marker {
        return [1.0, 1.0, 1.0, 1.0];
    }
    [
        hue[0] * ramp * stripe,
        hue[1] * ramp * stripe,
        hue[2] * ramp * stripe,
        1.0,
    ]
}

/// The six faces of the skybox at `size` x `size`, sampled at texel centres.
pub fn skybox_faces(size: u32) -> Vec<FloatImage> {
    (0..6)
        .map(|face| {
            FloatImage::from_fn(size, size, |x, y| {
                let s = (x as f32 + 0.5) / size as f32;
                let t = (y as f32 + 0.5) / size as f32;
                skybox_texel(face, s, t)
            })
        })
        .collect()
}

/// A checker with a ramp and a corner marker, so the mapping of an object is readable.
pub fn checker(size: u32, cells: u32, a: [f32; 3], b: [f32; 3]) -> FloatImage {
    FloatImage::from_fn(size, size, |x, y| {
        let u = (x as f32 + 0.5) / size as f32;
        let v = (y as f32 + 0.5) / size as f32;
        let cell = ((u * cells as f32) as u32 + (v * cells as f32) as u32) % 2;
        let base = if cell == 0 { a } else { b };
        let shade = 0.6 + 0.4 * u;
        if u < 0.2 && v < 0.2 {
            return [1.0, 1.0, 1.0, 1.0];
        }
        [base[0] * shade, base[1] * shade, base[2] * shade, 1.0]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_face_differs_from_every_other_under_every_symmetry() {
        let faces = skybox_faces(16);
        for (i, a) in faces.iter().enumerate() {
            let variants = [
                a.clone(),
                a.flipped_horizontally(),
                a.flipped_vertically(),
                a.rotated_90(),
                a.rotated_90().rotated_90(),
                a.rotated_90().rotated_90().rotated_90(),
            ];
            for (j, b) in faces.iter().enumerate() {
                for (k, variant) in variants.iter().enumerate() {
                    if i == j && k == 0 {
                        continue;
                    }
                    assert_ne!(variant, b, "face {i} variant {k} equals face {j}");
                }
            }
        }
    }
}
