//! The stages the emulation compiles: the vertex shader and the geometry shader as compute
//! (or primitive assembly in the geometry shader's place), the compaction's passes, and
//! the pass-through rasteriser in front of each fragment shader.

use std::collections::BTreeMap;

use crate::frontend::declarations::Direction;
use crate::frontend::geometry::{InputPrimitive, OutputPrimitive};
use crate::frontend::{
    CompiledShader, Diagnostic, Diagnostics, FrontendError, ParsedShader, StageForm,
};

use super::super::device::Gpu;
use super::super::program::{
    collect_slots, layout_for, render_pipeline, shader_module, ProgramError, Slot,
};
use super::bindings::{self, AssemblyInput};
use super::generate::{self, VertexCodes};
use super::record::Record;
use super::{Primitives, Tuning, Updates};

/// A compute pipeline with the student's resources in group 0.
pub(super) struct ComputeStage {
    pub(super) pipeline: wgpu::ComputePipeline,
    pub(super) layout0: wgpu::BindGroupLayout,
    pub(super) slots0: BTreeMap<u32, Slot>,
    pub(super) layout1: wgpu::BindGroupLayout,
}

/// A generated stage compiled twice: for a plain update, and for an inspected one that
/// also writes everything the report reads. Whether to write it is a constant of each
/// variant rather than a uniform: a CPU driver runs both sides of every branch with lanes
/// masked off, so a store behind a uniform `false` still costs a loop over every lane.
pub(super) struct Variants {
    plain: Option<ComputeStage>,
    inspect: Option<ComputeStage>,
}

impl Variants {
    /// The variants `updates` runs, the plain one first, from `variant(inspect)`.
    fn build(
        updates: Updates,
        mut variant: impl FnMut(bool) -> Result<ComputeStage, ProgramError>,
    ) -> Result<Variants, ProgramError> {
        let plain = match updates {
            Updates::Both | Updates::Plain => Some(variant(false)?),
            Updates::Inspected => None,
        };
        let inspect = match updates {
            Updates::Both | Updates::Inspected => Some(variant(true)?),
            Updates::Plain => None,
        };
        Ok(Variants { plain, inspect })
    }

