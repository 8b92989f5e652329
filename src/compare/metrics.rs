//! Per-face comparison: statistics, the position-tolerant bad-pixel test, clusters, FLIP,
//! and the verdict.

use std::cmp::Ordering;

use crate::image::{classify, linear_to_srgb8, Finiteness, FloatImage};

/// Thresholds are data (read from TOML by the caller via serde), each with a note on where
/// it was measured.
#[derive(Clone, Debug, serde::Deserialize, serde::Serialize, PartialEq)]
pub struct Thresholds {
    /// A pixel is "bad" if the maximum over RGB channels of |actual - expected| exceeds
    /// this (linear units).
    pub pixel_error: f32,
    /// +-N px: a pixel is only bad if no pixel within the (2N+1)^2 window of the other
    /// image matches within `pixel_error`; checked both ways (actual -> expected and
    /// expected -> actual).
    pub position_tolerance_px: u32,
    /// Share of bad pixels allowed (0..1).
    pub max_bad_share: f32,
    /// Largest 8-connected cluster of bad pixels allowed.
    pub max_bad_cluster_px: u32,
    /// Mean absolute error over RGB allowed.
    pub max_mean_error: f32,
    /// FLIP mean allowed.
    pub max_flip_mean: f32,
    /// Where and on which device these numbers were measured.
    #[serde(default)]
    pub note: String,
}

impl Thresholds {
    /// Checks that every limit is a finite, non-negative number and that the share is at
    /// most 1, so that a typo in a TOML file is reported when it is loaded rather than
    /// turning into a face that can never (or always) pass.
    pub fn validate(&self) -> Result<(), String> {
        let limits = [
            ("pixel_error", self.pixel_error),
            ("max_bad_share", self.max_bad_share),
            ("max_mean_error", self.max_mean_error),
            ("max_flip_mean", self.max_flip_mean),
        ];
        for (name, value) in limits {
            if !value.is_finite() || value < 0.0 {
                return Err(format!(
                    "threshold `{name}` is {value}; it must be a finite, non-negative number"
                ));
            }
        }
        if self.max_bad_share > 1.0 {
            return Err(format!(
                "threshold `max_bad_share` is {}; it is a share and must be at most 1",
                self.max_bad_share
            ));
        }
        Ok(())
    }

    /// The thresholds for an image of values (a varying drawn as a colour): FLIP models
    /// how a person sees a picture, so it is not measured; every other criterion holds.
    pub fn for_values(&self) -> Thresholds {
        Thresholds {
            max_flip_mean: f32::INFINITY,
            ..self.clone()
        }
    }
}

/// The criteria a face is judged by, in the order in which they are checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    SizeMismatch,
    NonFinite,
    BadPixelShare,
    BadCluster,
    MeanError,
    Flip,
}

/// What was measured on one face.
///
/// Error statistics cover only the pixels that are finite in both images; NaN and Inf
/// pixels of the actual image are counted in `nan_count` and `inf_count` instead (a pixel
/// with both counts as NaN). On a size mismatch nothing but the size and the non-finite
/// counts is measured, and the rest is zero.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FaceStats {
    /// Width of the actual image.
    pub width: u32,
    /// Height of the actual image.
    pub height: u32,
    /// Pixels of the actual image with a NaN in any channel (alpha included).
    pub nan_count: u64,
    /// Pixels of the actual image with an infinity, but no NaN, in any channel.
    pub inf_count: u64,
    /// Largest |actual - expected| over RGB channels, without position tolerance.
    pub max_abs_error: f32,
    /// Mean |actual - expected| over RGB channels, without position tolerance.
    pub mean_abs_error: f32,
    /// Pixels that are bad after position tolerance.
    pub bad_pixels: u64,
    /// `bad_pixels` divided by the number of pixels finite in both images.
    pub bad_share: f32,
    /// Size of the largest 8-connected cluster of bad pixels.
    pub largest_bad_cluster: u64,
    /// Mean of NVIDIA FLIP's error map; 0 when `flip_evaluated` is false.
    pub flip_mean: f32,
    /// Whether FLIP was run: it is skipped on images smaller than [`FLIP_MIN_SIZE`] on
    /// either axis, on images too large for nv-flip's 32-bit size arithmetic, and on a
    /// size mismatch.
    pub flip_evaluated: bool,
}

/// The outcome for one face.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Verdict {
    pub passed: bool,
    /// The first failing criterion in [`Criterion`] order; `None` when the face passed.
    pub deciding: Option<Criterion>,
    /// One sentence naming the criterion and the measured value against the threshold.
    pub reason: String,
}

/// Everything a report needs for one face.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub stats: FaceStats,
    pub verdict: Verdict,
    /// A visual difference at the expected image's size: bad pixels are red, NaN pixels
    /// magenta, Inf pixels cyan, and every other pixel is grey with brightness
    /// proportional to its error (see [`DIFFERENCE_GAIN`]).
    pub difference: FloatImage,
    /// Row-major, at the expected image's size: `true` where a pixel is bad after position
    /// tolerance. Non-finite pixels are not in the mask (they are counted separately and
    /// coloured in `difference`), so the mask holds exactly `stats.bad_pixels` entries set.
    /// On a size mismatch every entry is `true`, because no pixel could be matched.
    pub bad_mask: Vec<bool>,
}

