//! Recording an update: the vertex shader over each group of instances, then each chunk of
//! primitives through the geometry stage (or primitive assembly), the inspected read-backs,
//! the compaction and the rasters, one method per step.

use wgpu::util::DeviceExt;

use crate::frontend::geometry::GeometryLayout;

use super::super::clock::StageClock;
use super::super::device::Gpu;
use super::super::passes;
use super::super::program::{bind_group, BindError};
use super::super::target::Target;
use super::bindings::{
    self, AssemblyGroup, CompactionGroup, GeometryGroup, RasterGroup, VertexGroup,
};
use super::dispatch::{AssemblyDispatch, CompactionDispatch, GeometryDispatch, VertexDispatch};
use super::generate::{self, VertexCodes, WORKGROUP};
use super::inspect::{Readback, ReadbackKind};
use super::plan::{ChunkPlan, ChunkStage};
use super::stage::{ComputeStage, Variants};
use super::{EmissionReport, EmulatedDraw, EmulatedProgram};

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

/// What a chunk's geometry stage or primitive assembly leaves for the compaction and the
/// rasters.
struct Emitted<'b> {
    /// The vertex records the triangle slots index: the geometry stage's, or the vertex
    /// stage's.
    vertices: &'b wgpu::Buffer,
    /// Each group's counts: the last says how many of its slots are used, the first three
    /// hold a plain update's packed per-layer counts.
    group_counts: &'b wgpu::Buffer,
    groups: u64,
    /// Whether the compaction counts by walking the slots (an inspected update's groups,
    /// and those assembled from the records, carry no packed per-layer counts).
    walk_slots: bool,
    /// The emitted vertices' layers, for an inspected update.
    layers: Option<&'b wgpu::Buffer>,
}

