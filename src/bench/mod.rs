//! `grade bench`: the lab's cube-map update methods timed on this device: the six passes
//! (the baseline), then each task that names itself for the benchmark (`bench = ...` in
//! its task file), its update built by its method ([`crate::grading::method::TimedUpdate`]).
//!
//! The scene mirrors the native-GL anchor (`../shared/tools/native_gl_methods.py`): six
//! UV spheres on the axes around the centre, merged into one mesh and drawn with one draw
//! call, so the figures compare with native OpenGL on the same machine. Each method runs
//! once to warm up, then `runs` times; the median, minimum and maximum are reported, in
//! wall time and, where the device has in-encoder timestamps, in GPU time.

pub mod native;
pub mod plot;

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use glam::{Mat4, Vec3};

use crate::frontend::{self, InputLimits, ParsedShader};
use crate::grading::method::{Method, TimedDraw, TimedUpdate};
use crate::grading::task::{ProgramSpec, ShaderRef};
use crate::grading::{GraderData, TaskSpec};
use crate::render::clock::StageClock;
use crate::render::mesh::Mesh;
use crate::render::passes::{encode_layer, face_camera, Draw};
use crate::render::program::{BoundTexture, Value, Values};
use crate::render::scene::GpuMesh;
use crate::render::target::upload;
use crate::render::textures::checker;
use crate::render::{Gpu, Program, ProgramError, Target};

/// The name of the baseline: the surroundings' object program, six cameras, six passes.
pub use crate::grading::method::layered::SIX_PASSES;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BenchConfig {
    pub triangles: Vec<u32>,
    pub sizes: Vec<u32>,
    /// Samples per pixel (1 or 4).
    pub samples: Vec<u32>,
    pub runs: u32,
    /// The methods by name (see [`methods`]); none means all of them.
    pub methods: Vec<String>,
    /// Also time each stage of every update on its own (see [`StageClock`]).
    pub stages: bool,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            triangles: vec![6_000, 120_000, 1_000_000],
            sizes: vec![256],
            samples: vec![1],
            runs: 5,
            methods: Vec::new(),
            stages: false,
        }
    }
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BenchRun {
    pub method: String,
    pub triangles: u64,
    pub size: u32,
    pub samples: u32,
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    /// GPU time between timestamps around the whole update, where the device has them.
    pub gpu_median_ms: Option<f64>,
    /// With `--stages`: the median time of each stage (clear, vertex, geometry or assembly,
    /// compaction, raster), each stage submitted and waited for on its own.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub stages_ms: BTreeMap<String, f64>,
    pub emulated: bool,
    /// The method's geometry shader is a pass-through, which a plain update leaves out:
    /// primitive assembly draws the vertex shader's records (`frontend::passthrough`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub geometry_left_out: bool,
    /// With `--against-native`: the native peer's median on the same scene and faces.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub native_median_ms: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BenchReport {
    pub device: String,
    pub backend: String,
    /// Why this backend (see [`crate::render::AdapterSummary::chosen`]).
    pub backend_chosen: String,
    pub runs: Vec<BenchRun>,
}

