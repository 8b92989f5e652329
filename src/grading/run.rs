//! Grading one task: load the shaders, render the task's images with the student's program
//! and with the reference (or read the goldens), compare, and collect the verdict.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::Instant;

use crate::compare::{self, FloatImage};
use crate::frontend::{self, FrontendError, InputLimits, ParsedShader, Stage};
use crate::render::passes::{
    encode_layer, scene_textures, six_pass_update, surroundings, Draw, Surroundings,
};
use crate::render::{
    BackendChoice, BindError, DeviceError, Gpu, GpuScene, Program, ProgramError, Target,
};

use super::data::GraderData;
use super::golden;
use super::outcome::*;
use super::task::{Method, ProgramSpec, ShaderRef, TaskSpec};

/// Where the expected images come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Expected {
    /// Render the teacher's solutions from this folder on the same device.
    Reference(PathBuf),
    /// Read the committed goldens.
    Goldens,
}

/// The expected images of one task, rendered once per session.
type ExpectedImages = Rc<Vec<Rendered>>;

/// A rendered image of a task, before comparison.
#[derive(Clone, Debug)]
pub struct Rendered {
    pub name: String,
    pub kind: ImageKind,
    pub image: FloatImage,
}

/// Work shared by every grading of the same scene and settings: the scene on the GPU, the
/// framework programs and the six-pass environment map.
struct Prepared {
    scene: GpuScene,
    surroundings: Surroundings,
    environment: Option<wgpu::TextureView>,
}

/// A grading session on one device. Work that is the same for all students (scenes,
/// framework programs, reference renders) is done once per session.
pub struct Grader {
    pub gpu: Gpu,
    pub data: GraderData,
    pub device_ms: f64,
    pub limits: InputLimits,
    prepared: RefCell<HashMap<String, Rc<Prepared>>>,
    expected: RefCell<HashMap<(String, String), ExpectedImages>>,
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1000.0
}