impl EmulatedProgram {
    /// A dispatch's uniform (see [`super::dispatch`]).
    fn uniform<T: bytemuck::Pod>(gpu: &Gpu, value: &T) -> wgpu::Buffer {
        gpu.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("emulation dispatch"),
                contents: bytemuck::bytes_of(value),
                usage: wgpu::BufferUsages::UNIFORM,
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
            let group = self.instance_group(gpu, draw, binding_limit)?;
            for instance_base in (0..self.instances).step_by(group as usize) {
                let instances = (instance_base, group.min(self.instances - instance_base));
                self.encode_instances(
                    gpu,
                    encoder,
                    (draw, targets, inspect),
                    instances,
                    binding_limit,
                    (&mut readbacks, cleared.as_mut_slice()),
                    &mut mark,
                )?;
            }
        }
        // Layers no pass drew into (no draws, or empty meshes) are still cleared.
        for (target, cleared) in targets.iter().zip(&cleared) {
            let layers = 0..target.layers.min(6);
            for layer in layers.filter(|&layer| !cleared[layer as usize]) {
                passes::encode_layer(gpu, encoder, target, layer, &[])?;
                mark(encoder, "clear");
            }
        }
        Ok(readbacks)
    }

    /// One group of instances of `draw` (`instances` from `instance_base`): 1. the vertex
    /// shader, then its primitives in chunks (see [`EmulatedProgram::encode_chunk`]).
    #[allow(clippy::too_many_arguments)]
    fn encode_instances(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (draw, targets, inspect): (&EmulatedDraw<'_>, &[&Target], bool),
        (instance_base, instances): (u32, u32),
        binding_limit: u64,
        (readbacks, cleared): (&mut Vec<Readback>, &mut [[bool; 6]]),
        mark: &mut dyn FnMut(&mut wgpu::CommandEncoder, &'static str),
    ) -> Result<(), BindError> {
        let vertices = u64::from(draw.mesh.vertex_count) * u64::from(instances);
        let primitives = u64::from(draw.mesh.index_count / self.corners());
        let (vertex_records, vertex_codes, vertex_layers) =
            self.vertex_buffers(gpu, draw, vertices);
        // 1. The vertex shader, in dispatches the device can take.
        self.encode_vertices(
            gpu,
            encoder,
            draw,
            (instance_base, instances),
            (
                &vertex_records,
                vertex_codes.as_ref(),
                vertex_layers.as_ref(),
            ),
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
                layout: &self.compaction.count.layout0,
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
            self.encode_chunk(
                gpu,
                encoder,
                (draw, targets, inspect),
                (&plan, range),
                &group,
                (&mut *readbacks, &mut *cleared),
                &mut *mark,
            )?;
            first += range.count;
        }
        Ok(())
    }

    /// The vertex shader over one group of instances of `draw`, writing `buffers`: the
    /// records and, where the program has them, the vertices' code words and layers.
    fn encode_vertices(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        draw: &EmulatedDraw<'_>,
        (instance_base, instances): (u32, u32),
        (records, codes, layers): (&wgpu::Buffer, Option<&wgpu::Buffer>, Option<&wgpu::Buffer>),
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
                &VertexDispatch {
                    vertex_count: draw.mesh.vertex_count,
                    instance_count: instances,
                    first: first as u32,
                    instance_base,
                },
            );
            let group = VertexGroup {
                mesh: &draw.mesh.vertices,
                records,
                dispatch: &uniform,
                codes,
                layers,
            };
            let group1 = bindings::bind(gpu, &self.vertex.layout1, group.numbered());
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

    /// One chunk of a group of instances: the geometry stage (or primitive assembly), the
    /// inspected read-backs, the compaction and the rasters into `targets`.
    #[allow(clippy::too_many_arguments)]
    fn encode_chunk(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (draw, targets, inspect): (&EmulatedDraw<'_>, &[&Target], bool),
        (plan, range): (&ChunkPlan<'_>, PrimitiveRange),
        group: &GroupBuffers,
        (readbacks, cleared): (&mut Vec<Readback>, &mut [[bool; 6]]),
        mark: &mut dyn FnMut(&mut wgpu::CommandEncoder, &'static str),
    ) -> Result<(), BindError> {
        let slots = self.groups(range.count, inspect) * self.group_size(inspect);
        let emitted = match &plan.stage {
            ChunkStage::Geometry {
                variants,
                layout,
                vertices,
                counts,
                layers,
            } => {
                let buffers = [&group.records, vertices, &plan.triangles, counts];
                let copied = self.encode_geometry(
                    gpu,
                    encoder,
                    draw,
                    (variants.get(inspect), layout),
                    range,
                    buffers,
                    layers.as_ref(),
                )?;
                mark(encoder, "geometry");
                readbacks.extend(copied.filter(|_| inspect));
                Emitted {
                    vertices,
                    group_counts: counts,
                    groups: self.groups(range.count, inspect),
                    walk_slots: inspect,
                    layers: layers.as_ref(),
                }
            }
            ChunkStage::Assembly(variants) => {
                let emitted = self.encode_assembly(
                    gpu,
                    encoder,
                    (draw, inspect),
                    (plan, range),
                    group,
                    variants,
                );
                mark(encoder, "assembly");
                if inspect {
                    readbacks.push(Readback::copy(
                        gpu,
                        encoder,
                        ReadbackKind::GroupCounts,
                        &plan.assembly_counts,
                        emitted.groups * 16,
                    ));
                }
                emitted
            }
        };
        if inspect {
            let layers = emitted
                .layers
                .expect("an inspected update keeps its vertices' layers");
            readbacks.extend(self.inspected(
                gpu,
                encoder,
                (&plan.triangles, slots),
                layers,
                emitted.vertices,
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
            [&plan.triangles, emitted.group_counts, &plan.counts],
            faces,
            (emitted.groups, emitted.walk_slots, inspect),
        );
        mark(encoder, "compaction");
        self.encode_rasters(
            gpu,
            encoder,
            (targets, &group.raster_groups, cleared),
            emitted.vertices,
            faces,
        );
        mark(encoder, "raster");
        Ok(())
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
            &GeometryDispatch {
                primitive_count: range.primitives as u32,
                instance_count: range.instances,
                vertex_count: draw.mesh.vertex_count,
                first: first_invocation as u32,
                total: (first_invocation + invocations) as u32,
                invocations: layout.invocations,
                ..Default::default()
            },
        );
        let group0 = bind_group(
            gpu,
            &self.label,
            &stage.layout0,
            &stage.slots0,
            &draw.values,
            &draw.textures,
        )?;
        let group = GeometryGroup {
            records: vertex_records,
            indices: &draw.mesh.indices,
            vertices: gs_vertices,
            triangles,
            counts: gs_counts,
            dispatch: &uniform,
            layers: gs_layers,
        };
        let group1 = bindings::bind(gpu, &stage.layout1, group.numbered());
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

    /// Primitive assembly of a chunk's `range` of `draw`, into the plan's triangle slots and
    /// group counts: a plain update from the vertices' code words, packed ones covering the
    /// whole draw in one dispatch; an inspected update, or packed codes in chunks, from the
    /// records.
    fn encode_assembly<'b>(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (draw, inspect): (&EmulatedDraw<'_>, bool),
        (plan, range): (&'b ChunkPlan<'_>, PrimitiveRange),
        group: &'b GroupBuffers,
        variants: &Variants,
    ) -> Emitted<'b> {
        // Packed codes cover the whole draw in one dispatch; a draw
        // in chunks is assembled from the records, as inspected.
        let packed = plan.packs && !inspect;
        let from_records = inspect || (self.vertex_codes == VertexCodes::Packed && !packed);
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
        let uniform = Self::uniform(
            gpu,
            &AssemblyDispatch {
                primitive_count: range.primitives as u32,
                instance_count: range.instances,
                vertex_count: draw.mesh.vertex_count,
                first: range.first as u32,
                total: (range.first + range.count) as u32,
                ..Default::default()
            },
        );
        let bound = AssemblyGroup {
            vertices,
            indices: &draw.mesh.indices,
            triangles: &plan.triangles,
            group_counts: &plan.assembly_counts,
            dispatch: &uniform,
            layers,
        };
        let stage = variants.get(from_records);
        let group1 = bindings::bind(gpu, &stage.layout1, bound.numbered());
        let mut pass = encoder.begin_compute_pass(&Default::default());
        Self::dispatch(&mut pass, stage, &group.empty, &group1, threads);
        drop(pass);
        Emitted {
            vertices: &group.records,
            group_counts: &plan.assembly_counts,
            groups,
            walk_slots: from_records,
            layers: group.layers.as_ref(),
        }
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
            &CompactionDispatch {
                group_count: groups as u32,
                thread_count: chunk_threads as u32,
                group_size: self.group_size(inspect) as u32,
                ..Default::default()
            },
        );
        let mut pass = encoder.begin_compute_pass(&Default::default());
        let compaction = &self.compaction;
        let count = if walk_slots {
            &compaction.count
        } else {
            &compaction.count_packed
        };
        // The scan runs one thread per layer.
        let phases = [
            (count, chunk_threads),
            (&compaction.scan, 6),
            (&compaction.scatter, chunk_threads),
        ];
        for (stage, phase_threads) in phases {
            let group = CompactionGroup {
                slots: triangles,
                group_counts,
                counts,
                indices: faces.indices,
                arguments: faces.arguments,
                dispatch: &compaction_uniform,
            };
            let group1 = bindings::bind(gpu, &stage.layout1, group.numbered());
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
        let group = RasterGroup {
            records: vertex_source,
        };
        let group1 = bindings::bind(gpu, &self.raster_layout1, group.numbered());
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
}
