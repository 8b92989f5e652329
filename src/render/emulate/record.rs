//! The vertex record the emulated stages pass between them: one run of 32-bit words per
//! vertex, `gl_Position` (4), then each user output in declaration order. Integers travel
//! as their bits, so nothing is converted. `gl_Layer` is not in it: the stage after it never
//! reads a vertex's layer (a triangle's travels in its slot). Only the report and an
//! inspected primitive assembly read vertices' layers, from a buffer of their own, which the
//! vertex stage (one variant for both kinds of update) always writes and the geometry stage
//! only when inspected.

use crate::frontend::declarations::{Declarations, Direction, Varying};
use crate::frontend::types::{GlslType, Scalar};

/// One user variable in the record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    pub key: String,
    pub offset: u32,
    pub scalar: Scalar,
    pub components: u32,
}

impl Field {
    /// GLSL that reads this field from a `vec4` array, `buffer[base4 + ...]`, where the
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

    /// Builds the field's value from its words, `word(offset)` being the GLSL of one.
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

fn field_type(v: &Varying) -> Result<(Scalar, u32), Unsupported> {
    let unsupported = |reason: &str| Unsupported {
        key: v.key.clone(),
        reason: reason.to_owned(),
    };
    if !v.array_text.is_empty() {
        return Err(unsupported(
            "arrays between stages are not supported by the emulated stages",
        ));
    }
    match v.ty {
        GlslType::Numeric {
            scalar: scalar @ (Scalar::Float | Scalar::Int | Scalar::UInt),
            rows,
            columns: 1,
        } => Ok((scalar, u32::from(rows))),
        GlslType::Numeric { columns, .. } if columns > 1 => Err(unsupported(
            "matrices between stages are not supported by the emulated stages",
        )),
        _ => Err(unsupported(
            "only float, int and uint scalars and vectors can pass between stages",
        )),
    }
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
            let (scalar, components) = field_type(varying)?;
            fields.push(Field {
                key: varying.key.clone(),
                offset,
                scalar,
                components,
            });
            offset += components;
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
            for i in 0..field.components {
                let component = if field.components == 1 {
                    value.clone()
                } else {
                    format!("{value}.{}", swizzle[i as usize])
                };
                words[(field.offset + i) as usize] = match field.scalar {
                    Scalar::Int => format!("intBitsToFloat({component})"),
                    Scalar::UInt => format!("uintBitsToFloat({component})"),
                    _ => component,
                };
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

    #[test]
    fn loads_and_stores_keep_integer_bits() {
        let field = Field {
            key: "k".into(),
            offset: 5,
            scalar: Scalar::Int,
            components: 2,
        };
        assert_eq!(
            field.load_vec4("b", "i"),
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
}
