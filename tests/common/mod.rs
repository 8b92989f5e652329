//! Set-up shared by the render tests.

use std::path::Path;

use shadergrade::frontend::{self, InputLimits, Stage};
use shadergrade::render::passes::Surroundings;
use shadergrade::render::scene::{SceneSpec, SkyboxSpec};
use shadergrade::render::{Gpu, GpuScene, Program};

/// A framework shader (grader/shaders), parsed.
pub fn framework_shader(name: &str) -> frontend::ParsedShader {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("grader/shaders")
        .join(name);
    let limits = InputLimits::default();
    let file = frontend::read_source(&path, &limits).unwrap();
    frontend::parse_shader(file, Stage::from_path(&path).unwrap(), &limits).unwrap()
}

/// A scene holding only the procedural skybox (`skybox_size` texels per face), and the
/// framework programs that draw surroundings.
pub fn skybox_only(gpu: &Gpu, skybox_size: u32) -> (GpuScene, Surroundings) {
    let spec = SceneSpec {
        name: "skybox only".into(),
        description: String::new(),
        skybox: Some(SkyboxSpec { size: skybox_size }),
        objects: Vec::new(),
        central: None,
        cameras: Vec::new(),
        cube_center: [0.0; 3],
    };
    let program = |name: &str, vertex: &str, fragment: &str| {
        Program::new(
            gpu,
            name,
            &framework_shader(vertex),
            &framework_shader(fragment),
        )
        .unwrap()
    };
    let programs = Surroundings {
        skybox: program("skybox", "skybox_vertex.glsl", "skybox_fragment.glsl"),
        object: program("object", "object_vertex.glsl", "object_fragment.glsl"),
    };
    (GpuScene::new(gpu, &spec), programs)
}