    pub(super) fn get(&self, inspect: bool) -> &ComputeStage {
        let (stage, which) = if inspect {
            (&self.inspect, "inspected")
        } else {
            (&self.plain, "plain")
        };
        stage.as_ref().unwrap_or_else(|| {
            panic!("a program built without {which} updates (Tuning::updates) ran one")
        })
    }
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
        bindings: Vec<(u32, bindings::Slot)>,
    ) -> Result<ComputeStage, ProgramError> {
        ComputeStage::new(gpu, label, Some(shader), &shader.module, bindings)
    }

    fn new(
        gpu: &Gpu,
        label: &str,
        shader: Option<&CompiledShader>,
        module: &naga::Module,
        bindings: Vec<(u32, bindings::Slot)>,
    ) -> Result<ComputeStage, ProgramError> {
        let (slots0, stages) = match shader {
            Some(shader) => collect_slots(&[(&shader.reflection, wgpu::ShaderStages::COMPUTE)]),
            None => (BTreeMap::new(), BTreeMap::new()),
        };
        let layout0 = layout_for(gpu, label, &slots0, &stages);
        let layout1 = bindings::layout(gpu, label, bindings, wgpu::ShaderStages::COMPUTE);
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
    let module = crate::frontend::naga_ir::parse(&naga::front::glsl::Options::from(stage), text)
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

/// One fragment shader behind the pass-through rasteriser that draws the records.
pub(super) struct Raster {
    pub(super) pipeline: wgpu::RenderPipeline,
    pub(super) layout0: wgpu::BindGroupLayout,
    pub(super) slots0: BTreeMap<u32, Slot>,
}

impl Raster {
    /// The rasteriser of `fragment`, reading `record`s (bound in group 1 by `layout1`).
    pub(super) fn build(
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

fn unsupported(file: &crate::frontend::SourceFile, message: String) -> ProgramError {
    ProgramError::Shader(FrontendError::Invalid(Diagnostics {
        file: file.clone(),
        items: vec![Diagnostic::error(message)],
    }))
}

/// A varying OpenGL passes between stages but the emulated stages cannot carry (e.g. an
/// array of arrays, or a struct or matrix for the fragment shader): the grader's
/// limitation, not the student's mistake.
fn cannot_carry(file: &crate::frontend::SourceFile, message: String) -> ProgramError {
    ProgramError::Shader(FrontendError::Unsupported(Diagnostics {
        file: file.clone(),
        items: vec![Diagnostic::error(message)],
    }))
}

/// Refuses a record for the rasteriser with an array, a matrix or a struct in it: the
/// rasteriser hands the fragment shader its inputs as vertex outputs, scalars and vectors.
fn to_the_rasteriser(
    file: &crate::frontend::SourceFile,
    record: &Record,
) -> Result<(), ProgramError> {
    match record.compound() {
        Some(field) => Err(cannot_carry(
            file,
            format!(
                "`{}`: only scalars and vectors pass from the emulated stages to the fragment shader",
                field.key
            ),
        )),
        None => Ok(()),
    }
}

/// Refuses a geometry shader's input that is an array of arrays after its name (`in float
/// uv[][2];`, or a member of `in B { ... } b[][2];`) of a record field: the dimensions past
/// the per-vertex one have no place in the variable the stage declares for it (a block
/// member's own go with its type, and pass).
fn loose_arrays_of_arrays(
    geometry: &ParsedShader,
    vertex_record: &Record,
) -> Result<(), ProgramError> {
    let input = geometry.declarations.varyings(Direction::In).find(|input| {
        dimensions(&input.array_text) > 1 && vertex_record.field(&input.key).is_some()
    });
    match input {
        Some(input) => Err(cannot_carry(
            &geometry.file,
            format!(
                "`{}`: arrays of arrays between stages are not supported by the emulated stages (an array member of an input block is)",
                input.key
            ),
        )),
        None => Ok(()),
    }
}

/// The dimensions of an array part as written (`[][N]` has two).
fn dimensions(array_text: &str) -> usize {
    let mut depth = 0usize;
    let mut count = 0;
    for c in array_text.chars() {
        match c {
            '[' => {
                count += usize::from(depth == 0);
                depth += 1;
            }
            ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    count
}

/// The keys of the varyings a stage reads.
pub(super) fn reads(shader: &ParsedShader) -> Vec<String> {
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
pub(super) struct VertexPart {
    pub(super) stage: ComputeStage,
    pub(super) compiled: CompiledShader,
    pub(super) record: Record,
    pub(super) codes: VertexCodes,
    /// One thread runs every instance of its vertex.
    pub(super) fused: bool,
}

impl VertexPart {
    /// `readers`: what the next stage reads; `(instances, has_geometry, layer_from)` as
    /// [`EmulatedProgram::build`](super::EmulatedProgram::build) has them.
    pub(super) fn build(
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
        if !has_geometry {
            to_the_rasteriser(&vertex.file, &record)?;
        }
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
        let stage = ComputeStage::of_shader(
            gpu,
            &format!("{label} vertex"),
            &compiled,
            bindings::vertex_slots(codes).numbered(),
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

/// The geometry shader as compute, in the variants its updates run: [`Primitives::Geometry`], the record it
/// writes carrying what `fragment_reads` names, and the inspected variant's compiled shader
/// (for the report).
pub(super) fn geometry_part(
    gpu: &Gpu,
    label: &str,
    geometry: &ParsedShader,
    (plan, tuning): (&crate::frontend::LinkPlan, Tuning),
    vertex_record: &Record,
    fragment_reads: &[String],
) -> Result<(Primitives, CompiledShader), ProgramError> {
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
    to_the_rasteriser(&geometry.file, &record)?;
    loose_arrays_of_arrays(geometry, vertex_record)?;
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
            (inspect, fused, tuning.single_layer),
        );
        let compiled = geometry.compile(plan, &emulated_form(tuning, text))?;
        let stage = ComputeStage::of_shader(
            gpu,
            &format!("{label} geometry"),
            &compiled,
            bindings::geometry_slots(inspect).numbered(),
        )?;
        // The report shows the inspected variant where there is one.
        if inspect || inspected.is_none() {
            inspected = Some(compiled);
        }
        Ok(stage)
    };
    let variants = Variants::build(tuning.updates, variant)?;
    let inspected = inspected.expect("a variant is built");
    let primitives = Primitives::Geometry {
        variants,
        layout,
        record,
        fused,
    };
    Ok((primitives, inspected))
}

/// Primitive assembly straight from the vertex records, in the variants `updates` runs (a
/// plain update of packed codes in chunks runs the records' variant too).
pub(super) fn assembly_part(
    gpu: &Gpu,
    label: &str,
    vertex_record: &Record,
    codes: VertexCodes,
    updates: Updates,
) -> Result<Primitives, ProgramError> {
    let updates = match updates {
        Updates::Plain => Updates::Both,
        other => other,
    };
    let variants = Variants::build(
        updates,
        |inspect: bool| -> Result<ComputeStage, ProgramError> {
            let input = match (inspect, codes) {
                (true, _) => AssemblyInput::Records,
                (false, VertexCodes::Packed) => AssemblyInput::PackedCodes,
                (false, _) => AssemblyInput::Codes,
            };
            let text = generate::assembly_shader(vertex_record, input);
            let module = generated_module(naga::ShaderStage::Compute, &text, "primitive assembly")?;
            ComputeStage::new(
                gpu,
                &format!("{label} assembly"),
                None,
                &module,
                bindings::assembly_slots(input).numbered(),
            )
        },
    )?;
    Ok(Primitives::Assembly(variants))
}

/// The compaction's passes (see `generate::compaction_shader`), which turn a chunk's
/// triangle slots into each face's run of indices, in GL's order, and its indirect draw.
pub(crate) struct Compaction {
    /// Counts each thread's triangles per layer by walking its groups' slots (an inspected
    /// update's, or one whose groups carry no packed per-layer counts).
    pub(super) count: ComputeStage,
    /// Turns the counts into offsets and writes each layer's indexed indirect draw.
    pub(super) scan: ComputeStage,
    /// Writes each thread's triangles' indices at its offsets in their layers' runs.
    pub(super) scatter: ComputeStage,
    /// The count of a plain update, which reads the groups' packed per-layer counts
    /// instead of their triangles.
    pub(super) count_packed: ComputeStage,
}

impl Compaction {
    /// The device's compaction, compiled on first use.
    pub(super) fn shared(gpu: &Gpu) -> Result<std::sync::Arc<Compaction>, ProgramError> {
        if let Some(shared) = gpu.compaction.get() {
            return Ok(shared.clone());
        }
        let built = std::sync::Arc::new(Compaction::build(gpu, "compaction")?);
        Ok(gpu.compaction.get_or_init(|| built).clone())
    }

    /// The four passes, compiled in the order count, scan, scatter, count_packed.
    pub(super) fn build(gpu: &Gpu, label: &str) -> Result<Compaction, ProgramError> {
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
                bindings::compaction_slots().numbered(),
            )
        };
        Ok(Compaction {
            count: stage("count")?,
            scan: stage("scan")?,
            scatter: stage("scatter")?,
            count_packed: stage("count_packed")?,
        })
    }
}

/// Group 1 of the rasters: the records they draw.
pub(super) fn raster_layout(gpu: &Gpu, label: &str) -> wgpu::BindGroupLayout {
    bindings::layout(
        gpu,
        label,
        bindings::raster_slots().numbered(),
        wgpu::ShaderStages::VERTEX,
    )
}

#[cfg(test)]
mod tests {
    use super::dimensions;

    #[test]
    fn dimensions_are_counted_at_the_top_level() {
        assert_eq!(dimensions(""), 0);
        assert_eq!(dimensions("[]"), 1);
        assert_eq!(dimensions("[][N]"), 2);
        assert_eq!(dimensions("[sizes[1]]"), 1);
    }
}
