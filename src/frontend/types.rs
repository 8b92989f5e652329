//! The GLSL types the front end needs to reason about: enough to lay out loose uniforms,
//! split combined samplers, count output components and flag integer varyings.

use glsl_lang::ast::TypeSpecifierNonArrayData as T;

/// A scalar, vector or matrix type, or a sampler, or a named (struct) type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GlslType {
    /// `columns == 1` for scalars and vectors; `rows` is the vector size.
    Numeric {
        scalar: Scalar,
        rows: u8,
        columns: u8,
    },
    Sampler(SamplerType),
    /// Images, atomic counters and other opaque types the lab does not use.
    OtherOpaque(&'static str),
    Named(String),
    Void,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    Float,
    Double,
    Int,
    UInt,
    Bool,
}

/// A combined GL sampler and the separate texture and sampler types naga wants instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplerType {
    pub combined: &'static str,
    pub texture: &'static str,
    pub shadow: bool,
}

impl SamplerType {
    /// The separate sampler type: shadow samplers compare.
    pub fn sampler(&self) -> &'static str {
        if self.shadow {
            "samplerShadow"
        } else {
            "sampler"
        }
    }
}

const fn sampler(combined: &'static str, texture: &'static str, shadow: bool) -> GlslType {
    GlslType::Sampler(SamplerType {
        combined,
        texture,
        shadow,
    })
}

const fn numeric(scalar: Scalar, rows: u8, columns: u8) -> GlslType {
    GlslType::Numeric {
        scalar,
        rows,
        columns,
    }
}

