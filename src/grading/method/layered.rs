//! `kind = "layered"`: one layered pass into the cube map with the program under test (a
//! geometry shader writing `gl_Layer`, or a vertex shader writing it), through the emulated
//! stages; the six faces are the images (tasks 2 to 5). The task's `[[varyings]]` are drawn
//! in the same update, each through its own framework fragment shader.

use std::path::Path;
use std::time::Instant;

use crate::frontend::ParsedShader;
use crate::render::cube::{FACE_COUNT, FACE_NAMES};
use crate::render::emulate::{EmulatedDraw, EmulatedProgram, Tuning, Updates};
use crate::render::passes::{encode_layer, face_camera, scene_textures, Draw};
use crate::render::scene::cube_values;
use crate::render::{BindError, Target};

use super::{GradingMethod, Images, SceneImages, TimedDraw, TimedUpdate, UnderTest};
use crate::grading::outcome::{ImageKind, Problem, ProblemKind, Timings};
use crate::grading::run::{internal, ms, program_problem, Grader, Prepared};
use crate::grading::task::{RenderSettings, TaskSpec};

#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Layered {
    /// What the program draws into the cube map.
    pub draw: DrawSet,
    /// Instances per draw (6 for the instancing methods).
    #[serde(default = "one_instance")]
    pub instances: u32,
}

fn one_instance() -> u32 {
    1
}

/// What a layered task draws into the cube map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DrawSet {
    /// The textured objects around the centre.
    Objects,
    /// The skybox alone.
    Skybox,
}

/// The name of the baseline every layered method is timed against (`grade bench`).
pub const SIX_PASSES: &str = "six_passes";

impl GradingMethod for Layered {
    fn validate(&self, task: &TaskSpec) -> Result<(), String> {
        if self.instances == 0 {
            return Err(
                "method.instances = 0: a layered draw has at least one instance (6, one per face, for the instancing methods)".into(),
            );
        }
        if task.bench.as_deref() == Some(SIX_PASSES) {
            return Err(format!(
                "bench = \"{SIX_PASSES}\" names the baseline every layered method is compared with; choose another name"
            ));
        }
        if task.bench.is_some() && self.draw != DrawSet::Objects {
            return Err(
                "bench: the benchmark times layered methods drawing the objects (`draw = \"objects\"`)".into(),
            );
        }
        Ok(())
    }

    /// In the timed scene, the baseline the method is compared with: the same draws, six
    /// cameras, six passes. The first run warms the driver; the second is timed.
    fn prepare(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        prepared: &mut Prepared,
        timed: bool,
    ) -> Result<(), Problem> {
        if !timed {
            return Ok(());
        }
        let target = six_pass_target(grader, &task.render);
        let mut best = f64::INFINITY;
        for _ in 0..2 {
            let started = Instant::now();
            six_pass_set(grader, prepared, self.draw, &target)
                .map_err(|e| internal(e.to_string()))?;
            grader.gpu.wait();
            best = best.min(ms(started));
        }
        prepared.six_pass_ms = Some(best);
        Ok(())
    }

    /// The task's program through the emulated stages, with its varying checks.
    fn build(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        label: &str,
        student_dir: &Path,
    ) -> Result<Box<dyn UnderTest>, Problem> {
        let parsed = grader.parse_program(&task.program, student_dir)?;
        let (vertex, geometry, fragment) =
            match parsed.as_slice() {
                [vertex, geometry, fragment] => (vertex, Some(geometry), fragment),
                [vertex, fragment] => (vertex, None, fragment),
                _ => return Err(internal(
                    "a layered program has a vertex, an optional geometry and a fragment shader",
                )),
            };
        if let Some(geometry) = geometry {
            // Both draw sets are triangles.
            super::check_input(task, geometry, 3)?;
        }
        let checks = varying_checks(grader, task, student_dir)?;
        let checks: Vec<&ParsedShader> = checks.iter().collect();
        let build = |checks: &[&ParsedShader]| {
            EmulatedProgram::with_checks(
                &grader.gpu,
                label,
                vertex,
                geometry,
                fragment,
                checks,
                self.instances,
                task.render.samples,
                // Plain updates are the timed ones.
                Tuning {
                    updates: if grader.time_methods {
                        Updates::Both
                    } else {
                        Updates::Inspected
                    },
                    ..grader.tuning
                },
            )
            .map_err(|e| program_problem(e, None))
        };
        let program = match build(&checks) {
            Ok(program) => program,
            // Said as the student's problem when the program fails without the checks too.
            Err(problem) if checks.is_empty() => return Err(problem),
            Err(mut problem) => {
                build(&[])?;
                problem.kind = ProblemKind::Internal;
                problem.message = format!("the varying checks do not build: {}", problem.message);
                return Err(problem);
            }
        };
        Ok(Box::new(Faces {
            program,
            draw: self.draw,
            checks: task.varyings.len(),
        }))
    }

