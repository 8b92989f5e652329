//! Recognising a pass-through geometry shader: one that sends each input triangle, as it
//! is, to a layer an input names.
//!
//! The lab's instancing method (task 4) pairs a vertex shader that does all the work with
//! a geometry shader that only copies each vertex and sets `gl_Layer` from a flat input.
//! Emulated as written, that copy is the costliest stage of the method: 720,000 compute
//! invocations for the benchmark's 120,000 triangles in six instances, each loading its
//! vertices' records and storing them again, and a rasteriser that cannot share a vertex
//! between triangles. Such a shader draws exactly what primitive assembly draws from the
//! vertex shader's own records with the layer taken from that input (the triangle's layer
//! is the one of its last vertex either way), so a plain update runs it so; an inspected
//! update still runs the shader, for the report (`render::emulate`).
//!
//! Only a shader that cannot do anything else is recognised, as the AST says: triangles in,
//! a triangle strip of at least three vertices out, one invocation, `main` its only
//! function and no globals of its own, and `main` three times (in a `for` loop from 0 to 3,
//! or written out with the literals 0, 1 and 2) the same assignments and `EmitVertex()`,
//! then at most an `EndPrimitive()`: `gl_Position = gl_in[i].gl_Position`, `gl_Layer =
//! L[i]` for one flat `int` input `L`, and every output assigned once from the input of
//! the same name and type for vertex `i` (outputs and inputs are then members of blocks
//! of one name, as the lab's `VertexData`). No output may be named like the loop's counter
//! (inside the loop the name is the counter), and the file may hold no preprocessor
//! directive but `#version`, `#extension` and `#pragma` (naga preprocesses the text on its
//! own, with other predefined macros, and must compile the shader this AST describes).
//! Anything else runs as written.

use glsl_lang::ast::{self, ExprData, StatementData};

use super::declarations::{Declarations, Direction, Varying};
use super::geometry::{InputPrimitive, OutputPrimitive};
use super::ParsedShader;

/// What a pass-through geometry shader takes its layer from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PassThrough {
    /// The key of the flat `int` input (a vertex-shader output) that `gl_Layer` copies.
    pub layer_key: String,
}

/// The pass-through a geometry shader is, if it is one.
pub fn pass_through(shader: &ParsedShader) -> Option<PassThrough> {
    let layout = shader.geometry.as_ref()?;
    if layout.input != InputPrimitive::Triangles
        || layout.output != OutputPrimitive::TriangleStrip
        || layout.max_vertices < 3
        || layout.invocations != 1
    {
        return None;
    }
    // The AST is glsl-lang's preprocessed text, and naga preprocesses on its own (with
    // other predefined macros): a directive could make the two see different shaders.
    let refused_directive = |line: &str| {
        super::lexer::directive_name(line)
            .is_some_and(|name| !matches!(name, "version" | "extension" | "pragma"))
    };
    if shader.file.text.lines().any(refused_directive) {
        return None;
    }
    let declarations = &shader.declarations;
    if !declarations.private_globals.is_empty()
        || declarations.functions.len() != 1
        || !declarations.functions.contains("main")
    {
        return None;
    }
    let main = shader
        .unit
        .0
        .iter()
        .find_map(|external| match &external.content {
            ast::ExternalDeclarationData::FunctionDefinition(f)
                if f.prototype.name.as_str() == "main" =>
            {
                Some(f)
            }
            _ => None,
        })?;
    if !main.prototype.parameters.is_empty() {
        return None;
    }
    let statements = &main.statement.statement_list;
    // Three copies of one body (a loop), or three bodies written out.
    let (bodies, rest): (Vec<(&[ast::Statement], Index)>, &[ast::Statement]) =
        match statements.first().map(|s| &s.content) {
            Some(StatementData::Iteration(iteration)) => {
                let (counter, body) = vertex_loop(iteration)?;
                let body = match &body.content {
                    StatementData::Compound(compound) => &compound.statement_list[..],
                    _ => std::slice::from_ref(body),
                };
                let bodies = (0..3).map(|_| (body, Index::Counter(counter))).collect();
                (bodies, &statements[1..])
            }
            _ => {
                let mut bodies = Vec::new();
                let mut start = 0;
                for (at, statement) in statements.iter().enumerate() {
                    if bodies.len() < 3 && is_call(statement, "EmitVertex") {
                        bodies.push((&statements[start..=at], Index::Literal(bodies.len() as i32)));
                        start = at + 1;
                    }
                }
                if bodies.len() != 3 {
                    return None;
                }
                (bodies, &statements[start..])
            }
        };
    if !(rest.is_empty() || (rest.len() == 1 && is_call(&rest[0], "EndPrimitive"))) {
        return None;
    }
    let mut layer_key = None;
    for (body, index) in bodies {
        let key = vertex_copy(declarations, body, index)?;
        if layer_key.get_or_insert_with(|| key.clone()) != &key {
            return None;
        }
    }
    Some(PassThrough {
        layer_key: layer_key?,
    })
}

