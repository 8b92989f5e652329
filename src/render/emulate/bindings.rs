//! Group 1 of each generated stage, defined once: a struct per stage whose fields, in
//! order, are its bindings, a field's place being its binding number. The same struct
//! holds [`Slot`]s where the stage is generated (the GLSL it declares, and the layout its
//! pipeline is built with) and buffers where a dispatch binds them, so the declarations,
//! the layout and the bind groups cannot drift apart.

use super::super::device::Gpu;
use super::dispatch::{AssemblyDispatch, CompactionDispatch, GeometryDispatch, VertexDispatch};
use super::generate::VertexCodes;

/// How a stage may touch one of its buffers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Access {
    ReadOnly,
    ReadWrite,
    Uniform,
}

/// One binding as a generated stage declares it: its access and its block, as in
/// `_sg_MeshVertices { vec4 _sg_mesh[]; }`.
#[derive(Clone, Debug)]
pub(super) struct Slot {
    access: Access,
    block: &'static str,
}

impl Slot {
    pub(super) const fn read_only(block: &'static str) -> Slot {
        Slot {
            access: Access::ReadOnly,
            block,
        }
    }

    pub(super) const fn read_write(block: &'static str) -> Slot {
        Slot {
            access: Access::ReadWrite,
            block,
        }
    }

    /// A dispatch's uniform (see [`super::dispatch`]).
    pub(super) const fn uniform(block: &'static str) -> Slot {
        Slot {
            access: Access::Uniform,
            block,
        }
    }

    /// The GLSL declaration of this slot at `binding`.
    fn declare(&self, binding: u32) -> String {
        let (layout, qualifier) = match self.access {
            Access::ReadOnly => ("std430", "readonly buffer"),
            Access::ReadWrite => ("std430", "buffer"),
            Access::Uniform => ("std140", "uniform"),
        };
        format!(
            "layout({layout}, set = 1, binding = {binding}) {qualifier} {};",
            self.block
        )
    }
}

