//! Front-end benchmark: how long validating a typical lab shader takes (parse, rewrite,
//! naga parse and validation). Run with `cargo bench --bench frontend`.

use std::path::Path;
use std::time::Instant;

use shadergrade::frontend::{self, InputLimits, LinkPlan, Stage, StageForm};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let limits = InputLimits::default();
    let files = [
        "reference_shaders/reflection_fragment.glsl",
        "grader/shaders/object_vertex.glsl",
        "reference_shaders/texture_to_cube_geometry.glsl",
        "reference_shaders/texture_to_cube_instancing_no_gs_vertex.glsl",
    ];
    println!(
        "{:<58} {:>10} {:>10} {:>10}",
        "shader", "median ms", "min ms", "guarded ms"
    );
    for file in files {
        let path = root.join(file);
        let stage = Stage::from_path(&path).unwrap();
        let source = frontend::read_source(&path, &limits).unwrap();
        let mut samples = Vec::new();
        for _ in 0..50 {
            let started = Instant::now();
            let parsed = frontend::parse_shader(source.clone(), stage, &limits).unwrap();
            parsed
                .compile(&LinkPlan::default(), &StageForm::Native)
                .unwrap();
            samples.push(started.elapsed().as_secs_f64() * 1000.0);
        }
        samples.sort_by(f64::total_cmp);
        // The whole `grade validate` path: reading the file and the guarded thread included.
        let started = Instant::now();
        frontend::validate_file(&path, &limits).unwrap();
        let guarded = started.elapsed().as_secs_f64() * 1000.0;
        println!(
            "{file:<58} {:>10.3} {:>10.3} {:>10.3}",
            samples[samples.len() / 2],
            samples[0],
            guarded
        );
    }
}
