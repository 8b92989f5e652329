//! Passes: the building blocks a task composes. A pass draws a list of draws into one
//! layer of a target; the six-pass update and the main view are made of them.

use std::collections::HashMap;

use glam::Vec3;

use super::cube;
use super::device::Gpu;
use super::program::{BindError, BoundTexture, Program, Values};
use super::scene::{camera_values, cube_values, GpuMesh, GpuObject, GpuScene};
use super::target::Target;

/// One draw call: a program, a mesh, the values and textures it binds.
pub struct Draw<'a> {
    pub program: &'a Program,
    pub mesh: &'a GpuMesh,
    pub values: Values,
    pub textures: HashMap<&'static str, BoundTexture<'a>>,
    pub instances: u32,
}

/// The textures every draw of a scene may sample, by the names the scenes document.
pub fn scene_textures<'a>(
    scene: &'a GpuScene,
    object: Option<&'a GpuObject>,
    environment: Option<&'a wgpu::TextureView>,
) -> HashMap<&'static str, BoundTexture<'a>> {
    let mut textures = HashMap::new();
    let bound = |view| BoundTexture {
        view,
        sampler: &scene.sampler,
    };
    if let Some(skybox) = &scene.skybox_texture {
        textures.insert("skybox_texture", bound(skybox));
    }
    textures.insert(
        "object_texture",
        bound(object.map_or(&scene.blank_texture, |o| &o.texture)),
    );
    if let Some(environment) = environment {
        textures.insert("environment_map", bound(environment));
    }
    textures
}

/// Clears `layer` of `target` and draws `draws` into it, in order.
pub fn encode_layer(
    gpu: &Gpu,
    encoder: &mut wgpu::CommandEncoder,
    target: &Target,
    layer: u32,
    draws: &[Draw<'_>],
) -> Result<(), BindError> {
    if let Some(draw) = draws.iter().find(|d| d.program.samples != target.samples) {
        return Err(BindError::SampleCount {
            program: draw.program.label.clone(),
            program_samples: draw.program.samples,
            target_samples: target.samples,
        });
    }
    let bind_groups = draws
        .iter()
        .map(|d| d.program.bind_group(gpu, &d.values, &d.textures))
        .collect::<Result<Vec<_>, _>>()?;
    let mut pass = target.begin_layer_pass(encoder, layer, false, "layer");
    for (draw, bind_group) in draws.iter().zip(&bind_groups) {
        pass.set_pipeline(&draw.program.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.set_vertex_buffer(0, draw.mesh.vertices.slice(..));
        pass.set_index_buffer(draw.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..draw.mesh.index_count, 0, 0..draw.instances);
    }
    drop(pass);
    target.end_layer_pass(encoder, layer);
    Ok(())
}

/// The framework programs that draw what surrounds the central object.
pub struct Surroundings {
    pub skybox: Program,
    pub object: Program,
}

/// The skybox and the objects around the centre, seen through `camera`.
pub fn surroundings<'a>(
    scene: &'a GpuScene,
    programs: &'a Surroundings,
    camera: &Values,
    environment: Option<&'a wgpu::TextureView>,
) -> Vec<Draw<'a>> {
    let mut draws = Vec::new();
    if scene.skybox_texture.is_some() {
        draws.push(Draw {
            program: &programs.skybox,
            mesh: &scene.skybox_mesh,
            values: camera.clone(),
            textures: scene_textures(scene, None, environment),
            instances: 1,
        });
    }
    for object in &scene.objects {
        draws.push(Draw {
            program: &programs.object,
            mesh: &object.mesh,
            values: camera.merged(&object.values),
            textures: scene_textures(scene, Some(object), environment),
            instances: 1,
        });
    }
    draws
}

/// The lab's baseline cube-map update: six cameras, six passes, the scene drawn six times.
pub fn six_pass_update(
    gpu: &Gpu,
    scene: &GpuScene,
    programs: &Surroundings,
    size: u32,
) -> Result<Target, BindError> {
    // The environment is drawn with as many samples as the programs were built for.
    let target = Target::multisampled(gpu, "environment", size, size, 6, programs.skybox.samples);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encode_six_passes(gpu, &mut encoder, scene, programs, &target)?;
    gpu.queue.submit([encoder.finish()]);
    Ok(target)
}

pub fn encode_six_passes(
    gpu: &Gpu,
    encoder: &mut wgpu::CommandEncoder,
    scene: &GpuScene,
    programs: &Surroundings,
    target: &Target,
) -> Result<(), BindError> {
    let centre = scene.cube_center();
    for face in 0..cube::FACE_COUNT {
        let camera = face_camera(face, centre);
        let draws = surroundings(scene, programs, &camera, None);
        encode_layer(gpu, encoder, target, face as u32, &draws)?;
    }
    Ok(())
}

/// The values of face `face`'s camera: `CameraData` and `CubeMapData`.
pub fn face_camera(face: usize, centre: Vec3) -> Values {
    camera_values(
        cube::face_projection(),
        cube::face_view(face, centre),
        centre,
    )
    .merged(&cube_values(centre))
}
