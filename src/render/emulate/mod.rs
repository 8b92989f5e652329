//! The emulated geometry stage (and the vertex shader that writes `gl_Layer`), on compute.
//!
//! wgpu has no geometry stage and no layer output, so layered rendering runs in three steps
//! (see `../shared/notes/geometry-stage.md` for the rules):
//!
//! 1. the vertex shader as compute: attributes pulled from the mesh, outputs stored as
//!    [`record::Record`]s, one per (instance, vertex);
//! 2. the geometry shader as compute, one invocation per (instance, primitive, GS
//!    invocation), writing its vertices and strip triangles into fixed slots — or, without
//!    a geometry shader, primitive assembly straight from the vertex records;
//! 3. rasterisation per cube face: a generated pass-through vertex shader draws the slots,
//!    moving every triangle of another layer outside the clip volume, and the student's
//!    fragment shader runs unchanged.
//!
//! Memory is bounded: primitives are processed in chunks sized so that no buffer exceeds
//! the device's storage-binding limit.

pub mod generate;
pub mod record;

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};

use wgpu::util::DeviceExt;

use crate::frontend::declarations::Direction;
use crate::frontend::geometry::{GeometryLayout, InputPrimitive, OutputPrimitive};
use crate::frontend::{
    CompiledShader, Diagnostic, Diagnostics, FrontendError, ParsedShader, StageForm,
};

use super::clock::StageClock;
use super::device::Gpu;
use super::program::{
    bind_group, collect_slots, layout_for, link, render_pipeline, shader_module, BindError,
    BoundTexture, ProgramError, Slot, Values,
};
use super::scene::GpuMesh;
use super::target::Target;
use generate::{VertexCodes, UNUSED, WORKGROUP};
use record::Record;

/// A compute pipeline with the student's resources in group 0.
struct ComputeStage {
    pipeline: wgpu::ComputePipeline,
    layout0: wgpu::BindGroupLayout,
    slots0: BTreeMap<u32, Slot>,
    layout1: wgpu::BindGroupLayout,
}

/// How to build an emulated program: for grading, where a program runs a few updates of
/// small scenes and compiling it is most of the cost, or for throughput (`grade bench`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tuning {
    /// Unroll constant loops in the stages run as compute (see `frontend::unroll`): the
    /// 18-vertex geometry stage then runs in ~14 ms instead of ~24 at 120k triangles on
    /// lavapipe, but each of its pipelines takes ~86 ms to compile instead of ~22.
    pub unroll_loops: bool,
    /// Leave a [pass-through](crate::frontend::passthrough) geometry shader out of plain
    /// updates: the lab's instancing method then runs in ~31 ms instead of ~55 at 120k
    /// triangles on lavapipe, but the program without it is compiled too (~60-90 ms more
    /// for `grade task4`, which times a student's shader as written).
    pub leave_out_pass_through: bool,
}

impl Tuning {
    /// For many updates of large scenes.
    pub fn throughput() -> Tuning {
        Tuning {
            unroll_loops: true,
            leave_out_pass_through: true,
        }
    }
}

/// A generated stage compiled twice: for a plain update, and for an inspected one that
/// also writes everything the report reads. Whether to write it is a constant of each
/// variant rather than a uniform: a CPU driver runs both sides of every branch with lanes
/// masked off, so a store behind a uniform `false` still costs a loop over every lane.
struct Variants {
    plain: ComputeStage,
    inspect: ComputeStage,
}

impl Variants {
    /// Both variants, the plain one first, from `variant(inspect)`.
    fn build(
        mut variant: impl FnMut(bool) -> Result<ComputeStage, ProgramError>,
    ) -> Result<Variants, ProgramError> {
        Ok(Variants {
            plain: variant(false)?,
            inspect: variant(true)?,
        })
    }

    fn get(&self, inspect: bool) -> &ComputeStage {
        if inspect {
            &self.inspect
        } else {
            &self.plain
        }
    }
}

/// Group 1 of the geometry stage and of the compaction passes: two buffers read, three
/// written, and the dispatch's uniform.
const TWO_IN_THREE_OUT: [Binding; 6] = [
    Binding::ReadOnly,
    Binding::ReadOnly,
    Binding::ReadWrite,
    Binding::ReadWrite,
    Binding::ReadWrite,
    Binding::Uniform,
];

/// Group 1 of primitive assembly: vertex codes (or records), mesh indices, triangle slots,
/// group counts, the dispatch's uniform, and for an inspected update the vertices' layers.
const ASSEMBLY: [Binding; 6] = [
    Binding::ReadOnly,
    Binding::ReadOnly,
    Binding::ReadWrite,
    Binding::ReadWrite,
    Binding::Uniform,
    Binding::ReadOnly,
];

/// The kinds of generated bindings of group 1.
#[derive(Clone, Copy)]
enum Binding {
    ReadOnly,
    ReadWrite,
    Uniform,
}

fn generated_layout(
    gpu: &Gpu,
    label: &str,
    bindings: &[Binding],
    visibility: wgpu::ShaderStages,
) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupLayoutEntry {
            binding: i as u32,
            visibility,
            ty: match b {
                Binding::ReadOnly | Binding::ReadWrite => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage {
                        read_only: matches!(b, Binding::ReadOnly),
                    },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                Binding::Uniform => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
            },
            count: None,
        })
        .collect();
    gpu.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &entries,
        })
}

fn device_error(what: &str, error: Option<wgpu::Error>) -> Result<(), ProgramError> {
    match error {
        Some(error) => Err(ProgramError::Device {
            what: what.to_owned(),
            message: error.to_string(),
        }),
        None => Ok(()),
    }
}

impl ComputeStage {
    /// The stage of a compiled shader of the student's, with its resources in group 0.
    fn of_shader(
        gpu: &Gpu,
        label: &str,
        shader: &CompiledShader,
        bindings: &[Binding],
    ) -> Result<ComputeStage, ProgramError> {
        ComputeStage::new(gpu, label, Some(shader), &shader.module, bindings)
    }

    fn new(
        gpu: &Gpu,
        label: &str,
        shader: Option<&CompiledShader>,
        module: &naga::Module,
        bindings: &[Binding],
    ) -> Result<ComputeStage, ProgramError> {
        let (slots0, stages) = match shader {
            Some(shader) => collect_slots(&[(&shader.reflection, wgpu::ShaderStages::COMPUTE)]),
            None => (BTreeMap::new(), BTreeMap::new()),
        };
        let layout0 = layout_for(gpu, label, &slots0, &stages);
        let layout1 = generated_layout(gpu, label, bindings, wgpu::ShaderStages::COMPUTE);
        let module = shader_module(gpu, label, module)?;
        let pipeline_layout = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(&layout0), Some(&layout1)],
                immediate_size: 0,
            });
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipeline = gpu
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            });
        device_error(
            &format!("compute pipeline {label}"),
            pollster::block_on(scope.pop()),
        )?;
        Ok(ComputeStage {
            pipeline,
            layout0,
            slots0,
            layout1,
        })
    }
}

/// Parses generated GLSL (ours, never a student's) into naga IR.
fn generated_module(
    stage: naga::ShaderStage,
    text: &str,
    what: &str,
) -> Result<naga::Module, ProgramError> {
    let module = naga::front::glsl::Frontend::default()
        .parse(&naga::front::glsl::Options::from(stage), text)
        .map_err(|e| ProgramError::Device {
            what: format!("generated {what}"),
            message: e.emit_to_string(text),
        })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        crate::frontend::validation_capabilities(),
    )
    .validate(&module)
    .map_err(|e| ProgramError::Device {
        what: format!("generated {what}"),
        message: e.emit_to_string(text),
    })?;
    Ok(module)
}

