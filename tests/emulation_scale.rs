//! Bounded memory: a scene of a million triangles goes through the emulated geometry stage
//! in chunks and comes out as the six-pass update draws it; small chunks change nothing.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};
use shadergrade::bench::six_spheres;
use shadergrade::compare::{self, FloatImage, Thresholds};
use shadergrade::frontend::{self, InputLimits, Stage};
use shadergrade::render::emulate::{EmissionReport, EmulatedDraw, EmulatedProgram, Tuning};
use shadergrade::render::passes::{encode_layer, face_camera, Draw};
use shadergrade::render::program::BoundTexture;
use shadergrade::render::scene::{cube_values, GpuMesh};
use shadergrade::render::target::upload;
use shadergrade::render::textures::checker;
use shadergrade::render::{BackendChoice, Gpu, Program, Target, Value, Values};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn parsed(path: &Path) -> frontend::ParsedShader {
    let limits = InputLimits::default();
    let file = frontend::read_source(path, &limits).unwrap();
    frontend::parse_shader(file, Stage::from_path(path).unwrap(), &limits).unwrap()
}

fn thresholds() -> Thresholds {
    Thresholds {
        pixel_error: 0.04,
        position_tolerance_px: 1,
        max_bad_share: 0.002,
        max_bad_cluster_px: 8,
        max_mean_error: 0.004,
        max_flip_mean: 0.02,
        note: String::new(),
    }
}

struct Fixture {
    gpu: Gpu,
    texture: wgpu::TextureView,
    sampler: wgpu::Sampler,
    object: Values,
}

impl Fixture {
    fn new(backend: BackendChoice) -> Fixture {
        let gpu = Gpu::open(backend).unwrap();
        let texture = upload(
            &gpu,
            "t",
            &[checker(32, 4, [0.9, 0.5, 0.1], [0.1, 0.2, 0.9])],
        )
        .create_view(&Default::default());
        let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let mut object = Values::default();
        object
            .set("model", Value::Mat4(Mat4::IDENTITY))
            .set("normal_matrix", Value::Mat4(Mat4::IDENTITY))
            .set("material_color", Value::Vec3(Vec3::ONE))
            .set("use_texture", Value::Bool(true));
        Fixture {
            gpu,
            texture,
            sampler,
            object,
        }
    }

    fn textures(&self) -> HashMap<&'static str, BoundTexture<'_>> {
        let mut map = HashMap::new();
        map.insert(
            "object_texture",
            BoundTexture {
                view: &self.texture,
                sampler: &self.sampler,
            },
        );
        map
    }

    fn six_passes(&self, mesh: &GpuMesh, size: u32) -> Vec<FloatImage> {
        let shaders = root().join("grader/shaders");
        let program = Program::new(
            &self.gpu,
            "six",
            &parsed(&shaders.join("object_vertex.glsl")),
            &parsed(&shaders.join("object_fragment.glsl")),
        )
        .unwrap();
        let target = Target::new(&self.gpu, "six", size, size, 6);
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        for face in 0..6 {
            let draw = Draw {
                program: &program,
                mesh,
                values: face_camera(face, Vec3::ZERO).merged(&self.object),
                textures: self.textures(),
                instances: 1,
            };
            encode_layer(&self.gpu, &mut encoder, &target, face as u32, &[draw]).unwrap();
        }
        self.gpu.queue.submit([encoder.finish()]);
        target.read(&self.gpu)
    }

    fn layered(&self, mesh: &GpuMesh, size: u32, chunk_limit: Option<u64>) -> Vec<FloatImage> {
        let method = Method {
            vertex: "grader/shaders/texture_to_cube_vertex.glsl",
            geometry: Some("reference_shaders/texture_to_cube_geometry.glsl"),
            instances: 1,
        };
        self.layered_with(&method, mesh, size, chunk_limit, false, Tuning::default())
    }

    fn layered_with(
        &self,
        method: &Method,
        mesh: &GpuMesh,
        size: u32,
        chunk_limit: Option<u64>,
        inspect: bool,
        tuning: Tuning,
    ) -> Vec<FloatImage> {
        self.layered_report(method, mesh, size, chunk_limit, inspect, tuning)
            .0
    }

    /// The program of `method`'s shaders.
    fn program(&self, method: &Method, tuning: Tuning) -> EmulatedProgram {
        let geometry = method.geometry.map(|path| parsed(&root().join(path)));
        EmulatedProgram::new(
            &self.gpu,
            "layered",
            &parsed(&root().join(method.vertex)),
            geometry.as_ref(),
            &parsed(&root().join("grader/shaders/texture_to_cube_fragment.glsl")),
            method.instances,
            1,
            tuning,
        )
        .unwrap()
    }