#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("cannot build {method}")]
    Program {
        method: String,
        #[source]
        source: Box<ProgramError>,
    },
    #[error("cannot read {path}: {message}")]
    Shader { path: String, message: String },
    #[error("the native peer: {message}")]
    Native { message: String },
    #[error("cannot read the tasks")]
    Tasks(#[source] Box<crate::grading::data::DataError>),
    #[error("unknown method `{name}`; the methods are {known}")]
    UnknownMethod { name: String, known: String },
    #[error("{0}")]
    Bind(#[from] crate::render::program::BindError),
    #[error("cannot write the scene to {path}")]
    Export {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

/// The texture every object of the benchmark's scene samples.
fn bench_texture() -> crate::image::FloatImage {
    checker(64, 8, [0.9, 0.6, 0.2], [0.2, 0.3, 0.8])
}

/// Writes the benchmark's scene of about `triangles` triangles to `dir`, so that another
/// renderer (the like-for-like native-GL peer, `docs/native_lab_peer.py`) can draw exactly
/// what `grade bench` draws: `vertices.bin` (position, normal and texture coordinates,
/// eight little-endian f32 per vertex), `indices.bin` (u32), `texture.bin` (RGBA f32, row
/// by row from the top) and `scene.json` (counts, and each face's matrices, column-major).
pub fn export_scene(triangles: u32, dir: &Path) -> Result<(), BenchError> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::create_dir_all(dir)
            .and_then(|_| std::fs::write(&path, bytes))
            .map_err(|source| BenchError::Export {
                path: path.display().to_string(),
                source,
            })
    };
    let mesh = six_spheres(triangles);
    let texture = bench_texture();
    write("vertices.bin", bytemuck::cast_slice(&mesh.vertices))?;
    write("indices.bin", bytemuck::cast_slice(&mesh.indices))?;
    write("texture.bin", bytemuck::cast_slice(&texture.pixels))?;
    let matrix = |m: Mat4| m.to_cols_array().to_vec();
    let scene = serde_json::json!({
        "triangles": mesh.triangle_count(),
        "vertices": mesh.vertices.len(),
        "texture_size": [texture.width, texture.height],
        "cube_projection": matrix(crate::render::cube::face_projection()),
        "cube_views": (0..6)
            .map(|face| matrix(crate::render::cube::face_view(face, Vec3::ZERO)))
            .collect::<Vec<_>>(),
        "model": matrix(Mat4::IDENTITY),
        "normal_matrix": matrix(Mat4::IDENTITY),
    });
    write("scene.json", scene.to_string().as_bytes())
}

/// Six spheres with about `triangles` triangles in all, merged into one mesh.
pub fn six_spheres(triangles: u32) -> Mesh {
    let sphere = Mesh::sphere_with_triangles((triangles / 6).max(8));
    let offsets = [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ]
    .map(|d| d * 3.0);
    let mut mesh = Mesh::default();
    for offset in offsets {
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(sphere.vertices.iter().map(|v| {
            let mut v = *v;
            v.position = (Vec3::from(v.position) * 0.8 + offset).to_array();
            v
        }));
        mesh.indices.extend(sphere.indices.iter().map(|i| i + base));
    }
    mesh
}

/// A method as `grade bench` times it, read from the task files.
#[derive(Clone, Debug)]
pub struct BenchMethod {
    /// Its name in the JSON: [`SIX_PASSES`], or the task's `bench`.
    pub name: String,
    program: ProgramSpec,
    /// The task's method, which builds the update; None for the six passes.
    method: Option<Method>,
}

/// The methods in the lab's order: the six passes (the surroundings' object program of the
/// first timed task), then each task that names itself for the benchmark with `bench`, in
/// the tasks' order.
pub fn methods(data: &GraderData) -> Result<Vec<BenchMethod>, BenchError> {
    let tasks = data.tasks().map_err(|e| BenchError::Tasks(Box::new(e)))?;
    let timed: Vec<&TaskSpec> = tasks.iter().filter(|t| t.bench.is_some()).collect();
    let Some(first) = timed.first() else {
        return Ok(Vec::new());
    };
    let mut methods = vec![BenchMethod {
        name: SIX_PASSES.to_owned(),
        program: first.surroundings.object.clone(),
        method: None,
    }];
    if let Some(twice) = timed
        .iter()
        .enumerate()
        .find(|(i, t)| timed[..*i].iter().any(|u| u.bench == t.bench))
    {
        return Err(BenchError::Shader {
            path: data.root.join("tasks").display().to_string(),
            message: format!(
                "bench = {:?} names two tasks' methods",
                twice.1.bench.as_deref().unwrap_or_default()
            ),
        });
    }
    methods.extend(timed.iter().filter_map(|task| {
        Some(BenchMethod {
            name: task.bench.clone()?,
            program: task.program.clone(),
            method: Some(task.method.clone()),
        })
    }));
    Ok(methods)
}

/// The methods `config` names, in its order (all of them where it names none).
fn chosen(data: &GraderData, config: &BenchConfig) -> Result<Vec<BenchMethod>, BenchError> {
    let all = methods(data)?;
    if config.methods.is_empty() {
        return Ok(all);
    }
    config
        .methods
        .iter()
        .map(|name| {
            all.iter()
                .find(|m| m.name == *name)
                .cloned()
                .ok_or_else(|| BenchError::UnknownMethod {
                    name: name.clone(),
                    known: all
                        .iter()
                        .map(|m| m.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                })
        })
        .collect()
}

/// Reads and checks a program as grading does (OpenGL's rules, in a guarded thread), with
/// the student's files from `shaders`.
fn parse(
    data: &GraderData,
    shaders: &Path,
    spec: &ProgramSpec,
) -> Result<Vec<ParsedShader>, BenchError> {
    let limits = InputLimits::default();
    let mut files = Vec::new();
    for reference in spec.files() {
        let path = data.shader_path(reference, shaders);
        let student = matches!(reference, ShaderRef::Student(_));
        let file =
            frontend::read_stage(&path, student, &limits).map_err(|e| BenchError::Shader {
                path: path.display().to_string(),
                message: e.to_string(),
            })?;
        files.push(file);
    }
    frontend::parse_program(files, &limits).map_err(|e| BenchError::Shader {
        path: shaders.display().to_string(),
        message: e.to_string(),
    })
}

enum Built {
    SixPasses(Program),
    Method(Box<dyn TimedUpdate>),
}

fn build(
    gpu: &Gpu,
    data: &GraderData,
    shaders: &Path,
    method: &BenchMethod,
    samples: u32,
) -> Result<Built, BenchError> {
    let program_error = |source| BenchError::Program {
        method: method.name.clone(),
        source: Box::new(source),
    };
    let parsed = parse(data, shaders, &method.program)?;
    let built = match (&method.method, parsed.as_slice()) {
        (None, [vertex, fragment]) => Some(
            Program::multisampled(gpu, &method.name, vertex, fragment, samples)
                .map(Built::SixPasses),
        ),
        (None, _) => None,
        (Some(task_method), _) => task_method
            .implementation()
            .timed_update(gpu, &method.name, &parsed, samples)
            .map(|update| update.map(Built::Method)),
    };
    match built {
        Some(built) => built.map_err(program_error),
        None => Err(BenchError::Shader {
            path: data.root.join("tasks").display().to_string(),
            message: format!(
                "method {}: a program of vertex, optional geometry and fragment shaders",
                method.name
            ),
        }),
    }
}

fn statistics(mut samples: Vec<f64>) -> (f64, f64, f64) {
    samples.sort_by(f64::total_cmp);
    let median = samples[samples.len() / 2];
    (median, samples[0], samples[samples.len() - 1])
}

/// Records one cube-map update by `built` of `mesh` around the centre; a `clock` hears
/// where each stage ends.
#[allow(clippy::too_many_arguments)]
fn encode_update<'a>(
    gpu: &Gpu,
    encoder: &mut wgpu::CommandEncoder,
    built: &'a Built,
    target: &Target,
    mesh: &'a GpuMesh,
    object: &Values,
    textures: std::collections::HashMap<&'static str, BoundTexture<'a>>,
    clock: Option<&mut StageClock>,
) -> Result<(), BenchError> {
    match built {
        Built::SixPasses(program) => {
            for face in 0..6 {
                let draw = Draw {
                    program,
                    mesh,
                    values: face_camera(face, Vec3::ZERO).merged(object),
                    textures: textures.clone(),
                    instances: 1,
                };
                encode_layer(gpu, encoder, target, face as u32, &[draw])?;
            }
            if let Some(clock) = clock {
                clock.mark(gpu, encoder, "raster");
            }
        }
        Built::Method(update) => {
            let draw = TimedDraw {
                mesh,
                object,
                textures,
            };
            update.encode(gpu, encoder, target, draw, clock)?;
        }
    }
    Ok(())
}

/// Records one update into an encoder, a clock hearing where each stage ends.
type Update<'a> =
    dyn Fn(&mut wgpu::CommandEncoder, Option<&mut StageClock>) -> Result<(), BenchError> + 'a;

/// One update, submitted and waited for: its wall time and, where the device has
/// in-encoder timestamps, its GPU time, in milliseconds.
fn timed_update(
    gpu: &Gpu,
    timestamps: bool,
    update: &Update<'_>,
) -> Result<(f64, Option<f64>), BenchError> {
    let queries = timestamps.then(|| {
        gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: None,
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        })
    });
    let started = Instant::now();
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    if let Some(queries) = &queries {
        encoder.write_timestamp(queries, 0);
    }
    update(&mut encoder, None)?;
    let resolved = queries.as_ref().map(|queries| {
        encoder.write_timestamp(queries, 1);
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: 16,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.resolve_query_set(queries, 0..2, &resolve, 0);
        encoder.copy_buffer_to_buffer(&resolve, 0, &read, 0, 16);
        read
    });
    gpu.queue.submit([encoder.finish()]);
    gpu.wait();
    let elapsed = started.elapsed().as_secs_f64() * 1000.0;
    let gpu_ms = resolved.and_then(|read| {
        let slice = read.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.wait();
        let data = slice.get_mapped_range().ok()?;
        let stamps: &[u64] = bytemuck::cast_slice(&data);
        let ticks = stamps[1].saturating_sub(stamps[0]);
        Some(ticks as f64 * f64::from(gpu.queue.get_timestamp_period()) / 1e6)
    });
    Ok((elapsed, gpu_ms))
}