/// Below this many pixels on either axis FLIP is not run: its filters span about 19 px at
/// the default 67 pixels per degree, so on a tiny image the result is dominated by edge
/// clamping and says little about what a viewer would see.
pub const FLIP_MIN_SIZE: u32 = 8;

/// The viewing condition FLIP is evaluated under: nv-flip's default of 67 pixels per
/// degree (a 0.7 m viewing distance from a 24" 4K monitor), which is also what wgpu's own
/// image tests use, so their thresholds carry over.
pub const FLIP_PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

/// In the difference image a pixel whose error equals `pixel_error` is drawn at this
/// linear grey (about mid-grey once sRGB-encoded), and brightness grows linearly with the
/// error up to white at four times the threshold, so that errors well under the
/// threshold are still visible while those near it are clearly brighter.
pub const DIFFERENCE_GAIN: f32 = 0.25;

const BAD_RGBA: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
const NAN_RGBA: [f32; 4] = [1.0, 0.0, 1.0, 1.0];
const INF_RGBA: [f32; 4] = [0.0, 1.0, 1.0, 1.0];

/// Compares a rendered face against its reference.
///
/// See the [module documentation](super) for the rules. The result is deterministic: the
/// computation is single-threaded and all sums run in a fixed order in f64.
pub fn compare(actual: &FloatImage, expected: &FloatImage, thresholds: &Thresholds) -> Comparison {
    let run = evaluate(actual, expected, thresholds, Mode::Full);
    let verdict = judge(&run.stats, actual, expected, thresholds);
    let outputs = run
        .outputs
        .expect("full evaluation always produces outputs");
    Comparison {
        stats: run.stats,
        verdict,
        difference: outputs.difference,
        bad_mask: outputs.bad_mask,
    }
}

/// Whether `actual` passes against `expected`, decided as cheaply as [`compare`] would
/// decide it (no difference image; FLIP only when every earlier criterion passed).
pub fn matches(actual: &FloatImage, expected: &FloatImage, thresholds: &Thresholds) -> bool {
    let run = evaluate(actual, expected, thresholds, Mode::VerdictOnly);
    judge(&run.stats, actual, expected, thresholds).passed
}

/// Whether two images of values (drawn over transparent black) cover different pixels: a
/// pixel drawn in one (alpha over one half) and not drawn anywhere within
/// ±`position_tolerance_px` in the other counts against `max_bad_share`.
pub fn coverage_differs(
    actual: &FloatImage,
    expected: &FloatImage,
    thresholds: &Thresholds,
) -> bool {
    if size_mismatch(actual, expected) {
        return true;
    }
    let (w, h) = (actual.width as i64, actual.height as i64);
    let r = i64::from(thresholds.position_tolerance_px);
    let drawn = |image: &FloatImage, x: i64, y: i64| image.pixels[(y * w + x) as usize][3] > 0.5;
    let covered_near = |image: &FloatImage, x: i64, y: i64, wanted: bool| {
        (y - r..=y + r).any(|ny| {
            (x - r..=x + r).any(|nx| {
                (0..w).contains(&nx) && (0..h).contains(&ny) && drawn(image, nx, ny) == wanted
            })
        })
    };
    let mut differing = 0u64;
    for y in 0..h {
        for x in 0..w {
            let (a, e) = (drawn(actual, x, y), drawn(expected, x, y));
            if a != e && (!covered_near(expected, x, y, a) || !covered_near(actual, x, y, e)) {
                differing += 1;
            }
        }
    }
    exceeds(
        share(differing, (w * h) as u64) as f64,
        thresholds.max_bad_share as f64,
    )
}

/// How much work [`evaluate`] does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mode {
    /// Every statistic, the difference image and the mask, as a report needs.
    Full,
    /// Only enough to decide pass or fail: FLIP, the most expensive step, runs only when
    /// every earlier criterion passed, and no images are built. The diagnosis uses this to
    /// try dozens of candidate matches cheaply.
    VerdictOnly,
}

pub(crate) struct Evaluation {
    pub(crate) stats: FaceStats,
    outputs: Option<Outputs>,
}

struct Outputs {
    difference: FloatImage,
    bad_mask: Vec<bool>,
}