    fn image_names(
        &self,
        _grader: &Grader,
        _scene: &str,
    ) -> Result<Vec<(String, ImageKind)>, Problem> {
        Ok(FACE_NAMES
            .iter()
            .enumerate()
            .map(|(face, name)| (name.to_string(), ImageKind::Face(face as u32)))
            .collect())
    }

    fn view_size(&self, _render: &RenderSettings) -> Option<u32> {
        None
    }

    fn timed_update(
        &self,
        gpu: &crate::render::Gpu,
        label: &str,
        program: &[ParsedShader],
        samples: u32,
    ) -> Option<Result<Box<dyn TimedUpdate>, crate::render::ProgramError>> {
        let [vertex, geometry @ .., fragment] = program else {
            return None;
        };
        if geometry.len() > 1 {
            return None;
        }
        // Many updates of a large scene: worth the longer compile of unrolled loops.
        let built = EmulatedProgram::new(
            gpu,
            label,
            vertex,
            geometry.first(),
            fragment,
            self.instances,
            samples,
            Tuning::throughput(),
        );
        Some(built.map(|program| Box::new(LayeredUpdate(program)) as Box<dyn TimedUpdate>))
    }
}

/// The fragment shader of each varying check, parsed with the student's stages. Each is a
/// framework fragment shader of the same interface, judged with the student's stages as GL
/// would link them: where the task's program builds, the checks do, or the grader is wrong.
fn varying_checks(
    grader: &Grader,
    task: &TaskSpec,
    student_dir: &Path,
) -> Result<Vec<ParsedShader>, Problem> {
    let mut checks = Vec::new();
    for check in &task.varyings {
        let mut parsed = grader
            .parse_program(&task.varying_program(check), student_dir)
            .map_err(|mut problem| {
                problem.kind = ProblemKind::Internal;
                problem.message = format!(
                    "the check of `{}` does not build: {}",
                    check.name, problem.message
                );
                problem
            })?;
        checks.push(parsed.pop().expect("a program has a fragment shader"));
    }
    Ok(checks)
}

fn six_pass_target(grader: &Grader, render: &RenderSettings) -> Target {
    let size = render.cube_size;
    Target::multisampled(&grader.gpu, "six passes", size, size, 6, render.samples)
}

/// The six-pass update of one draw set (objects or skybox) into `target`.
fn six_pass_set(
    grader: &Grader,
    prepared: &Prepared,
    draw_set: DrawSet,
    target: &Target,
) -> Result<(), BindError> {
    let scene = &prepared.scene;
    let mut encoder = grader
        .gpu
        .device
        .create_command_encoder(&Default::default());
    for face in 0..FACE_COUNT {
        let camera = face_camera(face, scene.cube_center());
        let draws: Vec<Draw> = match draw_set {
            DrawSet::Objects => scene
                .objects
                .iter()
                .map(|o| Draw {
                    program: &prepared.surroundings.object,
                    mesh: &o.mesh,
                    values: camera.merged(&o.values),
                    textures: scene_textures(scene, Some(o), None),
                    instances: 1,
                })
                .collect(),
            DrawSet::Skybox => vec![Draw {
                program: &prepared.surroundings.skybox,
                mesh: &scene.skybox_mesh,
                values: camera.clone(),
                textures: scene_textures(scene, None, None),
                instances: 1,
            }],
        };
        encode_layer(&grader.gpu, &mut encoder, target, face as u32, &draws)?;
    }
    grader.gpu.queue.submit([encoder.finish()]);
    Ok(())
}