/// How a body names the vertex it copies.
#[derive(Clone, Copy)]
enum Index<'a> {
    Counter(&'a str),
    Literal(i32),
}

impl Index<'_> {
    fn matches(self, expr: &ast::Expr) -> bool {
        match (self, &expr.content) {
            (Index::Counter(name), ExprData::Variable(v)) => v.as_str() == name,
            (Index::Literal(k), ExprData::IntConst(v)) => *v == k,
            (Index::Literal(k), ExprData::UIntConst(v)) => i64::from(*v) == i64::from(k),
            _ => false,
        }
    }
}

/// `for (int i = 0; i < 3; i++) BODY` (or `++i`, `i += 1`, `i < gl_in.length()`): the
/// counter and the body.
fn vertex_loop(iteration: &ast::IterationStatement) -> Option<(&str, &ast::Statement)> {
    let ast::IterationStatementData::For(init, rest, body) = &iteration.content else {
        return None;
    };
    let ast::ForInitStatementData::Declaration(declaration) = &init.content else {
        return None;
    };
    let ast::DeclarationData::InitDeclaratorList(list) = &declaration.content else {
        return None;
    };
    let head = &list.head;
    if !list.tail.is_empty()
        || head.ty.qualifier.is_some()
        || head.array_specifier.is_some()
        || !matches!(head.ty.ty.ty.content, ast::TypeSpecifierNonArrayData::Int)
    {
        return None;
    }
    let counter = head.name.as_ref()?.as_str();
    let ast::InitializerData::Simple(start) = &head.initializer.as_ref()?.content else {
        return None;
    };
    if !matches!(start.content, ExprData::IntConst(0)) {
        return None;
    }
    let ast::ConditionData::Expr(condition) = &rest.condition.as_ref()?.content else {
        return None;
    };
    let ExprData::Binary(op, left, right) = &condition.content else {
        return None;
    };
    let bound_is_three = match &right.content {
        ExprData::IntConst(3) => true,
        // `gl_in.length()`: three for triangles.
        ExprData::FunCall(function, arguments) => {
            arguments.is_empty()
                && matches!(&function.content, ast::FunIdentifierData::Expr(e)
                    if matches!(&e.content, ExprData::Dot(base, method)
                        if method.as_str() == "length" && is_variable(base, "gl_in")))
        }
        _ => false,
    };
    if !matches!(op.content, ast::BinaryOpData::Lt)
        || !is_variable(left, counter)
        || !bound_is_three
    {
        return None;
    }
    let steps_by_one = match &rest.post_expr.as_ref()?.content {
        ExprData::PostInc(e) => is_variable(e, counter),
        ExprData::Unary(op, e) => {
            matches!(op.content, ast::UnaryOpData::Inc) && is_variable(e, counter)
        }
        ExprData::Assignment(target, op, amount) => {
            is_variable(target, counter)
                && matches!(op.content, ast::AssignmentOpData::Add)
                && matches!(amount.content, ExprData::IntConst(1))
        }
        _ => false,
    };
    steps_by_one.then_some((counter, &**body))
}

fn is_variable(expr: &ast::Expr, name: &str) -> bool {
    matches!(&expr.content, ExprData::Variable(v) if v.as_str() == name)
}

/// `NAME();` as a statement.
fn is_call(statement: &ast::Statement, name: &str) -> bool {
    let StatementData::Expression(expression) = &statement.content else {
        return false;
    };
    matches!(&expression.0, Some(ast::Expr { content: ExprData::FunCall(function, arguments), .. })
        if arguments.is_empty()
            && matches!(&function.content, ast::FunIdentifierData::Expr(e) if is_variable(e, name)))
}

