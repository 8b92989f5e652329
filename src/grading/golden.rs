//! Golden images: the reference renders committed with the grader, so a student without
//! `reference_shaders/` can grade too. Stored as 16-bit linear RGBA PNG: lossless for the
//! scenes' 0..1 colours at 1/65535 steps, and readable by any image viewer.

use std::path::Path;

use crate::compare::FloatImage;

#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    #[error("cannot read golden image {path}: {message}")]
    Read { path: String, message: String },
    #[error("cannot write golden image {path}: {message}")]
    Write { path: String, message: String },
}

/// How a value is kept in a golden's 16 bits.
pub fn quantised(value: f32) -> u16 {
    (value.clamp(0.0, 1.0) * 65535.0).round() as u16
}

pub fn save(path: &Path, image: &FloatImage) -> Result<(), GoldenError> {
    let error = |message: String| GoldenError::Write {
        path: path.display().to_string(),
        message,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| error(e.to_string()))?;
    }
    let data: Vec<u16> = image.pixels.iter().flat_map(|p| p.map(quantised)).collect();
    let buffer =
        image::ImageBuffer::<image::Rgba<u16>, Vec<u16>>::from_raw(image.width, image.height, data)
            .ok_or_else(|| error("image size does not match its pixels".into()))?;
    buffer.save(path).map_err(|e| error(e.to_string()))
}

pub fn load(path: &Path) -> Result<FloatImage, GoldenError> {
    let image = image::open(path).map_err(|e| GoldenError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let rgba = image.into_rgba16();
    let (width, height) = rgba.dimensions();
    let pixels = rgba
        .pixels()
        .map(|p| p.0.map(|c| f32::from(c) / 65535.0))
        .collect();
    Ok(FloatImage {
        width,
        height,
        pixels,
    })
}
