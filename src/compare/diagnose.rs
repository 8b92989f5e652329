//! Says what a failed face looks like instead: another face, the same face mirrored or
//! rotated, an empty image, or non-finite output.

use super::metrics::{evaluate, judge, Mode, Thresholds};
use crate::image::{classify, Finiteness, FloatImage};
use crate::render::cube::FACE_NAMES;

/// What a failed face looks like instead of its reference.
///
/// Transforms describe what was done to the reference to obtain the actual image: for
/// `Rotated { degrees: 90 }` the actual face is the reference turned 90 degrees clockwise.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FaceDiagnosis {
    /// The face is (nearly) one colour, as when nothing but the clear colour or a
    /// constant was drawn: it passes the thresholds against a flat image of its own
    /// median colour.
    Empty,
    /// The face shows another face's reference unchanged.
    MatchesOtherFace { face: usize },
    /// The face shows its own reference mirrored left to right.
    MirroredHorizontally,
    /// The face shows its own reference mirrored top to bottom.
    MirroredVertically,
    /// The face shows its own reference rotated clockwise by 90, 180 or 270 degrees.
    Rotated { degrees: u32 },
    /// The face shows its own reference mirrored about the main diagonal (x and y
    /// swapped), the typical result of swapping two direction components.
    Transposed,
    /// The face shows its own reference mirrored about the anti-diagonal.
    AntiTransposed,
    /// The face shows another face's reference under a transform, named as by
    /// [`Symmetry::name`].
    MatchesOtherFaceTransformed { face: usize, transform: String },
    /// The face contains NaN or Inf, which fails every comparison.
    NonFinite,
    /// No candidate passes the thresholds.
    Unrecognised,
}

impl FaceDiagnosis {
    /// What the face looks like, said to a student.
    pub fn in_words(&self) -> String {
        match self {
            FaceDiagnosis::Empty => "empty: one colour, as if nothing was drawn".into(),
            FaceDiagnosis::MatchesOtherFace { face } => {
                format!("looks like face {}: two faces swapped?", face_name(*face))
            }
            FaceDiagnosis::MirroredHorizontally => Symmetry::MirrorHorizontal.in_words().into(),
            FaceDiagnosis::MirroredVertically => Symmetry::MirrorVertical.in_words().into(),
            FaceDiagnosis::Rotated { degrees } => format!("rotated {degrees} degrees clockwise"),
            FaceDiagnosis::Transposed => Symmetry::Transpose.in_words().into(),
            FaceDiagnosis::AntiTransposed => Symmetry::AntiTranspose.in_words().into(),
            FaceDiagnosis::MatchesOtherFaceTransformed { face, transform } => {
                let transform = Symmetry::ALL
                    .iter()
                    .find(|s| s.name() == transform)
                    .map_or(transform.as_str(), |s| s.in_words());
                format!("looks like face {}, {transform}", face_name(*face))
            }
            FaceDiagnosis::NonFinite => "NaN or Inf pixels".into(),
            FaceDiagnosis::Unrecognised => "like no face of the reference".into(),
        }
    }
}

fn face_name(face: usize) -> &'static str {
    FACE_NAMES.get(face).copied().unwrap_or("?")
}

/// The eight symmetries of a square (the dihedral group D4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    Identity,
    MirrorHorizontal,
    MirrorVertical,
    /// Clockwise.
    Rotate90,
    Rotate180,
    /// Clockwise, i.e. 90 degrees counter-clockwise.
    Rotate270,
    Transpose,
    AntiTranspose,
}

impl Symmetry {
    /// All eight, identity first: candidates are tried in this order and the earlier one
    /// wins a tie, so the simplest explanation is preferred.
    pub const ALL: [Symmetry; 8] = [
        Symmetry::Identity,
        Symmetry::MirrorHorizontal,
        Symmetry::MirrorVertical,
        Symmetry::Rotate90,
        Symmetry::Rotate180,
        Symmetry::Rotate270,
        Symmetry::Transpose,
        Symmetry::AntiTranspose,
    ];

