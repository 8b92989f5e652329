//! The vertex record the emulated stages pass between them: one run of 32-bit words per
//! vertex, `gl_Position` (4), then each user output in declaration order, an array element
//! by element, a matrix column by column and a struct member by member (see [`Part`]).
//! Integers travel as their bits, so nothing is converted. `gl_Layer` is not in it: the stage after it never
//! reads a vertex's layer (a triangle's travels in its slot). Only the report and an
//! inspected primitive assembly read vertices' layers, from a buffer of their own, which the
//! vertex stage (one variant for both kinds of update) always writes and the geometry stage
//! only when inspected.

use crate::frontend::declarations::{Declarations, Direction, StructDefinition, Varying};
use crate::frontend::types::{GlslType, Scalar};

/// One scalar or vector of the record: a user variable that is one, or one element,
/// column or member of one that is an array, a matrix or a struct (element by element,
/// column by column, member by member, in declaration order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// The GLSL that follows the variable's name to reach this part: empty for a scalar or
    /// vector, else e.g. `[1]` (an element or a column) or `.normal_ws[0]`.
    pub path: String,
    pub offset: u32,
    pub scalar: Scalar,
    pub components: u32,
}

impl Part {
    /// GLSL that reads this part from a `vec4` array, `buffer[base4 + ...]`, where the
    /// record starts at vec4 `base4`.
    pub fn load_vec4(&self, buffer: &str, base4: &str) -> String {
        let swizzle = ["x", "y", "z", "w"];
        self.load_words(|at| {
            format!(
                "{buffer}[{base4} + {}u].{}",
                at / 4,
                swizzle[(at % 4) as usize]
            )
        })
    }

    /// Builds the part's value from its words, `word(offset)` being the GLSL of one.
    fn load_words(&self, word: impl Fn(u32) -> String) -> String {
        let words: Vec<String> = (0..self.components)
            .map(|i| {
                let raw = word(self.offset + i);
                match self.scalar {
                    Scalar::Int => format!("floatBitsToInt({raw})"),
                    Scalar::UInt => format!("floatBitsToUint({raw})"),
                    _ => raw,
                }
            })
            .collect();
        if self.components == 1 {
            return words[0].clone();
        }
        let constructor = match self.scalar {
            Scalar::Int => format!("ivec{}", self.components),
            Scalar::UInt => format!("uvec{}", self.components),
            _ => format!("vec{}", self.components),
        };
        format!("{constructor}({})", words.join(", "))
    }
}

/// One user variable in the record, in one or more [`Part`]s.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    pub key: String,
    pub parts: Vec<Part>,
}

impl Field {
    /// The field's one part where it is a scalar or a vector (None for an array, a matrix
    /// or a struct).
    pub fn whole(&self) -> Option<&Part> {
        match self.parts.as_slice() {
            [part] if part.path.is_empty() => Some(part),
            _ => None,
        }
    }
}

/// The record layout of a stage's outputs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Record {
    pub fields: Vec<Field>,
    /// Words per vertex.
    pub stride: u32,
}

pub const POSITION_OFFSET: u32 = 0;
const FIRST_FIELD: u32 = 4;

/// Why a varying cannot travel through the emulated stages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported {
    pub key: String,
    pub reason: String,
}

/// Structs nest at most this deep in a varying (GLSL has no recursive structs; this only
/// bounds the walk).
const STRUCT_DEPTH: usize = 16;