    /// The faces and, when inspected, the report on what was emitted.
    fn layered_report(
        &self,
        method: &Method,
        mesh: &GpuMesh,
        size: u32,
        chunk_limit: Option<u64>,
        inspect: bool,
        tuning: Tuning,
    ) -> (Vec<FloatImage>, Option<EmissionReport>) {
        let mut program = self.program(method, tuning);
        program.limit_chunks(chunk_limit);
        let target = Target::new(&self.gpu, "layered", size, size, 6);
        let draw = EmulatedDraw {
            mesh,
            values: cube_values(Vec3::ZERO).merged(&self.object),
            textures: self.textures(),
        };
        let report = program
            .encode(&self.gpu, &target, &[draw], inspect)
            .unwrap();
        (target.read(&self.gpu), report)
    }
}

/// One of the lab's emulated methods, by its shaders.
#[derive(Clone)]
struct Method {
    vertex: &'static str,
    geometry: Option<&'static str>,
    instances: u32,
}

impl Method {
    /// The method's shaders and the device, for assertion messages.
    fn describe(&self, gpu: &Gpu) -> String {
        format!(
            "{} {:?}, {} instances, on {}",
            self.vertex, self.geometry, self.instances, gpu.adapter
        )
    }
}

const METHODS: [Method; 4] = [
    Method {
        vertex: "grader/shaders/texture_to_cube_vertex.glsl",
        geometry: Some("reference_shaders/texture_to_cube_geometry.glsl"),
        instances: 1,
    },
    Method {
        vertex: "grader/shaders/texture_to_cube_vertex.glsl",
        geometry: Some("reference_shaders/texture_to_cube_invocations_geometry.glsl"),
        instances: 1,
    },
    Method {
        vertex: "reference_shaders/texture_to_cube_instancing_vertex.glsl",
        geometry: Some("reference_shaders/texture_to_cube_instancing_geometry.glsl"),
        instances: 6,
    },
    Method {
        vertex: "reference_shaders/texture_to_cube_instancing_no_gs_vertex.glsl",
        geometry: None,
        instances: 6,
    },
];

fn assert_faces_match(actual: &[FloatImage], expected: &[FloatImage], what: &str) {
    for (face, (a, e)) in actual.iter().zip(expected).enumerate() {
        let comparison = compare::compare(a, e, &thresholds());
        assert!(
            comparison.verdict.passed,
            "{what}: face {face}: {}",
            comparison.verdict.reason
        );
    }
}

#[test]
fn a_million_triangles_through_the_geometry_stage() {
    let fixture = Fixture::new(BackendChoice::Vulkan);
    let mesh = six_spheres(1_000_000);
    assert!(mesh.triangle_count() >= 990_000);
    let gpu_mesh = GpuMesh::new(&fixture.gpu, "million", &mesh);
    let expected = fixture.six_passes(&gpu_mesh, 64);
    let actual = fixture.layered(&gpu_mesh, 64, None);
    assert_faces_match(
        &actual,
        &expected,
        "1M triangles, 18-vertex geometry shader",
    );
}

fn small_chunks(backend: BackendChoice) {
    let fixture = Fixture::new(backend);
    let gpu_mesh = GpuMesh::new(&fixture.gpu, "small", &six_spheres(3_000));
    let whole = fixture.layered(&gpu_mesh, 48, None);
    let chunked = fixture.layered(&gpu_mesh, 48, Some(97));
    // The same triangles in the same order: the same pixels.
    assert_eq!(whole, chunked, "{}", fixture.gpu.adapter);
    assert_faces_match(&whole, &fixture.six_passes(&gpu_mesh, 48), "3k triangles");
}

#[test]
fn chunks_change_nothing_on_vulkan() {
    small_chunks(BackendChoice::Vulkan);
}

#[test]
fn chunks_change_nothing_on_gl() {
    small_chunks(BackendChoice::Gl);
}