    /// The snake_case name used in [`FaceDiagnosis::MatchesOtherFaceTransformed`].
    pub fn name(self) -> &'static str {
        match self {
            Symmetry::Identity => "identity",
            Symmetry::MirrorHorizontal => "mirror_horizontal",
            Symmetry::MirrorVertical => "mirror_vertical",
            Symmetry::Rotate90 => "rotate_90",
            Symmetry::Rotate180 => "rotate_180",
            Symmetry::Rotate270 => "rotate_270",
            Symmetry::Transpose => "transpose",
            Symmetry::AntiTranspose => "anti_transpose",
        }
    }

    /// The symmetry as a student reads it.
    pub fn in_words(self) -> &'static str {
        match self {
            Symmetry::Identity => "unchanged",
            Symmetry::MirrorHorizontal => "mirrored left to right",
            Symmetry::MirrorVertical => "mirrored top to bottom (y flipped?)",
            Symmetry::Rotate90 => "rotated 90 degrees clockwise",
            Symmetry::Rotate180 => "rotated 180 degrees",
            Symmetry::Rotate270 => "rotated 90 degrees counter-clockwise",
            Symmetry::Transpose => "mirrored about its diagonal (x and y swapped?)",
            Symmetry::AntiTranspose => "mirrored about its other diagonal",
        }
    }

    /// Whether the symmetry keeps a `width` x `height` image's size; the ones that swap
    /// the axes only make sense for square images.
    pub fn keeps_size(self, width: u32, height: u32) -> bool {
        width == height
            || matches!(
                self,
                Symmetry::Identity
                    | Symmetry::MirrorHorizontal
                    | Symmetry::MirrorVertical
                    | Symmetry::Rotate180
            )
    }

    /// Applies the symmetry to an image.
    pub fn apply(self, img: &FloatImage) -> FloatImage {
        match self {
            Symmetry::Identity => img.clone(),
            Symmetry::MirrorHorizontal => img.flipped_horizontally(),
            Symmetry::MirrorVertical => img.flipped_vertically(),
            Symmetry::Rotate90 => img.rotated_90(),
            Symmetry::Rotate180 => img.rotated_180(),
            Symmetry::Rotate270 => img.rotated_270(),
            Symmetry::Transpose => img.transposed(),
            Symmetry::AntiTranspose => img.anti_transposed(),
        }
    }
}

/// For a failed face, say what it looks like instead: compares `actual[face]` against
/// every expected face under the 8 square symmetries (identity, mirrors, rotations,
/// transposes) and picks the best match that passes the thresholds.
///
/// The checks run in this order, and the first that applies is the answer:
/// 1. `NonFinite` if the face holds any NaN or Inf, since such a face fails every
///    comparison and nothing can be said about its shape.
/// 2. `Empty` if the face passes the thresholds against a flat image of its own
///    per-channel median colour. This comes before matching because a blank face would
///    otherwise "match" any reference face that happens to be blank, which would hide the
///    more useful finding that nothing was drawn.
/// 3. The candidate with the lowest mean error among those that pass, where the
///    candidates are the transformed references `T(expected[e])` for every face `e` and
///    symmetry `T` (the face's own identity excluded, as that is the comparison that
///    failed). Its own face's transforms are tried first and earlier candidates win ties.
/// 4. Otherwise `Unrecognised`.
///
/// Candidates are judged by the same criteria as [`compare`](super::compare), but FLIP is
/// only computed for candidates that pass every cheaper criterion.
///
/// # Panics
///
/// Panics if `face >= actual.len()`.
pub fn diagnose_face(
    actual: &[FloatImage],
    expected: &[FloatImage],
    face: usize,
    thresholds: &Thresholds,
) -> FaceDiagnosis {
    assert!(
        face < actual.len(),
        "face {face} is out of range for {} actual faces",
        actual.len()
    );
    let img = &actual[face];
    if img
        .pixels
        .iter()
        .any(|p| classify(*p) != Finiteness::Finite)
    {
        return FaceDiagnosis::NonFinite;
    }
    if img.is_consistent() && looks_empty(img, thresholds) {
        return FaceDiagnosis::Empty;
    }

    let order = std::iter::once(face).chain((0..expected.len()).filter(|&e| e != face));
    let mut best: Option<(f32, usize, Symmetry)> = None;
    for e in order {
        let Some(reference) = expected.get(e) else {
            continue;
        };
        for sym in Symmetry::ALL {
            if (e == face && sym == Symmetry::Identity)
                || !sym.keeps_size(reference.width, reference.height)
            {
                continue;
            }
            let candidate = sym.apply(reference);
            let run = evaluate(img, &candidate, thresholds, Mode::VerdictOnly);
            if !judge(&run.stats, img, &candidate, thresholds).passed {
                continue;
            }
            let error = run.stats.mean_abs_error;
            if best.is_none_or(|(b, _, _)| error < b) {
                best = Some((error, e, sym));
            }
        }
    }

    match best {
        None => FaceDiagnosis::Unrecognised,
        Some((_, e, sym)) if e == face => match sym {
            Symmetry::MirrorHorizontal => FaceDiagnosis::MirroredHorizontally,
            Symmetry::MirrorVertical => FaceDiagnosis::MirroredVertically,
            Symmetry::Rotate90 => FaceDiagnosis::Rotated { degrees: 90 },
            Symmetry::Rotate180 => FaceDiagnosis::Rotated { degrees: 180 },
            Symmetry::Rotate270 => FaceDiagnosis::Rotated { degrees: 270 },
            Symmetry::Transpose => FaceDiagnosis::Transposed,
            Symmetry::AntiTranspose => FaceDiagnosis::AntiTransposed,
            // The face's own identity is never a candidate.
            Symmetry::Identity => FaceDiagnosis::Unrecognised,
        },
        Some((_, e, Symmetry::Identity)) => FaceDiagnosis::MatchesOtherFace { face: e },
        Some((_, e, sym)) => FaceDiagnosis::MatchesOtherFaceTransformed {
            face: e,
            transform: sym.name().to_string(),
        },
    }
}