/// Runs the benchmark; `progress` hears one line per measurement.
pub fn run(
    gpu: &Gpu,
    data: &GraderData,
    shaders: &Path,
    config: &BenchConfig,
    progress: &mut dyn FnMut(&BenchRun),
) -> Result<BenchReport, BenchError> {
    let methods = chosen(data, config)?;
    let programs = config
        .samples
        .iter()
        .flat_map(|&samples| methods.iter().map(move |m| (samples, m)))
        .map(|(samples, m)| {
            Ok((
                m.name.clone(),
                samples,
                build(gpu, data, shaders, m, samples)?,
            ))
        })
        .collect::<Result<Vec<_>, BenchError>>()?;
    let texture = upload(gpu, "bench texture", &[bench_texture()]).create_view(&Default::default());
    let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let timestamps = gpu
        .features
        .contains(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS);
    let mut runs = Vec::new();
    for &triangles in &config.triangles {
        let mesh = six_spheres(triangles);
        let gpu_mesh = GpuMesh::new(gpu, "six spheres", &mesh);
        let mut object = Values::default();
        object
            .set("model", Value::Mat4(Mat4::IDENTITY))
            .set("normal_matrix", Value::Mat4(Mat4::IDENTITY))
            .set("material_color", Value::Vec3(Vec3::ONE))
            .set("use_texture", Value::Bool(true));
        let settings = config
            .sizes
            .iter()
            .flat_map(|&size| config.samples.iter().map(move |&samples| (size, samples)));
        for (size, samples) in settings {
            let target = Target::multisampled(gpu, "bench", size, size, 6, samples);
            for (method, _, built) in programs.iter().filter(|(_, n, _)| *n == samples) {
                let mut wall = Vec::new();
                let mut gpu_times = Vec::new();
                let textures = || {
                    let mut map = std::collections::HashMap::new();
                    map.insert(
                        "object_texture",
                        BoundTexture {
                            view: &texture,
                            sampler: &sampler,
                        },
                    );
                    map
                };
                let update = |encoder: &mut wgpu::CommandEncoder,
                              clock: Option<&mut StageClock>| {
                    encode_update(
                        gpu,
                        encoder,
                        built,
                        &target,
                        &gpu_mesh,
                        &object,
                        textures(),
                        clock,
                    )
                };
                for iteration in 0..=config.runs {
                    let (elapsed, gpu_ms) = timed_update(gpu, timestamps, &update)?;
                    // Iteration 0 warms the driver up and is not counted.
                    if iteration > 0 {
                        wall.push(elapsed);
                        gpu_times.extend(gpu_ms.filter(|t| *t > 0.0));
                    }
                }
                // The breakdown runs apart from the timed runs: it submits once per stage.
                let mut stage_times: BTreeMap<&'static str, Vec<f64>> = BTreeMap::new();
                for _ in 0..if config.stages { config.runs } else { 0 } {
                    let mut encoder = gpu.device.create_command_encoder(&Default::default());
                    let mut clock = StageClock::start(gpu, &mut encoder);
                    update(&mut encoder, Some(&mut clock))?;
                    for (stage, ms) in clock.stage_ms() {
                        stage_times.entry(stage).or_default().push(*ms);
                    }
                }
                let (median_ms, min_ms, max_ms) = statistics(wall);
                let run = BenchRun {
                    method: method.clone(),
                    triangles: mesh.triangle_count() as u64,
                    size,
                    samples,
                    median_ms,
                    min_ms,
                    max_ms,
                    gpu_median_ms: (!gpu_times.is_empty()).then(|| statistics(gpu_times).0),
                    stages_ms: stage_times
                        .into_iter()
                        .map(|(stage, times)| (stage.to_owned(), statistics(times).0))
                        .collect(),
                    // Every task method bench times runs through the emulated stages.
                    emulated: matches!(built, Built::Method(_)),
                    geometry_left_out: matches!(built, Built::Method(u) if u.geometry_left_out()),
                    native_median_ms: None,
                };
                progress(&run);
                runs.push(run);
            }
        }
    }
    Ok(BenchReport {
        device: gpu.adapter.to_string(),
        backend: gpu.adapter.backend.clone(),
        backend_chosen: gpu.adapter.chosen.clone(),
        runs,
    })
}