/// One vertex's body: assignments, then `EmitVertex()`, copying vertex `index` whole. Gives
/// the key of the input its layer comes from.
fn vertex_copy(
    declarations: &Declarations,
    body: &[ast::Statement],
    index: Index,
) -> Option<String> {
    let (emit, assignments) = body.split_last()?;
    if !is_call(emit, "EmitVertex") {
        return None;
    }
    let mut position = false;
    let mut layer = None;
    let mut copied: Vec<&str> = Vec::new();
    for statement in assignments {
        let StatementData::Expression(expression) = &statement.content else {
            return None;
        };
        let Some(ast::Expr {
            content: ExprData::Assignment(target, op, value),
            ..
        }) = &expression.0
        else {
            return None;
        };
        if !matches!(op.content, ast::AssignmentOpData::Equal) {
            return None;
        }
        // An output named like the loop's counter is the counter inside the loop.
        if let (Index::Counter(counter), ExprData::Variable(name)) = (index, &target.content) {
            if name.as_str() == counter {
                return None;
            }
        }
        if is_variable(target, "gl_Position") {
            // gl_in[i].gl_Position
            let ExprData::Dot(base, field) = &value.content else {
                return None;
            };
            let ExprData::Bracket(array, at) = &base.content else {
                return None;
            };
            if position
                || field.as_str() != "gl_Position"
                || !is_variable(array, "gl_in")
                || !index.matches(at)
            {
                return None;
            }
            position = true;
        } else if is_variable(target, "gl_Layer") {
            let ExprData::Bracket(array, at) = &value.content else {
                return None;
            };
            let ExprData::Variable(name) = &array.content else {
                return None;
            };
            let input = declarations
                .varyings(Direction::In)
                .find(|v| v.block.is_none() && v.key == name.as_str())?;
            if layer.is_some() || !index.matches(at) || input.type_text != "int" {
                return None;
            }
            layer = Some(input.key.clone());
        } else {
            let output = output_named(declarations, target)?;
            let input = input_named(declarations, value, index)?;
            if output.key != input.key
                || output.type_text != input.type_text
                || copied.contains(&output.key.as_str())
            {
                return None;
            }
            copied.push(&output.key);
        }
    }
    let every_output = declarations
        .varyings(Direction::Out)
        .all(|output| copied.contains(&output.key.as_str()));
    (position && every_output).then_some(layer?)
}

/// The output an assignment's target names: `instance.member`, or a member of a block
/// without an instance name, or a variable outside blocks.
fn output_named<'d>(declarations: &'d Declarations, target: &ast::Expr) -> Option<&'d Varying> {
    let key = match &target.content {
        ExprData::Dot(base, member) => {
            let ExprData::Variable(instance) = &base.content else {
                return None;
            };
            let block = declarations.interface_blocks.iter().find(|b| {
                b.direction == Direction::Out
                    && !b.instance_is_array
                    && b.instance.as_deref() == Some(instance.as_str())
            })?;
            format!("{}.{}", block.name, member.as_str())
        }
        ExprData::Variable(name) => {
            return declarations
                .varyings(Direction::Out)
                .find(|v| match v.block {
                    None => v.key == name.as_str(),
                    Some(b) => {
                        let block = &declarations.interface_blocks[b];
                        block.instance.is_none()
                            && v.key == format!("{}.{}", block.name, name.as_str())
                    }
                })
        }
        _ => return None,
    };
    declarations.varyings(Direction::Out).find(|v| v.key == key)
}