/// Measures `actual` against `expected`; [`judge`] turns the result into a verdict.
pub(crate) fn evaluate(
    actual: &FloatImage,
    expected: &FloatImage,
    thresholds: &Thresholds,
    mode: Mode,
) -> Evaluation {
    let mut stats = unmeasured_stats(actual);

    if size_mismatch(actual, expected) {
        let outputs = (mode == Mode::Full).then(|| mismatch_outputs(expected));
        return Evaluation { stats, outputs };
    }

    let w = actual.width as usize;
    let h = actual.height as usize;

    // Both images are copied into RGB triples with every non-finite pixel replaced by NaN.
    // A NaN never compares as within tolerance, so non-finite pixels can neither match nor
    // be matched in the search below without any extra test in its inner loop.
    let a = to_rgb_nan(actual);
    let e = to_rgb_nan(expected);

    let direct = direct_errors(&a, &e);
    stats.max_abs_error = direct.max;
    stats.mean_abs_error = if direct.finite_count == 0 {
        0.0
    } else {
        (direct.sum / (3.0 * direct.finite_count as f64)) as f32
    };

    let search = search_bad_pixels(&a, &e, &direct, w, h, thresholds, mode);
    stats.bad_pixels = search.bad_count;
    stats.bad_share = share(search.bad_count, direct.finite_count);
    if !search.share_failed {
        stats.largest_bad_cluster = largest_cluster(&search.bad, w, h);
    }

    let earlier_pass = judge_before_flip(&stats, thresholds).is_none();
    let perceptual = thresholds.max_flip_mean.is_finite();
    if perceptual && (mode == Mode::Full || earlier_pass) {
        if let Some(mean) = flip_mean(&a, &e, &direct.finite, actual.width, actual.height) {
            stats.flip_mean = mean;
            stats.flip_evaluated = true;
        }
    }

    let outputs = (mode == Mode::Full).then(|| {
        full_outputs(
            actual,
            expected,
            thresholds.pixel_error,
            &direct,
            search.bad,
        )
    });
    Evaluation { stats, outputs }
}

/// The statistics before any comparison: the actual image's size and non-finite counts,
/// and zero for the rest (all that a size mismatch reports).
fn unmeasured_stats(actual: &FloatImage) -> FaceStats {
    let (nan_count, inf_count) = count_non_finite(actual);
    FaceStats {
        width: actual.width,
        height: actual.height,
        nan_count,
        inf_count,
        max_abs_error: 0.0,
        mean_abs_error: 0.0,
        bad_pixels: 0,
        bad_share: 0.0,
        largest_bad_cluster: 0,
        flip_mean: 0.0,
        flip_evaluated: false,
    }
}

/// The outputs on a size mismatch, at the expected image's size (empty if that image is
/// inconsistent): no pixel could be matched, so every pixel is bad.
fn mismatch_outputs(expected: &FloatImage) -> Outputs {
    let n = if expected.is_consistent() {
        expected.pixels.len()
    } else {
        0
    };
    Outputs {
        difference: FloatImage {
            width: expected.width,
            height: expected.height,
            pixels: vec![BAD_RGBA; n],
        },
        bad_mask: vec![true; n],
    }
}

/// What the first pass of [`evaluate`] measures per pixel, and the sums over the pixels
/// finite in both images that the error statistics come from.
struct DirectErrors {
    /// The largest |actual - expected| over RGB channels, per pixel (0 where non-finite).
    err: Vec<f32>,
    /// Whether a pixel is finite in both images.
    finite: Vec<bool>,
    /// The sum of |actual - expected| over every channel of the finite pixels, in order.
    sum: f64,
    /// The largest of `err`.
    max: f32,
    /// How many pixels are finite in both images.
    finite_count: u64,
}

/// First pass: direct per-pixel error, and which pixels need the neighbourhood search.
fn direct_errors(a: &[[f32; 3]], e: &[[f32; 3]]) -> DirectErrors {
    let len = a.len();
    let mut err = vec![0.0f32; len];
    let mut finite = vec![false; len];
    let mut sum = 0.0f64;
    let mut max = 0.0f32;
    let mut finite_count = 0u64;
    for i in 0..len {
        let (p, q) = (a[i], e[i]);
        if p[0].is_nan() || q[0].is_nan() {
            continue;
        }
        let d = [
            (p[0] - q[0]).abs(),
            (p[1] - q[1]).abs(),
            (p[2] - q[2]).abs(),
        ];
        let m = d[0].max(d[1]).max(d[2]);
        sum += d[0] as f64 + d[1] as f64 + d[2] as f64;
        max = max.max(m);
        err[i] = m;
        finite[i] = true;
        finite_count += 1;
    }
    DirectErrors {
        err,
        finite,
        sum,
        max,
        finite_count,
    }
}

/// What the second pass of [`evaluate`] found.
struct BadPixels {
    /// Row-major: whether a pixel is bad after position tolerance.
    bad: Vec<bool>,
    /// How many entries of `bad` are set.
    bad_count: u64,
    /// Whether the search stopped early because the share criterion was certain to fail
    /// (verdict-only mode), leaving `bad` incomplete.
    share_failed: bool,
}