/// The scalars and vectors of a value of type `ty` with array sizes `lengths` (outermost
/// first), each as (path, scalar, components), appended to `parts`.
fn parts_of(
    (ty, lengths): (&GlslType, &[Option<u32>]),
    structs: &[StructDefinition],
    path: &str,
    depth: usize,
    parts: &mut Vec<(String, Scalar, u32)>,
) -> Result<(), String> {
    match lengths {
        [] => {}
        [Some(length)] => {
            for i in 0..*length {
                parts_of((ty, &[]), structs, &format!("{path}[{i}]"), depth, parts)?;
            }
            return Ok(());
        }
        [None] => return Err("arrays of unknown size cannot pass between stages".into()),
        _ => {
            return Err(
                "arrays of arrays between stages are not supported by the emulated stages".into(),
            )
        }
    }
    match ty {
        GlslType::Numeric {
            scalar: scalar @ (Scalar::Float | Scalar::Int | Scalar::UInt),
            rows,
            columns: 1,
        } => parts.push((path.to_owned(), *scalar, u32::from(*rows))),
        GlslType::Numeric {
            scalar: Scalar::Float,
            rows,
            columns,
        } => {
            for column in 0..*columns {
                parts.push((format!("{path}[{column}]"), Scalar::Float, u32::from(*rows)));
            }
        }
        GlslType::Named(name) => {
            let Some(definition) = structs.iter().find(|s| s.name == *name) else {
                return Err(format!(
                    "the struct `{name}` must be declared at global scope to pass between stages"
                ));
            };
            if depth >= STRUCT_DEPTH {
                return Err(format!("the struct `{name}` nests too deeply"));
            }
            for member in &definition.members {
                parts_of(
                    (&member.ty, &member.lengths),
                    structs,
                    &format!("{path}.{}", member.name),
                    depth + 1,
                    parts,
                )?;
            }
        }
        _ => {
            return Err(
                "only float, int and uint scalars and vectors, float matrices, and arrays and structs of them can pass between stages"
                    .into(),
            )
        }
    }
    Ok(())
}

/// The parts of an output, as (path, scalar, components).
fn field_parts(
    v: &Varying,
    declarations: &Declarations,
) -> Result<Vec<(String, Scalar, u32)>, Unsupported> {
    let mut parts = Vec::new();
    parts_of(
        (&v.ty, &v.lengths),
        &declarations.structs,
        "",
        0,
        &mut parts,
    )
    .map_err(|reason| Unsupported {
        key: v.key.clone(),
        reason,
    })?;
    Ok(parts)
}

impl Record {
    /// The layout of a stage's outputs (`Direction::Out`) or inputs (`Direction::In`).
    pub fn of(declarations: &Declarations, direction: Direction) -> Result<Record, Unsupported> {
        Record::of_read(declarations, direction, |_| true)
    }

    /// The layout of the outputs the next stage reads (`read(key)`): an output nobody reads
    /// would be written for every vertex and never loaded, which on a CPU rasteriser costs
    /// as much as the useful words.
    pub fn of_read(
        declarations: &Declarations,
        direction: Direction,
        read: impl Fn(&str) -> bool,
    ) -> Result<Record, Unsupported> {
        let mut fields = Vec::new();
        let mut offset = FIRST_FIELD;
        for varying in declarations
            .varyings(direction)
            .filter(|varying| read(&varying.key))
        {
            let mut parts = Vec::new();
            for (path, scalar, components) in field_parts(varying, declarations)? {
                parts.push(Part {
                    path,
                    offset,
                    scalar,
                    components,
                });
                offset += components;
            }
            fields.push(Field {
                key: varying.key.clone(),
                parts,
            });
        }
        // Whole vec4s per vertex, so the rasteriser reads a vertex in a few wide loads.
        Ok(Record {
            fields,
            stride: offset.next_multiple_of(4),
        })
    }

