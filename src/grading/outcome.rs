//! What grading a task produced: the verdict, the problems, and per image the statistics.

use crate::compare::{FaceDiagnosis, FaceStats, FloatImage, Verdict};
use crate::frontend::Diagnostics;
use crate::render::AdapterSummary;

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Passed,
    Failed,
    /// The grader could not grade (no expected images, a device failure, a grader bug).
    Error,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    MissingFile,
    Skeleton,
    Compile,
    Link,
    Binding,
    /// What the student's shaders emit is undefined in OpenGL (a primitive whose vertices
    /// disagree on `gl_Layer`): a driver may draw anything.
    Undefined,
    Device,
    Internal,
    NoExpectedImages,
}

impl ProblemKind {
    /// Problems that are the student's to fix fail the task; the others make it ungradable.
    pub fn is_students(self) -> bool {
        matches!(
            self,
            ProblemKind::MissingFile
                | ProblemKind::Skeleton
                | ProblemKind::Compile
                | ProblemKind::Link
                | ProblemKind::Binding
                | ProblemKind::Undefined
        )
    }
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Problem {
    pub kind: ProblemKind,
    pub file: Option<String>,
    pub message: String,
    /// The codespan rendering on the student's file, without colour.
    pub rendered: Option<String>,
    #[serde(skip)]
    pub diagnostics: Option<Box<Diagnostics>>,
}

impl Problem {
    pub fn new(kind: ProblemKind, file: Option<&str>, message: impl Into<String>) -> Problem {
        Problem {
            kind,
            file: file.map(str::to_owned),
            message: message.into(),
            rendered: None,
            diagnostics: None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "layer")]
pub enum ImageKind {
    View,
    Face(u32),
}

/// A finding of the emulated stages, on the student's line where one applies.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Note {
    pub message: String,
    pub file: Option<String>,
    pub line: Option<usize>,
}

/// The file-name stem of an image: `+X` becomes `posX`, `-X` becomes `negX`.
pub fn file_stem(name: &str) -> String {
    name.replace('+', "pos")
        .replace('-', "neg")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Whether the images a grading drew earn their points: not where the grader could not
/// grade, and not where the student's code has a problem of its own (a compile error, an
/// untouched skeleton, an undefined layer: then nothing it drew is credited). The one rule
/// `grade` and `grade batch` both apply.
pub fn images_earn_points(status: Status, problems: &[Problem]) -> bool {
    status != Status::Error && !problems.iter().any(|p| p.kind.is_students())
}

/// One compared image.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ImageResult {
    /// The set it belongs to: a scene, or a scene and a varying (`probe position_ws`).
    pub set: String,
    pub name: String,
    pub kind: ImageKind,
    pub stats: FaceStats,
    pub verdict: Verdict,
    pub diagnosis: Option<FaceDiagnosis>,
    pub files: ImageFiles,
}

/// The pictures of one image, relative to the report folder once written.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ImageFiles {
    pub expected: String,
    pub actual: String,
    pub difference: String,
}

/// The reference render against the committed golden, when both exist.
#[derive(Clone, Debug, serde::Serialize)]
pub struct GoldenCheck {
    pub name: String,
    pub max_abs_error: f32,
    pub passed: bool,
}

#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Timings {
    /// Opening the device (once per session; repeated in every task's figures).
    pub device_ms: f64,
    /// The scene, the framework programs and the six-pass environment map (once per
    /// session and scene).
    pub prepare_ms: f64,
    /// The program under test: front end, naga, wgpu pipeline.
    pub pipelines_ms: f64,
    /// The expected images: the reference rendered (once per session) or the goldens read,
    /// and the reference checked against the goldens.
    pub expected_ms: f64,
    /// Layered tasks: the student's method on its own (no inspection, no read-back) ...
    pub method_ms: Option<f64>,
    /// ... and the six-pass update of the same draws on the same device, for comparison.
    pub six_pass_ms: Option<f64>,
    pub render_ms: f64,
    pub readback_ms: f64,
    pub compare_ms: f64,
    /// Failed gradings: the pictures matched against the task's known mistakes.
    pub mistakes_ms: f64,
    pub total_ms: f64,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct TaskResult {
    pub task: String,
    pub title: String,
    pub status: Status,
    pub summary: String,
    pub points: f32,
    pub max_points: f32,
    pub adapter: AdapterSummary,
    pub expected_from: String,
    pub problems: Vec<Problem>,
    /// What the emulated stages saw, said to the student (layered tasks).
    pub notes: Vec<Note>,
    /// The known mistakes (seeded bugs of the task's corpus) whose pictures these are: one,
    /// or several that draw the same pictures.
    pub mistakes: Vec<super::mistakes::NamedMistake>,
    pub emission: Option<crate::render::emulate::EmissionReport>,
    pub expected_emission: Option<crate::render::emulate::EmissionReport>,
    pub images: Vec<ImageResult>,
    pub golden_check: Vec<GoldenCheck>,
    pub timings: Timings,
    pub grader_version: String,
    #[serde(skip)]
    pub pictures: Vec<Pictures>,
}

/// The float images behind one [`ImageResult`], for the report's PNGs.
#[derive(Clone, Debug)]
pub struct Pictures {
    pub expected: FloatImage,
    pub actual: Option<FloatImage>,
    pub difference: Option<FloatImage>,
}
