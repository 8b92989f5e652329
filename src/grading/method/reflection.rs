//! `kind = "reflection"`: a six-pass update of the surroundings into the cube map, then the
//! scene's main views, the program under test drawing the central object and sampling the
//! cube map as `environment_map` (task 1).

use std::path::Path;
use std::time::Instant;

use crate::render::passes::{encode_layer, scene_textures, six_pass_update, surroundings, Draw};
use crate::render::{BindError, Program, Target};

use super::{GradingMethod, SceneImages, UnderTest};
use crate::grading::outcome::{ImageKind, Problem, Timings};
use crate::grading::run::{internal, ms, Grader, Prepared};
use crate::grading::task::{RenderSettings, TaskSpec};

/// The method has no settings of its own: the views are the scene's cameras.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Reflection {}

impl GradingMethod for Reflection {
    fn validate(&self, task: &TaskSpec) -> Result<(), String> {
        super::native_program_only(task, "reflection")
    }

    fn prepare(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        prepared: &mut Prepared,
        _timed: bool,
    ) -> Result<(), Problem> {
        let target = six_pass_update(
            &grader.gpu,
            &prepared.scene,
            &prepared.surroundings,
            task.render.cube_size,
        )
        .map_err(|e| internal(e.to_string()))?;
        prepared.environment = Some(target.cube_view(&grader.gpu));
        Ok(())
    }

    fn build(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        label: &str,
        student_dir: &Path,
    ) -> Result<Box<dyn UnderTest>, Problem> {
        let program = grader.program(label, &task.program, student_dir, task.render.samples)?;
        Ok(Box::new(Views(program)))
    }

    fn image_names(
        &self,
        grader: &Grader,
        scene: &str,
    ) -> Result<Vec<(String, ImageKind)>, Problem> {
        camera_names(grader, scene)
    }

    fn view_size(&self, render: &RenderSettings) -> Option<u32> {
        Some(render.view_size)
    }
}

/// The main views of `scene`, by its cameras' names.
pub(super) fn camera_names(
    grader: &Grader,
    scene: &str,
) -> Result<Vec<(String, ImageKind)>, Problem> {
    Ok(grader
        .data
        .scene(scene)
        .map_err(|e| internal(e.to_string()))?
        .cameras
        .iter()
        .map(|c| (c.name.clone(), ImageKind::View))
        .collect())
}

/// The program under test, drawing the central object in each main view.
struct Views(Program);

impl UnderTest for Views {
    fn render_scene(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        prepared: &Prepared,
        _timed: bool,
        timings: &mut Timings,
    ) -> Result<SceneImages, BindError> {
        let gpu = &grader.gpu;
        let scene = &prepared.scene;
        let environment = prepared.environment.as_ref();
        let size = task.render.view_size;
        let mut targets = Vec::new();
        let started = Instant::now();
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        for camera in &scene.spec.cameras {
            let values = camera.values(1.0);
            let mut draws = surroundings(scene, &prepared.surroundings, &values, environment);
            if let Some(central) = &scene.central {
                draws.push(Draw {
                    program: &self.0,
                    mesh: &central.mesh,
                    values: values.merged(&central.values),
                    textures: scene_textures(scene, Some(central), environment),
                    instances: 1,
                });
            }
            let target =
                Target::multisampled(gpu, &camera.name, size, size, 1, task.render.samples);
            encode_layer(gpu, &mut encoder, &target, 0, &draws)?;
            targets.push((camera.name.clone(), target));
        }
        gpu.queue.submit([encoder.finish()]);
        gpu.wait();
        timings.render_ms += ms(started);
        Ok(super::read_views(gpu, targets, timings))
    }
}
