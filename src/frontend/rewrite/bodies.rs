//! The function bodies and parameters: built-ins renamed to what the stage has, samplers
//! passed as a texture and a sampler, interface-block members and geometry-shader inputs
//! reached through the globals they became, `main` renamed where the stage is emulated,
//! and a fallback `return` where a non-void function can run off its end.

use std::collections::{BTreeSet, HashMap};
use std::ops::Range;

use glsl_lang::ast::{self, ExprData, ExternalDeclarationData, FunIdentifierData};
use glsl_lang::visitor::{Host, Visit, Visitor};

use super::{sampler_variable, Rewriter, RESERVED_PREFIX, STUDENT_MAIN};
use crate::frontend::declarations::{span_of, Declarations, Refusal};
use crate::frontend::splice::{Origin, Splicer};
use crate::frontend::stage::Stage;
use crate::frontend::types::{GlslType, SamplerType};

impl Rewriter<'_, '_> {
    pub(super) fn bodies(&mut self) {
        let parts = self.parts;
        let text = parts.text;
        let emulated = self.form.is_emulated();
        let context = BodyContext::new(parts.declarations, parts.stage, text, emulated);
        let gs_input_length = self.gs_input_length();
        let mut walker = BodyWalker {
            splicer: &mut self.splicer,
            text,
            context: &context,
            parameter_samplers: HashMap::new(),
            refusals: Vec::new(),
            builtins: BTreeSet::new(),
            gs_input_length,
        };
        for external in &parts.unit.0 {
            match &external.content {
                ExternalDeclarationData::FunctionDefinition(definition) => {
                    walker.parameter_samplers.clear();
                    walker.prototype(&definition.prototype);
                    if emulated && definition.prototype.name.as_str() == "main" {
                        walker
                            .splicer
                            .rewrite(span_of(&definition.prototype.name.span), STUDENT_MAIN);
                    }
                    definition.statement.visit(&mut walker);
                    if let Some(fallback) = fallback_return(definition, text) {
                        let body = span_of(&definition.statement.span);
                        walker.splicer.insert(
                            body.end.saturating_sub(1),
                            format!(" return {fallback}; "),
                            Origin::Synthetic,
                        );
                    }
                }
                ExternalDeclarationData::Declaration(declaration) => match &declaration.content {
                    ast::DeclarationData::FunctionPrototype(prototype) => {
                        walker.parameter_samplers.clear();
                        walker.prototype(prototype);
                    }
                    // An initialiser the globals pass made a function's body is code too.
                    ast::DeclarationData::InitDeclaratorList(list)
                        if !super::globals::initialised_globals(list, text).is_empty() =>
                    {
                        walker.parameter_samplers.clear();
                        let initializers = std::iter::once(&list.head.initializer)
                            .chain(list.tail.iter().map(|t| &t.initializer));
                        for initializer in initializers.flatten() {
                            initializer.visit(&mut walker);
                        }
                    }
                    _ => {}
                },
                ExternalDeclarationData::Preprocessor(_) => {}
            }
        }
        self.refusals.append(&mut walker.refusals);
        self.resolved.builtins = std::mem::take(&mut walker.builtins);
    }
}

/// What a non-void function returns where it runs off its end. GLSL allows a path without
/// a `return` (the value is undefined there); naga does not, so the end of such a body
/// gets `return T(0);` (dead code where every path already returns). `None` for `void`,
/// for a body that ends in a `return`, and for types that `T(0)` does not construct.
fn fallback_return(definition: &ast::FunctionDefinition, text: &str) -> Option<String> {
    let ends_in_return = definition
        .statement
        .statement_list
        .last()
        .is_some_and(|last| {
            matches!(&last.content, ast::StatementData::Jump(jump)
            if matches!(jump.content, ast::JumpStatementData::Return(_)))
        });
    if ends_in_return {
        return None;
    }
    let ty = &definition.prototype.ty.ty;
    if ty.array_specifier.is_some() {
        return None;
    }
    if !matches!(GlslType::from_ast(&ty.ty.content), GlslType::Numeric { .. }) {
        return None;
    }
    Some(format!("{}(0)", &text[span_of(&ty.ty.span)]))
}