impl BenchReport {
    /// The table `grade bench` prints: one row per run, with the ratio to the six-pass
    /// update of the same scene and size.
    pub fn table(&self) -> String {
        let mut out = format!("device: {}\n", self.device);
        out.push_str(&format!(
            "{:<22} {:>10} {:>6} {:>7} {:>11} {:>9} {:>9} {:>9} {:>10}\n",
            "method",
            "triangles",
            "size",
            "samples",
            "median ms",
            "min ms",
            "max ms",
            "gpu ms",
            "vs six"
        ));
        for run in &self.runs {
            let six = self
                .runs
                .iter()
                .find(|r| {
                    r.method == SIX_PASSES
                        && r.triangles == run.triangles
                        && r.size == run.size
                        && r.samples == run.samples
                })
                .map(|r| r.median_ms);
            out.push_str(&format!(
                "{:<22} {:>10} {:>6} {:>7} {:>11.2} {:>9.2} {:>9.2} {:>9} {:>10}\n",
                run.method,
                run.triangles,
                run.size,
                run.samples,
                run.median_ms,
                run.min_ms,
                run.max_ms,
                run.gpu_median_ms.map_or("-".into(), |t| format!("{t:.2}")),
                six.map_or("-".into(), |s| format!("{:.2}x", run.median_ms / s)),
            ));
        }
        let compared: Vec<(&BenchRun, f64)> = self
            .runs
            .iter()
            .filter_map(|r| Some((r, r.native_median_ms?)))
            .collect();
        if !compared.is_empty() {
            out.push_str(&format!(
                "against native GL (docs/native_lab_peer.py, the same scene and shaders):\n{:<22} {:>11} {:>11} {:>10}\n",
                "method", "median ms", "native ms", "vs native"
            ));
            for (run, native) in compared {
                out.push_str(&format!(
                    "{:<22} {:>11.2} {:>11.2} {:>9.2}x\n",
                    run.method,
                    run.median_ms,
                    native,
                    run.median_ms / native
                ));
            }
        }
        if let Some(run) = self.runs.iter().find(|r| r.geometry_left_out) {
            out.push_str(&format!(
                "({}: the geometry shader is a pass-through; timed updates leave it out)\n",
                run.method
            ));
        }
        let staged: Vec<&BenchRun> = self
            .runs
            .iter()
            .filter(|r| !r.stages_ms.is_empty())
            .collect();
        if !staged.is_empty() {
            out.push_str("\nms per stage, each submitted on its own (median of the runs):\n");
            for run in staged {
                let stages: Vec<String> = run
                    .stages_ms
                    .iter()
                    .map(|(stage, ms)| format!("{stage} {ms:.2}"))
                    .collect();
                out.push_str(&format!(
                    "{:<22} {:>10} {:>6} {:>7}   {}\n",
                    run.method,
                    run.triangles,
                    run.size,
                    run.samples,
                    stages.join(", ")
                ));
            }
        }
        out
    }
}
