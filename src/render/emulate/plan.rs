//! The chunk plan: how many input primitives go through the geometry stage (or primitive
//! assembly), the compaction and the rasters at once, so that no buffer exceeds the
//! device's storage-binding limit, and the scratch buffers a chunk writes.

use crate::frontend::geometry::GeometryLayout;

use super::super::device::Gpu;
use super::super::program::BindError;
use super::generate::{self, VertexCodes, WORKGROUP};
use super::stage::Variants;
use super::{EmulatedDraw, EmulatedProgram, Primitives};

/// The scratch one chunk of a draw that needs several may take: a 1M-triangle scene's
/// updates stay within 512 MiB resident (docs/performance.md).
const SEVERAL_CHUNKS_BYTES: u64 = 64 << 20;
/// How a group of instances of a draw is cut into chunks of primitives, with the chunk's
/// scratch buffers (see [`EmulatedProgram::chunk_plan`]).
pub(super) struct ChunkPlan<'a> {
    /// Primitives per chunk, and in the group.
    pub(super) chunk: u64,
    pub(super) total_primitives: u64,
    /// Packed assembly's ranges per instance and groups in all.
    pub(super) ranges: u64,
    pub(super) packed_groups: u64,
    /// Whether packed assembly takes the whole draw in one chunk.
    pub(super) packs: bool,
    /// The program's stage that makes the chunk's triangles, with its buffers.
    pub(super) stage: ChunkStage<'a>,
    pub(super) triangles: wgpu::Buffer,
    pub(super) counts: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) arguments: wgpu::Buffer,
    pub(super) assembly_counts: wgpu::Buffer,
}

/// A program's [`Primitives`] as a chunk runs them, with the geometry stage's buffers.
pub(super) enum ChunkStage<'a> {
    Geometry {
        variants: &'a Variants,
        layout: &'a GeometryLayout,
        /// The geometry stage's vertices and counts.
        vertices: wgpu::Buffer,
        counts: wgpu::Buffer,
        /// The emitted vertices' layers, which only an inspected stage writes.
        layers: Option<wgpu::Buffer>,
    },
    Assembly(&'a Variants),
}

