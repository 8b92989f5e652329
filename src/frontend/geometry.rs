//! The typed description of a geometry shader, and GL 4.5's limits on it.

use super::declarations::{Declarations, Direction, Refusal};

/// The lab driver's limits (Mesa's, as `GL_MAX_GEOMETRY_OUTPUT_VERTICES` and
/// `GL_MAX_GEOMETRY_SHADER_INVOCATIONS` report them): what OpenGL accepts is graded.
/// Mesa does not hold a shader to `GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS`, so neither
/// does the grader.
pub const MAX_OUTPUT_VERTICES: u32 = 1024;
pub const MAX_INVOCATIONS: u32 = 32;

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InputPrimitive {
    Points,
    Lines,
    Triangles,
}

impl InputPrimitive {
    /// Vertices per input primitive: the length of `gl_in[]`.
    pub fn vertex_count(self) -> u32 {
        match self {
            InputPrimitive::Points => 1,
            InputPrimitive::Lines => 2,
            InputPrimitive::Triangles => 3,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputPrimitive {
    Points,
    LineStrip,
    TriangleStrip,
}

/// One user-defined input or output of the geometry stage.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct StageVariable {
    /// The name GL links by (`Block.member` for block members).
    pub key: String,
    /// The name the generated code uses.
    pub variable: String,
    pub type_text: String,
    pub components: u32,
    pub integer: bool,
}

/// What a geometry shader declares: everything the emulation needs to size and run it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct GeometryLayout {
    pub input: InputPrimitive,
    pub output: OutputPrimitive,
    pub max_vertices: u32,
    pub invocations: u32,
    pub inputs: Vec<StageVariable>,
    pub outputs: Vec<StageVariable>,
    /// Components per emitted vertex, `gl_Position` included.
    pub components_per_vertex: u32,
}

impl GeometryLayout {
    /// Triangle slots one invocation needs: a strip of `max_vertices` vertices holds
    /// `max_vertices - 2` triangles, and separate strips hold fewer (at least one slot, so
    /// that slot arithmetic never divides by zero).
    pub fn max_triangles(&self) -> u32 {
        self.max_vertices.saturating_sub(2).max(1)
    }

    /// Reads the layouts and checks them against GL 4.5's limits.
    pub fn from_declarations(
        declarations: &Declarations,
        file_end: usize,
    ) -> Result<GeometryLayout, Vec<Refusal>> {
        let mut problems = Vec::new();
        let mut input = None;
        let mut output = None;
        let mut max_vertices = None;
        let mut invocations = 1u32;
        let mut input_range = 0..0;
        let mut output_range = 0..0;
        for layout in &declarations.layouts {
            for (name, value, range) in &layout.layout.entries {
                let range = if range.is_empty() {
                    layout.declaration.clone()
                } else {
                    range.clone()
                };
                match (layout.direction, name.as_str()) {
                    (Some(Direction::In), "points") => input = Some(InputPrimitive::Points),
                    (Some(Direction::In), "lines") => input = Some(InputPrimitive::Lines),
                    (Some(Direction::In), "triangles") => input = Some(InputPrimitive::Triangles),
                    (Some(Direction::In), "invocations") => match value {
                        Some(v) if (1..=i64::from(MAX_INVOCATIONS)).contains(v) => invocations = *v as u32,
                        Some(v) => problems.push(Refusal {
                            range,
                            message: format!("`invocations = {v}` is outside 1..={MAX_INVOCATIONS} (GL_MAX_GEOMETRY_SHADER_INVOCATIONS)"),
                            note: Some(format!(
                                "GL_MAX_GEOMETRY_SHADER_INVOCATIONS is {MAX_INVOCATIONS} on the lab's driver"
                            )),
                        }),
                        None => problems.push(Refusal {
                            range,
                            message: "`invocations` needs an integer constant".into(),
                            note: None,
                        }),
                    },
                    (Some(Direction::Out), "points") => output = Some(OutputPrimitive::Points),
                    (Some(Direction::Out), "line_strip") => output = Some(OutputPrimitive::LineStrip),
                    (Some(Direction::Out), "triangle_strip") => output = Some(OutputPrimitive::TriangleStrip),
                    (Some(Direction::Out), "max_vertices") => match value {
                        Some(v) if (1..=i64::from(MAX_OUTPUT_VERTICES)).contains(v) => {
                            max_vertices = Some(*v as u32);
                            output_range = range;
                        }
                        Some(v) => problems.push(Refusal {
                            range,
                            message: format!("`max_vertices = {v}` is outside 1..={MAX_OUTPUT_VERTICES}"),
                            note: Some(format!(
                                "GL_MAX_GEOMETRY_OUTPUT_VERTICES is {MAX_OUTPUT_VERTICES} on the lab's driver"
                            )),
                        }),
                        None => problems.push(Refusal {
                            range,
                            message: "`max_vertices` needs an integer constant".into(),
                            note: None,
                        }),
                    },
                    _ => {}
                }
                if layout.direction == Some(Direction::In) && input_range.is_empty() {
                    input_range = layout.declaration.clone();
                }
                if layout.direction == Some(Direction::Out) && output_range.is_empty() {
                    output_range = layout.declaration.clone();
                }
            }
        }
        let missing = |what: &str, example: &str| Refusal {
            range: file_end..file_end,
            message: format!("the geometry shader does not declare its {what}"),
            note: Some(format!("add `{example}`")),
        };
        if input.is_none() {
            problems.push(missing("input primitive", "layout(triangles) in;"));
        }
        if output.is_none() {
            problems.push(missing(
                "output primitive",
                "layout(triangle_strip, max_vertices = 3) out;",
            ));
        }
        if max_vertices.is_none() && !problems.iter().any(|p| p.message.contains("max_vertices")) {
            let mut refusal = missing("maximum output vertex count", "max_vertices = N");
            if !output_range.is_empty() {
                refusal.range = output_range.clone();
            }
            problems.push(refusal);
        }
        let variables = |direction| {
            declarations
                .varyings(direction)
                .map(|v| StageVariable {
                    key: v.key.clone(),
                    variable: v.variable.clone(),
                    type_text: v.type_text.clone(),
                    components: v.ty.components(),
                    integer: v.ty.is_integer(),
                })
                .collect::<Vec<_>>()
        };
        let inputs = variables(Direction::In);
        let outputs = variables(Direction::Out);
        let components_per_vertex = 4 + outputs.iter().map(|o| o.components).sum::<u32>();
        let _ = input_range;
        if !problems.is_empty() {
            return Err(problems);
        }
        Ok(GeometryLayout {
            input: input.expect("checked above"),
            output: output.expect("checked above"),
            max_vertices: max_vertices.expect("checked above"),
            invocations,
            inputs,
            outputs,
            components_per_vertex,
        })
    }
}