/// Second pass: position tolerance, only for pixels whose direct error is too large.
/// A pixel that matches directly matches both ways with the window's centre, so the
/// search cost is proportional to the number of mismatching pixels, not the image.
fn search_bad_pixels(
    a: &[[f32; 3]],
    e: &[[f32; 3]],
    direct: &DirectErrors,
    w: usize,
    h: usize,
    thresholds: &Thresholds,
    mode: Mode,
) -> BadPixels {
    let (err, finite) = (&direct.err, &direct.finite);
    let t = thresholds.pixel_error;
    let n = thresholds.position_tolerance_px as usize;
    let mut bad = vec![false; w * h];
    let mut bad_count = 0u64;
    // In verdict-only mode the search stops as soon as the share criterion is certain to
    // fail. The share only grows with more bad pixels and the test below is the one
    // `judge` applies, so stopping early never changes the verdict; it only leaves the
    // other statistics incomplete, which that mode does not promise anyway.
    let mut share_failed = false;
    'search: for y in 0..h {
        let (y0, y1) = (y.saturating_sub(n), (y + n).min(h - 1));
        for x in 0..w {
            let i = y * w + x;
            // With a NaN threshold no comparison holds, so every finite pixel ends up bad
            // and the face fails instead of passing on a broken threshold.
            if !finite[i] || err[i] <= t {
                continue;
            }
            let (x0, x1) = (x.saturating_sub(n), (x + n).min(w - 1));
            let is_bad = n == 0
                || !window_has_match(a[i], e, w, x0, x1, y0, y1, t)
                || !window_has_match(e[i], a, w, x0, x1, y0, y1, t);
            if is_bad {
                bad[i] = true;
                bad_count += 1;
                if mode == Mode::VerdictOnly
                    && exceeds(
                        share(bad_count, direct.finite_count) as f64,
                        thresholds.max_bad_share as f64,
                    )
                {
                    share_failed = true;
                    break 'search;
                }
            }
        }
    }
    BadPixels {
        bad,
        bad_count,
        share_failed,
    }
}

/// The difference image and the bad-pixel mask a full evaluation reports, from the two
/// passes' results (`t` is the pixel-error threshold, which scales the grey).
fn full_outputs(
    actual: &FloatImage,
    expected: &FloatImage,
    t: f32,
    direct: &DirectErrors,
    bad: Vec<bool>,
) -> Outputs {
    let (err, finite) = (&direct.err, &direct.finite);
    let scale = DIFFERENCE_GAIN / t.max(1.0 / 255.0);
    let pixels = (0..bad.len())
        .map(|i| {
            if bad[i] {
                BAD_RGBA
            } else if finite[i] {
                let g = (err[i] * scale).min(1.0);
                [g, g, g, 1.0]
            } else {
                // The actual image's own fault is shown first; a non-finite pixel in
                // the reference only shows where the actual pixel is finite.
                let which = match classify(actual.pixels[i]) {
                    Finiteness::Finite => classify(expected.pixels[i]),
                    f => f,
                };
                if which == Finiteness::Inf {
                    INF_RGBA
                } else {
                    NAN_RGBA
                }
            }
        })
        .collect();
    Outputs {
        difference: FloatImage {
            width: actual.width,
            height: actual.height,
            pixels,
        },
        bad_mask: bad,
    }
}

/// The share of bad pixels as reported, computed in one place so that the early exit in
/// [`evaluate`] and the verdict round it identically.
fn share(bad: u64, finite: u64) -> f32 {
    if finite == 0 {
        0.0
    } else {
        (bad as f64 / finite as f64) as f32
    }
}

fn size_mismatch(actual: &FloatImage, expected: &FloatImage) -> bool {
    !actual.is_consistent()
        || !expected.is_consistent()
        || actual.width != expected.width
        || actual.height != expected.height
}

fn count_non_finite(img: &FloatImage) -> (u64, u64) {
    let (mut nan, mut inf) = (0, 0);
    for p in &img.pixels {
        match classify(*p) {
            Finiteness::Finite => {}
            Finiteness::Nan => nan += 1,
            Finiteness::Inf => inf += 1,
        }
    }
    (nan, inf)
}

fn to_rgb_nan(img: &FloatImage) -> Vec<[f32; 3]> {
    img.pixels
        .iter()
        .map(|p| {
            if classify(*p) == Finiteness::Finite {
                [p[0], p[1], p[2]]
            } else {
                [f32::NAN; 3]
            }
        })
        .collect()
}

/// Whether any pixel of `img` in the window `[x0, x1] x [y0, y1]` matches `p` within `t`
/// on every RGB channel.
///
/// This is the hot loop of the comparison. Each window row is one contiguous slice, and
/// the three channel tests are combined with a non-short-circuiting `&` so the compiler
/// can evaluate them without branches; a NaN on either side makes a test false, so NaN
/// pixels never match.
#[allow(clippy::too_many_arguments)]
#[inline]
fn window_has_match(
    p: [f32; 3],
    img: &[[f32; 3]],
    w: usize,
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
    t: f32,
) -> bool {
    (y0..=y1).any(|y| {
        img[y * w + x0..=y * w + x1].iter().any(|q| {
            ((p[0] - q[0]).abs() <= t) & ((p[1] - q[1]).abs() <= t) & ((p[2] - q[2]).abs() <= t)
        })
    })
}

