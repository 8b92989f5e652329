//! Geometry-shader features through the emulated stages, against hand-computed
//! expectations: the emitted triangles are read back and checked one by one.

use std::path::Path;

use shadergrade::frontend::{self, InputLimits, Stage};
use shadergrade::render::emulate::{EmissionReport, EmulatedDraw, EmulatedProgram, Tuning};
use shadergrade::render::mesh::{Mesh, Vertex};
use shadergrade::render::scene::GpuMesh;
use shadergrade::render::{BackendChoice, Gpu, Target, Values};

fn parsed(name: &str) -> frontend::ParsedShader {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/emulation")
        .join(name);
    let limits = InputLimits::default();
    let file = frontend::read_source(&path, &limits).unwrap();
    frontend::parse_shader(file, Stage::from_path(&path).unwrap(), &limits).unwrap()
}

/// Two triangles, so that primitive order can be seen.
fn two_triangles() -> Mesh {
    let vertex = |x: f32, y: f32| Vertex {
        position: [x, y, 0.5],
        normal: [0.0, 0.0, 1.0],
        tex_coord: [0.0, 0.0],
    };
    Mesh {
        vertices: vec![
            vertex(0.0, 0.0),
            vertex(1.0, 0.0),
            vertex(0.0, 1.0),
            vertex(1.0, 1.0),
        ],
        indices: vec![0, 1, 2, 2, 1, 3],
    }
}

fn emit(gpu: &Gpu, geometry: &str, mesh: &Mesh) -> EmissionReport {
    let program = EmulatedProgram::new(
        gpu,
        geometry,
        &parsed("passthrough_vertex.glsl"),
        Some(&parsed(geometry)),
        &parsed("plain_fragment.glsl"),
        1,
        1,
        Tuning::default(),
    )
    .unwrap_or_else(|e| panic!("{geometry}: {e}"));
    let mesh = GpuMesh::new(gpu, "test", mesh);
    let target = Target::new(gpu, "test", 8, 8, 6);
    let draws = [EmulatedDraw {
        mesh: &mesh,
        values: Values::default(),
        textures: Default::default(),
    }];
    let report = program.encode(gpu, &target, &draws, true).unwrap().unwrap();
    if geometry == "degenerate_geometry.glsl" {
        // Nothing was drawn: every face is still the clear colour.
        for face in target.read(gpu) {
            assert!(
                face.pixels.iter().all(|p| p[..3] == [0.0, 0.0, 0.0]),
                "a zero-area triangle drew pixels"
            );
        }
    }
    report
}

fn xs(report: &EmissionReport) -> Vec<[f32; 3]> {
    report
        .triangles
        .iter()
        .map(|t| t.positions.map(|p| p[0]))
        .collect()
}

fn check(backend: BackendChoice) {
    let gpu = Gpu::open(backend).unwrap();
    let mesh = two_triangles();

    // A 4-vertex strip is two triangles: (v0, v1, v2) and, with odd parity, (v2, v1, v3).
    // Each comes provoking vertex (the last) first, rotated so the winding is kept.
    let strip = emit(&gpu, "strip_geometry.glsl", &mesh);
    let first_primitive: Vec<[f32; 3]> = xs(&strip)[..2].to_vec();
    assert_eq!(
        first_primitive,
        vec![[2.0, 0.0, 1.0], [3.0, 2.0, 1.0]],
        "{}",
        gpu.adapter
    );
    assert!(strip.triangles.iter().all(|t| t.layer == 2));
    assert_eq!(strip.triangles_per_layer, [0, 0, 4, 0, 0, 0]);
    // gl_VertexID reached the geometry shader: primitive 1 starts at index 2.
    assert_eq!(strip.triangles[2].positions[0][1], 2.0);

    // EndPrimitive() starts a new strip; a strip of two vertices emits nothing; the end
    // of the invocation ends the last strip.
    let ended = emit(&gpu, "end_primitive_geometry.glsl", &mesh);
    assert_eq!(
        xs(&ended)[..2].to_vec(),
        vec![[2.0, 0.0, 1.0], [22.0, 20.0, 21.0]]
    );
    assert_eq!(ended.triangles_per_layer, [2, 0, 0, 2, 0, 0]);
    assert_eq!(ended.silent_invocations, 0);

    // Vertices past max_vertices are dropped and counted.
    let overflow = emit(&gpu, "overflow_geometry.glsl", &mesh);
    assert_eq!(overflow.dropped_vertices, 4, "two per primitive");
    assert_eq!(overflow.triangles.len(), 2);

    // Output order: by input primitive, then invocation, then emission.
    let invocations = emit(&gpu, "invocations_geometry.glsl", &mesh);
    let order: Vec<(f32, f32)> = invocations
        .triangles
        .iter()
        .map(|t| (t.positions[0][0], t.positions[0][1]))
        .collect();
    assert_eq!(
        order,
        vec![
            (0.0, 0.0),
            (0.0, 1.0),
            (0.0, 2.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (1.0, 2.0)
        ]
    );
    assert_eq!(invocations.triangles_per_layer, [2, 2, 2, 0, 0, 0]);
    assert_eq!(invocations.invocations, 6);
    // A shader with a global of its own runs each invocation with fresh globals: every
    // triangle counted its vertices from zero (the provoking vertex, first, is the third).
    let global = emit(&gpu, "invocations_global_geometry.glsl", &mesh);
    let counted: Vec<[f32; 3]> = global
        .triangles
        .iter()
        .map(|t| t.positions.map(|p| p[2]))
        .collect();
    assert_eq!(counted, vec![[2.0, 0.0, 1.0]; 6], "{}", gpu.adapter);
    let order_of = |report: &EmissionReport| -> Vec<(f32, f32)> {
        report
            .triangles
            .iter()
            .map(|t| (t.positions[0][0], t.positions[0][1]))
            .collect()
    };
    assert_eq!(order_of(&global), order_of(&invocations));
    // Zero-area triangles are emitted and counted, and cover no pixel.
    let degenerate = emit(&gpu, "degenerate_geometry.glsl", &mesh);
    assert_eq!(degenerate.triangles_per_layer, [2, 2, 0, 0, 0, 0]);
    assert_eq!(degenerate.non_finite_positions, 0);

    // Deterministic: the same again.
    assert_eq!(
        emit(&gpu, "invocations_geometry.glsl", &mesh).triangles,
        invocations.triangles
    );
}

#[test]
fn geometry_features_on_vulkan() {
    check(BackendChoice::Vulkan);
}

#[test]
fn geometry_features_on_gl() {
    check(BackendChoice::Gl);
}
