//! Scenes as data: a TOML file under `grader/scenes/` names the skybox, the objects around
//! the centre, the central reflective object and the main-view cameras. Only what a scene
//! lists is built, so a scene for a task that needs no objects costs nothing for them.

use std::collections::HashMap;
use std::path::Path;

use glam::{EulerRot, Mat4, Quat, Vec3};
use wgpu::util::DeviceExt;

use crate::image::FloatImage;

use super::device::Gpu;
use super::mesh::Mesh;
use super::program::{Value, Values};
use super::target::upload;
use super::textures;

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MeshSpec {
    Sphere {
        #[serde(default = "default_segments")]
        segments: u32,
        #[serde(default = "default_rings")]
        rings: u32,
    },
    Cube,
    Torus {
        #[serde(default = "default_major")]
        major: f32,
        #[serde(default = "default_minor")]
        minor: f32,
        #[serde(default = "default_segments")]
        segments: u32,
        #[serde(default = "default_rings")]
        sides: u32,
    },
    /// A particle cloud: `count` points, drawn only by a program whose geometry shader
    /// takes `points` ([`Mesh::points`]).
    Points {
        count: u32,
        radius: f32,
    },
}

fn default_segments() -> u32 {
    32
}
fn default_rings() -> u32 {
    16
}
fn default_major() -> f32 {
    1.0
}
fn default_minor() -> f32 {
    0.35
}
fn one() -> [f32; 3] {
    [1.0; 3]
}

impl MeshSpec {
    pub fn build(&self) -> Mesh {
        match *self {
            MeshSpec::Sphere { segments, rings } => Mesh::sphere(segments, rings),
            MeshSpec::Cube => Mesh::cube(),
            MeshSpec::Torus {
                major,
                minor,
                segments,
                sides,
            } => Mesh::torus(major, minor, segments, sides),
            MeshSpec::Points { count, radius } => Mesh::points(count, radius),
        }
    }

    /// The indices per primitive: 1 for a point cloud, else 3 (triangles).
    pub fn corners(&self) -> u32 {
        match self {
            MeshSpec::Points { .. } => 1,
            _ => 3,
        }
    }
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct CheckerSpec {
    #[serde(default = "default_cells")]
    pub cells: u32,
    pub colors: [[f32; 3]; 2],
    #[serde(default = "default_texture_size")]
    pub size: u32,
}

fn default_cells() -> u32 {
    8
}
fn default_texture_size() -> u32 {
    64
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    pub name: String,
    pub mesh: MeshSpec,
    #[serde(default)]
    pub position: [f32; 3],
    #[serde(default)]
    pub rotation_degrees: [f32; 3],
    #[serde(default = "one")]
    pub scale: [f32; 3],
    #[serde(default)]
    pub texture: Option<CheckerSpec>,
    #[serde(default = "one")]
    pub material_color: [f32; 3],
    #[serde(default)]
    pub reflectivity: f32,
}

impl ObjectSpec {
    pub fn model(&self) -> Mat4 {
        let [rx, ry, rz] = self.rotation_degrees.map(f32::to_radians);
        Mat4::from_scale_rotation_translation(
            Vec3::from(self.scale),
            Quat::from_euler(EulerRot::XYZ, rx, ry, rz),
            Vec3::from(self.position),
        )
    }

    /// The values the object offers to shaders: `ModelData` and its material.
    pub fn values(&self) -> Values {
        let model = self.model();
        let mut values = Values::default();
        values
            .set("model", Value::Mat4(model))
            .set("normal_matrix", Value::Mat4(model.inverse().transpose()))
            .set(
                "material_color",
                Value::Vec3(Vec3::from(self.material_color)),
            )
            .set("reflectivity", Value::Float(self.reflectivity))
            .set("use_texture", Value::Bool(self.texture.is_some()));
        values
    }
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub name: String,
    pub eye: [f32; 3],
    pub target: [f32; 3],
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    #[serde(default = "default_fov")]
    pub fov_degrees: f32,
    #[serde(default)]
    pub note: String,
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f32 {
    50.0
}

impl CameraSpec {
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(
            Vec3::from(self.eye),
            Vec3::from(self.target),
            Vec3::from(self.up),
        )
    }

    /// A main-view projection: wgpu's top-left origin is what images expect, so no flip.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(
            self.fov_degrees.to_radians(),
            aspect,
            super::cube::NEAR,
            super::cube::FAR,
        )
    }

    pub fn values(&self, aspect: f32) -> Values {
        camera_values(self.projection(aspect), self.view(), Vec3::from(self.eye))
    }
}

/// The `CameraData` block's values.
pub fn camera_values(projection: Mat4, view: Mat4, eye: Vec3) -> Values {
    let mut values = Values::default();
    values
        .set("projection", Value::Mat4(projection))
        .set("view", Value::Mat4(view))
        .set("eye_position", Value::Vec3(eye));
    values
}