/// Names the body rewrite looks for, gathered once per shader.
struct BodyContext<'d> {
    stage: Stage,
    samplers: HashMap<&'d str, SamplerType>,
    loose_bools: HashMap<&'d str, &'static str>,
    /// Interface-block instance name -> (is an array, member name -> generated variable).
    instances: HashMap<&'d str, (bool, HashMap<String, String>)>,
    functions: &'d BTreeSet<String>,
    /// Whether the shader enables an extension that lets a vertex shader write `gl_Layer`.
    layer_extension: bool,
    /// Whether the stage runs as compute in the renderer's emulation.
    emulated: bool,
}

/// Extensions that let a vertex shader write `gl_Layer` and `gl_ViewportIndex`.
pub const LAYER_EXTENSIONS: [&str; 3] = [
    "GL_ARB_shader_viewport_layer_array",
    "GL_AMD_vertex_shader_layer",
    "GL_NV_viewport_array2",
];

impl<'d> BodyContext<'d> {
    fn new(declarations: &'d Declarations, stage: Stage, text: &str, emulated: bool) -> Self {
        let mut instances = HashMap::new();
        for block in &declarations.interface_blocks {
            if let Some(instance) = &block.instance {
                let members = block
                    .members
                    .iter()
                    .map(|&i| {
                        let v = &declarations.varyings[i];
                        let member = v.key.rsplit('.').next().unwrap_or(&v.key).to_owned();
                        (member, v.variable.clone())
                    })
                    .collect();
                instances.insert(instance.as_str(), (block.instance_is_array, members));
            }
        }
        BodyContext {
            stage,
            samplers: declarations
                .samplers
                .iter()
                .map(|s| (s.name.as_str(), s.ty))
                .collect(),
            loose_bools: declarations
                .loose_uniforms
                .iter()
                .filter_map(|u| u.ty.host_shareable_bool().map(|t| (u.name.as_str(), t)))
                .collect(),
            instances,
            functions: &declarations.functions,
            layer_extension: crate::frontend::declarations::find_extensions(text)
                .iter()
                .any(|e| LAYER_EXTENSIONS.contains(&e.as_str())),
            emulated,
        }
    }
}

struct BodyWalker<'s, 'a, 'c> {
    splicer: &'s mut Splicer<'a>,
    text: &'a str,
    context: &'c BodyContext<'c>,
    parameter_samplers: HashMap<String, SamplerType>,
    refusals: Vec<Refusal>,
    builtins: BTreeSet<String>,
    gs_input_length: u32,
}

/// Built-ins renamed in each stage, and what they become.
fn builtin_replacement(stage: Stage, emulated: bool, name: &str) -> Option<&'static str> {
    if emulated && stage == Stage::Vertex {
        match name {
            "gl_VertexID" | "gl_VertexIndex" => return Some("int(_sg_vertex_index)"),
            "gl_InstanceID" | "gl_InstanceIndex" => return Some("int(_sg_instance_index)"),
            "gl_Position" => return Some("_sg_gl_Position"),
            "gl_PointSize" => return Some("_sg_gl_PointSize"),
            _ => {}
        }
    }
    Some(match (stage, name) {
        (_, "gl_VertexID") => "int(gl_VertexIndex)",
        (_, "gl_InstanceID") => "int(gl_InstanceIndex)",
        (Stage::Vertex | Stage::Geometry, "gl_Layer") => "_sg_gl_Layer",
        (Stage::Vertex | Stage::Geometry, "gl_ViewportIndex") => "_sg_gl_ViewportIndex",
        (Stage::Geometry, "gl_Position") => "_sg_gl_Position",
        (Stage::Geometry, "gl_PointSize") => "_sg_gl_PointSize",
        (Stage::Geometry, "gl_InvocationID") => "_sg_gl_InvocationID",
        (Stage::Geometry, "gl_PrimitiveIDIn") => "_sg_gl_PrimitiveIDIn",
        (Stage::Geometry, "gl_PrimitiveID") => "_sg_gl_PrimitiveID",
        _ => return None,
    })
}