/// What the emulation saw the student's shaders emit; only an emulated stage can say.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct EmissionReport {
    /// Triangles per cube face, over all draws.
    pub triangles_per_layer: [u64; 6],
    /// Triangles whose layer is outside 0..5 (GL drops them).
    pub out_of_range_layers: u64,
    /// Primitives whose vertices carry different layers (only the provoking vertex counts).
    pub mixed_layer_primitives: u64,
    /// `EmitVertex()` calls past `max_vertices`, dropped as GL drops them.
    pub dropped_vertices: u64,
    /// Emitted vertices with a NaN or infinite position.
    pub non_finite_positions: u64,
    /// Geometry-shader invocations that emitted nothing.
    pub silent_invocations: u64,
    pub invocations: u64,
    /// Every emitted triangle in GL's order, provoking vertex first (for tests and tools).
    #[serde(skip)]
    pub triangles: Vec<EmittedTriangle>,
}

/// One triangle as the rasteriser receives it.
#[derive(Clone, Debug, PartialEq)]
pub struct EmittedTriangle {
    pub layer: i32,
    /// Clip-space positions, the provoking (last emitted) vertex first, then the other two
    /// in the order that keeps GL's winding.
    pub positions: [[f32; 4]; 3],
}

impl EmissionReport {
    pub fn add(&mut self, other: &EmissionReport) {
        for (a, b) in self
            .triangles_per_layer
            .iter_mut()
            .zip(other.triangles_per_layer)
        {
            *a += b;
        }
        self.out_of_range_layers += other.out_of_range_layers;
        self.mixed_layer_primitives += other.mixed_layer_primitives;
        self.dropped_vertices += other.dropped_vertices;
        self.non_finite_positions += other.non_finite_positions;
        self.silent_invocations += other.silent_invocations;
        self.invocations += other.invocations;
        self.triangles.extend(other.triangles.iter().cloned());
    }
}

/// One draw through the emulated stages.
pub struct EmulatedDraw<'a> {
    pub mesh: &'a GpuMesh,
    pub values: Values,
    pub textures: HashMap<&'static str, BoundTexture<'a>>,
}

/// How a group of instances of a draw is cut into chunks of primitives, with the chunk's
/// scratch buffers (see [`EmulatedProgram::chunk_plan`]).
struct ChunkPlan {
    /// Primitives per chunk, and in the group.
    chunk: u64,
    total_primitives: u64,
    /// Packed assembly's ranges per instance and groups in all.
    ranges: u64,
    packed_groups: u64,
    /// Whether packed assembly takes the whole draw in one chunk.
    packs: bool,
    /// The geometry stage's vertices and counts.
    geometry_buffers: Option<(wgpu::Buffer, wgpu::Buffer)>,
    gs_layers: Option<wgpu::Buffer>,
    triangles: wgpu::Buffer,
    counts: wgpu::Buffer,
    indices: wgpu::Buffer,
    arguments: wgpu::Buffer,
    assembly_counts: wgpu::Buffer,
}

/// What every chunk of a group of instances reads: the vertex stage's buffers (see
/// [`EmulatedProgram::vertex_buffers`]), the rasters' group 0, and an empty group.
struct GroupBuffers {
    records: wgpu::Buffer,
    codes: Option<wgpu::Buffer>,
    layers: Option<wgpu::Buffer>,
    raster_groups: Vec<wgpu::BindGroup>,
    empty: wgpu::BindGroup,
}

/// A range of a draw's primitives, and the draw's primitives and instances of this group.
#[derive(Clone, Copy)]
struct PrimitiveRange {
    first: u64,
    count: u64,
    primitives: u64,
    instances: u32,
}

/// Each face's run of indices and its indirect draw, as the compaction writes them.
#[derive(Clone, Copy)]
struct Faces<'a> {
    indices: &'a wgpu::Buffer,
    arguments: &'a wgpu::Buffer,
}

/// One fragment shader behind the pass-through rasteriser that draws the records.
struct Raster {
    pipeline: wgpu::RenderPipeline,
    layout0: wgpu::BindGroupLayout,
    slots0: BTreeMap<u32, Slot>,
}

impl Raster {
    /// The rasteriser of `fragment`, reading `record`s (bound in group 1 by `layout1`).
    fn build(
        gpu: &Gpu,
        label: &str,
        fragment: &ParsedShader,
        plan: &crate::frontend::LinkPlan,
        record: &Record,
        layout1: &wgpu::BindGroupLayout,
        samples: u32,
    ) -> Result<(Raster, CompiledShader), ProgramError> {
        let compiled = fragment.compile(plan, &StageForm::Native)?;
        let text = generate::raster_shader(record, &compiled.reflection.inputs)
            .map_err(|message| unsupported(&fragment.file, message))?;
        let module = generated_module(naga::ShaderStage::Vertex, &text, "rasteriser")?;
        let (slots0, stages) =
            collect_slots(&[(&compiled.reflection, wgpu::ShaderStages::FRAGMENT)]);
        let layout0 = layout_for(gpu, label, &slots0, &stages);
        let pipeline_layout = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(&layout0), Some(layout1)],
                immediate_size: 0,
            });
        let vertex = shader_module(gpu, &format!("{label} rasteriser"), &module)?;
        let pipeline = render_pipeline(
            gpu,
            label,
            &pipeline_layout,
            &vertex,
            &[],
            &compiled,
            samples,
        )?;
        Ok((
            Raster {
                pipeline,
                layout0,
                slots0,
            },
            compiled,
        ))
    }
}

/// A layered program: vertex (as compute), an optional geometry shader (as compute), and
/// the fragment shader behind a pass-through rasteriser.
pub struct EmulatedProgram {
    pub label: String,
    pub shaders: Vec<CompiledShader>,
    pub instances: u32,
    /// Samples per pixel of the targets the rasteriser draws into.
    pub samples: u32,
    vertex: ComputeStage,
    vertex_record: Record,
    geometry: Option<(Variants, GeometryLayout, Record)>,
    /// One thread runs all GS invocations of its primitive (see `generate::geometry_stage`).
    geometry_fused: bool,
    /// The code words the vertex stage writes for primitive assembly.
    vertex_codes: VertexCodes,
    /// One vertex-stage thread runs every instance of its vertex.
    vertex_fused: bool,
    assembly: Option<Variants>,
    /// The compaction's passes: count, scan, scatter, and the count of a plain update,
    /// which reads the groups' packed per-layer counts instead of their triangles.
    compaction: [ComputeStage; 4],
    /// The program's fragment shader first, then each check's (see
    /// [`EmulatedProgram::with_checks`]), all reading the same records.
    rasters: Vec<Raster>,
    raster_layout1: wgpu::BindGroupLayout,
    /// Words per vertex of the records the rasteriser reads.
    raster_stride: u32,
    /// An upper bound on the primitives per chunk below the device's own (for tests of
    /// the chunked path on small scenes).
    chunk_limit: Option<u64>,
    /// For a [pass-through](crate::frontend::passthrough) geometry shader: the program
    /// without it, the layer taken from the input the shader copies, which a plain update
    /// runs instead (it draws the same triangles, and the stage it leaves out was most of
    /// the method's cost). An inspected update runs the shader as written, for the report.
    assembled: Option<Box<EmulatedProgram>>,
    /// Scratch buffers kept between updates: allocating (and zero-filling) hundreds of
    /// megabytes for every update would cost more than the update.
    scratch: RefCell<HashMap<&'static str, wgpu::Buffer>>,
}

fn unsupported(file: &crate::frontend::SourceFile, message: String) -> ProgramError {
    ProgramError::Shader(FrontendError::Invalid(Diagnostics {
        file: file.clone(),
        items: vec![Diagnostic::error(message)],
    }))
}