/// A plain update leaves out the triangles wholly outside their face's clip volume and writes
/// only the vertices the others use; an inspected update (what grading reads back) keeps
/// everything. Both must give the same pixels, on spheres turned so that they straddle the
/// faces' edges and corners, where the clip planes cut triangles.
fn culling_changes_no_pixel(backend: BackendChoice) {
    let mut fixture = Fixture::new(backend);
    let turn = Mat4::from_rotation_y(0.785) * Mat4::from_rotation_x(0.615);
    fixture
        .object
        .set("model", Value::Mat4(turn))
        .set("normal_matrix", Value::Mat4(turn));
    let gpu_mesh = GpuMesh::new(&fixture.gpu, "turned", &six_spheres(3_000));
    let six = fixture.six_passes(&gpu_mesh, 48);
    for method in &METHODS {
        let what = format!("{} {:?}", method.vertex, method.geometry);
        let plain = fixture.layered_with(method, &gpu_mesh, 48, None, false, Tuning::default());
        let inspected = fixture.layered_with(method, &gpu_mesh, 48, None, true, Tuning::default());
        assert_eq!(plain, inspected, "{what} on {}", fixture.gpu.adapter);
        assert_faces_match(&plain, &six, &what);
    }
}

#[test]
fn culling_changes_no_pixel_on_vulkan() {
    culling_changes_no_pixel(BackendChoice::Vulkan);
}

#[test]
fn culling_changes_no_pixel_on_gl() {
    culling_changes_no_pixel(BackendChoice::Gl);
}

/// `grade bench` builds its programs for throughput (constant loops unrolled); grading
/// builds them to compile fast. Both must draw the same pixels, plain, inspected and in
/// chunks, for every method.
fn tuning_changes_no_pixel(backend: BackendChoice) {
    let fixture = Fixture::new(backend);
    // The 18-vertex geometry shader's face loop is unrolled for throughput only.
    let unrolled = |tuning| {
        let program = EmulatedProgram::new(
            &fixture.gpu,
            "tuned",
            &parsed(&root().join(METHODS[0].vertex)),
            Some(&parsed(&root().join(METHODS[0].geometry.unwrap()))),
            &parsed(&root().join("grader/shaders/texture_to_cube_fragment.glsl")),
            1,
            1,
            tuning,
        )
        .unwrap();
        program.shaders[1].unrolled
    };
    assert!(unrolled(Tuning::throughput()));
    assert!(!unrolled(Tuning::default()));
    let gpu_mesh = GpuMesh::new(&fixture.gpu, "tuned", &six_spheres(3_000));
    for method in &METHODS {
        let what = method.describe(&fixture.gpu);
        let graded = fixture.layered_with(method, &gpu_mesh, 48, None, false, Tuning::default());
        for (chunk, inspect) in [(None, false), (None, true), (Some(97), false)] {
            let fast =
                fixture.layered_with(method, &gpu_mesh, 48, chunk, inspect, Tuning::throughput());
            assert_eq!(graded, fast, "{what}, chunk {chunk:?}, inspect {inspect}");
        }
    }
}

#[test]
fn tuning_changes_no_pixel_on_vulkan() {
    tuning_changes_no_pixel(BackendChoice::Vulkan);
}

#[test]
fn tuning_changes_no_pixel_on_gl() {
    tuning_changes_no_pixel(BackendChoice::Gl);
}

/// Layers outside 0..5 at either end, and layers that differ within a primitive, one
/// method each way a layer reaches the compaction. A plain update takes each triangle's
/// layer from the vertices' code words (no geometry stage, or a pass-through one left out)
/// or from the packed per-layer counts of a group (with one), an inspected update from the
/// records and slots themselves: both must draw the same pixels, whatever the tuning.
fn stray_layers_draw_the_same(backend: BackendChoice) {
    let fixture = Fixture::new(backend);
    // The reference pass-through geometry shader copies the stray layers: with six
    // instances (the vertex stage packs their codes), one and eight (one code each).
    let pass_through = [6, 1, 8].map(|instances| Method {
        vertex: "tests/emulation/stray_layers_instancing_vertex.glsl",
        geometry: Some("reference_shaders/texture_to_cube_instancing_geometry.glsl"),
        instances,
    });
    let methods = [
        Method {
            vertex: "tests/emulation/stray_layers_vertex.glsl",
            geometry: None,
            instances: 6,
        },
        Method {
            vertex: "reference_shaders/texture_to_cube_instancing_vertex.glsl",
            geometry: Some("tests/emulation/stray_layers_geometry.glsl"),
            instances: 6,
        },
        Method {
            vertex: "grader/shaders/texture_to_cube_vertex.glsl",
            geometry: Some("tests/emulation/stray_layers_invocations_geometry.glsl"),
            instances: 1,
        },
    ];
    let gpu_mesh = GpuMesh::new(&fixture.gpu, "stray", &six_spheres(3_000));
    let six = fixture.six_passes(&gpu_mesh, 48);
    for method in methods.iter().chain(&pass_through) {
        let what = method.describe(&fixture.gpu);
        let (inspected, report) =
            fixture.layered_report(method, &gpu_mesh, 48, None, true, Tuning::default());
        // The report sees the stray layers, each vertex's own where the vertex shader
        // writes them.
        let report = report.expect("an inspected update reports");
        assert!(report.out_of_range_layers > 0, "{what}");
        if method.geometry.is_none() {
            assert!(report.mixed_layer_primitives > 0, "{what}");
        }
        // The stray layers must show, or the comparison below proves nothing.
        assert!(
            inspected
                .iter()
                .zip(&six)
                .any(|(a, e)| { !compare::compare(a, e, &thresholds()).verdict.passed }),
            "{what}: the stray layers draw what the reference draws"
        );
        for (chunk, tuning) in [
            (None, Tuning::default()),
            (None, Tuning::throughput()),
            (Some(97), Tuning::default()),
            (Some(97), Tuning::throughput()),
        ] {
            let plain = fixture.layered_with(method, &gpu_mesh, 48, chunk, false, tuning);
            assert!(
                plain == inspected,
                "{what}, chunk {chunk:?}: the pictures differ"
            );
        }
    }
}

