//! Arrays, matrices and structs between the emulated stages: the record carries them part
//! by part (element, column, member). Programs of task 4 and its skybox variant whose
//! vertex shader hands the geometry shader such varyings, each proved correct natively
//! (tests/unusual, `native_check.py`), are graded and draw the reference's pictures, in
//! every update the emulation runs; the same programs with one part read from the wrong
//! place fail; what the record still cannot carry is refused as the grader's limitation.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};
use shadergrade::bench::six_spheres;
use shadergrade::compare::{self, FloatImage};
use shadergrade::frontend::{self, InputLimits, Stage};
use shadergrade::grading::outcome::ProblemKind;
use shadergrade::grading::{corpus, Expected, Grader, GraderData, Status, TaskResult, TaskSpec};
use shadergrade::render::emulate::{EmulatedDraw, EmulatedProgram, Tuning};
use shadergrade::render::program::BoundTexture;
use shadergrade::render::scene::{cube_values, GpuMesh};
use shadergrade::render::target::upload;
use shadergrade::render::textures::checker;
use shadergrade::render::{BackendChoice, Gpu, Target, Value, Values};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The programs, as (task, case folder under tests/unusual/TASK).
const PROGRAMS: [(&str, &str); 3] = [
    // A struct member, a float[2] member and a flat int member of an instance-named block.
    ("task4", "struct_array_block"),
    // mat3 and mat2 members, a vec2[2] member, a loose flat ivec2, a loose mat4 not read.
    ("task4", "matrix_array_members"),
    // A loose flat struct with a nested struct, a block member that is an array of structs
    // holding a vec2[2], a uint member.
    ("task4-skybox", "nested_struct_varyings"),
];

/// The same programs with one part read from the wrong place: (task, case, file, what the
/// case reads, what the mutant reads instead).
const MUTANTS: [(&str, &str, &str, &str, &str); 4] = [
    (
        "task4",
        "struct_array_block",
        "texture_to_cube_instancing_geometry.glsl",
        "vec2(carried[i].uv[0], carried[i].uv[1])",
        "vec2(carried[i].uv[1], carried[i].uv[0])",
    ),
    (
        "task4",
        "matrix_array_members",
        "texture_to_cube_instancing_geometry.glsl",
        "basis[0] * frames[i].normal_os.x",
        "basis[1] * frames[i].normal_os.x",
    ),
    (
        "task4",
        "matrix_array_members",
        "texture_to_cube_instancing_geometry.glsl",
        "0.5 * frames[i].uvs[0]",
        "0.5 * frames[i].uvs[1]",
    ),
    (
        "task4-skybox",
        "nested_struct_varyings",
        "skybox_to_cube_instancing_geometry.glsl",
        "first.parts[1].x",
        "first.parts[0].y",
    ),
];

fn grader(backend: BackendChoice) -> Grader {
    Grader::new(
        backend,
        GraderData::locate(Some(&root().join("grader"))).unwrap(),
    )
    .unwrap()
}

fn task(grader: &Grader, name: &str) -> TaskSpec {
    grader.data.task(name).unwrap()
}

/// A case's student files with the reference's others, in a folder of their own.
fn staged(task: &TaskSpec, case: &str, tag: &str) -> PathBuf {
    let into = std::env::temp_dir()
        .join(format!("shadergrade-varyings-{}", std::process::id()))
        .join(tag)
        .join(&task.name)
        .join(case);
    let folder = root().join("tests/unusual").join(&task.name).join(case);
    corpus::stage_case(task, &folder, &root().join("reference_shaders"), &into).unwrap()
}

fn grade(grader: &Grader, task: &TaskSpec, dir: &Path) -> TaskResult {
    grader.grade(
        task,
        dir,
        &Expected::Reference(root().join("reference_shaders")),
    )
}