impl BodyWalker<'_, '_, '_> {
    fn refuse(&mut self, range: Range<usize>, message: impl Into<String>, note: Option<String>) {
        self.refusals.push(Refusal {
            range,
            message: message.into(),
            note,
        });
    }

    fn sampler_of(&self, name: &str) -> Option<SamplerType> {
        self.parameter_samplers
            .get(name)
            .copied()
            .or_else(|| self.context.samplers.get(name).copied())
    }

    /// Sampler parameters become a texture and a sampler parameter.
    fn prototype(&mut self, prototype: &ast::FunctionPrototype) {
        for parameter in &prototype.parameters {
            let (ty, name, end) = match &parameter.content {
                ast::FunctionParameterDeclarationData::Named(_, declarator) => (
                    &declarator.ty,
                    Some(declarator.ident.ident.as_str().to_owned()),
                    span_of(&declarator.span).end,
                ),
                ast::FunctionParameterDeclarationData::Unnamed(_, ty) => {
                    (ty, None, span_of(&ty.span).end)
                }
            };
            if let GlslType::Sampler(sampler) = GlslType::from_ast(&ty.ty.content) {
                self.splicer.rewrite(span_of(&ty.ty.span), sampler.texture);
                let extra = match &name {
                    Some(name) => format!(", {} {}", sampler.sampler(), sampler_variable(name)),
                    None => format!(", {}", sampler.sampler()),
                };
                self.splicer
                    .insert(end, extra, Origin::Rewrite(span_of(&parameter.span)));
                if let Some(name) = name {
                    self.parameter_samplers.insert(name, sampler);
                }
            }
        }
    }

    /// Checks that a span really holds the token we are about to rewrite: a token that came
    /// out of a macro expansion has no place of its own in the text to edit.
    fn token_at(&mut self, range: &Range<usize>, expected: &str) -> bool {
        if self.text.get(range.clone()) == Some(expected) {
            return true;
        }
        self.refuse(
            range.clone(),
            format!("`{expected}` comes out of a macro here, and the grader must rewrite it"),
            Some(format!(
                "write `{expected}` directly instead of through a macro"
            )),
        );
        false
    }

    fn variable(&mut self, identifier: &ast::Identifier) {
        let name = identifier.as_str();
        let range = span_of(&identifier.span);
        if name.starts_with(RESERVED_PREFIX) {
            self.refuse(
                range,
                format!("names starting with `{RESERVED_PREFIX}` are reserved for the grader's generated code"),
                Some("rename this variable".into()),
            );
            return;
        }
        if name.starts_with("gl_") {
            self.builtins.insert(name.to_owned());
        }
        if self.context.stage == Stage::Vertex
            && matches!(name, "gl_Layer" | "gl_ViewportIndex")
            && !self.context.layer_extension
        {
            self.refuse(
                range,
                format!("`{name}` in a vertex shader needs `#extension GL_ARB_shader_viewport_layer_array : require`"),
                Some("without the extension only a geometry shader may write the layer".into()),
            );
            return;
        }
        if let Some(replacement) =
            builtin_replacement(self.context.stage, self.context.emulated, name)
        {
            if self.token_at(&range, name) {
                self.splicer.rewrite(range, replacement);
            }
            return;
        }
        if name == "gl_in" {
            self.refuse(
                range,
                "`gl_in` must be indexed and a member read, e.g. `gl_in[i].gl_Position`",
                None,
            );
            return;
        }
        if let Some(sampler) = self.sampler_of(name) {
            if self.token_at(&range, name) {
                self.splicer.rewrite(
                    range,
                    format!("{}({name}, {})", sampler.combined, sampler_variable(name)),
                );
            }
            return;
        }
        if let Some(carrier) = self.context.loose_bools.get(name) {
            if self.token_at(&range, name) {
                let replacement = if *carrier == "uint" {
                    format!("({name} != 0u)")
                } else {
                    format!("notEqual({name}, {carrier}(0u))")
                };
                self.splicer.rewrite(range, replacement);
            }
            return;
        }
        if self.context.instances.contains_key(name) {
            self.refuse(
                range,
                format!("`{name}` is used as a whole; the grader supports interface blocks member by member"),
                Some(format!("read or write its members, e.g. `{name}.member`")),
            );
        }
    }

    /// `instance.member` and `instance[i].member` of an interface block, and `gl_in[i].x`.
    fn member_access(
        &mut self,
        whole: &ast::Expr,
        base: &ast::Expr,
        field: &ast::Identifier,
    ) -> bool {
        let whole_range = span_of(&whole.span);
        let (variable, index) = match &base.content {
            ExprData::Variable(v) => (v, None),
            ExprData::Bracket(array, index) => match &array.content {
                ExprData::Variable(v) => (v, Some(index)),
                _ => return false,
            },
            _ => return false,
        };
        let name = variable.as_str();
        let replacement = if name == "gl_in" {
            if self.context.stage != Stage::Geometry {
                return false;
            }
            match field.as_str() {
                "gl_Position" => "_sg_gl_in_Position".to_owned(),
                "gl_PointSize" => "_sg_gl_in_PointSize".to_owned(),
                other => {
                    self.refuse(
                        span_of(&field.span),
                        format!("`gl_in[].{other}` is not supported"),
                        None,
                    );
                    return true;
                }
            }
        } else if let Some((_, members)) = self.context.instances.get(name) {
            match members.get(field.as_str()) {
                Some(variable) => variable.clone(),
                None => {
                    self.refuse(
                        whole_range,
                        format!(
                            "the interface block `{name}` has no member `{}`",
                            field.as_str()
                        ),
                        None,
                    );
                    return true;
                }
            }
        } else {
            return false;
        };
        self.builtins
            .extend((name == "gl_in").then(|| "gl_in".to_owned()));
        let variable_range = span_of(&variable.span);
        if !self.token_at(&variable_range, name) {
            return true;
        }
        self.splicer.rewrite(variable_range, replacement);
        let base_end = span_of(&base.span).end;
        self.splicer.delete(base_end..whole_range.end);
        if let Some(index) = index {
            self.expr(index);
        }
        true
    }

    fn call(&mut self, whole: &ast::Expr, callee: &ast::FunIdentifier, arguments: &[ast::Expr]) {
        let whole_range = span_of(&whole.span);
        let (name, name_range) = match &callee.content {
            FunIdentifierData::Expr(expr) => match &expr.content {
                ExprData::Variable(v) => (Some(v.as_str().to_owned()), span_of(&v.span)),
                ExprData::Dot(base, method) if method.as_str() == "length" => {
                    self.length_call(whole, base);
                    return;
                }
                _ => {
                    self.expr(expr);
                    (None, 0..0)
                }
            },
            FunIdentifierData::TypeSpecifier(ty) => match &ty.ty.content {
                ast::TypeSpecifierNonArrayData::TypeName(name) => {
                    (Some(name.as_str().to_owned()), span_of(&ty.span))
                }
                _ => (None, 0..0),
            },
        };
        let name = name.unwrap_or_default();
        let stage = self.context.stage;
        match name.as_str() {
            "EmitVertex" | "EndPrimitive" => {
                if stage == Stage::Geometry {
                    if self.token_at(&name_range, &name) {
                        self.splicer.rewrite(name_range, format!("_sg_{name}"));
                    }
                } else {
                    self.refuse(
                        name_range,
                        format!("`{name}()` exists only in geometry shaders"),
                        Some(format!("this is a {stage} shader")),
                    );
                }
            }
            "EmitStreamVertex" | "EndStreamPrimitive" => self.refuse(
                name_range,
                "several geometry-shader output streams are not supported",
                Some("use `EmitVertex()` and `EndPrimitive()`".into()),
            ),
            n if n.starts_with("atomic") || n.starts_with("imageAtomic") => self.refuse(
                name_range,
                format!("`{n}` is not supported: the grader's shaders may not use atomics"),
                None,
            ),
            // Outside the fragment stage there are no derivatives, so GL samples the base
            // level; naga wants that said explicitly.
            "texture"
                if stage != Stage::Fragment
                    && self.token_at(&name_range, "texture")
                    && self.text.as_bytes().get(whole_range.end - 1) == Some(&b')') =>
            {
                self.splicer.rewrite(name_range, "textureLod");
                self.splicer.insert(
                    whole_range.end - 1,
                    ", 0.0",
                    Origin::Rewrite(whole_range.clone()),
                );
            }
            _ => {}
        }
        let user_function = self.context.functions.contains(&name);
        for argument in arguments {
            if user_function {
                if let ExprData::Variable(v) = &argument.content {
                    if self.sampler_of(v.as_str()).is_some() {
                        let range = span_of(&v.span);
                        if self.token_at(&range, v.as_str()) {
                            self.splicer.insert(
                                range.end,
                                format!(", {}", sampler_variable(v.as_str())),
                                Origin::Rewrite(range.clone()),
                            );
                        }
                        continue;
                    }
                }
            }
            self.expr(argument);
        }
    }

    /// `gl_in.length()` and `in_data.length()` are the input primitive's vertex count.
    fn length_call(&mut self, whole: &ast::Expr, base: &ast::Expr) {
        if let ExprData::Variable(v) = &base.content {
            let is_input_array = v.as_str() == "gl_in"
                || self
                    .context
                    .instances
                    .get(v.as_str())
                    .is_some_and(|(array, _)| *array);
            if is_input_array && self.context.stage == Stage::Geometry {
                self.splicer
                    .rewrite(span_of(&whole.span), format!("{}", self.gs_input_length));
                return;
            }
        }
        self.expr(base);
    }

    fn expr(&mut self, expr: &ast::Expr) {
        match &expr.content {
            ExprData::Variable(identifier) => self.variable(identifier),
            ExprData::IntConst(_)
            | ExprData::UIntConst(_)
            | ExprData::BoolConst(_)
            | ExprData::FloatConst(_)
            | ExprData::DoubleConst(_) => {}
            ExprData::Unary(_, e) | ExprData::PostInc(e) | ExprData::PostDec(e) => self.expr(e),
            ExprData::Binary(_, a, b) | ExprData::Bracket(a, b) | ExprData::Comma(a, b) => {
                self.expr(a);
                self.expr(b);
            }
            ExprData::Assignment(a, _, b) => {
                self.component_of_indexed(a);
                self.expr(a);
                self.expr(b);
            }
            ExprData::Ternary(a, b, c) => {
                self.expr(a);
                self.expr(b);
                self.expr(c);
            }
            ExprData::FunCall(callee, arguments) => self.call(expr, callee, arguments),
            ExprData::Dot(base, field) => {
                if !self.member_access(expr, base, field) {
                    self.expr(base);
                }
            }
        }
    }
}