    pub fn field(&self, key: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.key == key)
    }

    /// The first field that is not a scalar or a vector, which only the emulated stages
    /// carry (the rasteriser hands the fragment shader scalars and vectors).
    pub fn compound(&self) -> Option<&Field> {
        self.fields.iter().find(|field| field.whole().is_none())
    }

    /// GLSL of the record as `vec4`s, for wide stores: `position` names the built-in,
    /// `value(key)` the GLSL of a user output (None leaves its words zero).
    pub fn vec4_values(
        &self,
        position: &str,
        value: impl Fn(&str) -> Option<String>,
    ) -> Vec<String> {
        let swizzle = ["x", "y", "z", "w"];
        let mut words = vec!["0.0".to_owned(); self.stride as usize];
        for (i, c) in swizzle.iter().enumerate() {
            words[POSITION_OFFSET as usize + i] = format!("{position}.{c}");
        }
        for field in &self.fields {
            let Some(value) = value(&field.key) else {
                continue;
            };
            for part in &field.parts {
                let value = format!("{value}{}", part.path);
                for i in 0..part.components {
                    let component = if part.components == 1 {
                        value.clone()
                    } else {
                        format!("{value}.{}", swizzle[i as usize])
                    };
                    words[(part.offset + i) as usize] = match part.scalar {
                        Scalar::Int => format!("intBitsToFloat({component})"),
                        Scalar::UInt => format!("uintBitsToFloat({component})"),
                        _ => component,
                    };
                }
            }
        }
        words
            .chunks(4)
            .map(|chunk| format!("vec4({})", chunk.join(", ")))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frontend::{parse_shader, InputLimits, SourceFile, Stage};

    #[test]
    fn loads_and_stores_keep_integer_bits() {
        let field = Field {
            key: "k".into(),
            parts: vec![Part {
                path: String::new(),
                offset: 5,
                scalar: Scalar::Int,
                components: 2,
            }],
        };
        assert_eq!(
            field.whole().unwrap().load_vec4("b", "i"),
            "ivec2(floatBitsToInt(b[i + 1u].y), floatBitsToInt(b[i + 1u].z))"
        );
        let record = Record {
            fields: vec![field],
            stride: 8,
        };
        assert_eq!(
            record.vec4_values("p", |key| (key == "k").then(|| "v".to_owned())),
            [
                "vec4(p.x, p.y, p.z, p.w)",
                "vec4(0.0, intBitsToFloat(v.x), intBitsToFloat(v.y), 0.0)"
            ]
        );
    }

    fn outputs(text: &str) -> Result<Record, Unsupported> {
        let limits = InputLimits::default();
        let file = SourceFile::new("test_vertex.glsl", text);
        let shader = parse_shader(file, Stage::Vertex, &limits).unwrap();
        Record::of(&shader.declarations, Direction::Out)
    }

    #[test]
    fn arrays_matrices_and_structs_go_part_by_part() {
        let record = outputs(
            "#version 450 core
const int N = 2;
struct Inner { float w; ivec2 i; };
struct Surface { vec3 p; Inner inner[N]; };
out Carry { Surface surface; float uv[N]; flat int layer; } carry;
out mat3 basis;
void main() { gl_Position = vec4(0.0); }
",
        )
        .unwrap();
        let parts: Vec<(&str, &str, u32, u32)> = record
            .fields
            .iter()
            .flat_map(|f| {
                f.parts
                    .iter()
                    .map(|p| (f.key.as_str(), p.path.as_str(), p.offset, p.components))
            })
            .collect();
        assert_eq!(
            parts,
            [
                ("Carry.surface", ".p", 4, 3),
                ("Carry.surface", ".inner[0].w", 7, 1),
                ("Carry.surface", ".inner[0].i", 8, 2),
                ("Carry.surface", ".inner[1].w", 10, 1),
                ("Carry.surface", ".inner[1].i", 11, 2),
                ("Carry.uv", "[0]", 13, 1),
                ("Carry.uv", "[1]", 14, 1),
                ("Carry.layer", "", 15, 1),
                ("basis", "[0]", 16, 3),
                ("basis", "[1]", 19, 3),
                ("basis", "[2]", 22, 3),
            ]
        );
        assert_eq!(record.stride, 28);
        assert_eq!(record.compound().unwrap().key, "Carry.surface");
        let words = record.vec4_values("p", |key| Some(format!("v_{}", key.len())));
        assert_eq!(
            words[2],
            "vec4(intBitsToFloat(v_13.inner[0].i.x), intBitsToFloat(v_13.inner[0].i.y), v_13.inner[1].w, intBitsToFloat(v_13.inner[1].i.x))"
        );
        assert_eq!(words[4], "vec4(v_5[0].x, v_5[0].y, v_5[0].z, v_5[1].x)");
    }

    #[test]
    fn what_cannot_be_carried_says_why() {
        let reason = |declaration: &str| {
            outputs(&format!(
                "#version 450 core\n{declaration}\nvoid main() {{ gl_Position = vec4(0.0); }}\n"
            ))
            .unwrap_err()
            .reason
        };
        assert!(reason("out float a[2][3];").contains("arrays of arrays"));
        assert!(reason("flat out dvec2 d;").contains("only float, int and uint"));
    }
}
