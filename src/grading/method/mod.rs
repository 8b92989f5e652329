//! The building blocks a task composes, one module per method: its settings (what a task
//! file writes under `[method]`), the work it shares across gradings of a scene, how it
//! builds the program under test, how it draws a scene's images, and their names.
//!
//! A task file names its method with `kind` and the method's own keys beside it; an unknown
//! kind or key is refused when the task loads. Grading and the study reach a method only
//! through [`GradingMethod`] and [`UnderTest`].

pub mod emulated_views;
pub mod layered;
pub mod reflection;

use std::path::Path;

use crate::render::emulate::EmissionReport;
use crate::render::BindError;

use super::outcome::{ImageKind, Problem, Timings};
use super::run::{Grader, Prepared};
use super::task::{RenderSettings, TaskSpec};

pub use emulated_views::EmulatedViews;
pub use layered::{DrawSet, Layered};
pub use reflection::Reflection;

/// A task's method and its settings (`[method]` in the task file).
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Method {
    Reflection(Reflection),
    Layered(Layered),
    EmulatedViews(EmulatedViews),
}

impl Method {
    pub fn implementation(&self) -> &dyn GradingMethod {
        match self {
            Method::Reflection(method) => method,
            Method::Layered(method) => method,
            Method::EmulatedViews(method) => method,
        }
    }

    /// The settings of a layered method, where it is one.
    pub fn layered(&self) -> Option<&Layered> {
        match self {
            Method::Layered(layered) => Some(layered),
            Method::Reflection(_) | Method::EmulatedViews(_) => None,
        }
    }
}

/// A method that draws the program natively has no geometry stage, and none of what only a
/// layered task has.
fn native_program_only(task: &TaskSpec, kind: &str) -> Result<(), String> {
    if task.program.geometry.is_some() {
        return Err(format!(
            "program.geometry: `kind = \"{kind}\"` draws the program natively, without a geometry stage; a program with a geometry shader is graded by `layered` or `emulated_views`"
        ));
    }
    layered_only(task, kind)
}

/// What only a layered task has: `[[varyings]]` (drawn into its cube map through the
/// emulated stages) and a `bench` name (the benchmark times layered updates).
fn layered_only(task: &TaskSpec, kind: &str) -> Result<(), String> {
    if !task.varyings.is_empty() {
        return Err(format!(
            "[[varyings]] are graded through the emulated stages: only for `kind = \"layered\"`, not `{kind}`"
        ));
    }
    if task.bench.is_some() {
        return Err(format!(
            "bench: the benchmark times layered methods (`kind = \"layered\"`), not `{kind}`"
        ));
    }
    Ok(())
}

/// One set's images as a method draws them: the camera or face name, its kind, the image.
pub type Images = Vec<(String, ImageKind, crate::compare::FloatImage)>;

/// What a program under test drew in one scene.
pub struct SceneImages {
    /// One list per image set of the scene, in the order of [`super::sets::ImageSet::of`].
    pub sets: Vec<Images>,
    /// What the emulated stages saw the program emit, where they ran.
    pub emission: Option<EmissionReport>,
    /// The method's own time (timed scenes of the layered methods).
    pub method_ms: Option<f64>,
}

/// A geometry shader whose input primitive is not what the task draws: OpenGL links the
/// program but refuses every draw with it (`GL_INVALID_OPERATION`), so nothing is drawn.
/// Said on the student's file, before anything is built.
fn check_input(
    task: &TaskSpec,
    geometry: &crate::frontend::ParsedShader,
    drawn_corners: u32,
) -> Result<(), Problem> {
    let Some(layout) = &geometry.geometry else {
        return Ok(());
    };
    if layout.input.vertex_count() == drawn_corners {
        return Ok(());
    }
    let word = |corners: u32| match corners {
        1 => "points",
        2 => "lines",
        _ => "triangles",
    };
    let file = task.program.geometry.as_ref().map(|g| g.file_name());
    Err(Problem::new(
        super::outcome::ProblemKind::Binding,
        file,
        format!(
            "this geometry shader takes {} (`layout({}) in`), but the task draws {}: OpenGL refuses to draw with it, so nothing is drawn; declare `layout({}) in`",
            word(layout.input.vertex_count()),
            word(layout.input.vertex_count()),
            word(drawn_corners),
            word(drawn_corners)
        ),
    ))
}