impl BodyWalker<'_, '_, '_> {
    /// `m[i].w = x` (one component of a matrix column or of an array element) as
    /// `m[i][3] = x`: the same in GLSL, and naga cannot store through the swizzle. Left
    /// alone where a struct of the shader has a member of that name.
    fn component_of_indexed(&mut self, target: &ast::Expr) {
        let ExprData::Dot(base, field) = &target.content else {
            return;
        };
        if !matches!(base.content, ExprData::Bracket(..)) {
            return;
        }
        let index = match field.as_str() {
            "x" | "r" | "s" => 0,
            "y" | "g" | "t" => 1,
            "z" | "b" | "p" => 2,
            "w" | "a" | "q" => 3,
            _ => return,
        };
        if struct_has_member(self.text, field.as_str()) {
            return;
        }
        let field_range = span_of(&field.span);
        let base_end = span_of(&base.span).end;
        if base_end > field_range.start || !self.text[base_end..field_range.start].trim().eq(".") {
            return;
        }
        self.splicer
            .rewrite(base_end..field_range.end, format!("[{index}]"));
    }

    /// `a = x, EmitVertex();` as `{ a = x; EmitVertex(); }`: GLSL lets a void call stand in
    /// a comma expression, naga does not.
    fn split_comma_statement(&mut self, statement: &ast::Statement) {
        let ast::StatementData::Expression(expression) = &statement.content else {
            return;
        };
        let Some(expr) = &expression.content.0 else {
            return;
        };
        let mut operands = Vec::new();
        let mut top = expr;
        while let ExprData::Comma(a, b) = &top.content {
            operands.push(b.as_ref());
            top = a;
        }
        if operands.is_empty() {
            return;
        }
        operands.push(top);
        operands.reverse();
        let calls_function = operands.iter().any(|e| {
            matches!(
                &e.content,
                ExprData::FunCall(
                    ast::FunIdentifier {
                        content: FunIdentifierData::Expr(_),
                        ..
                    },
                    _
                )
            )
        });
        if !calls_function {
            return;
        }
        let whole = span_of(&statement.span);
        self.splicer.insert(whole.start, "{ ", Origin::Synthetic);
        for pair in operands.windows(2) {
            let (end, start) = (span_of(&pair[0].span).end, span_of(&pair[1].span).start);
            if let Some(comma) = self.text[end..start].find(',') {
                self.splicer.rewrite(end + comma..end + comma + 1, ";");
            }
        }
        self.splicer.insert(whole.end, " }", Origin::Synthetic);
    }
}