/// The six faces of the six-pass update of the method's draw set in `prepared`'s scene
/// (the baseline every layered method must agree with).
pub(crate) fn six_pass_faces(
    grader: &Grader,
    task: &TaskSpec,
    layered: &Layered,
    prepared: &Prepared,
) -> Result<Vec<crate::image::FloatImage>, Problem> {
    let target = six_pass_target(grader, &task.render);
    six_pass_set(grader, prepared, layered.draw, &target).map_err(|e| internal(e.to_string()))?;
    Ok(target.read(&grader.gpu))
}

/// A layered program under test: the task's program, with one more fragment shader per
/// varying check (in the task's order) drawing the same emitted triangles in the same
/// update.
struct Faces {
    program: EmulatedProgram,
    draw: DrawSet,
    checks: usize,
}

impl UnderTest for Faces {
    /// The six faces of one layered draw of a scene's draw set: the program's colour
    /// images, then each varying check's, drawn in one inspected update (and, when `timed`,
    /// timed first without inspection and without the checks).
    fn render_scene(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        prepared: &Prepared,
        timed: bool,
        timings: &mut Timings,
    ) -> Result<SceneImages, BindError> {
        let gpu = &grader.gpu;
        let scene = &prepared.scene;
        let cube = cube_values(scene.cube_center());
        let draws: Vec<EmulatedDraw> = match self.draw {
            DrawSet::Objects => scene
                .objects
                .iter()
                .map(|o| EmulatedDraw {
                    mesh: &o.mesh,
                    values: cube.merged(&o.values),
                    textures: scene_textures(scene, Some(o), None),
                })
                .collect(),
            DrawSet::Skybox => vec![EmulatedDraw {
                mesh: &scene.skybox_mesh,
                values: cube.clone(),
                textures: scene_textures(scene, None, None),
            }],
        };
        let size = task.render.cube_size;
        let samples = task.render.samples;
        // A check's image is of values: transparent where nothing is drawn, so that a note
        // can tell a wrong value from a wrong coverage.
        let targets: Vec<Target> = (0..=self.checks)
            .map(|index| {
                let mut target = Target::multisampled(gpu, "layered", size, size, 6, samples);
                if index > 0 {
                    target.clear = wgpu::Color::TRANSPARENT;
                }
                target
            })
            .collect();
        let targets: Vec<&Target> = targets.iter().collect();
        // Timed without inspection, as the six-pass baseline is: the first run warms the
        // driver up, the second is timed.
        let mut method_ms = None;
        for _ in 0..if timed { 2 } else { 0 } {
            let started = Instant::now();
            self.program.encode(gpu, targets[0], &draws, false)?;
            gpu.wait();
            method_ms = Some(method_ms.unwrap_or(f64::INFINITY).min(ms(started)));
        }
        let started = Instant::now();
        let emission = self
            .program
            .encode_checked(gpu, &targets, &draws, true)?
            .expect("an inspected update reports what was emitted");
        gpu.wait();
        timings.render_ms += ms(started);
        let started = Instant::now();
        let sets: Vec<Images> = targets
            .iter()
            .map(|target| {
                target
                    .read(gpu)
                    .into_iter()
                    .enumerate()
                    .map(|(face, image)| {
                        let name = FACE_NAMES[face].to_owned();
                        (name, ImageKind::Face(face as u32), image)
                    })
                    .collect()
            })
            .collect();
        timings.readback_ms += ms(started);
        Ok(SceneImages {
            sets,
            emission: Some(emission),
            method_ms,
        })
    }
}

/// A layered method's update for `grade bench`.
struct LayeredUpdate(EmulatedProgram);

impl TimedUpdate for LayeredUpdate {
    fn encode<'a>(
        &'a self,
        gpu: &crate::render::Gpu,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        draw: TimedDraw<'a>,
        clock: Option<&mut crate::render::clock::StageClock>,
    ) -> Result<(), BindError> {
        let draw = EmulatedDraw {
            mesh: draw.mesh,
            values: cube_values(glam::Vec3::ZERO).merged(draw.object),
            textures: draw.textures,
        };
        self.0
            .encode_into(gpu, encoder, &[target], &[draw], false, clock)
            .map(|_| ())
    }

    fn geometry_left_out(&self) -> bool {
        self.0.passes_through()
    }
}