/// Whether `img` passes the thresholds against a flat image of its median colour.
///
/// The median rather than the mean is the reference colour so that a few stray pixels,
/// which the share and cluster budgets allow, do not shift it.
fn looks_empty(img: &FloatImage, thresholds: &Thresholds) -> bool {
    if img.pixels.is_empty() {
        return true;
    }
    let mut colour = [0.0f32, 0.0, 0.0, 1.0];
    let mut channel = Vec::with_capacity(img.pixels.len());
    for (c, out) in colour.iter_mut().enumerate().take(3) {
        channel.clear();
        channel.extend(img.pixels.iter().map(|p| p[c]));
        let mid = channel.len() / 2;
        *out = *channel.select_nth_unstable_by(mid, f32::total_cmp).1;
    }
    let flat = FloatImage::new(img.width, img.height, colour);
    let run = evaluate(img, &flat, thresholds, Mode::VerdictOnly);
    judge(&run.stats, img, &flat, thresholds).passed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thresholds() -> Thresholds {
        Thresholds {
            pixel_error: 0.02,
            position_tolerance_px: 1,
            max_bad_share: 0.01,
            max_bad_cluster_px: 4,
            max_mean_error: 0.01,
            max_flip_mean: 0.05,
            note: "unit tests".into(),
        }
    }

    /// Six distinct, asymmetric faces: a gradient whose direction and tint depend on the
    /// face, with a marker square off the diagonals, so no symmetry maps one face onto
    /// itself or onto another.
    fn cube(size: u32) -> Vec<FloatImage> {
        (0..6)
            .map(|f| {
                let tint = f as f32 / 6.0;
                FloatImage::from_fn(size, size, |x, y| {
                    let (u, v) = (x as f32 / size as f32, y as f32 / size as f32);
                    let marker = x >= size / 8 && x < size / 8 + size / 6 && y >= size / 3;
                    let marker = marker && y < size / 3 + size / 6;
                    if marker {
                        [1.0, 1.0 - tint, tint, 1.0]
                    } else {
                        let g = match f % 3 {
                            0 => 0.8 * u + 0.1 * v,
                            1 => 0.3 * u + 0.6 * v * v,
                            _ => 0.7 * (u * v) + 0.2 * u,
                        };
                        [g, 0.5 * tint + 0.2 * v, 0.9 - 0.5 * g, 1.0]
                    }
                })
            })
            .collect()
    }

    #[test]
    fn finds_a_swapped_face() {
        let expected = cube(64);
        let mut actual = expected.clone();
        actual.swap(0, 1);
        assert_eq!(
            diagnose_face(&actual, &expected, 0, &thresholds()),
            FaceDiagnosis::MatchesOtherFace { face: 1 }
        );
        assert_eq!(
            diagnose_face(&actual, &expected, 1, &thresholds()),
            FaceDiagnosis::MatchesOtherFace { face: 0 }
        );
    }

    #[test]
    fn finds_a_horizontally_mirrored_face() {
        let expected = cube(64);
        let mut actual = expected.clone();
        actual[2] = expected[2].flipped_horizontally();
        assert_eq!(
            diagnose_face(&actual, &expected, 2, &thresholds()),
            FaceDiagnosis::MirroredHorizontally
        );
        actual[3] = expected[3].flipped_vertically();
        assert_eq!(
            diagnose_face(&actual, &expected, 3, &thresholds()),
            FaceDiagnosis::MirroredVertically
        );
    }

    #[test]
    fn finds_a_rotated_face() {
        let expected = cube(64);
        let mut actual = expected.clone();
        actual[4] = expected[4].rotated_90();
        assert_eq!(
            diagnose_face(&actual, &expected, 4, &thresholds()),
            FaceDiagnosis::Rotated { degrees: 90 }
        );
        actual[4] = expected[4].rotated_270();
        assert_eq!(
            diagnose_face(&actual, &expected, 4, &thresholds()),
            FaceDiagnosis::Rotated { degrees: 270 }
        );
        actual[5] = expected[5].transposed();
        assert_eq!(
            diagnose_face(&actual, &expected, 5, &thresholds()),
            FaceDiagnosis::Transposed
        );
    }

    #[test]
    fn finds_another_face_transformed() {
        let expected = cube(64);
        let mut actual = expected.clone();
        actual[0] = expected[3].rotated_180();
        assert_eq!(
            diagnose_face(&actual, &expected, 0, &thresholds()),
            FaceDiagnosis::MatchesOtherFaceTransformed {
                face: 3,
                transform: "rotate_180".into()
            }
        );
    }

    #[test]
    fn finds_an_empty_face() {
        let expected = cube(64);
        let mut actual = expected.clone();
        actual[1] = FloatImage::new(64, 64, [0.1, 0.2, 0.3, 1.0]);
        // A couple of stray pixels, as the edge of a distant object would leave.
        actual[1].pixels[100] = [1.0; 4];
        actual[1].pixels[2000] = [0.0, 1.0, 0.0, 1.0];
        assert_eq!(
            diagnose_face(&actual, &expected, 1, &thresholds()),
            FaceDiagnosis::Empty
        );
    }

    #[test]
    fn reports_non_finite_and_unrecognised() {
        let expected = cube(32);
        let mut actual = expected.clone();
        actual[0].pixels[7][1] = f32::NAN;
        assert_eq!(
            diagnose_face(&actual, &expected, 0, &thresholds()),
            FaceDiagnosis::NonFinite
        );
        // A checkerboard is neither blank nor like any face.
        actual[0] = FloatImage::from_fn(32, 32, |x, y| {
            let v = ((x / 4 + y / 4) % 2) as f32;
            [v, v, v, 1.0]
        });
        assert_eq!(
            diagnose_face(&actual, &expected, 0, &thresholds()),
            FaceDiagnosis::Unrecognised
        );
    }

    #[test]
    fn every_symmetry_is_its_own_inverse_or_paired() {
        let img = cube(16).swap_remove(0);
        for sym in Symmetry::ALL {
            let inverse = match sym {
                Symmetry::Rotate90 => Symmetry::Rotate270,
                Symmetry::Rotate270 => Symmetry::Rotate90,
                s => s,
            };
            assert_eq!(inverse.apply(&sym.apply(&img)), img, "{}", sym.name());
        }
        let distinct: std::collections::HashSet<Vec<u32>> = Symmetry::ALL
            .iter()
            .map(|s| {
                s.apply(&img)
                    .pixels
                    .iter()
                    .map(|p| p[0].to_bits())
                    .collect()
            })
            .collect();
        assert_eq!(distinct.len(), 8, "the test image must be asymmetric");
    }

    /// Prints how long diagnosing one 256x256 face against six references takes; run with
    /// `cargo test --release timing -- --nocapture`.
    #[test]
    fn timing_diagnosis_256() {
        let expected = cube(256);
        let mut actual = expected.clone();
        actual[5] = expected[5].anti_transposed();
        let start = std::time::Instant::now();
        let d = diagnose_face(&actual, &expected, 5, &thresholds());
        let ms = start.elapsed().as_secs_f64() * 1e3;
        assert_eq!(d, FaceDiagnosis::AntiTransposed);
        println!("TIMING diagnose_face() 256x256 against 6 faces x 8 symmetries: {ms:.1} ms");
    }
}
