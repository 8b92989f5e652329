//! PNG pictures for reports, and the cube cross.

use std::path::Path;

use crate::compare::FloatImage;

/// Saves a linear float image as an 8-bit sRGB PNG (NaN magenta, Inf cyan), compressed
/// fast: a report writes many small pictures, once each.
pub fn save_png(path: &Path, image: &FloatImage) -> Result<(), image::ImageError> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    PngEncoder::new_with_quality(file, CompressionType::Fast, FilterType::Sub).write_image(
        &image.to_rgba8(),
        image.width,
        image.height,
        image::ExtendedColorType::Rgba8,
    )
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