#[test]
fn stray_layers_draw_the_same_on_vulkan() {
    stray_layers_draw_the_same(BackendChoice::Vulkan);
}

#[test]
fn stray_layers_draw_the_same_on_gl() {
    stray_layers_draw_the_same(BackendChoice::Gl);
}

/// A vertex shader with a global variable of its own, with and without a geometry stage:
/// GL gives every invocation fresh globals, so the emulation must not run the instances of
/// a vertex in one thread, which would carry the global from one instance to the next.
fn vertex_globals_are_fresh(backend: BackendChoice) {
    let fixture = Fixture::new(backend);
    let methods = [
        Method {
            vertex: "tests/emulation/global_counter_vertex.glsl",
            geometry: None,
            instances: 6,
        },
        Method {
            vertex: "tests/emulation/global_counter_instancing_vertex.glsl",
            geometry: Some("reference_shaders/texture_to_cube_instancing_geometry.glsl"),
            instances: 6,
        },
    ];
    let gpu_mesh = GpuMesh::new(&fixture.gpu, "globals", &six_spheres(3_000));
    let six = fixture.six_passes(&gpu_mesh, 48);
    for method in &methods {
        let what = method.describe(&fixture.gpu);
        let plain = fixture.layered_with(method, &gpu_mesh, 48, None, false, Tuning::default());
        assert_faces_match(&plain, &six, &what);
    }
}

#[test]
fn vertex_globals_are_fresh_on_vulkan() {
    vertex_globals_are_fresh(BackendChoice::Vulkan);
}

#[test]
fn vertex_globals_are_fresh_on_gl() {
    vertex_globals_are_fresh(BackendChoice::Gl);
}

/// The lab's pass-through geometry shader (task 4) is left out of a plain update tuned for
/// throughput, whatever its vertex shader writes; one that computes its layer is not. (The pictures are the
/// same either way: every test above compares the plain update with the inspected one,
/// which runs the shader as written.)
#[test]
fn the_reference_pass_through_is_left_out() {
    let fixture = Fixture::new(BackendChoice::Vulkan);
    let instancing = |vertex, geometry| Method {
        vertex,
        geometry: Some(geometry),
        instances: 6,
    };
    let reference = "reference_shaders/texture_to_cube_instancing_geometry.glsl";
    for (method, passes) in [
        (
            instancing(
                "reference_shaders/texture_to_cube_instancing_vertex.glsl",
                reference,
            ),
            true,
        ),
        (
            instancing(
                "tests/emulation/stray_layers_instancing_vertex.glsl",
                reference,
            ),
            true,
        ),
        (
            instancing(
                "tests/emulation/global_counter_instancing_vertex.glsl",
                reference,
            ),
            true,
        ),
        (
            instancing(
                "reference_shaders/texture_to_cube_instancing_vertex.glsl",
                "tests/emulation/stray_layers_geometry.glsl",
            ),
            false,
        ),
        (METHODS[0].clone(), false),
    ] {
        let what = method.describe(&fixture.gpu);
        assert_eq!(
            fixture
                .program(&method, Tuning::throughput())
                .passes_through(),
            passes,
            "{what}"
        );
        // Grading times a student's shader as written.
        assert!(
            !fixture.program(&method, Tuning::default()).passes_through(),
            "{what}"
        );
    }
}
