//! Grading one task: load the shaders, render the task's images with the student's program
//! and with the reference (or read the goldens), compare, and collect the verdict.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::Instant;

use crate::compare::{self, FloatImage};
use crate::frontend::{self, FrontendError, InputLimits, ParsedShader};
use crate::render::cube::FACE_NAMES;
use crate::render::emulate::{EmissionReport, Tuning};
use crate::render::passes::Surroundings;
use crate::render::{BackendChoice, BindError, DeviceError, Gpu, GpuScene, Program, ProgramError};

use super::data::GraderData;
use super::golden;
use super::method::UnderTest;
use super::mistakes::{self, Mistake, NamedMistake};
use super::outcome::*;
use super::sets::{self, ImageSet};
use super::task::{ProgramSpec, ShaderRef, TaskSpec};

/// Where the expected images come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Expected {
    /// Render the teacher's solutions from this folder on the same device.
    Reference(PathBuf),
    /// Read the committed goldens.
    Goldens,
    /// Read goldens from this folder (one subfolder per task), as `grade batch` renders
    /// them once for the whole class.
    GoldensIn(PathBuf),
}

/// A rendered image of a task, before comparison.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The set it belongs to (see [`ImageSet`]), by its label.
    pub set: String,
    pub name: String,
    pub kind: ImageKind,
    pub image: FloatImage,
}

/// What one program rendered for a task.
#[derive(Clone, Debug)]
pub struct Rendering {
    pub images: Vec<Rendered>,
    /// What the emulated stages saw the program emit (layered tasks).
    pub emission: Option<EmissionReport>,
    /// Wall time of the method itself, without inspection or read-back (layered tasks).
    pub method_ms: Option<f64>,
}

/// Work shared by every grading of the same scene and settings: the scene on the GPU, the
/// framework programs, the six-pass environment map, and the six-pass update's time for
/// the layered tasks' comparison of speed.
pub struct Prepared {
    pub scene: GpuScene,
    pub surroundings: Surroundings,
    /// The six-pass environment map (the reflection method's).
    pub environment: Option<wgpu::TextureView>,
    /// The six-pass update's time (the layered methods', in the timed scene).
    pub six_pass_ms: Option<f64>,
}

/// Known mistakes by goldens folder and by task and fingerprint of the expected images.
type KnownMistakes = HashMap<(PathBuf, String), Rc<Vec<Mistake>>>;

/// A grading session on one device. Work that is the same for all students (scenes,
/// framework programs, reference renders) is done once per session.
pub struct Grader {
    pub gpu: Gpu,
    pub data: GraderData,
    pub device_ms: f64,
    pub limits: InputLimits,
    /// How the emulated programs under test are built: to compile fast by default, since
    /// a grading compiles a program and runs it a few times on a small scene.
    pub tuning: Tuning,
    /// Whether a failed grading looks for the known mistake it is (on by default; the
    /// study, which grades the task at other settings, turns it off).
    pub name_mistakes: bool,
    /// Whether a grading times the layered method against the six passes, for the report
    /// (on by default; a batch's workers, graded side by side, turn it off: they would
    /// time each other, and the plain variants of the student's stages then need not be
    /// compiled).
    pub time_methods: bool,
    /// Held for the process's glslang warm-up, joined when the grader goes.
    _warm_up: frontend::gl_rules::WarmUp,
    prepared: RefCell<HashMap<String, Rc<Prepared>>>,
    expected: RefCell<HashMap<(String, String), Rc<Rendering>>>,
    mistakes: RefCell<KnownMistakes>,
}

pub(crate) fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1000.0
}

/// Why a program could not be built, as a problem for the report.
pub(crate) fn program_problem(error: ProgramError, file: Option<&str>) -> Problem {
    match error {
        ProgramError::Shader(FrontendError::Invalid(diagnostics)) => {
            let file_name = diagnostics.file.name.clone();
            let first = diagnostics
                .items
                .first()
                .map(|d| d.message.clone())
                .unwrap_or_default();
            Problem {
                kind: ProblemKind::Compile,
                file: Some(file_name),
                message: first,
                rendered: Some(diagnostics.render(false)),
                diagnostics: Some(Box::new(diagnostics)),
            }
        }
        ProgramError::Shader(FrontendError::Unlinked(diagnostics)) => Problem {
            kind: ProblemKind::Link,
            file: Some(diagnostics.file.name.clone()),
            message: diagnostics
                .items
                .first()
                .map(|d| d.message.clone())
                .unwrap_or_default(),
            rendered: Some(diagnostics.render(false)),
            diagnostics: Some(Box::new(diagnostics)),
        },
        ProgramError::Shader(ref unsupported @ FrontendError::Unsupported(ref diagnostics)) => {
            Problem {
                kind: ProblemKind::Internal,
                file: Some(diagnostics.file.name.clone()),
                message: unsupported
                    .to_string()
                    .lines()
                    .next()
                    .unwrap_or_default()
                    .to_owned(),
                rendered: Some(diagnostics.render(false)),
                diagnostics: Some(Box::new(diagnostics.clone())),
            }
        }
        ProgramError::Shader(
            error @ (FrontendError::TimedOut { .. } | FrontendError::UnknownStage { .. }),
        ) => Problem::new(ProblemKind::Compile, file, error.to_string()),
        ProgramError::Shader(error @ FrontendError::Read { .. }) => {
            Problem::new(ProblemKind::MissingFile, file, error.to_string())
        }
        ProgramError::Shader(error @ FrontendError::Internal { .. }) => {
            Problem::new(ProblemKind::Internal, file, error.to_string())
        }
        ProgramError::Device { .. } => Problem::new(ProblemKind::Device, file, error.to_string()),
    }
}

