//! How GL's binding namespaces map onto one wgpu bind group.
//!
//! GL has separate numbers for uniform-block bindings and texture units; WebGPU has one
//! list of bindings per group. shadergrade keeps everything in group 0 and lays the GL
//! namespaces out side by side, so a shader's `layout(binding = N)` means what it says.

use super::stage::Stage;

/// Uniform-block bindings 0..12 map to wgpu bindings 0..12.
pub const MAX_BLOCK_BINDINGS: u32 = 12;
/// Texture units 0..16 map to a texture at 16 + 2u and its sampler at 17 + 2u.
pub const MAX_TEXTURE_UNITS: u32 = 16;
const TEXTURE_BASE: u32 = 16;

/// Each stage's loose uniforms get a block of their own, bound at 12 + stage.
pub fn loose_block_binding(stage: Stage) -> u32 {
    MAX_BLOCK_BINDINGS
        + match stage {
            Stage::Vertex => 0,
            Stage::Geometry => 1,
            Stage::Fragment => 2,
            Stage::Compute => 3,
        }
}

pub fn texture_binding(unit: u32) -> u32 {
    TEXTURE_BASE + 2 * unit
}

pub fn sampler_binding(unit: u32) -> u32 {
    TEXTURE_BASE + 2 * unit + 1
}

/// The first binding free for generated resources (the emulation's storage buffers).
pub const GENERATED_BASE: u32 = TEXTURE_BASE + 2 * MAX_TEXTURE_UNITS;
