//! The dispatch uniforms of the generated stages, each defined once: a `#[repr(C)]` struct
//! of the words a dispatch writes, and the GLSL block the generated stage declares, made
//! from the same list of fields, so that the two cannot drift apart.

macro_rules! dispatch_block {
    ($(#[$doc:meta])* $name:ident, $block:literal, [$($field:ident),* $(,)?]) => {
        $(#[$doc])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
        pub(super) struct $name {
            $(pub(super) $field: u32,)*
        }

        impl $name {
            /// The block as the generated GLSL declares it (each field `_sg_` + its name),
            /// without its layout, which its stage's group gives (see [`super::bindings`]).
            pub(super) const BLOCK: &'static str = concat!(
                $block,
                " { ",
                $("uint _sg_", stringify!($field), "; ",)*
                "}"
            );
        }
    };
}

dispatch_block!(
    /// One dispatch of the vertex stage: vertices `first..` of the mesh, for the instance
    /// group starting at `instance_base`.
    VertexDispatch, "_sg_VertexDispatch",
    [vertex_count, instance_count, first, instance_base]
);

dispatch_block!(
    /// One chunk of the geometry stage: invocations `first..total` of its primitives.
    GeometryDispatch, "_sg_GeometryDispatch",
    [primitive_count, instance_count, vertex_count, first, total, u1, invocations, u3]
);

dispatch_block!(
    /// One chunk of primitive assembly: primitives `first..total`.
    AssemblyDispatch, "_sg_AssemblyDispatch",
    [primitive_count, instance_count, vertex_count, first, total, u1, u2, u3]
);

dispatch_block!(
    /// The compaction of one chunk: its groups of slots, walked by `thread_count` threads.
    CompactionDispatch, "_sg_Compaction",
    [group_count, thread_count, group_size, u2]
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_block_is_declared_as_its_struct_is_laid_out() {
        // The blocks as the generated stages declared them by hand before (less their layouts).
        for (glsl, written) in [
            (VertexDispatch::BLOCK, "_sg_VertexDispatch { uint _sg_vertex_count; uint _sg_instance_count; uint _sg_first; uint _sg_instance_base; }"),
            (GeometryDispatch::BLOCK, "_sg_GeometryDispatch { uint _sg_primitive_count; uint _sg_instance_count; uint _sg_vertex_count; uint _sg_first; uint _sg_total; uint _sg_u1; uint _sg_invocations; uint _sg_u3; }"),
            (AssemblyDispatch::BLOCK, "_sg_AssemblyDispatch { uint _sg_primitive_count; uint _sg_instance_count; uint _sg_vertex_count; uint _sg_first; uint _sg_total; uint _sg_u1; uint _sg_u2; uint _sg_u3; }"),
            (CompactionDispatch::BLOCK, "_sg_Compaction { uint _sg_group_count; uint _sg_thread_count; uint _sg_group_size; uint _sg_u2; }"),
        ] {
            assert_eq!(glsl, written);
        }
        for (glsl, bytes) in [
            (VertexDispatch::BLOCK, std::mem::size_of::<VertexDispatch>()),
            (
                GeometryDispatch::BLOCK,
                std::mem::size_of::<GeometryDispatch>(),
            ),
            (
                AssemblyDispatch::BLOCK,
                std::mem::size_of::<AssemblyDispatch>(),
            ),
            (
                CompactionDispatch::BLOCK,
                std::mem::size_of::<CompactionDispatch>(),
            ),
        ] {
            // std140: a block of uints is laid out as the struct is, in 16-byte rows.
            assert_eq!(glsl.matches("uint ").count() * 4, bytes, "{glsl}");
            assert_eq!(bytes % 16, 0, "{glsl}");
        }
    }
}
