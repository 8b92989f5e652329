//! PNG pictures for reports, and the cube cross.

use std::path::Path;

use crate::compare::FloatImage;

/// Saves a linear float image as an 8-bit sRGB PNG (NaN magenta, Inf cyan), compressed
/// fast: a report writes many small pictures, once each.
pub fn save_png(path: &Path, image: &FloatImage) -> Result<(), image::ImageError> {
    save_rgba8(path, &to_rgba8(image))
}

/// The picture of a linear float image as [`save_png`] writes it.
pub fn to_rgba8(image: &FloatImage) -> image::RgbaImage {
    image::RgbaImage::from_raw(image.width, image.height, image.to_rgba8())
        .expect("a float image's pixels fill its size")
}

/// Saves an 8-bit picture as a PNG, compressed fast.
pub fn save_rgba8(path: &Path, picture: &image::RgbaImage) -> Result<(), image::ImageError> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    PngEncoder::new_with_quality(file, CompressionType::Fast, FilterType::Sub).write_image(
        picture.as_raw(),
        picture.width(),
        picture.height(),
        image::ExtendedColorType::Rgba8,
    )
}

/// The file beside a batch report's pictures that holds its contact sheet.
pub const CONTACT_SHEET: &str = "contact-sheet.png";

/// A strip of 64-pixel thumbnails of `pictures`, in order, as a PNG: the student's
/// pictures of one task, for feedback that must stay small (PrairieLearn's 1 MB). None
/// when there is no picture.
pub fn contact_sheet(pictures: &[image::RgbaImage]) -> Option<Vec<u8>> {
    const THUMBNAIL: u32 = 64;
    if pictures.is_empty() {
        return None;
    }
    let mut sheet = image::RgbaImage::new(THUMBNAIL * pictures.len() as u32, THUMBNAIL);
    for (index, picture) in pictures.iter().enumerate() {
        let tile = image::imageops::thumbnail(picture, THUMBNAIL, THUMBNAIL);
        image::imageops::overlay(&mut sheet, &tile, i64::from(index as u32 * THUMBNAIL), 0);
    }
    let mut png = Vec::new();
    image::DynamicImage::ImageRgba8(sheet)
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .ok()?;
    Some(png)
}

/// Lays six faces out as a cross, 4 faces wide and 3 high:
///
/// ```text
///        +Y
///   -X   +Z   +X   -Z
///        -Y
/// ```
///
/// Each face is shown as stored (row 0 at the top), so the cross is a map of the memory
/// layout rather than a seamless panorama; the labels in the report name each cell.
pub fn cube_cross(faces: &[FloatImage]) -> FloatImage {
    let size = faces[0].width;
    let cells = [
        (2usize, 1usize, 0usize),
        (0, 1, 1),
        (1, 0, 2),
        (1, 2, 3),
        (1, 1, 4),
        (3, 1, 5),
    ];
    let mut cross = FloatImage::new(size * 4, size * 3, [0.08, 0.08, 0.08, 1.0]);
    for (column, row, face) in cells {
        let image = &faces[face];
        for y in 0..size.min(image.height) {
            for x in 0..size.min(image.width) {
                let at =
                    ((row as u32 * size + y) * cross.width + column as u32 * size + x) as usize;
                cross.pixels[at] = image.get(x, y);
            }
        }
    }
    cross
}