/// Size of the largest 8-connected component of `true` pixels, by an explicit-stack flood
/// fill (no recursion, so a face that is entirely bad cannot overflow the stack).
pub(crate) fn largest_cluster(mask: &[bool], w: usize, h: usize) -> u64 {
    let mut seen = vec![false; mask.len()];
    let mut stack = Vec::new();
    let mut largest = 0u64;
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        let mut size = 0u64;
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % w, i / w);
            for ny in y.saturating_sub(1)..=(y + 1).min(h - 1) {
                for nx in x.saturating_sub(1)..=(x + 1).min(w - 1) {
                    let j = ny * w + nx;
                    if mask[j] && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        largest = largest.max(size);
    }
    largest
}

/// Runs NVIDIA FLIP and returns the mean of its error map over the pixels finite in both
/// images, or `None` where FLIP is skipped (see [`FaceStats::flip_evaluated`]).
///
/// nv-flip takes tightly packed sRGB-encoded RGB8 images, so both are encoded the same
/// way as [`FloatImage::to_rgba8`] without alpha. A pixel that is not finite in one image
/// is given the other image's value (black if neither is finite) so that FLIP, whose
/// filters spread every pixel over its neighbours, is not disturbed by a value that is
/// already failed and counted by the non-finite criterion.
fn flip_mean(
    a: &[[f32; 3]],
    e: &[[f32; 3]],
    finite: &[bool],
    width: u32,
    height: u32,
) -> Option<f32> {
    if width < FLIP_MIN_SIZE || height < FLIP_MIN_SIZE {
        return None;
    }
    // nv-flip computes `width * height * 3` in u32 before handing the buffer to C++.
    let bytes = (width as u64) * (height as u64) * 3;
    if bytes > u32::MAX as u64 {
        return None;
    }
    let mut test = Vec::with_capacity(bytes as usize);
    let mut reference = Vec::with_capacity(bytes as usize);
    for (p, q) in a.iter().zip(e) {
        let (p, q) = match (p[0].is_nan(), q[0].is_nan()) {
            (false, false) => (p, q),
            (true, false) => (q, q),
            (false, true) => (p, p),
            (true, true) => (&[0.0; 3], &[0.0; 3]),
        };
        test.extend(p.iter().map(|&c| linear_to_srgb8(c)));
        reference.extend(q.iter().map(|&c| linear_to_srgb8(c)));
    }
    let test = nv_flip::FlipImageRgb8::with_data(width, height, &test);
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, &reference);
    let map = nv_flip::flip(reference, test, FLIP_PIXELS_PER_DEGREE).to_vec();
    let (mut sum, mut count) = (0.0f64, 0u64);
    for (v, &f) in map.iter().zip(finite) {
        if f {
            sum += *v as f64;
            count += 1;
        }
    }
    Some(if count == 0 {
        0.0
    } else {
        (sum / count as f64) as f32
    })
}

/// True when `value` is over `limit`, or when either is NaN, so that a broken measurement
/// or a broken threshold fails the face instead of passing it silently.
fn exceeds(value: f64, limit: f64) -> bool {
    !matches!(
        value.partial_cmp(&limit),
        Some(Ordering::Less | Ordering::Equal)
    )
}

/// The first failing criterion among those measured before FLIP, with its reason.
fn judge_before_flip(stats: &FaceStats, th: &Thresholds) -> Option<(Criterion, String)> {
    let non_finite = stats.nan_count + stats.inf_count;
    if non_finite > 0 {
        return Some((
            Criterion::NonFinite,
            format!(
                "Non-finite output: the face has {} NaN and {} Inf pixels, and any non-finite \
                 pixel is a failure.",
                stats.nan_count, stats.inf_count
            ),
        ));
    }
    if exceeds(stats.bad_share as f64, th.max_bad_share as f64) {
        return Some((
            Criterion::BadPixelShare,
            format!(
                "Bad-pixel share: {} of the pixels ({} px) differ by more than {} even within \
                 +-{} px, over the allowed {}.",
                stats.bad_share,
                stats.bad_pixels,
                th.pixel_error,
                th.position_tolerance_px,
                th.max_bad_share
            ),
        ));
    }
    if exceeds(
        stats.largest_bad_cluster as f64,
        th.max_bad_cluster_px as f64,
    ) {
        return Some((
            Criterion::BadCluster,
            format!(
                "Bad-pixel cluster: the largest 8-connected cluster of bad pixels has {} px, \
                 over the allowed {} px.",
                stats.largest_bad_cluster, th.max_bad_cluster_px
            ),
        ));
    }
    if exceeds(stats.mean_abs_error as f64, th.max_mean_error as f64) {
        return Some((
            Criterion::MeanError,
            format!(
                "Mean error: the mean absolute RGB error is {}, over the allowed {}.",
                stats.mean_abs_error, th.max_mean_error
            ),
        ));
    }
    None
}