/// Defines a group's struct: its required bindings, then after `;` its optional ones. A
/// field's place in the list is its binding number, whether or not the optional ones
/// before it are present.
macro_rules! group_one {
    ($(#[$doc:meta])* $name:ident { $($field:ident),* $(; $($optional:ident),*)? }) => {
        $(#[$doc])*
        pub(super) struct $name<T> {
            $(pub(super) $field: T,)*
            $($(pub(super) $optional: Option<T>,)*)?
        }

        impl<T> $name<T> {
            /// The present bindings with their numbers, in order.
            pub(super) fn numbered(self) -> Vec<(u32, T)> {
                let mut present = Vec::new();
                let mut binding = 0u32;
                $(
                    present.push((binding, self.$field));
                    binding += 1;
                )*
                $($(
                    if let Some(value) = self.$optional {
                        present.push((binding, value));
                    }
                    binding += 1;
                )*)?
                let _ = binding;
                present
            }
        }
    };
}

group_one!(
    /// The vertex stage: it reads the mesh and writes the records; with code words (for
    /// primitive assembly) also each vertex's code and layer.
    VertexGroup { mesh, records, dispatch; codes, layers }
);

group_one!(
    /// The geometry stage: it reads the vertex records and the mesh's indices and writes
    /// its vertices, strip triangles and counts; an inspected one also each vertex's layer.
    GeometryGroup { records, indices, vertices, triangles, counts, dispatch; layers }
);

group_one!(
    /// Primitive assembly: it reads the vertices' code words (or records) and the mesh's
    /// indices and writes the triangle slots and the groups' counts; from the records, it
    /// also reads the vertices' layers.
    AssemblyGroup { vertices, indices, triangles, group_counts, dispatch; layers }
);

group_one!(
    /// Every pass of the compaction: the slots and the groups' counts it reads, the counts,
    /// each face's indices and indirect draws it writes.
    CompactionGroup { slots, group_counts, counts, indices, arguments, dispatch }
);

group_one!(
    /// The rasteriser in front of each fragment shader: the records it draws.
    RasterGroup { records }
);

/// The GLSL declarations of a group of slots, each followed by `separator`.
pub(super) fn declarations(group: Vec<(u32, Slot)>, separator: &str) -> String {
    group
        .iter()
        .map(|(binding, slot)| slot.declare(*binding) + separator)
        .collect()
}

/// The layout of a group of slots, visible to `visibility`.
pub(super) fn layout(
    gpu: &Gpu,
    label: &str,
    group: Vec<(u32, Slot)>,
    visibility: wgpu::ShaderStages,
) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = group
        .iter()
        .map(|(binding, slot)| wgpu::BindGroupLayoutEntry {
            binding: *binding,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: match slot.access {
                    Access::ReadOnly => wgpu::BufferBindingType::Storage { read_only: true },
                    Access::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
                    Access::Uniform => wgpu::BufferBindingType::Uniform,
                },
                has_dynamic_offset: false,
                min_binding_size: None,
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

/// A bind group of buffers laid out by `layout`.
pub(super) fn bind(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    group: Vec<(u32, &wgpu::Buffer)>,
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = group
        .iter()
        .map(|(binding, buffer)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout,
        entries: &entries,
    })
}

/// The vertex stage's slots.
pub(super) fn vertex_slots(codes: VertexCodes) -> VertexGroup<Slot> {
    let code_words = match codes {
        VertexCodes::None => None,
        VertexCodes::PerInstance => {
            Some(Slot::read_write("_sg_VertexCodes { uint _sg_vs_codes[]; }"))
        }
        VertexCodes::Packed => Some(Slot::read_write(
            "_sg_VertexCodes { uvec2 _sg_vs_codes[]; }",
        )),
    };
    VertexGroup {
        mesh: Slot::read_only("_sg_MeshVertices { vec4 _sg_mesh[]; }"),
        records: Slot::read_write("_sg_VertexRecords { vec4 _sg_vs_out[]; }"),
        dispatch: Slot::uniform(VertexDispatch::BLOCK),
        layers: code_words
            .as_ref()
            .map(|_| Slot::read_write("_sg_VertexLayers { uint _sg_vs_layers[]; }")),
        codes: code_words,
    }
}

/// The geometry stage's slots; an inspected one also keeps every emitted vertex's layer.
pub(super) fn geometry_slots(inspect: bool) -> GeometryGroup<Slot> {
    GeometryGroup {
        records: Slot::read_only("_sg_VertexRecords { vec4 _sg_vs_out[]; }"),
        indices: Slot::read_only("_sg_MeshIndices { uint _sg_indices[]; }"),
        vertices: Slot::read_write("_sg_GeometryVertices { vec4 _sg_gs_vertices[]; }"),
        triangles: Slot::read_write("_sg_GeometryTriangles { uvec4 _sg_gs_triangles[]; }"),
        counts: Slot::read_write("_sg_GeometryCounts { uvec4 _sg_gs_counts[]; }"),
        dispatch: Slot::uniform(GeometryDispatch::BLOCK),
        layers: inspect.then_some(Slot::read_write(
            "_sg_GeometryLayers { uint _sg_gs_layers[]; }",
        )),
    }
}

/// What primitive assembly reads its vertices from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum AssemblyInput {
    /// A code word per (instance, vertex).
    Codes,
    /// Six instances' code words packed per vertex.
    PackedCodes,
    /// The records themselves, and the vertices' layers.
    Records,
}

/// Primitive assembly's slots.
pub(super) fn assembly_slots(input: AssemblyInput) -> AssemblyGroup<Slot> {
    AssemblyGroup {
        vertices: match input {
            AssemblyInput::Codes => Slot::read_only("_sg_VertexCodes { uint _sg_vs_codes[]; }"),
            AssemblyInput::PackedCodes => {
                Slot::read_only("_sg_VertexCodes { uvec2 _sg_vs_codes[]; }")
            }
            AssemblyInput::Records => Slot::read_only("_sg_VertexRecords { vec4 _sg_vs_out[]; }"),
        },
        indices: Slot::read_only("_sg_MeshIndices { uint _sg_indices[]; }"),
        triangles: Slot::read_write("_sg_Triangles { uvec4 _sg_triangles[]; }"),
        group_counts: Slot::read_write("_sg_GroupCounts { uvec4 _sg_group_counts[]; }"),
        dispatch: Slot::uniform(AssemblyDispatch::BLOCK),
        layers: (input == AssemblyInput::Records).then_some(Slot::read_only(
            "_sg_VertexLayers { uint _sg_vs_layers[]; }",
        )),
    }
}

/// The slots of every compaction pass.
pub(super) fn compaction_slots() -> CompactionGroup<Slot> {
    CompactionGroup {
        slots: Slot::read_only("_sg_Slots { uvec4 _sg_slots[]; }"),
        group_counts: Slot::read_only("_sg_GroupCounts { uvec4 _sg_group_counts[]; }"),
        counts: Slot::read_write("_sg_Counts { uint _sg_counts[]; }"),
        indices: Slot::read_write("_sg_Indices { uint _sg_indices[]; }"),
        arguments: Slot::read_write("_sg_Arguments { uint _sg_args[]; }"),
        dispatch: Slot::uniform(CompactionDispatch::BLOCK),
    }
}

/// The rasteriser's slots.
pub(super) fn raster_slots() -> RasterGroup<Slot> {
    RasterGroup {
        records: Slot::read_only("_sg_Vertices { vec4 _sg_vertices[]; }"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_binding_keeps_its_number_when_an_optional_one_before_it_is_absent() {
        let group = AssemblyGroup {
            vertices: 'v',
            indices: 'i',
            triangles: 't',
            group_counts: 'g',
            dispatch: 'd',
            layers: None,
        };
        assert_eq!(
            group.numbered(),
            [(0, 'v'), (1, 'i'), (2, 't'), (3, 'g'), (4, 'd')]
        );
        let vertex = VertexGroup {
            mesh: 0,
            records: 1,
            dispatch: 2,
            codes: None,
            layers: Some(4),
        };
        assert_eq!(vertex.numbered(), [(0, 0), (1, 1), (2, 2), (4, 4)]);
    }

    #[test]
    fn each_group_is_declared_as_the_stages_declared_it_by_hand() {
        assert_eq!(
            declarations(vertex_slots(VertexCodes::None).numbered(), " "),
            "layout(std430, set = 1, binding = 0) readonly buffer _sg_MeshVertices { vec4 _sg_mesh[]; }; \
             layout(std430, set = 1, binding = 1) buffer _sg_VertexRecords { vec4 _sg_vs_out[]; }; \
             layout(std140, set = 1, binding = 2) uniform _sg_VertexDispatch { uint _sg_vertex_count; uint _sg_instance_count; uint _sg_first; uint _sg_instance_base; }; "
        );
        assert_eq!(
            declarations(compaction_slots().numbered(), "\n"),
            "layout(std430, set = 1, binding = 0) readonly buffer _sg_Slots { uvec4 _sg_slots[]; };
layout(std430, set = 1, binding = 1) readonly buffer _sg_GroupCounts { uvec4 _sg_group_counts[]; };
layout(std430, set = 1, binding = 2) buffer _sg_Counts { uint _sg_counts[]; };
layout(std430, set = 1, binding = 3) buffer _sg_Indices { uint _sg_indices[]; };
layout(std430, set = 1, binding = 4) buffer _sg_Arguments { uint _sg_args[]; };
layout(std140, set = 1, binding = 5) uniform _sg_Compaction { uint _sg_group_count; uint _sg_thread_count; uint _sg_group_size; uint _sg_u2; };
"
        );
    }
}