/// Whitespace-insensitive text, to tell an untouched skeleton from an edited file.
fn normalised(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

pub(crate) fn internal(message: impl Into<String>) -> Problem {
    Problem::new(ProblemKind::Internal, None, message)
}

impl Grader {
    pub fn new(backend: BackendChoice, data: GraderData) -> Result<Grader, DeviceError> {
        let started = Instant::now();
        // glslang's first compile builds its built-in tables: overlap it with the device.
        let warm_up = frontend::gl_rules::warm_up();
        let gpu = Gpu::open(backend)?;
        Ok(Grader {
            gpu,
            data,
            device_ms: ms(started),
            limits: InputLimits::default(),
            tuning: Tuning::default(),
            name_mistakes: true,
            time_methods: true,
            prepared: RefCell::new(HashMap::new()),
            expected: RefCell::new(HashMap::new()),
            mistakes: RefCell::new(HashMap::new()),
            _warm_up: warm_up,
        })
    }

    /// Reads every stage of a program spec, with student files from `student_dir`, and
    /// parses them once OpenGL's rules (glslang) have accepted the program.
    pub(crate) fn parse_program(
        &self,
        spec: &ProgramSpec,
        student_dir: &Path,
    ) -> Result<Vec<ParsedShader>, Problem> {
        let mut files = Vec::new();
        for reference in spec.files() {
            let path = self.data.shader_path(reference, student_dir);
            if !path.is_file() {
                return Err(Problem::new(
                    ProblemKind::MissingFile,
                    Some(reference.file_name()),
                    format!(
                        "`{}` is missing from {}",
                        reference.file_name(),
                        path.parent().unwrap_or(Path::new(".")).display()
                    ),
                ));
            }
            let student = matches!(reference, ShaderRef::Student(_));
            let file = frontend::read_stage(&path, student, &self.limits)
                .map_err(|e| program_problem(e.into(), Some(reference.file_name())))?;
            files.push(file);
        }
        frontend::parse_program(files, &self.limits).map_err(|e| program_problem(e.into(), None))
    }

    /// Builds a vertex + fragment program from its spec.
    pub fn program(
        &self,
        label: &str,
        spec: &ProgramSpec,
        student_dir: &Path,
        samples: u32,
    ) -> Result<Program, Problem> {
        if spec.geometry.is_some() {
            return Err(internal(
                "a geometry shader runs through the emulated stages: use `method = { kind = \"layered\", ... }` or `kind = \"emulated_views\"` for this task",
            ));
        }
        let parsed = self.parse_program(spec, student_dir)?;
        Program::multisampled(&self.gpu, label, &parsed[0], &parsed[1], samples)
            .map_err(|e| program_problem(e, None))
    }

    /// Builds the program under test for the task's method.
    pub fn build(
        &self,
        task: &TaskSpec,
        label: &str,
        student_dir: &Path,
    ) -> Result<Box<dyn UnderTest>, Problem> {
        let method = task.method.implementation();
        crate::frontend::contained::contained(|| method.build(self, task, label, student_dir))
            .unwrap_or_else(|panic| {
                Err(internal(format!(
                    "OpenGL accepts this program ({label}), but shadergrade failed translating it for {} ({panic}): a limitation of the grader, not a mistake in the shader; please report it",
                    self.gpu.adapter
                )))
            })
    }

    /// Whether the method is timed in a task's scene `index`: its first, where timing is
    /// on.
    fn timed_scene(&self, index: usize) -> bool {
        index == 0 && self.time_methods
    }

    /// The prepared work of each of the task's scenes, in the task's order. Only the first
    /// scene times the six-pass baseline: the report compares the method in that scene.
    pub(crate) fn prepared(&self, task: &TaskSpec) -> Result<Vec<Rc<Prepared>>, Problem> {
        task.scenes
            .iter()
            .enumerate()
            .map(|(index, scene)| self.prepared_scene(task, scene, self.timed_scene(index)))
            .collect()
    }

    fn prepared_scene(
        &self,
        task: &TaskSpec,
        scene_name: &str,
        timed: bool,
    ) -> Result<Rc<Prepared>, Problem> {
        let key = format!(
            "{}|{}|{}|{:?}|{:?}|{timed}",
            scene_name, task.render.cube_size, task.render.samples, task.surroundings, task.method
        );
        if let Some(prepared) = self.prepared.borrow().get(&key) {
            return Ok(prepared.clone());
        }
        let spec = self
            .data
            .scene(scene_name)
            .map_err(|e| internal(e.to_string()))?;
        let scene = GpuScene::new(&self.gpu, &spec);
        let framework = self.data.root.join("shaders");
        let surroundings = Surroundings {
            skybox: self.program(
                "skybox",
                &task.surroundings.skybox,
                &framework,
                task.render.samples,
            )?,
            object: self.program(
                "object",
                &task.surroundings.object,
                &framework,
                task.render.samples,
            )?,
        };
        let mut prepared = Prepared {
            scene,
            surroundings,
            environment: None,
            six_pass_ms: None,
        };
        task.method
            .implementation()
            .prepare(self, task, &mut prepared, timed)?;
        let prepared = Rc::new(prepared);
        self.prepared.borrow_mut().insert(key, prepared.clone());
        Ok(prepared)
    }

    /// The six faces of the six-pass update of a layered task's draw set in its first
    /// scene (the baseline every layered method must agree with).
    pub fn six_pass_faces(&self, task: &TaskSpec) -> Result<Vec<FloatImage>, Problem> {
        let layered = task
            .method
            .layered()
            .ok_or_else(|| internal(format!("task {} is not layered", task.name)))?;
        let prepared = self.prepared_scene(task, &task.scenes[0], true)?;
        super::method::layered::six_pass_faces(self, task, layered, &prepared)
    }

    /// Renders the task's images with the program under test: every set of
    /// [`ImageSet::of`], in its order. A layered program draws a scene's colour images and
    /// its varying checks in one update.
    fn render(
        &self,
        task: &TaskSpec,
        prepared: &[Rc<Prepared>],
        built: &dyn UnderTest,
        timings: &mut Timings,
    ) -> Result<Rendering, BindError> {
        let mut rendering = Rendering {
            images: Vec::new(),
            emission: None,
            method_ms: None,
        };
        let sets = ImageSet::of(task);
        for (index, prepared) in prepared.iter().enumerate() {
            let scene = &task.scenes[index];
            let scene_sets: Vec<&ImageSet> = sets.iter().filter(|s| s.scene == *scene).collect();
            let timed = self.timed_scene(index);
            let drawn = built.render_scene(self, task, prepared, timed, timings)?;
            if let Some(emission) = drawn.emission {
                match &mut rendering.emission {
                    Some(all) => all.add(&emission),
                    None => rendering.emission = Some(emission),
                }
            }
            if timed {
                rendering.method_ms = drawn.method_ms;
            }
            let images = drawn.sets;
            // The sets of a scene come in the order the targets are drawn: the colour
            // images, then each varying check's.
            assert_eq!(
                scene_sets.len(),
                images.len(),
                "{}: the image sets of scene {scene} and the targets drawn are in step",
                task.name
            );
            for (set, images) in scene_sets.into_iter().zip(images) {
                rendering
                    .images
                    .extend(images.into_iter().map(|(name, kind, image)| Rendered {
                        set: set.label(),
                        name: set.image_name(&name),
                        kind,
                        image,
                    }));
            }
        }
        Ok(rendering)
    }

    /// Renders the shaders in `dir` for `task` as a grading does, untimed.
    pub fn render_dir(&self, task: &TaskSpec, dir: &Path) -> Result<Rendering, Problem> {
        let prepared = self.prepared(task)?;
        let built = self.build(task, &format!("{} {}", task.name, dir.display()), dir)?;
        self.render(task, &prepared, built.as_ref(), &mut Timings::default())
            .map_err(|e| Problem::new(ProblemKind::Binding, None, e.to_string()))
    }

    /// The reference's rendering of `task` (rendered once per session).
    pub fn reference_rendering(
        &self,
        task: &TaskSpec,
        dir: &Path,
    ) -> Result<Rc<Rendering>, Problem> {
        let prepared = self.prepared(task)?;
        self.expected_from_reference(task, &prepared, dir)
    }

    /// The task's known mistakes for these expected images, read once per session: from the
    /// goldens' folder (a batch's own expected images first). Where they are missing or
    /// stale and the reference solutions and the corpus are at hand, they are rendered first
    /// (see [`mistakes`]); else there are none, and a grading names no mistake.
    fn known_mistakes(
        &self,
        task: &TaskSpec,
        expected: &Expected,
        expected_images: &[Rendered],
    ) -> Rc<Vec<Mistake>> {
        let mut roots = vec![self.goldens_root()];
        if let Expected::GoldensIn(root) = expected {
            roots.insert(0, root.clone());
        }
        let fingerprint = mistakes::fingerprint(expected_images);
        let key = (roots[0].clone(), format!("{} {fingerprint}", task.name));
        if let Some(known) = self.mistakes.borrow().get(&key) {
            return known.clone();
        }
        let corpus = self.data.default_corpus_dir().map(|c| c.join(&task.name));
        let corpus_fingerprint = corpus.as_deref().map(mistakes::corpus_fingerprint);
        let load = || {
            roots.iter().find_map(|root| {
                mistakes::load(
                    root,
                    &task.name,
                    &fingerprint,
                    corpus_fingerprint.as_deref(),
                )
                .ok()
                .flatten()
            })
        };
        // A batch's workers (goldens in a folder of their own) do not render them: the
        // batch prepared them before any grading.
        let reference = match expected {
            Expected::Reference(reference) => Some(reference.clone()),
            Expected::Goldens => self.data.default_reference_dir(),
            Expected::GoldensIn(_) => None,
        };
        let known = load()
            .or_else(|| {
                let (Some(reference), Some(_)) = (reference, &corpus) else {
                    return None;
                };
                self.prepare_known_mistakes(task, &reference, expected)
                    .ok()
                    .filter(|&current| current)?;
                load()
            })
            .unwrap_or_default();
        let known = Rc::new(known);
        self.mistakes.borrow_mut().insert(key, known.clone());
        known
    }

    /// Renders the task's known mistakes beside the expected images `beside` where they are
    /// missing or stale, over the reference in `reference` and the corpus beside the data
    /// (`grade batch` does this once for its workers, `grade kit` for its goldens). Goldens
    /// blessed on another device are not this device's pixels: the mistakes are rendered
    /// here beside them where the reference here passes against them. Returns false where
    /// it does not (the goldens are stale): no mistake can be named beside them.
    pub fn prepare_known_mistakes(
        &self,
        task: &TaskSpec,
        reference: &Path,
        beside: &Expected,
    ) -> Result<bool, mistakes::MistakeError> {
        let Some(corpus) = self.data.default_corpus_dir().map(|c| c.join(&task.name)) else {
            return Ok(true);
        };
        let root = self.goldens_root();
        let goldens = match beside {
            Expected::Reference(_) => None,
            Expected::Goldens => Some(self.load_goldens(task)),
            Expected::GoldensIn(folder) => Some(self.load_goldens_from(folder, task)),
        };
        let goldens = goldens
            .transpose()
            .map_err(|p| mistakes::MistakeError::Expected { message: p.message })?;
        // Current beside the goldens: nothing to render, whatever the reference does now.
        if let Some(goldens) = &goldens {
            if mistakes::current(&root, task, goldens, &corpus)? {
                return Ok(true);
            }
        }
        let rendering = self.reference_rendering(task, reference).map_err(|p| {
            mistakes::MistakeError::Render {
                path: reference.display().to_string(),
                message: p.message,
            }
        })?;
        let expected = match &goldens {
            None => &rendering.images,
            Some(goldens) if mistakes::same_pictures(task, &rendering.images, goldens) => goldens,
            Some(_) => return Ok(false),
        };
        mistakes::ensure_current(self, task, expected, (reference, &corpus), &root)?;
        Ok(true)
    }

    /// The known mistakes a failed grading's pictures (`rendered`: the expected and the
    /// student's) are; none where every image passed or the student's code has a problem of
    /// its own.
    fn named_mistakes(
        &self,
        task: &TaskSpec,
        expected: &Expected,
        (expected_images, actual): (&[Rendered], &[Rendered]),
        images: &[ImageResult],
        problems: &[Problem],
    ) -> Vec<NamedMistake> {
        let students_problem = problems.iter().any(|p| p.kind.is_students());
        if !self.name_mistakes || students_problem || images.iter().all(|i| i.verdict.passed) {
            return Vec::new();
        }
        let known = self.known_mistakes(task, expected, expected_images);
        let passed: Vec<bool> = expected_images
            .iter()
            .map(|e| images.iter().any(|i| i.name == e.name && i.verdict.passed))
            .collect();
        mistakes::recognise(task, &known, expected_images, actual, &passed)
            .into_iter()
            .map(|m| NamedMistake {
                name: m.entry.name.clone(),
                description: m.entry.description.clone(),
                hint: m.entry.hint.clone(),
            })
            .collect()
    }

    /// Renders the expected images from the teacher's solutions, once per session.
    fn expected_from_reference(
        &self,
        task: &TaskSpec,
        prepared: &[Rc<Prepared>],
        dir: &Path,
    ) -> Result<Rc<Rendering>, Problem> {
        // The same task at another size (as `grade study` grades it) is another rendering.
        let key = (
            format!(
                "{}@{}/{}x{}",
                task.name, task.render.cube_size, task.render.view_size, task.render.samples
            ),
            dir.display().to_string(),
        );
        if let Some(rendering) = self.expected.borrow().get(&key) {
            return Ok(rendering.clone());
        }
        let built = self
            .build(task, &format!("{} reference", task.name), dir)
            .map_err(|mut p| {
                // A broken reference is the teacher's problem, never the student's.
                p.kind = ProblemKind::Internal;
                p.message = format!("the reference solution does not build: {}", p.message);
                p
            })?;
        let rendering = self
            .render(task, prepared, built.as_ref(), &mut Timings::default())
            .map_err(|e| internal(format!("the reference solution does not bind: {e}")))?;
        let rendering = Rc::new(rendering);
        self.expected.borrow_mut().insert(key, rendering.clone());
        Ok(rendering)
    }

    /// The sets, names and kinds of the images a task produces, in order (for goldens).
    pub fn image_names(
        &self,
        task: &TaskSpec,
    ) -> Result<Vec<(String, String, ImageKind)>, Problem> {
        let mut names = Vec::new();
        for set in ImageSet::of(task) {
            let images = task.method.implementation().image_names(self, &set.scene)?;
            names.extend(
                images
                    .into_iter()
                    .map(|(name, kind)| (set.label(), set.image_name(&name), kind)),
            );
        }
        Ok(names)
    }

    fn golden_path(&self, root: &Path, task: &TaskSpec, name: &str) -> PathBuf {
        root.join(&task.name)
            .join(format!("{}.png", file_stem(name)))
    }

    /// The committed goldens' folder (one subfolder per task).
    pub fn goldens_root(&self) -> PathBuf {
        self.data.root.join("goldens")
    }

    pub fn load_goldens(&self, task: &TaskSpec) -> Result<Vec<Rendered>, Problem> {
        self.load_goldens_from(&self.goldens_root(), task)
    }

    pub fn load_goldens_from(
        &self,
        root: &Path,
        task: &TaskSpec,
    ) -> Result<Vec<Rendered>, Problem> {
        let mut images = Vec::new();
        for (set, name, kind) in self.image_names(task)? {
            let path = self.golden_path(root, task, &name);
            let image = golden::load(&path).map_err(|e| {
                Problem::new(
                    ProblemKind::NoExpectedImages,
                    None,
                    format!("{e}; run `grade bless` with reference_shaders/ to render the goldens"),
                )
            })?;
            images.push(Rendered {
                set,
                name,
                kind,
                image,
            });
        }
        Ok(images)
    }

    /// Renders the reference and writes it as the goldens; returns, per image, the largest
    /// difference from the golden it replaced (None where there was none).
    pub fn bless(
        &self,
        task: &TaskSpec,
        reference_dir: &Path,
    ) -> Result<Vec<(String, Option<f32>)>, Problem> {
        self.bless_into(task, reference_dir, &self.goldens_root())
    }

    /// Renders the reference into goldens under `root` (one subfolder per task).
    pub fn bless_into(
        &self,
        task: &TaskSpec,
        reference_dir: &Path,
        root: &Path,
    ) -> Result<Vec<(String, Option<f32>)>, Problem> {
        let prepared = self.prepared(task)?;
        let rendering = self.expected_from_reference(task, &prepared, reference_dir)?;
        let mut changes = Vec::new();
        for image in &rendering.images {
            let path = self.golden_path(root, task, &image.name);
            let before = golden::load(&path)
                .ok()
                .map(|old| max_abs_error(&old, &image.image));
            golden::save(&path, &image.image).map_err(|e| internal(e.to_string()))?;
            changes.push((image.name.clone(), before));
        }
        Ok(changes)
    }

    /// Grades one task for the shaders in `student_dir`.
    /// A student file left as the lab's skeleton is a problem of its own: it says what to
    /// do rather than what differs.
    fn skeleton_problems(&self, task: &TaskSpec, student_dir: &Path) -> Vec<Problem> {
        let untouched: Vec<&str> = task
            .student_files()
            .into_iter()
            .filter(|file| {
                let student = std::fs::read_to_string(student_dir.join(file));
                let skeleton = std::fs::read_to_string(self.data.skeleton(file));
                matches!((student, skeleton), (Ok(s), Ok(k)) if normalised(&s) == normalised(&k))
            })
            .collect();
        // One problem however many files: a skeleton is said in one line.
        let message =
            match untouched.as_slice() {
                [] => return Vec::new(),
                [file] => format!(
                    "`{file}` is still the lab's skeleton: write your solution where its TODO says"
                ),
                files => {
                    format!(
                "{} are still the lab's skeletons: write your solution where their TODOs say",
                files.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(" and ")
            )
                }
            };
        vec![Problem::new(
            ProblemKind::Skeleton,
            untouched.first().copied(),
            message,
        )]
    }

    /// The expected images of `task`: rendered from the reference (checked against the
    /// goldens where both exist) or read from goldens. A failure is added to `problems`.
    fn expected_images(
        &self,
        task: &TaskSpec,
        prepared: &[Rc<Prepared>],
        expected: &Expected,
        problems: &mut Vec<Problem>,
    ) -> ExpectedImages {
        match expected {
            Expected::Reference(dir) => match self.expected_from_reference(task, prepared, dir) {
                Ok(rendering) => {
                    let mut golden_check = Vec::new();
                    if let Ok(goldens) = self.load_goldens(task) {
                        for (image, golden) in rendering.images.iter().zip(&goldens) {
                            let check =
                                compare::compare(&image.image, &golden.image, &task.thresholds);
                            golden_check.push(GoldenCheck {
                                name: image.name.clone(),
                                max_abs_error: check.stats.max_abs_error,
                                passed: check.verdict.passed,
                            });
                        }
                    }
                    ExpectedImages {
                        images: Some(rendering.images.clone()),
                        from: format!("reference solution in {}", dir.display()),
                        golden_check,
                        emission: rendering.emission.clone(),
                    }
                }
                Err(problem) => {
                    problems.push(problem);
                    ExpectedImages::none()
                }
            },
            Expected::Goldens | Expected::GoldensIn(_) => {
                let root = match expected {
                    Expected::GoldensIn(root) => root.clone(),
                    _ => self.goldens_root(),
                };
                match self.load_goldens_from(&root, task) {
                    Ok(images) => ExpectedImages {
                        images: Some(images),
                        from: format!("goldens in {}", root.join(&task.name).display()),
                        golden_check: Vec::new(),
                        emission: None,
                    },
                    Err(problem) => {
                        problems.push(problem);
                        ExpectedImages::none()
                    }
                }
            }
        }
    }

    pub fn grade(&self, task: &TaskSpec, student_dir: &Path, expected: &Expected) -> TaskResult {
        let started = Instant::now();
        let mut timings = Timings {
            device_ms: self.device_ms,
            ..Default::default()
        };
        let mut problems = self.skeleton_problems(task, student_dir);
        let preparing = Instant::now();
        let prepared = self.prepared(task);
        timings.prepare_ms = ms(preparing);
        timings.six_pass_ms = prepared
            .as_ref()
            .ok()
            .and_then(|p| p.first())
            .and_then(|p| p.six_pass_ms);
        let pipelines = Instant::now();
        let built = match &prepared {
            Ok(_) => self
                .build(task, &task.name, student_dir)
                .map_err(|p| problems.push(p))
                .ok(),
            Err(problem) => {
                problems.push(problem.clone());
                None
            }
        };
        timings.pipelines_ms = ms(pipelines);
        let expecting = Instant::now();
        let ExpectedImages {
            images: expected_images,
            from: expected_from,
            golden_check,
            emission: expected_emission,
        } = match &prepared {
            Ok(prepared) => self.expected_images(task, prepared, expected, &mut problems),
            Err(_) => ExpectedImages::none(),
        };
        timings.expected_ms = ms(expecting);
        let actual = match (&prepared, &built) {
            (Ok(prepared), Some(built)) => {
                match self.render(task, prepared, built.as_ref(), &mut timings) {
                    Ok(rendering) => Some(rendering),
                    Err(error) => {
                        problems.push(Problem::new(ProblemKind::Binding, None, error.to_string()));
                        None
                    }
                }
            }
            _ => None,
        };
        timings.method_ms = actual.as_ref().and_then(|a| a.method_ms);
        let emission = actual.as_ref().and_then(|a| a.emission.clone());
        let mut notes = Vec::new();
        if let Some(emission) = &emission {
            let expected = expected_emission.as_ref();
            notes = emission_notes(task, emission, expected, student_dir);
            problems.extend(mixed_layer_problem(task, emission, student_dir));
        }
        let actual = actual.map(|a| a.images);

        let compare_started = Instant::now();
        let (images, pictures) = match &expected_images {
            Some(expected) => compare_images(task, expected, actual.as_deref()),
            None => (Vec::new(), Vec::new()),
        };
        timings.compare_ms = ms(compare_started);
        notes.extend(varying_notes(task, &images, &pictures, student_dir));
        let naming = Instant::now();
        let mistakes = match (&expected_images, &actual) {
            (Some(expected_images), Some(actual)) => self.named_mistakes(
                task,
                expected,
                (expected_images, actual),
                &images,
                &problems,
            ),
            _ => Vec::new(),
        };
        timings.mistakes_ms = ms(naming);
        timings.total_ms = ms(started) + self.device_ms;

        let (status, points, summary) = verdict(task, &problems, &images);
        TaskResult {
            task: task.name.clone(),
            title: task.title.clone(),
            status,
            summary,
            points,
            max_points: task.points,
            adapter: self.gpu.adapter.clone(),
            expected_from,
            problems,
            notes,
            mistakes,
            emission,
            expected_emission,
            images,
            golden_check,
            timings,
            grader_version: env!("CARGO_PKG_VERSION").to_owned(),
            pictures,
        }
    }
}

/// What a grading compares against, and where it came from.
struct ExpectedImages {
    images: Option<Vec<Rendered>>,
    from: String,
    golden_check: Vec<GoldenCheck>,
    emission: Option<EmissionReport>,
}

impl ExpectedImages {
    fn none() -> ExpectedImages {
        ExpectedImages {
            images: None,
            from: "none".to_owned(),
            golden_check: Vec::new(),
            emission: None,
        }
    }
}

/// Compares each expected image with the rendered one of the same place and name; a failed
/// face is diagnosed among the faces of its own set.
fn compare_images(
    task: &TaskSpec,
    expected: &[Rendered],
    actual: Option<&[Rendered]>,
) -> (Vec<ImageResult>, Vec<Pictures>) {
    let mut images = Vec::new();
    let mut pictures = Vec::new();
    // A face is diagnosed among the faces of its own set.
    let faces = |images: &[Rendered], set: &str| -> Vec<FloatImage> {
        images
            .iter()
            .filter(|e| matches!(e.kind, ImageKind::Face(_)) && e.set == set)
            .map(|e| e.image.clone())
            .collect()
    };
    let (all_expected, all_actual) = (expected, actual);
    let mut thresholds_of: HashMap<String, compare::Thresholds> = HashMap::new();
    for (index, expected) in expected.iter().enumerate() {
        let actual = actual
            .and_then(|a| a.get(index))
            .filter(|a| a.name == expected.name);
        let thresholds = thresholds_of
            .entry(expected.set.clone())
            .or_insert_with(|| sets::thresholds(task, &expected.set));
        match actual {
            Some(actual) => {
                let comparison = compare::compare(&actual.image, &expected.image, thresholds);
                let diagnosis = match (comparison.verdict.passed, expected.kind) {
                    (false, ImageKind::Face(layer)) => {
                        let expected_faces = faces(all_expected, &expected.set);
                        let actual_faces = all_actual
                            .map(|a| faces(a, &expected.set))
                            .unwrap_or_default();
                        (actual_faces.len() == expected_faces.len()).then(|| {
                            compare::diagnose_face(
                                &actual_faces,
                                &expected_faces,
                                layer as usize,
                                thresholds,
                            )
                        })
                    }
                    _ => None,
                };
                images.push(ImageResult {
                    set: expected.set.clone(),
                    name: expected.name.clone(),
                    kind: expected.kind,
                    stats: comparison.stats,
                    verdict: comparison.verdict,
                    diagnosis,
                    files: ImageFiles::default(),
                });
                pictures.push(Pictures {
                    expected: expected.image.clone(),
                    actual: Some(actual.image.clone()),
                    difference: Some(comparison.difference),
                });
            }
            None => pictures.push(Pictures {
                expected: expected.image.clone(),
                actual: None,
                difference: None,
            }),
        }
    }
    (images, pictures)
}

/// The verdict of a grading from its problems and compared images: the status, the points
/// and the one-line summary. A problem of the grader's makes it ungradable; a problem of
/// the student's fails it with nothing credited; otherwise each passing image earns its
/// share of the points. Pure, so that its rules are tested on their own.
fn verdict(task: &TaskSpec, problems: &[Problem], images: &[ImageResult]) -> (Status, f32, String) {
    let students_problem = problems.iter().any(|p| p.kind.is_students());
    let graders_problem = problems.iter().any(|p| !p.kind.is_students());
    let passed_images = images.iter().filter(|i| i.verdict.passed).count();
    let all_passed = !images.is_empty() && passed_images == images.len();
    let status = if graders_problem {
        Status::Error
    } else if students_problem || !all_passed {
        Status::Failed
    } else {
        Status::Passed
    };
    // Partial credit by default: the share of images that pass.
    let points = if !images_earn_points(status, problems) || images.is_empty() {
        0.0
    } else {
        task.points * passed_images as f32 / images.len() as f32
    };
    let summary = match status {
        Status::Passed => format!("passed: all {} images match", images.len()),
        Status::Error => format!(
            "could not grade: {}",
            problems
                .iter()
                .find(|p| !p.kind.is_students())
                .map(|p| p.message.clone())
                .unwrap_or_default()
        ),
        Status::Failed if students_problem => {
            let problem = problems
                .iter()
                .find(|p| p.kind.is_students())
                .expect("a student's problem");
            format!("failed: {}", problem.message)
        }
        Status::Failed => {
            let failed = images.iter().filter(|i| !i.verdict.passed).count();
            // A line: the first sets in words, then how many more (the report lists all).
            const SAID: usize = 2;
            let sets = failed_in_words(task, images);
            let mut words: Vec<&str> = sets.iter().take(SAID).map(|(_, w)| w.as_str()).collect();
            let more = format!(
                "and {} more (the report lists them)",
                sets.len().saturating_sub(SAID)
            );
            if sets.len() > SAID {
                words.push(&more);
            }
            format!(
                "failed: {failed} of {} images differ: {}",
                images.len(),
                words.join("; ")
            )
        }
    };
    (status, points, summary)
}

/// The 1-based line where a student's file first assigns to `name` (or, for a name that is
/// never assigned, first mentions it), skipping comment lines.
fn line_of(student_dir: &Path, file: &str, name: &str) -> Option<usize> {
    let text = std::fs::read_to_string(student_dir.join(file)).ok()?;
    let code = |line: &&str| !line.trim_start().starts_with("//");
    let assigns = |line: &str| {
        line.match_indices(name).any(|(at, _)| {
            let rest = line[at + name.len()..].trim_start();
            rest.starts_with('=') && !rest.starts_with("==")
        })
    };
    let lines: Vec<&str> = text.lines().collect();
    lines
        .iter()
        .enumerate()
        .filter(|(_, l)| code(l))
        .find(|(_, l)| assigns(l))
        .or_else(|| {
            lines
                .iter()
                .enumerate()
                .filter(|(_, l)| code(l))
                .find(|(_, l)| l.contains(name))
        })
        .map(|(i, _)| i + 1)
}

/// The failed images of each set in words, in the sets' order: `(set, words)`, the words
/// such as "+X, -Y differ", "position_ws differs on +X" or "in the probe scene, +Z differs".
fn failed_in_words(task: &TaskSpec, images: &[ImageResult]) -> Vec<(ImageSet, String)> {
    let mut out = Vec::new();
    for set in ImageSet::of(task) {
        let label = set.label();
        let prefix = set.image_name("");
        let failed: Vec<&ImageResult> = images
            .iter()
            .filter(|i| i.set == label && !i.verdict.passed)
            .collect();
        if failed.is_empty() {
            continue;
        }
        let every_face = failed.len() == FACE_NAMES.len()
            && failed.iter().all(|i| matches!(i.kind, ImageKind::Face(_)));
        let failed: Vec<&str> = failed
            .iter()
            .map(|i| i.name.strip_prefix(prefix.as_str()).unwrap_or(&i.name))
            .collect();
        let list = if every_face {
            "every face".to_owned()
        } else {
            failed.join(", ")
        };
        let scene = if set.first_scene {
            String::new()
        } else {
            format!("in the {} scene, ", set.scene)
        };
        let words = match &set.varying {
            Some(varying) => format!("{scene}{varying} differs on {list}"),
            None if failed.len() == 1 || every_face => format!("{scene}{list} differs"),
            None => format!("{scene}{list} differ"),
        };
        out.push((set, words));
    }
    out
}

/// A varying that differs, said once per varying with its hint, on the line of the
/// student's stage that writes it. Only where it is drawn where the reference draws it: a
/// face drawn elsewhere (or not at all) is wrong in its geometry, which the colour images
/// and the triangle counts say, not in the value passed on.
fn varying_notes(
    task: &TaskSpec,
    images: &[ImageResult],
    pictures: &[Pictures],
    student_dir: &Path,
) -> Vec<Note> {
    let varying_sets: Vec<String> = ImageSet::of(task)
        .into_iter()
        .filter(|set| set.varying.is_some())
        .map(|set| set.label())
        .collect();
    // Each image has its pictures where every expected image was rendered.
    let pictures_of = |index: usize| (images.len() == pictures.len()).then(|| &pictures[index]);
    let same_coverage: Vec<ImageResult> = images
        .iter()
        .enumerate()
        .filter(|(index, image)| {
            image.verdict.passed
                || !varying_sets.contains(&image.set)
                || pictures_of(*index)
                    .and_then(|p| Some((p.actual.as_ref()?, &p.expected)))
                    .is_none_or(|(actual, expected)| {
                        !compare::coverage_differs(actual, expected, &task.thresholds)
                    })
        })
        .map(|(_, image)| image.clone())
        .collect();
    let failed = failed_in_words(task, &same_coverage);
    let mut notes = Vec::new();
    for check in &task.varyings {
        let places: Vec<&str> = failed
            .iter()
            .filter(|(set, _)| set.varying.as_ref() == Some(&check.name))
            .map(|(_, words)| words.as_str())
            .collect();
        if places.is_empty() {
            continue;
        }
        // Where the student's stages write it: the first computes it, a later one may
        // pass it on; the note points at the first and names the others.
        let written: Vec<(&str, usize)> = task
            .student_files()
            .into_iter()
            .filter_map(|file| {
                line_of(student_dir, file, &format!(".{}", check.name))
                    .or_else(|| line_of(student_dir, file, &check.name))
                    .map(|line| (file, line))
            })
            .collect();
        let hint = if check.hint.is_empty() {
            String::new()
        } else {
            format!(": it should be {}", check.hint)
        };
        let passed_on: Vec<String> = written
            .iter()
            .skip(1)
            .map(|(file, line)| format!("{file}:{line}"))
            .collect();
        let passed_on = if passed_on.is_empty() {
            String::new()
        } else {
            format!(" (then passed on at {})", passed_on.join(", "))
        };
        notes.push(Note {
            message: format!(
                "the {} your shaders pass on is not the reference's ({}){hint}{passed_on}",
                check.name,
                places.join("; ")
            ),
            file: written.first().map(|(file, _)| file.to_string()),
            line: written.first().map(|(_, line)| *line),
        });
    }
    notes
}

/// The student's file that sets the layer: the geometry shader, else the vertex shader.
fn layer_file(task: &TaskSpec) -> Option<&str> {
    match task
        .program
        .geometry
        .as_ref()
        .unwrap_or(&task.program.vertex)
    {
        ShaderRef::Student(file) => Some(file),
        ShaderRef::Framework(_) => None,
    }
}

/// A primitive whose vertices carry different layers is undefined in OpenGL: the layer's
/// provoking vertex is the implementation's choice (`LAYER_PROVOKING_VERTEX`, which Mesa
/// reports as `UNDEFINED_VERTEX`), so such a shader is wrong even where one driver happens to
/// draw what was meant. It fails, pointing at the student's `gl_Layer` assignments.
fn mixed_layer_problem(
    task: &TaskSpec,
    emission: &EmissionReport,
    student_dir: &Path,
) -> Option<Problem> {
    let count = emission.mixed_layer_primitives;
    if count == 0 {
        return None;
    }
    let file = layer_file(task)?;
    let message = format!(
        "{count} primitives have vertices that write different values to gl_Layer: OpenGL leaves the layer of such a primitive undefined"
    );
    let mut problem = Problem::new(ProblemKind::Undefined, Some(file), message.clone());
    let Ok(text) = std::fs::read_to_string(student_dir.join(file)) else {
        return Some(problem);
    };
    let tokens = crate::frontend::lexer::tokens(&text);
    let is = |i: usize, word: &str| {
        tokens
            .get(i)
            .is_some_and(|t| &text[t.range.clone()] == word)
    };
    let assignments: Vec<_> = (0..tokens.len())
        .filter(|&i| is(i, "gl_Layer") && is(i + 1, "=") && !is(i + 2, "="))
        .map(|i| tokens[i].range.clone())
        .collect();
    let Some(first) = assignments.first() else {
        return Some(problem);
    };
    let mut diagnostic = crate::frontend::Diagnostic::error(message)
        .with_primary(first.clone(), "the layer is set per vertex here")
        .with_note("every vertex of a primitive (between EndPrimitive() calls, or of one triangle) must write the same gl_Layer");
    for range in &assignments[1..] {
        diagnostic = diagnostic.with_secondary(range.clone(), "and here");
    }
    let diagnostics = crate::frontend::Diagnostics {
        file: crate::frontend::SourceFile::new(file, text),
        items: vec![diagnostic],
    };
    problem.rendered = Some(diagnostics.render(false));
    problem.diagnostics = Some(Box::new(diagnostics));
    Some(problem)
}

/// What the emulated stages saw, said to the student, on the student's own line where one
/// applies.
fn emission_notes(
    task: &TaskSpec,
    emission: &EmissionReport,
    expected: Option<&EmissionReport>,
    student_dir: &Path,
) -> Vec<Note> {
    let layer_file = layer_file(task).map(str::to_owned);
    let at = |needle: &str| -> (Option<String>, Option<usize>) {
        match &layer_file {
            Some(file) => (Some(file.clone()), line_of(student_dir, file, needle)),
            None => (None, None),
        }
    };
    let mut notes = Vec::new();
    let mut note = |message: String, (file, line): (Option<String>, Option<usize>)| {
        notes.push(Note {
            message,
            file,
            line,
        })
    };
    if let Some(expected) = expected {
        for (face, name) in FACE_NAMES.iter().enumerate() {
            let (actual, wanted) = (
                emission.triangles_per_layer[face],
                expected.triangles_per_layer[face],
            );
            if actual != wanted {
                note(
                    format!("face {name}: {actual} triangles, the reference draws {wanted}"),
                    (None, None),
                );
            }
        }
        if emission.silent_invocations > expected.silent_invocations {
            note(
                format!(
                    "{} of {} geometry-shader invocations emitted no vertex",
                    emission.silent_invocations, emission.invocations
                ),
                at("EmitVertex"),
            );
        }
    }
    if emission.out_of_range_layers > 0 {
        note(
            format!(
                "{} triangles have a layer outside 0..5; GL draws them nowhere",
                emission.out_of_range_layers
            ),
            at("gl_Layer"),
        );
    }
    if emission.dropped_vertices > 0 {
        note(
            format!(
                "{} EmitVertex() calls came after max_vertices was reached and were dropped",
                emission.dropped_vertices
            ),
            at("max_vertices"),
        );
    }
    if emission.non_finite_positions > 0 {
        note(
            format!(
                "{} emitted vertices have a NaN or infinite gl_Position",
                emission.non_finite_positions
            ),
            at("gl_Position"),
        );
    }
    notes
}

/// The largest absolute channel difference between two images of the same size.
pub fn max_abs_error(a: &FloatImage, b: &FloatImage) -> f32 {
    if a.width != b.width || a.height != b.height {
        return f32::INFINITY;
    }
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0, f32::max))
        .fold(0.0, f32::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::{compare, Thresholds};

    fn task() -> TaskSpec {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("grader/tasks/task1.toml");
        TaskSpec::load(&path).unwrap()
    }

    /// An image compared for real: passing (the same picture) or failing (black for white).
    fn image(name: &str, passes: bool, thresholds: &Thresholds) -> ImageResult {
        let expected = FloatImage::new(16, 16, [1.0, 1.0, 1.0, 1.0]);
        let actual = if passes {
            expected.clone()
        } else {
            FloatImage::new(16, 16, [0.0, 0.0, 0.0, 1.0])
        };
        let comparison = compare(&actual, &expected, thresholds);
        ImageResult {
            set: "lab".into(),
            name: name.into(),
            kind: ImageKind::View,
            stats: comparison.stats,
            verdict: comparison.verdict,
            diagnosis: None,
            files: ImageFiles::default(),
        }
    }

    #[test]
    fn every_image_passing_is_full_points() {
        let task = task();
        let images = [
            image("front", true, &task.thresholds),
            image("above", true, &task.thresholds),
        ];
        let (status, points, summary) = verdict(&task, &[], &images);
        assert_eq!((status, points), (Status::Passed, task.points));
        assert_eq!(summary, "passed: all 2 images match");
    }

    #[test]
    fn partial_credit_is_the_share_of_images_that_pass() {
        let task = task();
        let th = &task.thresholds;
        let images = [
            image("front", true, th),
            image("above", false, th),
            image("grazing", false, th),
            image("x", true, th),
        ];
        let (status, points, summary) = verdict(&task, &[], &images);
        assert_eq!((status, points), (Status::Failed, task.points / 2.0));
        assert!(
            summary.starts_with("failed: 2 of 4 images differ"),
            "{summary}"
        );
    }

    #[test]
    fn a_students_problem_earns_nothing_whatever_was_drawn() {
        let task = task();
        let images = [image("front", true, &task.thresholds)];
        let problem = Problem::new(ProblemKind::Undefined, Some("a.glsl"), "undefined layer");
        let problems = [problem];
        let (status, points, summary) = verdict(&task, &problems, &images);
        assert_eq!((status, points), (Status::Failed, 0.0));
        assert_eq!(summary, "failed: undefined layer");
        assert!(!images_earn_points(status, &problems));
    }

    #[test]
    fn the_graders_problem_is_an_error_of_no_points() {
        let task = task();
        let images = [image("front", true, &task.thresholds)];
        let problems = [
            Problem::new(ProblemKind::Compile, Some("a.glsl"), "syntax error"),
            Problem::new(ProblemKind::Device, None, "lost the device"),
        ];
        let (status, points, summary) = verdict(&task, &problems, &images);
        assert_eq!((status, points), (Status::Error, 0.0));
        assert_eq!(summary, "could not grade: lost the device");
    }

    #[test]
    fn no_images_is_no_points() {
        let task = task();
        let (status, points, _) = verdict(&task, &[], &[]);
        assert_eq!((status, points), (Status::Failed, 0.0));
    }
}
