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
//!
//! The parts: `stage` compiles the stages (`Primitives` says which one makes the
//! triangles: the geometry shader or primitive assembly), `plan` sizes the chunks and
//! their scratch buffers, `encode` records an update, one method per step, and `inspect`
//! reads an inspected update back into an [`EmissionReport`]; `generate` writes the GLSL
//! of the generated stages and `record` lays out what a stage hands the next; `bindings`
//! (each stage's group 1) and `dispatch` (its uniform) are what the GLSL, the pipeline
//! layouts and the bind groups are all made from.

mod bindings;
mod dispatch;
mod encode;
pub mod generate;
mod inspect;
mod plan;
pub mod record;
mod stage;

use std::collections::HashMap;

use crate::frontend::declarations::Direction;
use crate::frontend::geometry::GeometryLayout;
use crate::frontend::{CompiledShader, ParsedShader};

use super::device::Gpu;
use super::program::{link, BoundTexture, ProgramError, Values};
use super::scene::GpuMesh;
use generate::VertexCodes;
pub use inspect::{EmissionReport, EmittedTriangle, Readback};
use record::Record;
pub(crate) use stage::Compaction;
use stage::{ComputeStage, Raster, Variants, VertexPart};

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
    /// The program draws into framebuffers that are not layered (main views): OpenGL then
    /// ignores the `gl_Layer` a geometry shader writes, so every emitted triangle goes to
    /// layer 0.
    pub single_layer: bool,
    /// Which updates the program runs: only their variants of the generated stages are
    /// compiled (each is a pipeline of the student's shader).
    pub updates: Updates,
}

/// The updates a program runs (see [`Tuning::updates`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Updates {
    /// Plain updates (timed, or drawn only) and inspected ones (reported on).
    #[default]
    Both,
    /// Plain updates only: a program whose draws are never reported on.
    Plain,
    /// Inspected updates only: a grading that does not time the method.
    Inspected,
}

impl Tuning {
    /// For many updates of large scenes.
    pub fn throughput() -> Tuning {
        Tuning {
            unroll_loops: true,
            leave_out_pass_through: true,
            single_layer: false,
            updates: Updates::Both,
        }
    }
}

/// One draw through the emulated stages.
pub struct EmulatedDraw<'a> {
    pub mesh: &'a GpuMesh,
    pub values: Values,
    pub textures: HashMap<&'static str, BoundTexture<'a>>,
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
    primitives: Primitives,
    /// The code words the vertex stage writes for primitive assembly.
    vertex_codes: VertexCodes,
    /// One vertex-stage thread runs every instance of its vertex.
    vertex_fused: bool,
    compaction: std::sync::Arc<Compaction>,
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
}

/// What makes the triangles between the vertex stage and the compaction: the student's
/// geometry shader as compute, or, without one, primitive assembly straight from the vertex
/// records.
enum Primitives {
    /// The geometry shader as compute, in the variants its updates run (see [`Tuning::updates`]).
    Geometry {
        variants: Variants,
        layout: GeometryLayout,
        /// The record the stage writes, which the rasters read.
        record: Record,
        /// One thread runs all GS invocations of its primitive (see
        /// `generate::geometry_stage`).
        fused: bool,
    },
    /// Primitive assembly, in the variants its updates run.
    Assembly(Variants),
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
        let fragment_reads: Vec<String> = fragments.iter().flat_map(|f| stage::reads(f)).collect();
        let vertex_readers = match geometry {
            Some(geometry) => stage::reads(geometry),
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
        let primitives = match geometry {
            Some(geometry) => {
                let (primitives, inspected) = stage::geometry_part(
                    gpu,
                    label,
                    geometry,
                    (&plans[1], tuning),
                    record,
                    &fragment_reads,
                )?;
                shaders.push(inspected);
                primitives
            }
            None => stage::assembly_part(gpu, label, record, vertex_part.codes, tuning.updates)?,
        };
        // The rasters read the records of the stage before them.
        let raster_record = match &primitives {
            Primitives::Geometry { record, .. } => record,
            Primitives::Assembly(_) => record,
        };
        let raster_layout1 = stage::raster_layout(gpu, label);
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
                raster_record,
                &raster_layout1,
                samples,
            )?;
            rasters.push(raster);
            shaders.push(compiled);
        }
        let raster_stride = raster_record.stride;
        Ok(EmulatedProgram {
            label: label.to_owned(),
            shaders,
            instances,
            samples,
            vertex: vertex_part.stage,
            raster_stride,
            vertex_record: vertex_part.record,
            primitives,
            vertex_codes: vertex_part.codes,
            vertex_fused: vertex_part.fused,
            compaction: Compaction::shared(gpu)?,
            rasters,
            raster_layout1,
            chunk_limit: None,
            assembled: None,
        })
    }
}