/// The `CubeMapData` block's values for a cube map centred at `centre`.
pub fn cube_values(centre: Vec3) -> Values {
    let mut values = Values::default();
    values
        .set(
            "cube_projection",
            Value::Mat4(super::cube::face_projection()),
        )
        .set(
            "cube_views",
            Value::Mat4Array((0..6).map(|f| super::cube::face_view(f, centre)).collect()),
        )
        .set("cube_center", Value::Vec3(centre));
    values
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SkyboxSpec {
    /// Texels per face of the procedural skybox.
    pub size: u32,
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub skybox: Option<SkyboxSpec>,
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    pub central: Option<ObjectSpec>,
    #[serde(default)]
    pub cameras: Vec<CameraSpec>,
    /// Where the dynamic cube map is centred.
    #[serde(default)]
    pub cube_center: [f32; 3],
}

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene {path}: {message}")]
    Read { path: String, message: String },
}

impl SceneSpec {
    pub fn load(path: &Path) -> Result<SceneSpec, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let error = |message: String| SceneError::Read {
            path: path.display().to_string(),
            message,
        };
        let spec: SceneSpec = toml::from_str(&text).map_err(|e| error(e.to_string()))?;
        // The framework's programs draw the surroundings as triangles.
        if let Some(object) = spec.objects.iter().find(|o| o.mesh.corners() != 3) {
            return Err(error(format!(
                "object `{}`: a point cloud can only be the central object, drawn by a geometry shader that takes points",
                object.name
            )));
        }
        Ok(spec)
    }
}

/// A mesh on the GPU.
pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub vertex_count: u32,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    /// Indices per primitive: 3 for triangles, 1 for points.
    pub corners: u32,
}

impl GpuMesh {
    pub fn new(gpu: &Gpu, label: &str, mesh: &Mesh) -> GpuMesh {
        GpuMesh {
            vertices: gpu
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytemuck::cast_slice(&mesh.vertices),
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
                }),
            indices: gpu
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytemuck::cast_slice(&mesh.indices),
                    usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::STORAGE,
                }),
            index_count: mesh.indices.len() as u32,
            vertex_count: mesh.vertices.len() as u32,
            corners: 3,
        }
    }

    /// A point cloud's mesh: each index one point.
    pub fn points(gpu: &Gpu, label: &str, mesh: &Mesh) -> GpuMesh {
        GpuMesh {
            corners: 1,
            ..GpuMesh::new(gpu, label, mesh)
        }
    }
}

/// One object on the GPU, with the values it binds.
pub struct GpuObject {
    pub spec: ObjectSpec,
    pub mesh: GpuMesh,
    pub triangles: usize,
    pub texture: wgpu::TextureView,
    pub values: Values,
}

/// A scene built on the GPU.
pub struct GpuScene {
    pub spec: SceneSpec,
    pub skybox_faces: Vec<FloatImage>,
    pub skybox_texture: Option<wgpu::TextureView>,
    pub skybox_mesh: GpuMesh,
    pub objects: Vec<GpuObject>,
    pub central: Option<GpuObject>,
    pub sampler: wgpu::Sampler,
    /// Bound when a shader samples `object_texture` on something without its own texture.
    pub blank_texture: wgpu::TextureView,
}

impl GpuScene {
    pub fn new(gpu: &Gpu, spec: &SceneSpec) -> GpuScene {
        let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("linear clamp"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Nearest,
            ..Default::default()
        });
        let blank = upload(gpu, "blank", &[FloatImage::new(1, 1, [1.0; 4])])
            .create_view(&Default::default());
        let skybox_faces = spec
            .skybox
            .as_ref()
            .map(|s| textures::skybox_faces(s.size))
            .unwrap_or_default();
        let skybox_texture = (!skybox_faces.is_empty()).then(|| {
            upload(gpu, "skybox", &skybox_faces).create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::Cube),
                ..Default::default()
            })
        });
        let object = |spec: &ObjectSpec| {
            let mesh = spec.mesh.build();
            let texture = match &spec.texture {
                Some(checker) => upload(
                    gpu,
                    &spec.name,
                    &[textures::checker(
                        checker.size,
                        checker.cells,
                        checker.colors[0],
                        checker.colors[1],
                    )],
                )
                .create_view(&Default::default()),
                None => upload(gpu, "blank", &[FloatImage::new(1, 1, [1.0; 4])])
                    .create_view(&Default::default()),
            };
            GpuObject {
                spec: spec.clone(),
                triangles: mesh.indices.len() / spec.mesh.corners() as usize,
                mesh: match spec.mesh.corners() {
                    1 => GpuMesh::points(gpu, &spec.name, &mesh),
                    _ => GpuMesh::new(gpu, &spec.name, &mesh),
                },
                texture,
                values: spec.values(),
            }
        };
        GpuScene {
            spec: spec.clone(),
            skybox_faces,
            skybox_texture,
            skybox_mesh: GpuMesh::new(gpu, "skybox", &Mesh::skybox()),
            objects: spec.objects.iter().map(object).collect(),
            central: spec.central.as_ref().map(object),
            sampler,
            blank_texture: blank,
        }
    }

    pub fn triangles(&self) -> usize {
        self.objects.iter().map(|o| o.triangles).sum()
    }

    pub fn cube_center(&self) -> Vec3 {
        Vec3::from(self.spec.cube_center)
    }

    pub fn cameras(&self) -> HashMap<&str, &CameraSpec> {
        self.spec
            .cameras
            .iter()
            .map(|c| (c.name.as_str(), c))
            .collect()
    }
}