impl EmulatedProgram {
    /// GS invocations one geometry-stage thread runs.
    pub(super) fn invocations_per_thread(&self) -> u64 {
        match &self.primitives {
            Primitives::Geometry {
                layout,
                fused: true,
                ..
            } => u64::from(layout.invocations),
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
    pub(super) fn group_size(&self, inspect: bool) -> u64 {
        match &self.primitives {
            Primitives::Geometry { layout, .. } => {
                self.invocations_per_group(inspect) * u64::from(layout.max_triangles())
            }
            Primitives::Assembly(_) => u64::from(generate::ASSEMBLY_RANGE),
        }
    }

    /// Indices per input primitive: the geometry shader's input (1 for `points`), else 3.
    pub(super) fn corners(&self) -> u32 {
        match &self.primitives {
            Primitives::Geometry { layout, .. } => layout.input.vertex_count(),
            Primitives::Assembly(_) => 3,
        }
    }

    /// Slot groups for `primitives` input primitives (per instance).
    pub(super) fn groups(&self, primitives: u64, inspect: bool) -> u64 {
        match &self.primitives {
            Primitives::Geometry { layout, .. } => {
                primitives * u64::from(layout.invocations) / self.invocations_per_group(inspect)
            }
            Primitives::Assembly(_) => primitives.div_ceil(u64::from(generate::ASSEMBLY_RANGE)),
        }
    }

    /// Triangle slots produced per input primitive (per instance).
    fn slots_per_primitive(&self) -> u64 {
        match &self.primitives {
            Primitives::Geometry { layout, .. } => {
                u64::from(layout.invocations) * u64::from(layout.max_triangles())
            }
            Primitives::Assembly(_) => 1,
        }
    }

    /// Bytes of output buffers per input primitive, for sizing the chunks.
    fn bytes_per_primitive(&self) -> u64 {
        match &self.primitives {
            Primitives::Geometry { layout, record, .. } => {
                let invocations = u64::from(layout.invocations);
                invocations * u64::from(layout.max_vertices) * u64::from(record.stride) * 4
                    + self.slots_per_primitive() * 16
            }
            Primitives::Assembly(_) => 16,
        }
    }

    /// GS invocations per input primitive (1 without a geometry shader).
    fn invocations(&self) -> u64 {
        match &self.primitives {
            Primitives::Geometry { layout, .. } => u64::from(layout.invocations),
            Primitives::Assembly(_) => 1,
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

    /// Instances of `draw` per group: instances are processed in groups whose vertex
    /// records fit one binding (each instance's primitives read only that instance's
    /// vertices), and the vertex stage dispatches a group's instances in y.
    pub(super) fn instance_group(
        &self,
        gpu: &Gpu,
        draw: &EmulatedDraw<'_>,
        binding_limit: u64,
    ) -> Result<u32, BindError> {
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
        Ok((binding_limit / instance_bytes.max(1))
            .min(u64::from(gpu.limits.max_compute_workgroups_per_dimension))
            .clamp(1, u64::from(self.instances)) as u32)
    }

    /// A scratch buffer of at least `size` bytes, reused from earlier updates (of any
    /// program on the device) when one is big enough. Every scratch buffer can be copied
    /// from, for inspection.
    fn scratch(
        &self,
        gpu: &Gpu,
        label: &'static str,
        size: u64,
        extra: wgpu::BufferUsages,
    ) -> wgpu::Buffer {
        let size = size.max(16).next_multiple_of(16);
        let mut cache = gpu.scratch.lock().unwrap_or_else(|e| e.into_inner());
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

    /// How a group of instances of a draw goes in chunks of primitives, and the chunk's
    /// scratch buffers (allocated once and reused, so memory stays bounded by one chunk).
    pub(super) fn chunk_plan(
        &self,
        gpu: &Gpu,
        (primitives, instances): (u64, u32),
        inspect: bool,
        binding_limit: u64,
    ) -> ChunkPlan<'_> {
        let max_threads =
            u64::from(gpu.limits.max_compute_workgroups_per_dimension) * u64::from(WORKGROUP);
        let total_primitives = primitives * u64::from(instances);
        // A chunk's threads fit one dispatch: one per GS invocation (or per primitive,
        // fused), or one per range of primitives in primitive assembly.
        let primitives_per_dispatch = match &self.primitives {
            Primitives::Geometry { .. } => {
                max_threads * self.invocations_per_thread() / self.invocations()
            }
            Primitives::Assembly(_) => max_threads * u64::from(generate::ASSEMBLY_RANGE),
        };
        // A draw that fits one chunk takes it whole (fastest); one that needs several anyway
        // goes in chunks of at most SEVERAL_CHUNKS_BYTES of scratch, so that a large
        // scene's memory stays bounded.
        let one_chunk = self.chunk_primitives(gpu);
        let per_chunk = if total_primitives > one_chunk && self.chunk_limit.is_none() {
            (SEVERAL_CHUNKS_BYTES / self.bytes_per_primitive().max(1)).clamp(1, one_chunk)
        } else {
            one_chunk
        };
        let chunk = per_chunk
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
        let stage = self.chunk_stage(gpu, chunk * self.invocations(), inspect);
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
            stage,
            triangles,
            counts,
            indices,
            arguments,
            assembly_counts,
        }
    }

    /// The program's stage for a chunk of `chunk_invocations` GS invocations, with the
    /// geometry stage's scratch buffers.
    fn chunk_stage(&self, gpu: &Gpu, chunk_invocations: u64, inspect: bool) -> ChunkStage<'_> {
        let (variants, layout, record) = match &self.primitives {
            Primitives::Geometry {
                variants,
                layout,
                record,
                ..
            } => (variants, layout, record),
            Primitives::Assembly(variants) => return ChunkStage::Assembly(variants),
        };
        let vertices = self.scratch(
            gpu,
            "gs vertices",
            chunk_invocations * u64::from(layout.max_vertices) * u64::from(record.stride) * 4,
            wgpu::BufferUsages::empty(),
        );
        let counts = self.scratch(
            gpu,
            "gs counts",
            chunk_invocations * 16,
            wgpu::BufferUsages::empty(),
        );
        // An inspected geometry stage also writes every emitted vertex's layer.
        let layers = inspect.then(|| {
            self.scratch(
                gpu,
                "gs layers",
                chunk_invocations * u64::from(layout.max_vertices) * 4,
                wgpu::BufferUsages::empty(),
            )
        });
        ChunkStage::Geometry {
            variants,
            layout,
            vertices,
            counts,
            layers,
        }
    }

    /// The scratch buffers the vertex stage writes for `vertices` vertices of `draw`: the
    /// records and, where primitive assembly reads them, the code words and the layers.
    pub(super) fn vertex_buffers(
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
}