/// Applies the criteria in [`Criterion`] order; the first failing one decides.
pub(crate) fn judge(
    stats: &FaceStats,
    actual: &FloatImage,
    expected: &FloatImage,
    th: &Thresholds,
) -> Verdict {
    let failure = if size_mismatch(actual, expected) {
        Some((Criterion::SizeMismatch, size_reason(actual, expected)))
    } else if let Some(f) = judge_before_flip(stats, th) {
        Some(f)
    } else if stats.flip_evaluated && exceeds(stats.flip_mean as f64, th.max_flip_mean as f64) {
        Some((
            Criterion::Flip,
            format!(
                "FLIP: the mean FLIP error is {}, over the allowed {}.",
                stats.flip_mean, th.max_flip_mean
            ),
        ))
    } else {
        None
    };
    match failure {
        Some((criterion, reason)) => Verdict {
            passed: false,
            deciding: Some(criterion),
            reason,
        },
        None => {
            let flip = if stats.flip_evaluated {
                format!("FLIP {} <= {}", stats.flip_mean, th.max_flip_mean)
            } else {
                format!("FLIP not run (smaller than {FLIP_MIN_SIZE} px)")
            };
            Verdict {
                passed: true,
                deciding: None,
                reason: format!(
                    "Passed: every criterion is within its threshold (bad share {} <= {}, \
                     largest cluster {} px <= {} px, mean error {} <= {}, {}).",
                    stats.bad_share,
                    th.max_bad_share,
                    stats.largest_bad_cluster,
                    th.max_bad_cluster_px,
                    stats.mean_abs_error,
                    th.max_mean_error,
                    flip
                ),
            }
        }
    }
}