/// Reads the main views drawn into `targets` (by camera name), timing the read-back: one
/// image set.
fn read_views(
    gpu: &crate::render::Gpu,
    targets: Vec<(String, crate::render::Target)>,
    timings: &mut Timings,
) -> SceneImages {
    let started = std::time::Instant::now();
    let images: Images = targets
        .into_iter()
        .map(|(name, target)| (name, ImageKind::View, target.read(gpu).remove(0)))
        .collect();
    timings.readback_ms += super::run::ms(started);
    SceneImages {
        sets: vec![images],
        emission: None,
        method_ms: None,
    }
}

/// What a method does for a grading.
pub trait GradingMethod {
    /// Refuses a task file this method cannot grade (said with the key at fault), so that
    /// it fails when it loads rather than at every grading.
    fn validate(&self, task: &TaskSpec) -> Result<(), String>;

    /// Work a scene needs for every grading of this method, done once per session (after
    /// the scene and the surroundings are on the device); `timed` for the first scene, in
    /// which a method's speed is compared.
    fn prepare(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        prepared: &mut Prepared,
        timed: bool,
    ) -> Result<(), Problem>;

    /// Builds the task's program, with the student's files from `student_dir`.
    fn build(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        label: &str,
        student_dir: &Path,
    ) -> Result<Box<dyn UnderTest>, Problem>;

    /// The names and kinds of one set's images in `scene`, in the order they are drawn.
    fn image_names(
        &self,
        grader: &Grader,
        scene: &str,
    ) -> Result<Vec<(String, ImageKind)>, Problem>;

    /// The size of the main views it draws, where it draws any.
    fn view_size(&self, render: &RenderSettings) -> Option<u32>;

    /// The method's cube-map update as `grade bench` times it (many updates of a large
    /// scene), built from a parsed program; None for a method the benchmark does not time.
    fn timed_update(
        &self,
        _gpu: &crate::render::Gpu,
        _label: &str,
        _program: &[crate::frontend::ParsedShader],
        _samples: u32,
    ) -> Option<Result<Box<dyn TimedUpdate>, crate::render::ProgramError>> {
        None
    }
}

/// What `grade bench` draws into the cube map: a mesh around the origin, its values and
/// textures.
pub struct TimedDraw<'a> {
    pub mesh: &'a crate::render::scene::GpuMesh,
    pub object: &'a crate::render::Values,
    pub textures: std::collections::HashMap<&'static str, crate::render::program::BoundTexture<'a>>,
}

/// A cube-map update as `grade bench` times it.
pub trait TimedUpdate {
    /// Records one update of `mesh` around the origin into the six layers of `target`;
    /// a `clock` hears where each stage ends.
    fn encode<'a>(
        &'a self,
        gpu: &crate::render::Gpu,
        encoder: &mut wgpu::CommandEncoder,
        target: &crate::render::Target,
        draw: TimedDraw<'a>,
        clock: Option<&mut crate::render::clock::StageClock>,
    ) -> Result<(), BindError>;

    /// Whether it leaves a pass-through geometry shader out of plain updates.
    fn geometry_left_out(&self) -> bool;
}

/// A built program under test.
pub trait UnderTest {
    /// Draws every image set of one prepared scene.
    fn render_scene(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        prepared: &Prepared,
        timed: bool,
        timings: &mut Timings,
    ) -> Result<SceneImages, BindError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    struct File {
        method: Method,
    }

    fn parse(text: &str) -> Result<Method, String> {
        toml::from_str::<File>(text)
            .map(|f| f.method)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn a_method_carries_its_settings() {
        assert_eq!(
            parse("[method]\nkind = \"reflection\"").unwrap(),
            Method::Reflection(Reflection {})
        );
        assert_eq!(
            parse("method = { kind = \"layered\", draw = \"skybox\", instances = 6 }").unwrap(),
            Method::Layered(Layered {
                draw: DrawSet::Skybox,
                instances: 6
            })
        );
        let layered = parse("method = { kind = \"layered\", draw = \"objects\" }").unwrap();
        assert_eq!(layered.layered().unwrap().instances, 1);
    }

    #[test]
    fn a_bad_method_is_refused_with_its_key() {
        let unknown = parse("method = { kind = \"raytraced\" }").unwrap_err();
        assert!(unknown.contains("raytraced"), "{unknown}");
        let missing = parse("method = { kind = \"layered\" }").unwrap_err();
        assert!(missing.contains("draw"), "{missing}");
        let extra = parse("method = { kind = \"reflection\", draw = \"objects\" }").unwrap_err();
        assert!(extra.contains("draw"), "{extra}");
        let typo =
            parse("method = { kind = \"layered\", draw = \"objects\", instance = 6 }").unwrap_err();
        assert!(typo.contains("instance"), "{typo}");
        let old = parse("method = \"layered\"").unwrap_err();
        assert!(old.contains("method"), "{old}");
    }
}