fn rendered(result: &TaskResult) -> String {
    result
        .problems
        .iter()
        .filter_map(|p| p.rendered.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

fn programs_pass(backend: BackendChoice) {
    let grader = grader(backend);
    for (task_name, case) in PROGRAMS {
        let task = task(&grader, task_name);
        let result = grade(
            &grader,
            &task,
            &staged(&task, case, &format!("{backend:?}")),
        );
        assert_eq!(
            result.status,
            Status::Passed,
            "{}: {task_name}/{case}: {}\n{}",
            grader.gpu.adapter,
            result.summary,
            rendered(&result)
        );
    }
}

#[test]
fn compound_varyings_draw_the_references_pictures_on_vulkan() {
    programs_pass(BackendChoice::Vulkan);
}

#[test]
fn compound_varyings_draw_the_references_pictures_on_gl() {
    programs_pass(BackendChoice::Gl);
}

#[test]
fn a_part_read_from_the_wrong_place_fails() {
    let grader = grader(BackendChoice::Vulkan);
    for (index, (task_name, case, file, from, to)) in MUTANTS.into_iter().enumerate() {
        let task = task(&grader, task_name);
        let dir = staged(&task, case, &format!("mutant{index}"));
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(
            text.contains(from),
            "{task_name}/{case}: no `{from}` in {file}"
        );
        std::fs::write(dir.join(file), text.replace(from, to)).unwrap();
        let result = grade(&grader, &task, &dir);
        assert_eq!(
            result.status,
            Status::Failed,
            "{task_name}/{case} reading `{to}`: {}\n{}",
            result.summary,
            rendered(&result)
        );
    }
}

/// A loose geometry-shader input that is an array of arrays (tests/unusual's
/// task4/loose_array_varying, marked unsupported there) is refused as the grader's
/// limitation, in so many words.
#[test]
fn a_loose_array_of_arrays_is_the_graders_limitation() {
    let grader = grader(BackendChoice::Vulkan);
    let task = task(&grader, "task4");
    let result = grade(
        &grader,
        &task,
        &staged(&task, "loose_array_varying", "limitation"),
    );
    assert_eq!(result.status, Status::Error, "{}", result.summary);
    assert!(
        result
            .problems
            .iter()
            .any(|p| p.kind == ProblemKind::Internal
                && p.message.contains("cannot translate")
                && p.rendered
                    .as_deref()
                    .is_some_and(|r| r.contains("arrays of arrays"))),
        "{}\n{}",
        result.summary,
        rendered(&result)
    );
}

fn parsed(path: &Path) -> frontend::ParsedShader {
    let limits = InputLimits::default();
    let file = frontend::read_source(path, &limits).unwrap();
    frontend::parse_shader(file, Stage::from_path(path).unwrap(), &limits).unwrap()
}

/// The faces of one update of the task-4 program in `folder` (its vertex and geometry
/// shaders) over `mesh`, tuned by `tuning`, inspected or not.
fn task4_faces(
    gpu: &Gpu,
    folder: &Path,
    mesh: &GpuMesh,
    (tuning, inspect): (Tuning, bool),
) -> Vec<FloatImage> {
    let program = EmulatedProgram::new(
        gpu,
        "varyings",
        &parsed(&folder.join("texture_to_cube_instancing_vertex.glsl")),
        Some(&parsed(
            &folder.join("texture_to_cube_instancing_geometry.glsl"),
        )),
        &parsed(&root().join("grader/shaders/texture_to_cube_fragment.glsl")),
        6,
        1,
        tuning,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", folder.display()));
    let texture = upload(
        gpu,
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
        .set("model", Value::Mat4(Mat4::from_rotation_y(0.4)))
        .set("normal_matrix", Value::Mat4(Mat4::from_rotation_y(0.4)))
        .set("material_color", Value::Vec3(Vec3::ONE))
        .set("use_texture", Value::Bool(true));
    let mut textures = HashMap::new();
    textures.insert(
        "object_texture",
        BoundTexture {
            view: &texture,
            sampler: &sampler,
        },
    );
    let target = Target::new(gpu, "varyings", 48, 48, 6);
    let draw = EmulatedDraw {
        mesh,
        values: cube_values(Vec3::ZERO).merged(&object),
        textures,
    };
    program.encode(gpu, &target, &[draw], inspect).unwrap();
    target.read(gpu)
}

/// Every update the emulation runs (plain and inspected, as graded and tuned for
/// throughput) draws each task-4 program's faces as it draws the reference's.
#[test]
fn every_update_carries_the_parts() {
    let gpu = Gpu::open(BackendChoice::Vulkan).unwrap();
    let mesh = GpuMesh::new(&gpu, "spheres", &six_spheres(3_000));
    let thresholds = grader(BackendChoice::Vulkan)
        .data
        .task("task4")
        .unwrap()
        .thresholds;
    for tuning in [Tuning::default(), Tuning::throughput()] {
        for inspect in [false, true] {
            let expected = task4_faces(
                &gpu,
                &root().join("reference_shaders"),
                &mesh,
                (tuning, inspect),
            );
            for (_, case) in PROGRAMS.iter().filter(|(task, _)| *task == "task4") {
                let folder = root().join("tests/unusual/task4").join(case);
                let faces = task4_faces(&gpu, &folder, &mesh, (tuning, inspect));
                for (face, (actual, expected)) in faces.iter().zip(&expected).enumerate() {
                    let check = compare::compare(actual, expected, &thresholds);
                    assert!(
                        check.verdict.passed,
                        "{case}, {tuning:?}, inspected {inspect}: face {face}: {}",
                        check.verdict.reason
                    );
                }
            }
        }
    }
}
