//! Reflection for the renderer: what a compiled shader reads and writes, by name, so scene
//! values can be bound by name and stages linked by name.

use naga::{proc::Layouter, AddressSpace, TypeInner};

use super::bindings;
use super::declarations::{Declarations, Direction};
use super::geometry::GeometryLayout;
use super::rewrite::{Resolved, LOOSE_BLOCK};
use super::stage::Stage;

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct UniformMember {
    pub name: String,
    /// The type in GLSL spelling as the GPU sees it (`uint` for a loose `bool`).
    pub ty: String,
    pub offset: u32,
    pub size: u32,
    /// True for a loose `bool` the grader carries as `uint` (write 0 or 1).
    pub from_bool: bool,
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct UniformBlock {
    /// The GL block name, or [`LOOSE_BLOCK`] for the gathered loose uniforms.
    pub name: String,
    pub loose: bool,
    /// The wgpu binding in group 0.
    pub binding: u32,
    pub size: u32,
    pub members: Vec<UniformMember>,
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Texture {
    pub name: String,
    /// The combined GL type the student declared, e.g. `samplerCube`.
    pub sampler_type: String,
    pub unit: u32,
    pub texture_binding: u32,
    pub sampler_binding: u32,
    pub comparison: bool,
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct StageVarying {
    pub key: String,
    pub variable: String,
    pub ty: String,
    pub location: Option<u32>,
    pub integer: bool,
}

/// Everything a renderer needs to bind a shader and link it with its neighbours.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Reflection {
    pub stage: Stage,
    pub uniform_blocks: Vec<UniformBlock>,
    pub textures: Vec<Texture>,
    pub inputs: Vec<StageVarying>,
    pub outputs: Vec<StageVarying>,
    /// GL built-ins the shader reads or writes (`gl_Layer`, `gl_InstanceID`...).
    pub builtins: Vec<String>,
    pub geometry: Option<GeometryLayout>,
}

impl Reflection {
    pub fn uniform(&self, name: &str) -> Option<(&UniformBlock, &UniformMember)> {
        self.uniform_blocks
            .iter()
            .find_map(|b| b.members.iter().find(|m| m.name == name).map(|m| (b, m)))
    }

    pub fn block(&self, name: &str) -> Option<&UniformBlock> {
        self.uniform_blocks.iter().find(|b| b.name == name)
    }
}

pub fn type_name(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
    fn scalar(s: naga::Scalar) -> (&'static str, &'static str) {
        match s.kind {
            naga::ScalarKind::Float if s.width == 8 => ("double", "dvec"),
            naga::ScalarKind::Float => ("float", "vec"),
            naga::ScalarKind::Sint => ("int", "ivec"),
            naga::ScalarKind::Uint => ("uint", "uvec"),
            naga::ScalarKind::Bool => ("bool", "bvec"),
            _ => ("?", "?vec"),
        }
    }
    let ty = &module.types[ty];
    match &ty.inner {
        TypeInner::Scalar(s) => scalar(*s).0.to_owned(),
        TypeInner::Vector { size, scalar: s } => format!("{}{}", scalar(*s).1, *size as u8),
        TypeInner::Matrix { columns, rows, .. } if *columns as u8 == *rows as u8 => {
            format!("mat{}", *columns as u8)
        }
        TypeInner::Matrix { columns, rows, .. } => format!("mat{}x{}", *columns as u8, *rows as u8),
        TypeInner::Array { base, size, .. } => {
            let n = match size {
                naga::ArraySize::Constant(n) => n.to_string(),
                _ => String::new(),
            };
            format!("{}[{n}]", type_name(module, *base))
        }
        TypeInner::Struct { .. } => ty.name.clone().unwrap_or_else(|| "struct".into()),
        _ => ty.name.clone().unwrap_or_else(|| format!("{:?}", ty.inner)),
    }
}

pub fn reflect(
    stage: Stage,
    module: &naga::Module,
    declarations: &Declarations,
    resolved: &Resolved,
    geometry: Option<&GeometryLayout>,
) -> Reflection {
    let mut layouter = Layouter::default();
    // A module naga just validated lays out; should it not, sizes are reported as 0.
    let laid_out = layouter.update(module.to_ctx()).is_ok();
    let mut uniform_blocks = Vec::new();
    let mut blocks: Vec<(String, u32, bool)> = resolved
        .block_bindings
        .iter()
        .map(|(n, b)| (n.clone(), *b, false))
        .collect();
    if let Some(binding) = resolved.loose_block_binding {
        blocks.push((LOOSE_BLOCK.to_owned(), binding, true));
    }
    let bools: Vec<&str> = declarations
        .loose_uniforms
        .iter()
        .filter(|u| u.ty.host_shareable_bool().is_some())
        .map(|u| u.name.as_str())
        .collect();
    for (name, binding, loose) in blocks {
        let Some((_, global)) = module.global_variables.iter().find(|(_, g)| {
            matches!(
                g.space,
                AddressSpace::Uniform | AddressSpace::Storage { .. }
            ) && g
                .binding
                .as_ref()
                .is_some_and(|b| b.group == 0 && b.binding == binding)
        }) else {
            continue;
        };
        let size = if laid_out {
            layouter[global.ty].size
        } else {
            0
        };
        let members = match &module.types[global.ty].inner {
            TypeInner::Struct { members, .. } => members
                .iter()
                .map(|m| {
                    let name = m.name.clone().unwrap_or_default();
                    UniformMember {
                        from_bool: loose && bools.contains(&name.as_str()),
                        name,
                        ty: type_name(module, m.ty),
                        offset: m.offset,
                        size: if laid_out { layouter[m.ty].size } else { 0 },
                    }
                })
                .collect(),
            _ => Vec::new(),
        };
        uniform_blocks.push(UniformBlock {
            name,
            loose,
            binding,
            size,
            members,
        });
    }
    let textures = declarations
        .samplers
        .iter()
        .map(|s| {
            let unit = resolved.texture_units.get(&s.name).copied().unwrap_or(0);
            Texture {
                name: s.name.clone(),
                sampler_type: s.ty.combined.to_owned(),
                unit,
                texture_binding: bindings::texture_binding(unit),
                sampler_binding: bindings::sampler_binding(unit),
                comparison: s.ty.shadow,
            }
        })
        .collect();
    let varyings = |direction: Direction| {
        let locations = if direction == Direction::In {
            &resolved.input_locations
        } else {
            &resolved.output_locations
        };
        declarations
            .varyings(direction)
            .map(|v| StageVarying {
                key: v.key.clone(),
                variable: v.variable.clone(),
                ty: v.type_text.clone(),
                location: locations.get(&v.key).copied(),
                integer: v.ty.is_integer(),
            })
            .collect::<Vec<_>>()
    };
    Reflection {
        stage,
        uniform_blocks,
        textures,
        inputs: varyings(Direction::In),
        outputs: varyings(Direction::Out),
        builtins: resolved.builtins.iter().cloned().collect(),
        geometry: geometry.cloned(),
    }
}