/// Why a program could not be built, as a problem for the report.
fn program_problem(error: ProgramError, file: Option<&str>) -> Problem {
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
        ProgramError::Shader(error @ FrontendError::TimedOut { .. }) => {
            Problem::new(ProblemKind::Compile, file, error.to_string())
        }
        ProgramError::Shader(error @ FrontendError::UnknownStage { .. }) => {
            Problem::new(ProblemKind::Compile, file, error.to_string())
        }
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

impl Grader {
    pub fn new(backend: BackendChoice, data: GraderData) -> Result<Grader, DeviceError> {
        let started = Instant::now();
        let gpu = Gpu::open(backend)?;
        Ok(Grader {
            gpu,
            data,
            device_ms: ms(started),
            limits: InputLimits::default(),
            prepared: RefCell::new(HashMap::new()),
            expected: RefCell::new(HashMap::new()),
        })
    }

    fn shader_path(&self, reference: &ShaderRef, student_dir: &Path) -> PathBuf {
        match reference {
            ShaderRef::Framework(file) => self.data.framework_shader(file),
            ShaderRef::Student(file) => student_dir.join(file),
        }
    }

    fn parse(&self, path: &Path) -> Result<ParsedShader, ProgramError> {
        let stage = Stage::from_path(path).ok_or_else(|| FrontendError::UnknownStage {
            path: path.display().to_string(),
        })?;
        let file = frontend::read_source(path, &self.limits)?;
        let limits = self.limits.clone();
        Ok(frontend::guarded(
            &file.name.clone(),
            &self.limits,
            move || frontend::parse_shader(file, stage, &limits),
        )?)
    }

    /// Builds a program from its spec, with student files from `student_dir`.
    pub fn program(
        &self,
        label: &str,
        spec: &ProgramSpec,
        student_dir: &Path,
    ) -> Result<Program, Problem> {
        let mut parsed = Vec::new();
        for reference in spec.files() {
            let path = self.shader_path(reference, student_dir);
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
            parsed.push(
                self.parse(&path)
                    .map_err(|e| program_problem(e, Some(reference.file_name())))?,
            );
        }
        if spec.geometry.is_some() {
            return Err(Problem::new(
                ProblemKind::Internal,
                None,
                "geometry-shader programs run through the emulated geometry stage, which this task's method does not use",
            ));
        }
        Program::new(&self.gpu, label, &parsed[0], &parsed[1]).map_err(|e| program_problem(e, None))
    }

    fn prepared(&self, task: &TaskSpec) -> Result<Rc<Prepared>, Problem> {
        let key = format!(
            "{}|{}|{:?}",
            task.scene, task.render.cube_size, task.surroundings
        );
        if let Some(prepared) = self.prepared.borrow().get(&key) {
            return Ok(prepared.clone());
        }
        let spec = self
            .data
            .scene(&task.scene)
            .map_err(|e| Problem::new(ProblemKind::Internal, None, e.to_string()))?;
        let scene = GpuScene::new(&self.gpu, &spec);
        let framework = self.data.root.join("shaders");
        let surroundings = Surroundings {
            skybox: self.program("skybox", &task.surroundings.skybox, &framework)?,
            object: self.program("object", &task.surroundings.object, &framework)?,
        };
        let environment = match task.method {
            Method::Reflection => {
                let target =
                    six_pass_update(&self.gpu, &scene, &surroundings, task.render.cube_size)
                        .map_err(|e| Problem::new(ProblemKind::Internal, None, e.to_string()))?;
                Some(target.cube_view(&self.gpu))
            }
        };
        let prepared = Rc::new(Prepared {
            scene,
            surroundings,
            environment,
        });
        self.prepared.borrow_mut().insert(key, prepared.clone());
        Ok(prepared)
    }

    /// Renders the task's images with the program under test.
    fn render(
        &self,
        task: &TaskSpec,
        prepared: &Prepared,
        program: &Program,
        timings: &mut Timings,
    ) -> Result<Vec<Rendered>, BindError> {
        match task.method {
            Method::Reflection => {
                let scene = &prepared.scene;
                let environment = prepared.environment.as_ref();
                let size = task.render.view_size;
                let mut targets = Vec::new();
                let started = Instant::now();
                let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
                for camera in &scene.spec.cameras {
                    let values = camera.values(1.0);
                    let mut draws =
                        surroundings(scene, &prepared.surroundings, &values, environment);
                    if let Some(central) = &scene.central {
                        draws.push(Draw {
                            program,
                            mesh: &central.mesh,
                            values: values.merged(&central.values),
                            textures: scene_textures(scene, Some(central), environment),
                            instances: 1,
                        });
                    }
                    let target = Target::new(&self.gpu, &camera.name, size, size, 1);
                    encode_layer(&self.gpu, &mut encoder, &target, 0, &draws)?;
                    targets.push((camera.name.clone(), target));
                }
                self.gpu.queue.submit([encoder.finish()]);
                self.gpu.wait();
                timings.render_ms += ms(started);
                let started = Instant::now();
                let rendered = targets
                    .into_iter()
                    .map(|(name, target)| Rendered {
                        name,
                        kind: ImageKind::View,
                        image: target.read(&self.gpu).remove(0),
                    })
                    .collect();
                timings.readback_ms += ms(started);
                Ok(rendered)
            }
        }
    }

    /// Renders the expected images from the teacher's solutions, once per session.
    fn expected_from_reference(
        &self,
        task: &TaskSpec,
        prepared: &Prepared,
        dir: &Path,
    ) -> Result<Rc<Vec<Rendered>>, Problem> {
        let key = (task.name.clone(), dir.display().to_string());
        if let Some(images) = self.expected.borrow().get(&key) {
            return Ok(images.clone());
        }
        let program = self
            .program(&format!("{} reference", task.name), &task.program, dir)
            .map_err(|mut p| {
                // A broken reference is the teacher's problem, never the student's.
                p.kind = ProblemKind::Internal;
                p.message = format!("the reference solution does not build: {}", p.message);
                p
            })?;
        let images = self
            .render(task, prepared, &program, &mut Timings::default())
            .map_err(|e| {
                Problem::new(
                    ProblemKind::Internal,
                    None,
                    format!("the reference solution does not bind: {e}"),
                )
            })?;
        let images = Rc::new(images);
        self.expected.borrow_mut().insert(key, images.clone());
        Ok(images)
    }

    /// The names of the images a task produces, in order (for goldens).
    pub fn image_names(&self, task: &TaskSpec) -> Result<Vec<(String, ImageKind)>, Problem> {
        match task.method {
            Method::Reflection => {
                let scene = self
                    .data
                    .scene(&task.scene)
                    .map_err(|e| Problem::new(ProblemKind::Internal, None, e.to_string()))?;
                Ok(scene
                    .cameras
                    .iter()
                    .map(|c| (c.name.clone(), ImageKind::View))
                    .collect())
            }
        }
    }

    fn golden_path(&self, task: &TaskSpec, name: &str) -> PathBuf {
        let file: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        self.data.goldens(&task.name).join(format!("{file}.png"))
    }

    pub fn load_goldens(&self, task: &TaskSpec) -> Result<Vec<Rendered>, Problem> {
        let mut images = Vec::new();
        for (name, kind) in self.image_names(task)? {
            let path = self.golden_path(task, &name);
            let image = golden::load(&path).map_err(|e| {
                Problem::new(
                    ProblemKind::NoExpectedImages,
                    None,
                    format!("{e}; run `grade bless` with reference_shaders/ to render the goldens"),
                )
            })?;
            images.push(Rendered { name, kind, image });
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
        let prepared = self.prepared(task)?;
        let images = self.expected_from_reference(task, &prepared, reference_dir)?;
        let mut changes = Vec::new();
        for image in images.iter() {
            let path = self.golden_path(task, &image.name);
            let before = golden::load(&path)
                .ok()
                .map(|old| max_abs_error(&old, &image.image));
            golden::save(&path, &image.image)
                .map_err(|e| Problem::new(ProblemKind::Internal, None, e.to_string()))?;
            changes.push((image.name.clone(), before));
        }
        Ok(changes)
    }

    /// Grades one task for the shaders in `student_dir`.
    pub fn grade(&self, task: &TaskSpec, student_dir: &Path, expected: &Expected) -> TaskResult {
        let started = Instant::now();
        let mut timings = Timings {
            device_ms: self.device_ms,
            ..Default::default()
        };
        let mut problems = Vec::new();
        for file in task.student_files() {
            let student = std::fs::read_to_string(student_dir.join(file));
            let skeleton = std::fs::read_to_string(self.data.skeleton(file));
            if let (Ok(student), Ok(skeleton)) = (student, skeleton) {
                if normalised(&student) == normalised(&skeleton) {
                    problems.push(Problem::new(
                        ProblemKind::Skeleton,
                        Some(file),
                        format!("`{file}` is still the lab's skeleton: write your solution where its TODO says"),
                    ));
                }
            }
        }
        let preparing = Instant::now();
        let prepared = self.prepared(task);
        timings.prepare_ms = ms(preparing);
        let pipelines = Instant::now();
        let program = match &prepared {
            Ok(_) => self
                .program(&task.name, &task.program, student_dir)
                .map_err(|p| problems.push(p))
                .ok(),
            Err(problem) => {
                problems.push(problem.clone());
                None
            }
        };
        timings.pipelines_ms = ms(pipelines);
        let expecting = Instant::now();
        let mut golden_check = Vec::new();
        let (expected_images, expected_from) = match (&prepared, expected) {
            (Err(_), _) => (None, "none".to_owned()),
            (Ok(prepared), Expected::Reference(dir)) => {
                match self.expected_from_reference(task, prepared, dir) {
                    Ok(images) => {
                        if let Ok(goldens) = self.load_goldens(task) {
                            for (image, golden) in images.iter().zip(&goldens) {
                                let check =
                                    compare::compare(&image.image, &golden.image, &task.thresholds);
                                golden_check.push(GoldenCheck {
                                    name: image.name.clone(),
                                    max_abs_error: check.stats.max_abs_error,
                                    passed: check.verdict.passed,
                                });
                            }
                        }
                        (
                            Some((*images).clone()),
                            format!("reference solution in {}", dir.display()),
                        )
                    }
                    Err(problem) => {
                        problems.push(problem);
                        (None, "none".to_owned())
                    }
                }
            }
            (Ok(_), Expected::Goldens) => match self.load_goldens(task) {
                Ok(images) => (
                    Some(images),
                    format!("goldens in {}", self.data.goldens(&task.name).display()),
                ),
                Err(problem) => {
                    problems.push(problem);
                    (None, "none".to_owned())
                }
            },
        };
        timings.expected_ms = ms(expecting);
        let actual = match (&prepared, &program) {
            (Ok(prepared), Some(program)) => {
                match self.render(task, prepared, program, &mut timings) {
                    Ok(images) => Some(images),
                    Err(error) => {
                        problems.push(Problem::new(ProblemKind::Binding, None, error.to_string()));
                        None
                    }
                }
            }
            _ => None,
        };
        let compare_started = Instant::now();
        let mut images = Vec::new();
        let mut pictures = Vec::new();
        if let Some(expected) = &expected_images {
            let expected_faces: Vec<FloatImage> = expected
                .iter()
                .filter(|e| matches!(e.kind, ImageKind::Face(_)))
                .map(|e| e.image.clone())
                .collect();
            let actual_faces: Vec<FloatImage> = actual
                .iter()
                .flatten()
                .filter(|e| matches!(e.kind, ImageKind::Face(_)))
                .map(|e| e.image.clone())
                .collect();
            for (index, expected) in expected.iter().enumerate() {
                let actual = actual
                    .as_ref()
                    .and_then(|a| a.get(index))
                    .filter(|a| a.name == expected.name);
                match actual {
                    Some(actual) => {
                        let comparison =
                            compare::compare(&actual.image, &expected.image, &task.thresholds);
                        let diagnosis = match (comparison.verdict.passed, expected.kind) {
                            (false, ImageKind::Face(layer))
                                if actual_faces.len() == expected_faces.len() =>
                            {
                                Some(compare::diagnose_face(
                                    &actual_faces,
                                    &expected_faces,
                                    layer as usize,
                                    &task.thresholds,
                                ))
                            }
                            _ => None,
                        };
                        images.push(ImageResult {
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
        }
        timings.compare_ms = ms(compare_started);
        timings.total_ms = ms(started) + self.device_ms;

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
        // Partial credit by default: the share of images that pass, unless the student's
        // code has a problem of its own (then nothing it drew is credited).
        let points = if status == Status::Error || students_problem || images.is_empty() {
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
                let failed: Vec<&str> = images
                    .iter()
                    .filter(|i| !i.verdict.passed)
                    .map(|i| i.name.as_str())
                    .collect();
                format!(
                    "failed: {} of {} images differ ({})",
                    failed.len(),
                    images.len(),
                    failed.join(", ")
                )
            }
        };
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
            images,
            golden_check,
            timings,
            grader_version: env!("CARGO_PKG_VERSION").to_owned(),
            pictures,
        }
    }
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