/// A varying OpenGL passes between stages but the emulated stages cannot carry (a struct
/// or matrix member): the grader's limitation, not the student's mistake.
fn cannot_carry(file: &crate::frontend::SourceFile, message: String) -> ProgramError {
    ProgramError::Shader(FrontendError::Unsupported(Diagnostics {
        file: file.clone(),
        items: vec![Diagnostic::error(message)],
    }))
}

/// The keys of the varyings a stage reads.
fn reads(shader: &ParsedShader) -> Vec<String> {
    shader
        .declarations
        .varyings(Direction::In)
        .map(|input| input.key.clone())
        .collect()
}

/// How the grader's text goes around a stage that runs as compute.
fn emulated_form(tuning: Tuning, (prelude, epilogue): (String, String)) -> StageForm {
    StageForm::Emulated {
        prelude,
        epilogue,
        unroll: tuning.unroll_loops,
    }
}

/// The vertex shader as compute, and the record it writes.
struct VertexPart {
    stage: ComputeStage,
    compiled: CompiledShader,
    record: Record,
    codes: VertexCodes,
    /// One thread runs every instance of its vertex.
    fused: bool,
}

impl VertexPart {
    /// `readers`: what the next stage reads; `(instances, has_geometry, layer_from)` as
    /// [`EmulatedProgram::build`] has them.
    fn build(
        gpu: &Gpu,
        label: &str,
        vertex: &ParsedShader,
        (plan, tuning): (&crate::frontend::LinkPlan, Tuning),
        (instances, has_geometry, layer_from): (u32, bool, Option<&str>),
        readers: &[String],
    ) -> Result<VertexPart, ProgramError> {
        let record = Record::of_read(&vertex.declarations, Direction::Out, |key| {
            readers.iter().any(|k| k == key)
        })
        .map_err(|u| cannot_carry(&vertex.file, format!("`{}`: {}", u.key, u.reason)))?;
        // One thread runs every instance of its vertex where they share nothing but their
        // inputs. Without a geometry stage, primitive assembly reads the vertices' code
        // words, packed for all instances where one thread runs them all.
        let fused = instances > 1 && vertex.declarations.private_globals.is_empty();
        let codes = if has_geometry {
            VertexCodes::None
        } else if fused && instances <= generate::PACKED_INSTANCES {
            VertexCodes::Packed
        } else {
            VertexCodes::PerInstance
        };
        let fused = fused && codes != VertexCodes::PerInstance;
        let text = generate::vertex_stage(&vertex.declarations, &record, codes, fused, layer_from);
        let compiled = vertex.compile(plan, &emulated_form(tuning, text))?;
        let bindings = [
            Binding::ReadOnly,
            Binding::ReadWrite,
            Binding::Uniform,
            Binding::ReadWrite,
            Binding::ReadWrite,
        ];
        let stage = ComputeStage::of_shader(
            gpu,
            &format!("{label} vertex"),
            &compiled,
            &bindings[..if codes == VertexCodes::None { 3 } else { 5 }],
        )?;
        Ok(VertexPart {
            stage,
            compiled,
            record,
            codes,
            fused,
        })
    }
}

/// The geometry shader as compute, in both variants: the stages, its layout, the record it
/// writes (what `fragment_reads` names), whether one thread runs a primitive's
/// invocations, and the inspected variant's compiled shader (for the report).
fn geometry_part(
    gpu: &Gpu,
    label: &str,
    geometry: &ParsedShader,
    (plan, tuning): (&crate::frontend::LinkPlan, Tuning),
    vertex_record: &Record,
    fragment_reads: &[String],
) -> Result<(Variants, GeometryLayout, Record, bool, CompiledShader), ProgramError> {
    let layout = geometry
        .geometry
        .clone()
        .expect("a parsed geometry shader has a layout");
    if !matches!(
        layout.input,
        InputPrimitive::Triangles | InputPrimitive::Points
    ) {
        return Err(unsupported(
            &geometry.file,
            format!(
                "the scenes draw triangles and points, but this geometry shader takes {:?}",
                layout.input
            )
            .to_lowercase(),
        ));
    }
    if layout.output != OutputPrimitive::TriangleStrip {
        return Err(unsupported(
            &geometry.file,
            "the emulated geometry stage rasterises `triangle_strip` output only; points and line strips are not drawn".into(),
        ));
    }
    let record = Record::of_read(&geometry.declarations, Direction::Out, |key| {
        fragment_reads.iter().any(|k| k == key)
    })
    .map_err(|u| cannot_carry(&geometry.file, format!("`{}`: {}", u.key, u.reason)))?;
    // Invocations of one primitive run in one thread where nothing but their inputs is
    // shared between them (see `generate::geometry_stage`).
    let fused = layout.invocations > 1 && geometry.declarations.private_globals.is_empty();
    let mut inspected = None;
    let variant = |inspect: bool| -> Result<ComputeStage, ProgramError> {
        let text = generate::geometry_stage(
            &geometry.declarations,
            &layout,
            vertex_record,
            &record,
            inspect,
            fused,
        );
        let compiled = geometry.compile(plan, &emulated_form(tuning, text))?;
        // An inspected stage also writes the emitted vertices' layers.
        let mut bindings = TWO_IN_THREE_OUT.to_vec();
        if inspect {
            bindings.push(Binding::ReadWrite);
        }
        let stage =
            ComputeStage::of_shader(gpu, &format!("{label} geometry"), &compiled, &bindings)?;
        if inspect {
            inspected = Some(compiled);
        }
        Ok(stage)
    };
    let stages = Variants::build(variant)?;
    let inspected = inspected.expect("both variants are built");
    Ok((stages, layout, record, fused, inspected))
}

/// Primitive assembly straight from the vertex records, in both variants.
fn assembly_part(
    gpu: &Gpu,
    label: &str,
    vertex_record: &Record,
    codes: VertexCodes,
) -> Result<Variants, ProgramError> {
    Variants::build(|inspect: bool| -> Result<ComputeStage, ProgramError> {
        let text = if !inspect && codes == VertexCodes::Packed {
            generate::packed_assembly_shader()
        } else {
            generate::assembly_shader(vertex_record, inspect)
        };
        let module = generated_module(naga::ShaderStage::Compute, &text, "primitive assembly")?;
        ComputeStage::new(
            gpu,
            &format!("{label} assembly"),
            None,
            &module,
            &ASSEMBLY[..if inspect { 6 } else { 5 }],
        )
    })
}

/// The compaction's passes: count, scan, scatter, and the count of a plain update.
fn compaction_stages(gpu: &Gpu, label: &str) -> Result<[ComputeStage; 4], ProgramError> {
    let stage = |phase: &str| -> Result<ComputeStage, ProgramError> {
        let module = generated_module(
            naga::ShaderStage::Compute,
            &generate::compaction_shader(phase),
            phase,
        )?;
        ComputeStage::new(
            gpu,
            &format!("{label} {phase}"),
            None,
            &module,
            &TWO_IN_THREE_OUT,
        )
    };
    Ok([
        stage("count")?,
        stage("scan")?,
        stage("scatter")?,
        stage("count_packed")?,
    ])
}