impl GlslType {
    pub fn from_ast(ty: &T) -> GlslType {
        use Scalar::*;
        match ty {
            T::Void => GlslType::Void,
            T::Bool => numeric(Bool, 1, 1),
            T::Int => numeric(Int, 1, 1),
            T::UInt => numeric(UInt, 1, 1),
            T::Float => numeric(Float, 1, 1),
            T::Double => numeric(Double, 1, 1),
            T::Vec2 => numeric(Float, 2, 1),
            T::Vec3 => numeric(Float, 3, 1),
            T::Vec4 => numeric(Float, 4, 1),
            T::DVec2 => numeric(Double, 2, 1),
            T::DVec3 => numeric(Double, 3, 1),
            T::DVec4 => numeric(Double, 4, 1),
            T::BVec2 => numeric(Bool, 2, 1),
            T::BVec3 => numeric(Bool, 3, 1),
            T::BVec4 => numeric(Bool, 4, 1),
            T::IVec2 => numeric(Int, 2, 1),
            T::IVec3 => numeric(Int, 3, 1),
            T::IVec4 => numeric(Int, 4, 1),
            T::UVec2 => numeric(UInt, 2, 1),
            T::UVec3 => numeric(UInt, 3, 1),
            T::UVec4 => numeric(UInt, 4, 1),
            T::Mat2 | T::Mat22 => numeric(Float, 2, 2),
            T::Mat3 | T::Mat33 => numeric(Float, 3, 3),
            T::Mat4 | T::Mat44 => numeric(Float, 4, 4),
            // GLSL's matCxR has C columns and R rows.
            T::Mat23 => numeric(Float, 3, 2),
            T::Mat24 => numeric(Float, 4, 2),
            T::Mat32 => numeric(Float, 2, 3),
            T::Mat34 => numeric(Float, 4, 3),
            T::Mat42 => numeric(Float, 2, 4),
            T::Mat43 => numeric(Float, 3, 4),
            T::DMat2 | T::DMat22 => numeric(Double, 2, 2),
            T::DMat3 | T::DMat33 => numeric(Double, 3, 3),
            T::DMat4 | T::DMat44 => numeric(Double, 4, 4),
            T::DMat23 => numeric(Double, 3, 2),
            T::DMat24 => numeric(Double, 4, 2),
            T::DMat32 => numeric(Double, 2, 3),
            T::DMat34 => numeric(Double, 4, 3),
            T::DMat42 => numeric(Double, 2, 4),
            T::DMat43 => numeric(Double, 3, 4),
            T::Sampler1D => sampler("sampler1D", "texture1D", false),
            T::Sampler2D => sampler("sampler2D", "texture2D", false),
            T::Sampler3D => sampler("sampler3D", "texture3D", false),
            T::SamplerCube => sampler("samplerCube", "textureCube", false),
            T::Sampler1DArray => sampler("sampler1DArray", "texture1DArray", false),
            T::Sampler2DArray => sampler("sampler2DArray", "texture2DArray", false),
            T::SamplerCubeArray => sampler("samplerCubeArray", "textureCubeArray", false),
            T::Sampler2DMs => sampler("sampler2DMS", "texture2DMS", false),
            T::Sampler2DMsArray => sampler("sampler2DMSArray", "texture2DMSArray", false),
            T::Sampler1DShadow => sampler("sampler1DShadow", "texture1D", true),
            T::Sampler2DShadow => sampler("sampler2DShadow", "texture2D", true),
            T::Sampler1DArrayShadow => sampler("sampler1DArrayShadow", "texture1DArray", true),
            T::Sampler2DArrayShadow => sampler("sampler2DArrayShadow", "texture2DArray", true),
            T::SamplerCubeShadow => sampler("samplerCubeShadow", "textureCube", true),
            T::SamplerCubeArrayShadow => {
                sampler("samplerCubeArrayShadow", "textureCubeArray", true)
            }
            T::ISampler1D => sampler("isampler1D", "itexture1D", false),
            T::ISampler2D => sampler("isampler2D", "itexture2D", false),
            T::ISampler3D => sampler("isampler3D", "itexture3D", false),
            T::ISamplerCube => sampler("isamplerCube", "itextureCube", false),
            T::ISampler1DArray => sampler("isampler1DArray", "itexture1DArray", false),
            T::ISampler2DArray => sampler("isampler2DArray", "itexture2DArray", false),
            T::ISamplerCubeArray => sampler("isamplerCubeArray", "itextureCubeArray", false),
            T::ISampler2DMs => sampler("isampler2DMS", "itexture2DMS", false),
            T::USampler1D => sampler("usampler1D", "utexture1D", false),
            T::USampler2D => sampler("usampler2D", "utexture2D", false),
            T::USampler3D => sampler("usampler3D", "utexture3D", false),
            T::USamplerCube => sampler("usamplerCube", "utextureCube", false),
            T::USampler1DArray => sampler("usampler1DArray", "utexture1DArray", false),
            T::USampler2DArray => sampler("usampler2DArray", "utexture2DArray", false),
            T::USamplerCubeArray => sampler("usamplerCubeArray", "utextureCubeArray", false),
            T::USampler2DMs => sampler("usampler2DMS", "utexture2DMS", false),
            T::AtomicUInt => GlslType::OtherOpaque("atomic_uint"),
            T::Sampler2DRect | T::Sampler2DRectShadow | T::ISampler2DRect | T::USampler2DRect => {
                GlslType::OtherOpaque("sampler2DRect")
            }
            T::SamplerBuffer | T::ISamplerBuffer | T::USamplerBuffer => {
                GlslType::OtherOpaque("samplerBuffer")
            }
            T::TypeName(name) => GlslType::Named(name.as_str().to_owned()),
            T::Struct(s) => GlslType::Named(
                s.name
                    .as_ref()
                    .map_or_else(|| "struct".to_owned(), |n| n.as_str().to_owned()),
            ),
            _ => GlslType::OtherOpaque("opaque type"),
        }
    }

    /// Components the type takes as a geometry-shader output, for GL's
    /// `MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS`.
    pub fn components(&self) -> u32 {
        match self {
            GlslType::Numeric {
                scalar,
                rows,
                columns,
            } => {
                let per = if *scalar == Scalar::Double { 2 } else { 1 };
                u32::from(*rows) * u32::from(*columns) * per
            }
            _ => 4,
        }
    }

    pub fn is_integer(&self) -> bool {
        matches!(
            self,
            GlslType::Numeric {
                scalar: Scalar::Int | Scalar::UInt | Scalar::Bool,
                ..
            }
        )
    }

    /// The type std140 carries a loose `bool`/`bvecN` uniform as, since booleans are not
    /// host-shareable.
    pub fn host_shareable_bool(&self) -> Option<&'static str> {
        match self {
            GlslType::Numeric {
                scalar: Scalar::Bool,
                rows,
                columns: 1,
            } => Some(match rows {
                1 => "uint",
                2 => "uvec2",
                3 => "uvec3",
                _ => "uvec4",
            }),
            _ => None,
        }
    }
}