fn size_reason(actual: &FloatImage, expected: &FloatImage) -> String {
    let describe = |img: &FloatImage| {
        if img.is_consistent() {
            format!("{}x{} px", img.width, img.height)
        } else {
            format!(
                "malformed ({}x{} px declared but {} pixels stored)",
                img.width,
                img.height,
                img.pixels.len()
            )
        }
    };
    format!(
        "Size mismatch: the actual face is {} and the reference is {}.",
        describe(actual),
        describe(expected)
    )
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

    /// A smooth gradient with a sharp-edged square, so that a shift produces mismatches
    /// only on the square's edges, as with rasterisation differences between drivers.
    fn scene(w: u32, h: u32, dx: i64) -> FloatImage {
        FloatImage::from_fn(w, h, |x, y| {
            let xs = x as i64 - dx;
            let inside = (40..80).contains(&xs) && (30..70).contains(&y);
            if inside {
                [0.9, 0.8, 0.1, 1.0]
            } else {
                let u = xs as f32 / w as f32;
                let v = y as f32 / h as f32;
                [0.2 + 0.3 * u, 0.1 + 0.3 * v, 0.4, 1.0]
            }
        })
    }

    #[test]
    fn identical_images_pass() {
        let img = scene(128, 128, 0);
        let c = compare(&img, &img, &thresholds());
        assert!(c.verdict.passed, "{}", c.verdict.reason);
        assert_eq!(c.verdict.deciding, None);
        assert_eq!(c.stats.max_abs_error, 0.0);
        assert_eq!(c.stats.bad_pixels, 0);
        assert!(c.stats.flip_evaluated);
        assert_eq!(c.stats.flip_mean, 0.0);
        assert!(c.bad_mask.iter().all(|b| !b));
        assert!(c.verdict.reason.starts_with("Passed"));
    }

    #[test]
    fn one_pixel_shift_passes_with_tolerance_one_only() {
        let expected = scene(128, 128, 0);
        let actual = scene(128, 128, 1);
        let c = compare(&actual, &expected, &thresholds());
        assert!(c.verdict.passed, "{}", c.verdict.reason);
        assert_eq!(c.stats.bad_pixels, 0);
        assert!(c.stats.max_abs_error > 0.5, "the shift must be visible");

        let strict = Thresholds {
            position_tolerance_px: 0,
            ..thresholds()
        };
        let c = compare(&actual, &expected, &strict);
        assert!(!c.verdict.passed);
        // Both vertical edges of the 40 px tall square mismatch.
        assert_eq!(c.stats.bad_pixels, 80);
        assert_eq!(c.stats.largest_bad_cluster, 40);
        assert_eq!(c.verdict.deciding, Some(Criterion::BadCluster));
        assert_eq!(c.bad_mask.iter().filter(|b| **b).count(), 80);
        assert_eq!(c.difference.get(40, 50), BAD_RGBA);
    }

    #[test]
    fn tolerance_is_checked_both_ways() {
        // The reference has a one-pixel line that the rendering lacks. Every actual pixel
        // finds a matching background pixel next to the line, so only the
        // expected -> actual direction can notice that the line is missing.
        let expected = FloatImage::from_fn(64, 64, |x, _| {
            if x == 30 {
                [1.0; 4]
            } else {
                [0.0, 0.0, 0.0, 1.0]
            }
        });
        let actual = FloatImage::new(64, 64, [0.0, 0.0, 0.0, 1.0]);
        let c = compare(&actual, &expected, &thresholds());
        assert_eq!(c.stats.bad_pixels, 64);
        assert_eq!(c.stats.largest_bad_cluster, 64);
        assert!(!c.verdict.passed);
        // And the other way round: an extra line in the rendering.
        let c = compare(&expected, &actual, &thresholds());
        assert_eq!(c.stats.bad_pixels, 64);
    }

    #[test]
    fn single_bad_pixel_passes_but_a_blob_fails_on_cluster() {
        let expected = scene(128, 128, 0);
        let mut one = expected.clone();
        one.pixels[100 * 128 + 10] = [1.0, 0.0, 1.0, 1.0];
        let c = compare(&one, &expected, &thresholds());
        assert!(c.verdict.passed, "{}", c.verdict.reason);
        assert_eq!(c.stats.bad_pixels, 1);
        assert_eq!(c.stats.largest_bad_cluster, 1);

        let mut blob = expected.clone();
        for y in 100..104 {
            for x in 10..15 {
                blob.pixels[y * 128 + x] = [1.0, 0.0, 1.0, 1.0];
            }
        }
        let c = compare(&blob, &expected, &thresholds());
        assert!(!c.verdict.passed);
        assert_eq!(c.stats.bad_pixels, 20);
        assert_eq!(c.stats.largest_bad_cluster, 20);
        assert!(c.stats.bad_share < 0.01, "the share alone must not decide");
        assert_eq!(c.verdict.deciding, Some(Criterion::BadCluster));
        assert!(c.verdict.reason.contains("20 px"), "{}", c.verdict.reason);
        assert!(c.verdict.reason.contains("4 px"), "{}", c.verdict.reason);
    }

    #[test]
    fn scattered_bad_pixels_fail_on_share() {
        let expected = scene(64, 64, 0);
        let mut actual = expected.clone();
        // Every 7th pixel on every 7th row: isolated, but 2% of the image.
        for y in (0..64).step_by(7) {
            for x in (0..64).step_by(7) {
                actual.pixels[y * 64 + x] = [0.0, 1.0, 0.0, 1.0];
            }
        }
        let c = compare(&actual, &expected, &thresholds());
        assert_eq!(c.stats.largest_bad_cluster, 1);
        assert_eq!(c.verdict.deciding, Some(Criterion::BadPixelShare));
    }

    #[test]
    fn nan_and_inf_are_detected_and_counted_separately() {
        let expected = scene(64, 64, 0);
        let mut actual = expected.clone();
        actual.pixels[5] = [f32::NAN, 0.0, 0.0, 1.0];
        actual.pixels[6] = [0.0, 0.0, 0.0, f32::NAN];
        actual.pixels[7] = [0.0, f32::NEG_INFINITY, 0.0, 1.0];
        let c = compare(&actual, &expected, &thresholds());
        assert!(!c.verdict.passed);
        assert_eq!(c.verdict.deciding, Some(Criterion::NonFinite));
        assert_eq!((c.stats.nan_count, c.stats.inf_count), (2, 1));
        // Statistics are over finite pixels only, and those are all identical.
        assert_eq!(c.stats.max_abs_error, 0.0);
        assert_eq!(c.stats.bad_pixels, 0);
        assert_eq!(c.stats.mean_abs_error, 0.0);
        assert!(c.stats.flip_evaluated);
        assert_eq!(c.stats.flip_mean, 0.0);
        assert_eq!(c.difference.pixels[5], NAN_RGBA);
        assert_eq!(c.difference.pixels[7], INF_RGBA);
        assert!(!c.bad_mask[5]);
    }

    #[test]
    fn uniform_offset_fails_on_mean_error() {
        let expected = scene(64, 64, 0);
        let mut actual = expected.clone();
        for p in &mut actual.pixels {
            for c in &mut p[..3] {
                *c += 0.015;
            }
        }
        let c = compare(&actual, &expected, &thresholds());
        assert_eq!(c.stats.bad_pixels, 0);
        assert!((c.stats.mean_abs_error - 0.015).abs() < 1e-4);
        assert_eq!(c.verdict.deciding, Some(Criterion::MeanError));
        assert!(c.verdict.reason.contains("0.01"), "{}", c.verdict.reason);
    }

    #[test]
    fn flip_decides_when_everything_else_passes() {
        let expected = scene(64, 64, 0);
        let mut actual = expected.clone();
        for (i, p) in actual.pixels.iter_mut().enumerate() {
            p[0] += if i % 2 == 0 { 0.01 } else { -0.01 };
        }
        let th = Thresholds {
            max_flip_mean: 0.0,
            ..thresholds()
        };
        let c = compare(&actual, &expected, &th);
        assert!(c.stats.flip_mean > 0.0);
        assert_eq!(c.verdict.deciding, Some(Criterion::Flip));
    }

    #[test]
    fn flip_is_skipped_on_tiny_images() {
        let a = FloatImage::new(4, 4, [0.0, 0.0, 0.0, 1.0]);
        let b = FloatImage::new(4, 4, [1.0, 1.0, 1.0, 1.0]);
        let th = Thresholds {
            max_bad_share: 1.0,
            max_bad_cluster_px: 100,
            max_mean_error: 1.0,
            max_flip_mean: 0.0,
            ..thresholds()
        };
        let c = compare(&a, &b, &th);
        assert!(!c.stats.flip_evaluated);
        assert_eq!(c.stats.flip_mean, 0.0);
        assert!(c.verdict.passed, "{}", c.verdict.reason);
        assert!(c.verdict.reason.contains("FLIP not run"));
    }

    #[test]
    fn size_mismatch_decides_first() {
        let a = FloatImage::new(32, 32, [f32::NAN; 4]);
        let b = FloatImage::new(64, 64, [0.0; 4]);
        let c = compare(&a, &b, &thresholds());
        assert_eq!(c.verdict.deciding, Some(Criterion::SizeMismatch));
        assert!(c.verdict.reason.contains("32x32"));
        assert_eq!(c.stats.nan_count, 32 * 32);
        assert_eq!((c.difference.width, c.difference.height), (64, 64));
        assert_eq!(c.bad_mask.len(), 64 * 64);

        let mut broken = FloatImage::new(8, 8, [0.0; 4]);
        broken.pixels.pop();
        let c = compare(&broken, &FloatImage::new(8, 8, [0.0; 4]), &thresholds());
        assert_eq!(c.verdict.deciding, Some(Criterion::SizeMismatch));
        assert!(c.verdict.reason.contains("malformed"));
    }

    #[test]
    fn zero_sized_faces_pass() {
        let a = FloatImage::new(0, 0, [0.0; 4]);
        let c = compare(&a, &a, &thresholds());
        assert!(c.verdict.passed);
        assert!(c.bad_mask.is_empty());
    }

    #[test]
    fn nan_threshold_fails_closed() {
        let img = scene(16, 16, 0);
        let th = Thresholds {
            max_mean_error: f32::NAN,
            ..thresholds()
        };
        assert!(th.validate().is_err());
        let c = compare(&img, &img, &th);
        assert_eq!(c.verdict.deciding, Some(Criterion::MeanError));
        assert!(thresholds().validate().is_ok());
    }

    #[test]
    fn comparison_is_deterministic() {
        let expected = scene(96, 96, 0);
        let actual = scene(96, 96, 2);
        let a = compare(&actual, &expected, &thresholds());
        let b = compare(&actual, &expected, &thresholds());
        assert_eq!(a.stats, b.stats);
        assert_eq!(a.verdict, b.verdict);
        assert_eq!(a.difference, b.difference);
        assert_eq!(a.bad_mask, b.bad_mask);
    }

    #[test]
    fn clusters_are_eight_connected() {
        // A diagonal line is one cluster under 8-connectivity.
        let mut mask = vec![false; 25];
        for i in 0..5 {
            mask[i * 5 + i] = true;
        }
        mask[4] = true;
        assert_eq!(largest_cluster(&mask, 5, 5), 5);
        assert_eq!(largest_cluster(&[true; 12], 4, 3), 12);
        assert_eq!(largest_cluster(&[], 0, 0), 0);
    }

    /// Prints how long a 256x256 comparison takes; run with
    /// `cargo test --release timing -- --nocapture`.
    #[test]
    fn timing_256() {
        use std::time::Instant;
        let expected = FloatImage::from_fn(256, 256, |x, y| {
            let inside = (80..160).contains(&x) && (60..140).contains(&y);
            if inside {
                [0.9, 0.8, 0.1, 1.0]
            } else {
                [x as f32 / 256.0, y as f32 / 256.0, 0.4, 1.0]
            }
        });
        // A one-pixel shift plus a little noise: realistic driver differences.
        let actual = FloatImage::from_fn(256, 256, |x, y| {
            let mut p = expected.get(x.saturating_sub(1), y);
            p[1] += ((x * 7 + y * 13) % 5) as f32 * 0.001;
            p
        });
        let unrelated = expected.rotated_90().flipped_horizontally();
        let th = thresholds();
        let best_of_10 = |a: &FloatImage, th: &Thresholds, mode: Mode| {
            let mut best = f64::MAX;
            for _ in 0..10 {
                let start = Instant::now();
                std::hint::black_box(evaluate(a, &expected, th, mode));
                best = best.min(start.elapsed().as_secs_f64() * 1e3);
            }
            best
        };
        let start = Instant::now();
        let c = compare(&actual, &expected, &th);
        let first = start.elapsed().as_secs_f64() * 1e3;
        assert!(c.verdict.passed, "{}", c.verdict.reason);
        assert!(c.stats.flip_evaluated);
        let full = best_of_10(&actual, &th, Mode::Full);
        // A zero mean-error limit fails before FLIP, so this times everything but FLIP.
        let no_flip_th = Thresholds {
            max_mean_error: 0.0,
            ..th.clone()
        };
        let no_flip = best_of_10(&actual, &no_flip_th, Mode::VerdictOnly);
        let unrelated_full = best_of_10(&unrelated, &th, Mode::Full);
        let unrelated_quick = best_of_10(&unrelated, &th, Mode::VerdictOnly);
        println!(
            "TIMING compare() 256x256 (release build is what counts): shifted+noise pair: \
             first call {first:.2} ms, best of 10 {full:.2} ms, of which without FLIP \
             {no_flip:.2} ms; unrelated pair (every pixel searched): compare {unrelated_full:.2} \
             ms, verdict-only as the diagnosis runs it {unrelated_quick:.2} ms"
        );
    }
}
