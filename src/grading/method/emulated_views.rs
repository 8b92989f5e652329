//! `kind = "emulated_views"`: the scene's main views, the program under test drawing the
//! central object through the emulated stages, its geometry shader included (the
//! billboards exercise: each point of a particle cloud expanded into a camera-facing quad).
//! The surroundings are not drawn: the views show the program's own output.

use std::path::Path;
use std::time::Instant;

use crate::render::emulate::{EmulatedDraw, EmulatedProgram, Tuning, Updates};
use crate::render::passes::scene_textures;
use crate::render::{BindError, Target};

use super::reflection::camera_names;
use super::{GradingMethod, SceneImages, UnderTest};
use crate::grading::outcome::{ImageKind, Problem, Timings};
use crate::grading::run::{internal, ms, program_problem, Grader, Prepared};
use crate::grading::task::{RenderSettings, TaskSpec};

#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct EmulatedViews {}

impl GradingMethod for EmulatedViews {
    fn validate(&self, task: &TaskSpec) -> Result<(), String> {
        if task.program.geometry.is_none() {
            return Err(
                "program.geometry: `kind = \"emulated_views\"` draws through a geometry shader; name one".into(),
            );
        }
        super::layered_only(task, "emulated_views")
    }

    fn prepare(
        &self,
        _grader: &Grader,
        _task: &TaskSpec,
        _prepared: &mut Prepared,
        _timed: bool,
    ) -> Result<(), Problem> {
        Ok(())
    }

    fn build(
        &self,
        grader: &Grader,
        task: &TaskSpec,
        label: &str,
        student_dir: &Path,
    ) -> Result<Box<dyn UnderTest>, Problem> {
        let parsed = grader.parse_program(&task.program, student_dir)?;
        let [vertex, geometry, fragment] = parsed.as_slice() else {
            return Err(internal(
                "an emulated-views program has a vertex, a geometry and a fragment shader",
            ));
        };
        // The task's scenes, prepared once per session (and before any build by grading).
        for (name, prepared) in task.scenes.iter().zip(grader.prepared(task)?) {
            let central = prepared.scene.central.as_ref().ok_or_else(|| {
                internal(format!(
                    "scene {name} has no central object for the program to draw"
                ))
            })?;
            super::check_input(task, geometry, central.mesh.corners)?;
        }
        let program = EmulatedProgram::new(
            &grader.gpu,
            label,
            vertex,
            Some(geometry),
            fragment,
            1,
            task.render.samples,
            // The views are not layered framebuffers: GL ignores the layer written.
            // The views are drawn by plain updates only.
            Tuning {
                single_layer: true,
                updates: Updates::Plain,
                ..grader.tuning
            },
        )
        .map_err(|e| program_problem(e, None))?;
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

/// The program under test, drawing the central object in each main view.
struct Views(EmulatedProgram);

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
        let size = task.render.view_size;
        let started = Instant::now();
        let mut targets = Vec::new();
        for camera in &scene.spec.cameras {
            let target =
                Target::multisampled(gpu, &camera.name, size, size, 1, task.render.samples);
            if let Some(central) = &scene.central {
                let draw = EmulatedDraw {
                    mesh: &central.mesh,
                    values: camera.values(1.0).merged(&central.values),
                    textures: scene_textures(scene, Some(central), None),
                };
                self.0.encode(gpu, &target, &[draw], false)?;
            }
            targets.push((camera.name.clone(), target));
        }
        gpu.wait();
        timings.render_ms += ms(started);
        Ok(super::read_views(gpu, targets, timings))
    }
}