/// The input an assignment's value names for vertex `index`: `instance[i].member` or
/// `variable[i]`.
fn input_named<'d>(
    declarations: &'d Declarations,
    value: &ast::Expr,
    index: Index,
) -> Option<&'d Varying> {
    let key = match &value.content {
        ExprData::Dot(base, member) => {
            let ExprData::Bracket(array, at) = &base.content else {
                return None;
            };
            let ExprData::Variable(instance) = &array.content else {
                return None;
            };
            let block = declarations.interface_blocks.iter().find(|b| {
                b.direction == Direction::In
                    && b.instance_is_array
                    && b.instance.as_deref() == Some(instance.as_str())
            })?;
            if !index.matches(at) {
                return None;
            }
            format!("{}.{}", block.name, member.as_str())
        }
        ExprData::Bracket(array, at) => {
            let ExprData::Variable(name) = &array.content else {
                return None;
            };
            if !index.matches(at) {
                return None;
            }
            name.as_str().to_owned()
        }
        _ => return None,
    };
    declarations
        .varyings(Direction::In)
        .find(|v| v.key == key && (v.block.is_some() || !key.contains('.')))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frontend::{parse_shader, InputLimits, SourceFile, Stage};

    const REFERENCE: &str =
        include_str!("../../reference_shaders/texture_to_cube_instancing_geometry.glsl");

    fn recognised(text: &str) -> Option<PassThrough> {
        let file = SourceFile::new("test_geometry.glsl", text);
        let shader = parse_shader(file, Stage::Geometry, &InputLimits::default())
            .expect("the test shader parses");
        pass_through(&shader)
    }

    /// The reference solution's `main` with `from` replaced by `to`, which must be there.
    fn changed(from: &str, to: &str) -> String {
        assert!(REFERENCE.contains(from), "the reference has `{from}`");
        REFERENCE.replacen(from, to, 1)
    }

    #[test]
    fn the_lab_reference_is_a_pass_through() {
        assert_eq!(
            recognised(REFERENCE),
            Some(PassThrough {
                layer_key: "vs_layer".into()
            })
        );
    }

    #[test]
    fn loops_written_out_and_other_counters_are_pass_throughs() {
        let body = |k: i32| {
            format!(
                "gl_Layer = vs_layer[{k}]; gl_Position = gl_in[{k}].gl_Position; \
                 out_data.tex_coord = in_data[{k}].tex_coord; \
                 out_data.normal_ws = in_data[{k}].normal_ws; \
                 out_data.position_ws = in_data[{k}].position_ws; EmitVertex();\n"
            )
        };
        let start = REFERENCE.find("void main()").unwrap();
        let written_out = format!(
            "{}void main() {{\n{}{}{}}}\n",
            &REFERENCE[..start],
            body(0),
            body(1),
            body(2)
        );
        assert!(recognised(&written_out).is_some());
        let other_loop = changed(
            "for (int i = 0; i < 3; i++)",
            "for (int i = 0; i < gl_in.length(); ++i)",
        );
        assert!(recognised(&other_loop).is_some());
        assert!(recognised(&changed("    EndPrimitive();\n", "")).is_some());
    }

    /// Each of these draws something else than its input triangle on its vertex's layer
    /// (or might), so it must run as written.
    #[test]
    fn anything_else_runs_as_written() {
        let cases = [
            // The layer of another vertex, or changed.
            changed("gl_Layer = vs_layer[i];", "gl_Layer = vs_layer[0];"),
            changed("gl_Layer = vs_layer[i];", "gl_Layer = vs_layer[i] + 1;"),
            changed("gl_Layer = vs_layer[i];", ""),
            // Vertices out of order, a position or an output changed or left out.
            changed("gl_in[i].gl_Position;", "gl_in[2 - i].gl_Position;"),
            changed("gl_in[i].gl_Position;", "gl_in[i].gl_Position * 2.0;"),
            changed("in_data[i].normal_ws;", "in_data[0].normal_ws;"),
            changed("in_data[i].normal_ws;", "-in_data[i].normal_ws;"),
            changed("in_data[i].normal_ws;", "in_data[i].position_ws;"),
            changed("out_data.normal_ws = in_data[i].normal_ws;", ""),
            // Something else in the body or around it.
            changed("EmitVertex();", "EmitVertex(); EmitVertex();"),
            changed("EndPrimitive();", "EndPrimitive(); EmitVertex();"),
            changed(
                "        EmitVertex();\n",
                "        if (i < 3) EmitVertex();\n",
            ),
            changed(
                "gl_Layer = vs_layer[i];",
                "gl_Layer = vs_layer[i]; gl_PrimitiveID = 1;",
            ),
            // Another loop, another layout.
            changed("i < 3;", "i < 2;"),
            changed("int i = 0;", "int i = 1;"),
            changed("max_vertices = 3", "max_vertices = 2"),
            changed(
                "layout(triangles) in;",
                "layout(triangles, invocations = 2) in;",
            ),
            // A function or global of its own.
            changed("void main()", "int calls = 0;\nvoid main()"),
            changed("void main()", "void helper() {}\nvoid main()"),
            // Preprocessing that naga might see otherwise than the recogniser does.
            changed(
                "    for (int i",
                "#ifndef GL_core_profile\n#define i (2 - i)\n#endif\n    for (int i",
            ),
            changed("void main()", "#define EMIT EmitVertex()\nvoid main()"),
        ];
        for (k, case) in cases.iter().enumerate() {
            assert_eq!(recognised(case), None, "case {k}:\n{case}");
        }
    }

    /// In the loop, a bare `i` is the counter, even where an output of a block without an
    /// instance name is called `i`: assigning to it changes the loop, not the output.
    #[test]
    fn an_output_shadowed_by_the_counter_is_not_copied() {
        let shader = "#version 450 core
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in VertexData { vec2 tex_coord; flat int i; } in_data[];
flat in int vs_layer[];
out VertexData { vec2 tex_coord; flat int i; };
void main() {
    for (int i = 0; i < 3; i++) {
        gl_Layer = vs_layer[i];
        gl_Position = gl_in[i].gl_Position;
        tex_coord = in_data[i].tex_coord;
        i = in_data[i].i;
        EmitVertex();
    }
    EndPrimitive();
}
";
        assert_eq!(recognised(shader), None);
        // Written out, the same copies are a pass-through: no counter to shadow.
        let body = |k: i32| {
            format!(
                "gl_Layer = vs_layer[{k}]; gl_Position = gl_in[{k}].gl_Position; \
                 tex_coord = in_data[{k}].tex_coord; i = in_data[{k}].i; EmitVertex();\n"
            )
        };
        let start = shader.find("void main()").unwrap();
        let written_out = format!(
            "{}void main() {{\n{}{}{}}}\n",
            &shader[..start],
            body(0),
            body(1),
            body(2)
        );
        assert!(recognised(&written_out).is_some(), "{written_out}");
    }
}
