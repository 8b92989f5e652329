//! Comparison of rendered cube-map faces against reference images, on the CPU.
//!
//! This module knows nothing about the GPU: it receives faces that were rendered into a
//! float target and read back, as [`FloatImage`]s in linear light, and judges each one
//! against its reference. Comparing in linear space on float data matters because an
//! sRGB or 8-bit target rounds differently between drivers and hides NaN and Inf, which
//! are among the bugs students' shaders produce.
//!
//! # What is compared
//!
//! Only the RGB channels are compared, because the faces are opaque and the alpha a
//! shader leaves behind is not part of what is being graded. Non-finite values are the
//! exception: a NaN or Inf in any channel, alpha included, fails the face.
//!
//! # The criteria
//!
//! [`compare`] measures a [`FaceStats`] and checks the criteria in the order of
//! [`Criterion`]; the first failing one decides the [`Verdict`], whose `reason` names it
//! with the measured value and the threshold:
//!
//! 1. [`Criterion::SizeMismatch`]: the images differ in size, or one is malformed.
//! 2. [`Criterion::NonFinite`]: any NaN or Inf in the actual image fails, always. They are
//!    counted separately and left out of every other statistic, which is computed over
//!    the pixels finite in both images, so that one NaN does not hide what the rest of the
//!    face looks like. A non-finite pixel in the reference, which a correct reference never
//!    has, is likewise left out of the statistics and marked in the difference image.
//! 3. [`Criterion::BadPixelShare`] and 4. [`Criterion::BadCluster`]: a pixel is bad if its
//!    largest RGB error exceeds `pixel_error` and no pixel within +-`position_tolerance_px`
//!    in the other image matches it, checked both ways (a missing thin line is only
//!    noticed from the reference's side, an extra one only from the rendering's). This is
//!    the fuzzy comparison of the Vulkan and GL conformance tests: drivers may legally
//!    move triangle edges by a pixel, since sub-pixel precision and tie-breaking rules
//!    differ. The share of bad pixels and the largest 8-connected cluster of them are both
//!    limited, because scattered edge pixels are conformant while a compact blob is a
//!    visible bug even when it is small.
//! 5. [`Criterion::MeanError`]: the mean absolute RGB error, without position tolerance,
//!    catches small errors spread over the whole face (a wrong exposure, a slightly wrong
//!    reflection vector) that never exceed `pixel_error` anywhere.
//! 6. [`Criterion::Flip`]: the mean of NVIDIA FLIP's perceptual error map, as in wgpu's
//!    own image tests, whose skybox example passes at a mean of 0.015. nv-flip takes
//!    sRGB-encoded 8-bit RGB, so both images are encoded as [`FloatImage::to_rgba8`]
//!    does, without alpha, and evaluated at 67 pixels per degree. FLIP is skipped, with
//!    `flip_mean` left at 0 and `flip_evaluated` false, on images smaller than
//!    [`FLIP_MIN_SIZE`] (8 px) on either axis, where its roughly 19 px wide filters would
//!    measure mostly edge clamping, and on images too large for nv-flip's 32-bit size
//!    arithmetic.
//!
//! Every threshold is data in [`Thresholds`], loaded from TOML by the caller, with a note
//! on where it was measured: how coarse a cube face may be before a bug becomes
//! invisible is a trade-off that has to be measured per course, not guessed here. A NaN
//! threshold or measurement counts as exceeding its limit, so a broken configuration
//! fails faces instead of passing them; [`Thresholds::validate`] reports it up front.
//!
//! # Outputs for the report
//!
//! Besides the statistics, a [`Comparison`] carries a difference image (bad pixels red,
//! NaN magenta, Inf cyan, the rest grey in proportion to their error) and the bad-pixel
//! mask, so that every failure can be shown next to the actual and reference images.
//! When a face fails, [`diagnose_face`] says what it looks like instead: blank, another
//! face, or its own or another face's reference mirrored, rotated or transposed, which
//! is how wrong face orientations and swapped direction components show up.
//!
//! # Determinism and speed
//!
//! Everything runs on one thread in a fixed order, with sums in f64, so the same inputs
//! give bit-identical results. The position-tolerance search only visits pixels whose
//! direct error is too large, so a face that nearly matches costs one pass over the
//! image plus FLIP.

#![forbid(unsafe_code)]

mod diagnose;
mod metrics;

pub use crate::image::{FloatImage, INF_RGBA8, NAN_RGBA8};
pub use diagnose::{diagnose_face, FaceDiagnosis, Symmetry};
pub use metrics::{
    compare, coverage_differs, matches, Comparison, Criterion, FaceStats, Thresholds, Verdict,
    DIFFERENCE_GAIN, FLIP_MIN_SIZE, FLIP_PIXELS_PER_DEGREE,
};