impl EmulatedProgram {
    /// The emulated program of a vertex shader, an optional geometry shader and a fragment
    /// shader, drawing `instances` instances into targets with `samples` samples per pixel.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gpu: &Gpu,
        label: &str,
        vertex: &ParsedShader,
        geometry: Option<&ParsedShader>,
        fragment: &ParsedShader,
        instances: u32,
        samples: u32,
        tuning: Tuning,
    ) -> Result<EmulatedProgram, ProgramError> {
        Self::with_checks(
            gpu,
            label,
            vertex,
            geometry,
            fragment,
            &[],
            instances,
            samples,
            tuning,
        )
    }

    /// [`EmulatedProgram::new`], with more fragment shaders (`checks`) that draw the same
    /// emitted triangles into targets of their own in the same update
    /// ([`EmulatedProgram::encode_checked`]): the records carry what any of them reads, and
    /// the vertex and geometry stages run once for all.
    #[allow(clippy::too_many_arguments)]
    pub fn with_checks(
        gpu: &Gpu,
        label: &str,
        vertex: &ParsedShader,
        geometry: Option<&ParsedShader>,
        fragment: &ParsedShader,
        checks: &[&ParsedShader],
        instances: u32,
        samples: u32,
        tuning: Tuning,
    ) -> Result<EmulatedProgram, ProgramError> {
        let fragments: Vec<&ParsedShader> = std::iter::once(fragment)
            .chain(checks.iter().copied())
            .collect();
        let mut program = Self::build(
            gpu, label, vertex, geometry, &fragments, instances, samples, tuning, None,
        )?;
        let layer_from = geometry
            .filter(|_| tuning.leave_out_pass_through)
            .and_then(crate::frontend::passthrough::pass_through)
            .and_then(|pass| {
                vertex
                    .declarations
                    .varyings(Direction::Out)
                    .find(|output| output.key == pass.layer_key && output.type_text == "int")
            });
        if let Some(layer) = layer_from {
            // The program as written already compiled, so this one, the same shaders less
            // a stage that only copied, fails only on a bug of ours; the update would
            // then run the shader as written, which draws the same.
            program.assembled = Self::build(
                gpu,
                &format!("{label} (assembled)"),
                vertex,
                None,
                &[fragment],
                instances,
                samples,
                tuning,
                Some(&layer.variable),
            )
            .ok()
            .map(Box::new);
        }
        Ok(program)
    }

    /// Whether a plain update leaves the geometry shader out, as a pass-through.
    pub fn passes_through(&self) -> bool {
        self.assembled.is_some()
    }

    /// Bounds the primitives per chunk below the device's own (for tests of the chunked
    /// path on small scenes).
    pub fn limit_chunks(&mut self, limit: Option<u64>) {
        self.chunk_limit = limit;
        if let Some(assembled) = &mut self.assembled {
            assembled.chunk_limit = limit;
        }
    }

    /// [`EmulatedProgram::new`], the vertex stage's layer taken from `layer_from` where given.
    #[allow(clippy::too_many_arguments)]
    fn build(
        gpu: &Gpu,
        label: &str,
        vertex: &ParsedShader,
        geometry: Option<&ParsedShader>,
        fragments: &[&ParsedShader],
        instances: u32,
        samples: u32,
        tuning: Tuning,
        layer_from: Option<&str>,
    ) -> Result<EmulatedProgram, ProgramError> {
        let chain: Vec<&ParsedShader> = std::iter::once(vertex)
            .chain(geometry)
            .chain(std::iter::once(fragments[0]))
            .collect();
        let plans = link(&chain)?;
        // Each record carries only what the next stage reads: the fragment stage's record
        // what any of the fragment shaders reads.
        let fragment_reads: Vec<String> = fragments.iter().flat_map(|f| reads(f)).collect();
        let vertex_readers = match geometry {
            Some(geometry) => reads(geometry),
            None => fragment_reads.clone(),
        };
        let vertex_part = VertexPart::build(
            gpu,
            label,
            vertex,
            (&plans[0], tuning),
            (instances, geometry.is_some(), layer_from),
            &vertex_readers,
        )?;
        let mut shaders = vec![vertex_part.compiled];
        let record = &vertex_part.record;
        let (geometry_stage, assembly, raster_record, geometry_fused) = match geometry {
            Some(geometry) => {
                let (stages, layout, out_record, fused, inspected) = geometry_part(
                    gpu,
                    label,
                    geometry,
                    (&plans[1], tuning),
                    record,
                    &fragment_reads,
                )?;
                shaders.push(inspected);
                let stage = Some((stages, layout, out_record.clone()));
                (stage, None, out_record, fused)
            }
            None => {
                let assembly = assembly_part(gpu, label, record, vertex_part.codes)?;
                (None, Some(assembly), record.clone(), false)
            }
        };
        let raster_layout1 =
            generated_layout(gpu, label, &[Binding::ReadOnly], wgpu::ShaderStages::VERTEX);
        let mut rasters = Vec::new();
        for (index, fragment) in fragments.iter().enumerate() {
            // A check links with the same stages as the program's own fragment shader does.
            let plan = if index == 0 {
                plans.last().expect("a fragment plan").clone()
            } else {
                let mut chain = chain.clone();
                *chain.last_mut().expect("a fragment stage") = fragment;
                link(&chain)?.pop().expect("a fragment plan")
            };
            let (raster, compiled) = Raster::build(
                gpu,
                label,
                fragment,
                &plan,
                &raster_record,
                &raster_layout1,
                samples,
            )?;
            rasters.push(raster);
            shaders.push(compiled);
        }
        Ok(EmulatedProgram {
            label: label.to_owned(),
            shaders,
            instances,
            samples,
            vertex: vertex_part.stage,
            raster_stride: raster_record.stride,
            vertex_record: vertex_part.record,
            geometry: geometry_stage,
            geometry_fused,
            vertex_codes: vertex_part.codes,
            vertex_fused: vertex_part.fused,
            assembly,
            compaction: compaction_stages(gpu, label)?,
            rasters,
            raster_layout1,
            chunk_limit: None,
            assembled: None,
            scratch: RefCell::new(HashMap::new()),
        })
    }

    /// GS invocations one geometry-stage thread runs.
    fn invocations_per_thread(&self) -> u64 {
        match &self.geometry {
            Some((_, layout, _)) if self.geometry_fused => u64::from(layout.invocations),
            _ => 1,
        }
    }

    /// GS invocations whose triangle slots form one group: a plain update's thread's, an
    /// inspected update's one invocation's (the report reads them per invocation).
    fn invocations_per_group(&self, inspect: bool) -> u64 {
        if inspect {
            1
        } else {
            self.invocations_per_thread()
        }
    }

    /// Triangle slots per group: a geometry-stage group's capacity, or the primitives one
    /// assembly thread walks.
    fn group_size(&self, inspect: bool) -> u64 {
        match &self.geometry {
            Some((_, layout, _)) => {
                self.invocations_per_group(inspect) * u64::from(layout.max_triangles())
            }
            None => u64::from(generate::ASSEMBLY_RANGE),
        }
    }

    /// Indices per input primitive: the geometry shader's input (1 for `points`), else 3.
    fn corners(&self) -> u32 {
        self.geometry
            .as_ref()
            .map_or(3, |(_, layout, _)| layout.input.vertex_count())
    }

    /// Slot groups for `primitives` input primitives (per instance).
    fn groups(&self, primitives: u64, inspect: bool) -> u64 {
        match &self.geometry {
            Some((_, layout, _)) => {
                primitives * u64::from(layout.invocations) / self.invocations_per_group(inspect)
            }
            None => primitives.div_ceil(u64::from(generate::ASSEMBLY_RANGE)),
        }
    }

    /// Triangle slots produced per input primitive (per instance).
    fn slots_per_primitive(&self) -> u64 {
        match &self.geometry {
            Some((_, layout, _)) => {
                u64::from(layout.invocations) * u64::from(layout.max_triangles())
            }
            None => 1,
        }
    }

    /// Bytes of output buffers per input primitive, for sizing the chunks.
    fn bytes_per_primitive(&self) -> u64 {
        match &self.geometry {
            Some((_, layout, record)) => {
                let invocations = u64::from(layout.invocations);
                invocations * u64::from(layout.max_vertices) * u64::from(record.stride) * 4
                    + self.slots_per_primitive() * 16
            }
            None => 16,
        }
    }

    /// The largest number of input primitives one chunk may hold on this device.
    pub fn chunk_primitives(&self, gpu: &Gpu) -> u64 {
        if let Some(limit) = self.chunk_limit {
            return limit.max(1);
        }
        let limit = gpu
            .limits
            .max_storage_buffer_binding_size
            .min(gpu.limits.max_buffer_size)
            .min(256 << 20);
        (limit / self.bytes_per_primitive().max(1)).max(1)
    }

    /// A scratch buffer of at least `size` bytes, reused from earlier updates when one is
    /// big enough. Every scratch buffer can be copied from, for inspection.
    fn scratch(
        &self,
        gpu: &Gpu,
        label: &'static str,
        size: u64,
        extra: wgpu::BufferUsages,
    ) -> wgpu::Buffer {
        let size = size.max(16).next_multiple_of(16);
        let mut cache = self.scratch.borrow_mut();
        if let Some(buffer) = cache.get(label) {
            if buffer.size() >= size {
                return buffer.clone();
            }
        }
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | extra,
            mapped_at_creation: false,
        });
        cache.insert(label, buffer.clone());
        buffer
    }

    fn uniform(gpu: &Gpu, words: &[u32]) -> wgpu::Buffer {
        let mut padded = words.to_vec();
        padded.resize(words.len().div_ceil(4) * 4, 0);
        gpu.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("emulation dispatch"),
                contents: bytemuck::cast_slice(&padded),
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    fn group(
        gpu: &Gpu,
        layout: &wgpu::BindGroupLayout,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout,
            entries: &entries,
        })
    }

    fn dispatch(
        pass: &mut wgpu::ComputePass<'_>,
        stage: &ComputeStage,
        group0: &wgpu::BindGroup,
        group1: &wgpu::BindGroup,
        threads: u64,
    ) {
        pass.set_pipeline(&stage.pipeline);
        pass.set_bind_group(0, group0, &[]);
        pass.set_bind_group(1, group1, &[]);
        pass.dispatch_workgroups(threads.div_ceil(u64::from(WORKGROUP)) as u32, 1, 1);
    }

    /// Clears the six layers of `target`, then draws every draw into them, and submits. With
    /// `inspect`, also reads back what was emitted and returns the report.
    pub fn encode(
        &self,
        gpu: &Gpu,
        target: &Target,
        draws: &[EmulatedDraw<'_>],
        inspect: bool,
    ) -> Result<Option<EmissionReport>, BindError> {
        self.encode_checked(gpu, &[target], draws, inspect)
    }

    /// [`EmulatedProgram::encode`] into one target per fragment shader: the program's own
    /// into the first, then the checks' in their order (as many as `targets` has).
    pub fn encode_checked(
        &self,
        gpu: &Gpu,
        targets: &[&Target],
        draws: &[EmulatedDraw<'_>],
        inspect: bool,
    ) -> Result<Option<EmissionReport>, BindError> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let readbacks = self.encode_into(gpu, &mut encoder, targets, draws, inspect, None)?;
        gpu.queue.submit([encoder.finish()]);
        if !inspect {
            return Ok(None);
        }
        Ok(Some(Readback::report(gpu, &readbacks)))
    }

    /// Records the whole layered update into `encoder` (for timing around it), drawing
    /// into `targets` as [`EmulatedProgram::encode_checked`] does; a `clock` hears where
    /// each stage ends.
    pub fn encode_into(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        targets: &[&Target],
        draws: &[EmulatedDraw<'_>],
        inspect: bool,
        mut clock: Option<&mut StageClock>,
    ) -> Result<Vec<Readback>, BindError> {
        let mut mark = |encoder: &mut wgpu::CommandEncoder, stage: &'static str| {
            if let Some(clock) = clock.as_deref_mut() {
                clock.mark(gpu, encoder, stage);
            }
        };
        if targets.is_empty() || targets.len() > self.rasters.len() {
            return Err(BindError::Targets {
                program: self.label.clone(),
                fragments: self.rasters.len(),
                targets: targets.len(),
            });
        }
        // The program without its pass-through geometry shader has no checks.
        if let (false, Some(assembled), 1) = (inspect, &self.assembled, targets.len()) {
            return assembled.encode_into(gpu, encoder, targets, draws, false, clock);
        }
        if let Some(target) = targets.iter().find(|t| t.samples != self.samples) {
            return Err(BindError::SampleCount {
                program: self.label.clone(),
                program_samples: self.samples,
                target_samples: target.samples,
            });
        }
        // Each layer is cleared by the first pass that draws into it, not by a pass of its
        // own: six clearing passes took 1.4-1.8 ms of an update on lavapipe at 256x256.
        let mut cleared = vec![[false; 6]; targets.len()];

        let mut readbacks: Vec<Readback> = Vec::new();
        let binding_limit = gpu
            .limits
            .max_storage_buffer_binding_size
            .min(gpu.limits.max_buffer_size);
        for draw in draws {
            if draw.mesh.corners != self.corners() {
                return Err(BindError::Primitives {
                    program: self.label.clone(),
                    program_corners: self.corners(),
                    mesh_corners: draw.mesh.corners,
                });
            }
            // Instances are processed in groups whose vertex records fit one binding: each
            // instance's primitives read only that instance's vertices.
            let instance_bytes =
                u64::from(draw.mesh.vertex_count) * u64::from(self.vertex_record.stride) * 4;
            if instance_bytes > binding_limit {
                return Err(BindError::TooLarge {
                    what: format!(
                        "the vertex records of one instance ({} MiB)",
                        instance_bytes >> 20
                    ),
                    limit: binding_limit >> 20,
                });
            }
            // The vertex stage dispatches a group's instances in y.
            let group = (binding_limit / instance_bytes.max(1))
                .min(u64::from(gpu.limits.max_compute_workgroups_per_dimension))
                .clamp(1, u64::from(self.instances)) as u32;
            for instance_base in (0..self.instances).step_by(group as usize) {
                let instances = group.min(self.instances - instance_base);
                let vertices = u64::from(draw.mesh.vertex_count) * u64::from(instances);
                let primitives = u64::from(draw.mesh.index_count / self.corners());
                let (vertex_records, vertex_codes, vertex_layers) =
                    self.vertex_buffers(gpu, draw, vertices);
                // 1. The vertex shader, in dispatches the device can take.
                let vertex_buffers = [
                    Some(&vertex_records),
                    vertex_codes.as_ref(),
                    vertex_layers.as_ref(),
                ];
                self.encode_vertices(
                    gpu,
                    encoder,
                    draw,
                    (instance_base, instances),
                    vertex_buffers,
                )?;
                mark(encoder, "vertex");
                // 2. The geometry stage (or primitive assembly), compaction and 3. rasterisation,
                // in chunks of primitives small enough for the device's buffers. The chunk's
                // buffers are allocated once and reused, so memory stays bounded by one chunk.
                let raster_groups = self.raster_groups(gpu, draw, targets.len())?;
                let plan = self.chunk_plan(gpu, (primitives, instances), inspect, binding_limit);
                let group = GroupBuffers {
                    records: vertex_records,
                    codes: vertex_codes,
                    layers: vertex_layers,
                    raster_groups,
                    empty: gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: None,
                        layout: &self.compaction[0].layout0,
                        entries: &[],
                    }),
                };
                let mut first = 0u64;
                while first < plan.total_primitives {
                    let range = PrimitiveRange {
                        first,
                        count: (plan.total_primitives - first).min(plan.chunk),
                        primitives,
                        instances,
                    };
                    let out = (&mut readbacks, cleared.as_mut_slice());
                    self.encode_chunk(
                        gpu,
                        encoder,
                        (draw, targets, inspect),
                        (&plan, range),
                        &group,
                        out,
                        &mut mark,
                    )?;
                    first += range.count;
                }
            }
        }
        // Layers no pass drew into (no draws, or empty meshes) are still cleared.
        for (target, cleared) in targets.iter().zip(&cleared) {
            let layers = 0..target.layers.min(6);
            for layer in layers.filter(|&layer| !cleared[layer as usize]) {
                super::passes::encode_layer(gpu, encoder, target, layer, &[])?;
                mark(encoder, "clear");
            }
        }
        Ok(readbacks)
    }

    /// The geometry shader over a `range` of primitives, writing `[records, gs vertices,
    /// triangle slots, gs counts]` (and the emitted layers, when inspected); returns the copy
    /// of the counts an inspected update reads.
    #[allow(clippy::too_many_arguments)]
    fn encode_geometry(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        draw: &EmulatedDraw<'_>,
        (stage, layout): (&ComputeStage, &GeometryLayout),
        range: PrimitiveRange,
        [vertex_records, gs_vertices, triangles, gs_counts]: [&wgpu::Buffer; 4],
        gs_layers: Option<&wgpu::Buffer>,
    ) -> Result<Option<Readback>, BindError> {
        let invocations = range.count * u64::from(layout.invocations);
        let first_invocation = range.first * u64::from(layout.invocations);
        let uniform = Self::uniform(
            gpu,
            &[
                range.primitives as u32,
                range.instances,
                draw.mesh.vertex_count,
                first_invocation as u32,
                (first_invocation + invocations) as u32,
                0,
                layout.invocations,
                0,
            ],
        );
        let group0 = bind_group(
            gpu,
            &self.label,
            &stage.layout0,
            &stage.slots0,
            &draw.values,
            &draw.textures,
        )?;
        let mut buffers = vec![
            vertex_records,
            &draw.mesh.indices,
            gs_vertices,
            triangles,
            gs_counts,
            &uniform,
        ];
        buffers.extend(gs_layers);
        let group1 = Self::group(gpu, &stage.layout1, &buffers);
        let mut pass = encoder.begin_compute_pass(&Default::default());
        let threads = invocations / self.invocations_per_thread();
        Self::dispatch(&mut pass, stage, &group0, &group1, threads);
        drop(pass);
        Ok(gs_layers.map(|_| {
            Readback::copy(
                gpu,
                encoder,
                ReadbackKind::Counts,
                gs_counts,
                invocations * 16,
            )
        }))
    }

    /// Primitive assembly of `draw` over a `range` of primitives in `threads` threads,
    /// from and into `buffers` (vertices, indices, triangle slots, group counts, then the
    /// vertices' layers when from the records); the range's uniform goes after the counts.
    #[allow(clippy::too_many_arguments)]
    fn encode_assembly(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        draw: &EmulatedDraw<'_>,
        (stage, empty): (&ComputeStage, &wgpu::BindGroup),
        range: PrimitiveRange,
        buffers: &[&wgpu::Buffer],
        threads: u64,
    ) {
        let uniform = Self::uniform(
            gpu,
            &[
                range.primitives as u32,
                range.instances,
                draw.mesh.vertex_count,
                range.first as u32,
                (range.first + range.count) as u32,
                0,
                0,
                0,
            ],
        );
        let mut group = buffers[..4].to_vec();
        group.push(&uniform);
        group.extend(&buffers[4..]);
        let group1 = Self::group(gpu, &stage.layout1, &group);
        let mut pass = encoder.begin_compute_pass(&Default::default());
        Self::dispatch(&mut pass, stage, empty, &group1, threads);
    }

    /// How a group of instances of a draw goes in chunks of primitives, and the chunk's
    /// scratch buffers (allocated once and reused, so memory stays bounded by one chunk).
    fn chunk_plan(
        &self,
        gpu: &Gpu,
        (primitives, instances): (u64, u32),
        inspect: bool,
        binding_limit: u64,
    ) -> ChunkPlan {
        let max_threads =
            u64::from(gpu.limits.max_compute_workgroups_per_dimension) * u64::from(WORKGROUP);
        let total_primitives = primitives * u64::from(instances);
        // A chunk's threads fit one dispatch: one per GS invocation (or per primitive,
        // fused), or one per range of primitives in primitive assembly.
        let primitives_per_dispatch = match &self.geometry {
            Some(_) => max_threads * self.invocations_per_thread() / self.invocations(),
            None => max_threads * u64::from(generate::ASSEMBLY_RANGE),
        };
        let chunk = self
            .chunk_primitives(gpu)
            .min(primitives_per_dispatch)
            .min(total_primitives.max(1));
        // Compaction walks groups: geometry-stage threads or invocations, or ranges of
        // primitives. The buffers fit either kind of update.
        // Packed assembly takes the whole draw in one chunk, in groups rounded up to
        // whole ranges per instance; where those would not fit one binding, the
        // draw goes in chunks assembled from the records.
        let ranges = primitives.div_ceil(u64::from(generate::ASSEMBLY_RANGE));
        let packed_groups = u64::from(instances) * ranges;
        let packs = self.vertex_codes == VertexCodes::Packed
            && chunk >= total_primitives
            && packed_groups * u64::from(generate::ASSEMBLY_RANGE) * 16 <= binding_limit;
        let chunk_groups = if packs {
            self.groups(chunk, true).max(packed_groups)
        } else {
            self.groups(chunk, true)
        };
        let chunk_slots = chunk_groups * self.group_size(true);
        let chunk_invocations = chunk * self.invocations();
        let geometry_buffers = self.geometry.as_ref().map(|(_, layout, record)| {
            (
                self.scratch(
                    gpu,
                    "gs vertices",
                    chunk_invocations
                        * u64::from(layout.max_vertices)
                        * u64::from(record.stride)
                        * 4,
                    wgpu::BufferUsages::empty(),
                ),
                self.scratch(
                    gpu,
                    "gs counts",
                    chunk_invocations * 16,
                    wgpu::BufferUsages::empty(),
                ),
            )
        });
        // An inspected geometry stage also writes every emitted vertex's layer.
        let gs_layers = match (&self.geometry, inspect) {
            (Some((_, layout, _)), true) => Some(self.scratch(
                gpu,
                "gs layers",
                chunk_invocations * u64::from(layout.max_vertices) * 4,
                wgpu::BufferUsages::empty(),
            )),
            _ => None,
        };
        let triangles = self.scratch(
            gpu,
            "triangle slots",
            chunk_slots * 16,
            wgpu::BufferUsages::empty(),
        );
        let threads = chunk_groups.div_ceil(u64::from(generate::COMPACTION_RANGE));
        let counts = self.scratch(
            gpu,
            "compaction counts",
            threads * 6 * 4,
            wgpu::BufferUsages::empty(),
        );
        let indices = self.scratch(
            gpu,
            "face indices",
            chunk_slots * 12,
            wgpu::BufferUsages::INDEX,
        );
        let arguments = self.scratch(gpu, "indirect draws", 6 * 20, wgpu::BufferUsages::INDIRECT);
        let assembly_counts = self.scratch(
            gpu,
            "assembly counts",
            chunk_groups * 16,
            wgpu::BufferUsages::empty(),
        );
        ChunkPlan {
            chunk,
            total_primitives,
            ranges,
            packed_groups,
            packs,
            geometry_buffers,
            gs_layers,
            triangles,
            counts,
            indices,
            arguments,
            assembly_counts,
        }
    }

    /// One chunk of a group of instances: the geometry stage (or primitive assembly), the
    /// inspected read-backs, the compaction and the rasters into `targets`.
    #[allow(clippy::too_many_arguments)]
    fn encode_chunk(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (draw, targets, inspect): (&EmulatedDraw<'_>, &[&Target], bool),
        (plan, range): (&ChunkPlan, PrimitiveRange),
        group: &GroupBuffers,
        (readbacks, cleared): (&mut Vec<Readback>, &mut [[bool; 6]]),
        mark: &mut dyn FnMut(&mut wgpu::CommandEncoder, &'static str),
    ) -> Result<(), BindError> {
        let slots = self.groups(range.count, inspect) * self.group_size(inspect);
        // Whether the compaction counts by walking the slots (an inspected update's
        // groups carry no packed per-layer counts).
        let mut walk_slots = inspect;
        let (vertex_source, group_counts, groups) =
            match (&self.geometry, &self.assembly, &plan.geometry_buffers) {
                (Some((stages, layout, _)), _, Some((gs_vertices, gs_counts))) => {
                    let buffers = [&group.records, gs_vertices, &plan.triangles, gs_counts];
                    let counts = self.encode_geometry(
                        gpu,
                        encoder,
                        draw,
                        (stages.get(inspect), layout),
                        range,
                        buffers,
                        plan.gs_layers.as_ref(),
                    )?;
                    mark(encoder, "geometry");
                    readbacks.extend(counts.filter(|_| inspect));
                    (gs_vertices, gs_counts, self.groups(range.count, inspect))
                }
                (None, Some(stages), _) => {
                    // Packed codes cover the whole draw in one dispatch; a draw
                    // in chunks is assembled from the records, as inspected.
                    let packed = plan.packs && !inspect;
                    let from_records =
                        inspect || (self.vertex_codes == VertexCodes::Packed && !packed);
                    walk_slots = from_records;
                    // A plain update classifies triangles by the vertices'
                    // code words; an inspected one reads their records.
                    let vertices = match (&group.codes, from_records) {
                        (Some(codes), false) => codes,
                        _ => &group.records,
                    };
                    let (groups, threads) = if packed {
                        (plan.packed_groups, plan.ranges)
                    } else {
                        let groups = self.groups(range.count, inspect);
                        (groups, groups)
                    };
                    let layers = group.layers.as_ref().filter(|_| from_records);
                    let mut buffers = vec![
                        vertices,
                        &draw.mesh.indices,
                        &plan.triangles,
                        &plan.assembly_counts,
                    ];
                    buffers.extend(layers);
                    self.encode_assembly(
                        gpu,
                        encoder,
                        draw,
                        (stages.get(from_records), &group.empty),
                        range,
                        &buffers,
                        threads,
                    );
                    mark(encoder, "assembly");
                    if inspect {
                        readbacks.push(Readback::copy(
                            gpu,
                            encoder,
                            ReadbackKind::GroupCounts,
                            &plan.assembly_counts,
                            groups * 16,
                        ));
                    }
                    (&group.records, &plan.assembly_counts, groups)
                }
                _ => {
                    unreachable!("a program has a geometry stage or primitive assembly")
                }
            };
        if inspect {
            let layers = plan
                .gs_layers
                .as_ref()
                .or(group.layers.as_ref())
                .expect("an inspected update keeps its vertices' layers");
            readbacks.extend(self.inspected(
                gpu,
                encoder,
                (&plan.triangles, slots),
                layers,
                vertex_source,
            ));
        }
        // Compaction: each face's triangles as one run of indices, in GL's order, and
        // the indexed indirect draw of each run.
        let faces = Faces {
            indices: &plan.indices,
            arguments: &plan.arguments,
        };
        self.encode_compaction(
            gpu,
            encoder,
            &group.empty,
            [&plan.triangles, group_counts, &plan.counts],
            faces,
            (groups, walk_slots, inspect),
        );
        mark(encoder, "compaction");
        let faces = Faces {
            indices: &plan.indices,
            arguments: &plan.arguments,
        };
        self.encode_rasters(
            gpu,
            encoder,
            (targets, &group.raster_groups, cleared),
            vertex_source,
            faces,
        );
        mark(encoder, "raster");
        Ok(())
    }

    /// The scratch buffers the vertex stage writes for `vertices` vertices of `draw`: the
    /// records and, where primitive assembly reads them, the code words and the layers.
    fn vertex_buffers(
        &self,
        gpu: &Gpu,
        draw: &EmulatedDraw<'_>,
        vertices: u64,
    ) -> (wgpu::Buffer, Option<wgpu::Buffer>, Option<wgpu::Buffer>) {
        let none = wgpu::BufferUsages::empty();
        let records = self.scratch(
            gpu,
            "vertex records",
            vertices * u64::from(self.vertex_record.stride) * 4,
            none,
        );
        let code_bytes = match self.vertex_codes {
            VertexCodes::None => None,
            VertexCodes::PerInstance => Some(vertices * 4),
            VertexCodes::Packed => Some(u64::from(draw.mesh.vertex_count) * 8),
        };
        let codes = code_bytes.map(|bytes| self.scratch(gpu, "vertex codes", bytes, none));
        // With codes, the vertices' layers as written, for an inspected update.
        let layers = code_bytes.map(|_| self.scratch(gpu, "vertex layers", vertices * 4, none));
        (records, codes, layers)
    }

    /// Group 0 of the first `count` rasters (the fragment shaders' resources) for `draw`.
    fn raster_groups(
        &self,
        gpu: &Gpu,
        draw: &EmulatedDraw<'_>,
        count: usize,
    ) -> Result<Vec<wgpu::BindGroup>, BindError> {
        self.rasters
            .iter()
            .take(count)
            .map(|raster| {
                bind_group(
                    gpu,
                    &self.label,
                    &raster.layout0,
                    &raster.slots0,
                    &draw.values,
                    &draw.textures,
                )
            })
            .collect()
    }

    /// The vertex shader over one group of instances of `draw`, writing `buffers`: the
    /// records and, where the program has them, the vertices' code words and layers.
    fn encode_vertices(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        draw: &EmulatedDraw<'_>,
        (instance_base, instances): (u32, u32),
        buffers: [Option<&wgpu::Buffer>; 3],
    ) -> Result<(), BindError> {
        let max_threads =
            u64::from(gpu.limits.max_compute_workgroups_per_dimension) * u64::from(WORKGROUP);
        let vertex_group0 = bind_group(
            gpu,
            &self.label,
            &self.vertex.layout0,
            &self.vertex.slots0,
            &draw.values,
            &draw.textures,
        )?;
        // Threads are laid out (vertex, instance), in dispatches of as many vertices as the
        // device takes in x.
        let mesh_vertices = u64::from(draw.mesh.vertex_count);
        let mut first = 0u64;
        while first < mesh_vertices {
            let count = (mesh_vertices - first).min(max_threads);
            let uniform = Self::uniform(
                gpu,
                &[
                    draw.mesh.vertex_count,
                    instances,
                    first as u32,
                    instance_base,
                ],
            );
            let mut group = vec![&draw.mesh.vertices];
            group.extend(buffers[0]);
            group.push(&uniform);
            group.extend(buffers[1..].iter().flatten());
            let group1 = Self::group(gpu, &self.vertex.layout1, &group);
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.vertex.pipeline);
            pass.set_bind_group(0, &vertex_group0, &[]);
            pass.set_bind_group(1, &group1, &[]);
            let rows = if self.vertex_fused { 1 } else { instances };
            pass.dispatch_workgroups(count.div_ceil(u64::from(WORKGROUP)) as u32, rows, 1);
            drop(pass);
            first += count;
        }
        Ok(())
    }

    /// What an inspected update copies back for the report: the `triangles` of a chunk's
    /// `slots`, the emitted vertices' `layers`, and the vertex records the faces draw.
    fn inspected(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (triangles, slots): (&wgpu::Buffer, u64),
        layers: &wgpu::Buffer,
        vertex_source: &wgpu::Buffer,
    ) -> [Readback; 3] {
        let group_size = self.group_size(true) as u32;
        [
            Readback::copy(
                gpu,
                encoder,
                ReadbackKind::Triangles { group_size },
                triangles,
                slots * 16,
            ),
            Readback::copy(gpu, encoder, ReadbackKind::Layers, layers, layers.size()),
            Readback::copy(
                gpu,
                encoder,
                ReadbackKind::Vertices(self.raster_stride),
                vertex_source,
                vertex_source.size(),
            ),
        ]
    }

    /// The compaction of a chunk's `groups` (`[triangles, group counts, counts]`) into each
    /// face's run of indices and its indirect draw; `walk_slots` where the groups carry no
    /// packed per-layer counts.
    fn encode_compaction(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        empty: &wgpu::BindGroup,
        [triangles, group_counts, counts]: [&wgpu::Buffer; 3],
        faces: Faces<'_>,
        (groups, walk_slots, inspect): (u64, bool, bool),
    ) {
        let chunk_threads = groups.div_ceil(u64::from(generate::COMPACTION_RANGE));
        let compaction_uniform = Self::uniform(
            gpu,
            &[
                groups as u32,
                chunk_threads as u32,
                self.group_size(inspect) as u32,
                0,
            ],
        );
        let mut pass = encoder.begin_compute_pass(&Default::default());
        let count = &self.compaction[if walk_slots { 0 } else { 3 }];
        let phases = [count, &self.compaction[1], &self.compaction[2]];
        for (phase, stage) in phases.into_iter().enumerate() {
            let group1 = Self::group(
                gpu,
                &stage.layout1,
                &[
                    triangles,
                    group_counts,
                    counts,
                    faces.indices,
                    faces.arguments,
                    &compaction_uniform,
                ],
            );
            let phase_threads = if phase == 1 { 6 } else { chunk_threads };
            Self::dispatch(&mut pass, stage, empty, &group1, phase_threads);
        }
    }

    /// Each face of each target drawn from `vertex_source` through its fragment shader; a
    /// layer's first pass clears it (`cleared` remembers which have been).
    fn encode_rasters(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (targets, groups0, cleared): (&[&Target], &[wgpu::BindGroup], &mut [[bool; 6]]),
        vertex_source: &wgpu::Buffer,
        faces: Faces<'_>,
    ) {
        let group1 = Self::group(gpu, &self.raster_layout1, &[vertex_source]);
        let drawn = self.rasters.iter().zip(groups0).zip(targets);
        for (((raster, group0), target), cleared) in drawn.zip(cleared) {
            // A target of one layer (a main view) takes layer 0's triangles only.
            for layer in 0..target.layers.min(6) {
                let load = std::mem::replace(&mut cleared[layer as usize], true);
                let mut pass = target.begin_layer_pass(encoder, layer, load, "emulated layer");
                pass.set_pipeline(&raster.pipeline);
                pass.set_bind_group(0, group0, &[]);
                pass.set_bind_group(1, &group1, &[]);
                pass.set_index_buffer(faces.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed_indirect(faces.arguments, u64::from(layer) * 20);
                drop(pass);
                target.end_layer_pass(encoder, layer);
            }
        }
    }

    fn invocations(&self) -> u64 {
        self.geometry
            .as_ref()
            .map_or(1, |(_, layout, _)| u64::from(layout.invocations))
    }
}

#[derive(Clone, Copy)]
enum ReadbackKind {
    /// A geometry shader's counts per invocation: emitted, dropped, triangles, stored.
    Counts,
    /// Primitive assembly's counts per range of primitives (the last two as above).
    GroupCounts,
    /// Triangle slots in groups of this size, of which the last counts say how many are used.
    Triangles { group_size: u32 },
    /// Each vertex's layer, as the stage before the rasteriser wrote it.
    Layers,
    /// Vertex records of this many words.
    Vertices(u32),
}

/// A buffer copied for the CPU to inspect after the submission.
pub struct Readback {
    kind: ReadbackKind,
    buffer: wgpu::Buffer,
}

impl Readback {
    fn copy(
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        kind: ReadbackKind,
        source: &wgpu::Buffer,
        size: u64,
    ) -> Readback {
        let size = size.clamp(16, source.size());
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("emulation readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(source, 0, &buffer, 0, size);
        Readback { kind, buffer }
    }

    fn words(&self, gpu: &Gpu) -> Vec<u32> {
        let slice = self.buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.wait();
        let data = slice
            .get_mapped_range()
            .expect("mapped for reading just above");
        let words = bytemuck::cast_slice(&data).to_vec();
        drop(data);
        self.buffer.unmap();
        words
    }

    /// Reads triangles, vertices and counts back and counts what matters to a student.
    fn report(gpu: &Gpu, readbacks: &[Readback]) -> EmissionReport {
        let mut report = EmissionReport::default();
        let mut pending_triangles: Option<Vec<u32>> = None;
        let mut last_counts: Option<Vec<u32>> = None;
        let mut pending_layers: Vec<u32> = Vec::new();
        for readback in readbacks {
            let words = readback.words(gpu);
            match readback.kind {
                ReadbackKind::Counts => {
                    let mut part = EmissionReport::default();
                    for count in words.chunks_exact(4) {
                        part.invocations += 1;
                        part.dropped_vertices += u64::from(count[1]);
                        if count[0] == 0 {
                            part.silent_invocations += 1;
                        }
                    }
                    report.add(&part);
                    last_counts = Some(words);
                }
                ReadbackKind::GroupCounts => last_counts = Some(words),
                ReadbackKind::Layers => pending_layers = words,
                ReadbackKind::Triangles { group_size } => {
                    // Keep only the used slots of each group, in order.
                    let used: Vec<u32> = match last_counts.take() {
                        Some(counts) if group_size > 1 || !counts.is_empty() => words
                            .chunks_exact(4 * group_size as usize)
                            .zip(counts.chunks_exact(4))
                            .flat_map(|(slots, count)| {
                                slots[..4 * (count[3].min(group_size) as usize)].to_vec()
                            })
                            .collect(),
                        _ => words,
                    };
                    pending_triangles = Some(used);
                }
                ReadbackKind::Vertices(stride) => {
                    let triangles = pending_triangles.take().unwrap_or_default();
                    let vertex = |index: u32| -> Option<&[u32]> {
                        let start = index as usize * stride as usize;
                        words.get(start..start + stride as usize)
                    };
                    for triangle in triangles.chunks_exact(4) {
                        if triangle[0] == UNUSED {
                            continue;
                        }
                        let layer = triangle[3] as i32;
                        if (0..6).contains(&layer) {
                            report.triangles_per_layer[layer as usize] += 1;
                        } else {
                            report.out_of_range_layers += 1;
                        }
                        let corners: Vec<&[u32]> = triangle[..3]
                            .iter()
                            .filter_map(|&i| vertex(i & !generate::CULLED))
                            .collect();
                        let layers: Vec<u32> = triangle[..3]
                            .iter()
                            .filter_map(|&i| {
                                pending_layers
                                    .get((i & !generate::CULLED) as usize)
                                    .copied()
                            })
                            .collect();
                        if layers.windows(2).any(|w| w[0] != w[1]) {
                            report.mixed_layer_primitives += 1;
                        }
                        for corner in &corners {
                            if corner[..4].iter().any(|&w| !f32::from_bits(w).is_finite()) {
                                report.non_finite_positions += 1;
                            }
                        }
                        if corners.len() == 3 {
                            let position = |v: &[u32]| [0, 1, 2, 3].map(|i| f32::from_bits(v[i]));
                            report.triangles.push(EmittedTriangle {
                                layer,
                                positions: [
                                    position(corners[0]),
                                    position(corners[1]),
                                    position(corners[2]),
                                ],
                            });
                        }
                    }
                }
            }
        }
        report
    }
}