/// A non-empty case of a switch that runs on into its `default:` label.
pub(crate) struct RunOn {
    /// The byte range of the `default:` label.
    pub label: Range<usize>,
    /// Whether that default does nothing but `break;` (or ends the switch): then the run-on
    /// is a break, and the rewrite writes one.
    pub trivial: bool,
}

/// The run-ons into `default:` of a switch's body.
pub(crate) fn run_ons_into_default(body: &[ast::Statement]) -> Vec<RunOn> {
    use ast::{JumpStatementData as J, StatementData as S};
    let mut run_ons = Vec::new();
    let mut open = false;
    for (i, statement) in body.iter().enumerate() {
        match &statement.content {
            S::CaseLabel(label) => {
                if open && matches!(label.content, ast::CaseLabelData::Def) {
                    let trivial = match body.get(i + 1).map(|s| &s.content) {
                        None => true,
                        Some(S::Jump(jump)) => matches!(jump.content, J::Break),
                        Some(_) => false,
                    };
                    run_ons.push(RunOn {
                        label: span_of(&statement.span),
                        trivial,
                    });
                }
                open = false;
            }
            _ if ends_in_jump(statement) => open = false,
            _ => open = true,
        }
    }
    run_ons
}

/// Whether control cannot run on past this statement: a jump, or a block ending in one.
pub(crate) fn ends_in_jump(statement: &ast::Statement) -> bool {
    use ast::{JumpStatementData as J, StatementData as S};
    match &statement.content {
        S::Jump(jump) => matches!(
            jump.content,
            J::Break | J::Continue | J::Return(_) | J::Discard
        ),
        S::Compound(block) => block.statement_list.last().is_some_and(ends_in_jump),
        _ => false,
    }
}

/// Whether a struct the shader declares has a member called `name`.
fn struct_has_member(text: &str, name: &str) -> bool {
    text.match_indices("struct").any(|(at, _)| {
        let Some(open) = text[at..].find('{').map(|i| at + i) else {
            return false;
        };
        let close = text[open..].find('}').map_or(text.len(), |i| open + i);
        text[open..close]
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .any(|word| word == name)
    })
}

impl Visitor for BodyWalker<'_, '_, '_> {
    fn visit_expr(&mut self, expr: &ast::Expr) -> Visit {
        self.expr(expr);
        Visit::Parent
    }

    fn visit_statement(&mut self, statement: &ast::Statement) -> Visit {
        self.split_comma_statement(statement);
        Visit::Children
    }

    fn visit_switch_statement(&mut self, switch: &ast::SwitchStatement) -> Visit {
        // A case that runs on into `default: break;` breaks: said so, since lavapipe loses
        // the device on the SPIR-V of a run-on after grouped labels.
        for run_on in run_ons_into_default(&switch.body) {
            if run_on.trivial {
                self.splicer
                    .insert(run_on.label.start, "break; ", Origin::Synthetic);
            }
        }
        Visit::Children
    }
}
