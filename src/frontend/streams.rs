//! GL's rules on vertex streams that glslang does not hold a desktop shader to, and Mesa
//! does: the stream of `EmitStreamVertex(stream)` and `EndStreamPrimitive(stream)` is a
//! constant integral expression (GLSL 4.50 section 8.15), and a stream other than 0 needs
//! `points` output (OpenGL 4.5 section 11.3.4.2; Mesa refuses it when it links).

use std::collections::HashSet;
use std::ops::Range;

use glsl_lang::ast::{self, ExprData};
use glsl_lang::visitor::{Host, Visit, Visitor};

use super::declarations::{const_int, span_of, Constants};
use super::diagnostic::Diagnostic;
use super::geometry::OutputPrimitive;

const FUNCTIONS: [&str; 2] = ["EmitStreamVertex", "EndStreamPrimitive"];

/// The first call that breaks a rule on streams in `unit`, a geometry shader with `output`
/// primitives (None where it declares none).
pub fn stream_rules(
    unit: &ast::TranslationUnit,
    constants: &Constants,
    output: Option<OutputPrimitive>,
) -> Option<Diagnostic> {
    let consts = ConstNames::of(unit);
    let mut calls = Calls(Vec::new());
    unit.visit(&mut calls);
    calls.0.into_iter().find_map(|(name, call, argument)| {
        let stream = span_of(&argument.span);
        match const_int(&argument, constants) {
            Some(0) => None,
            Some(n) if output != Some(OutputPrimitive::Points) => Some(
                Diagnostic::error(format!(
                    "`{name}({n})`: a stream other than 0 needs `points` output"
                ))
                .with_primary(call, "")
                .with_note("OpenGL 4.5, section 11.3.4.2: only a geometry shader whose output primitive is `points` may emit to several streams; with `triangle_strip` output, write `EmitVertex()` and `EndPrimitive()` (stream 0)"),
            ),
            Some(_) => None,
            // A name that no `const` declares (or a call of a function): not a constant.
            None if !is_constant(&argument, &consts) => Some(
                Diagnostic::error(format!(
                    "the stream of `{name}` must be a constant integral expression"
                ))
                .with_primary(stream, "not a constant")
                .with_note("GLSL 4.50, section 8.15: `stream` is a constant integral expression, such as `0` or a `const int`; stream 0 is what `EmitVertex()` writes"),
            ),
            // Constant, but of a value the grader does not fold: the rewrite says what it
            // cannot translate.
            None => None,
        }
    })
}

/// Whether `expr` may be a constant expression: literals, `const` names, the built-in
/// constants (`gl_MaxVertexStreams`), constructors, built-in functions and operators over
/// them. A name no `const` declares, another built-in variable (`gl_InvocationID`), or a
/// call of the shader's own function is not.
pub(crate) fn is_constant(expr: &ast::Expr, consts: &ConstNames) -> bool {
    let constant = |e: &ast::Expr| is_constant(e, consts);
    match &expr.content {
        ExprData::Variable(name) => {
            consts.names.contains(name.as_str()) || name.as_str().starts_with("gl_Max")
        }
        ExprData::IntConst(_)
        | ExprData::UIntConst(_)
        | ExprData::BoolConst(_)
        | ExprData::FloatConst(_)
        | ExprData::DoubleConst(_) => true,
        ExprData::Unary(_, inner) => constant(inner),
        ExprData::Binary(_, a, b) => constant(a) && constant(b),
        ExprData::Ternary(c, a, b) => constant(c) && constant(a) && constant(b),
        ExprData::FunCall(callee, arguments) => {
            let own_function = match &callee.content {
                ast::FunIdentifierData::TypeSpecifier(_) => false,
                ast::FunIdentifierData::Expr(callee) => match &callee.content {
                    ExprData::Variable(name) => consts.functions.contains(name.as_str()),
                    _ => true,
                },
            };
            !own_function && arguments.iter().all(constant)
        }
        _ => false,
    }
}

/// Every name a `const` declaration declares, at any scope, and the shader's own
/// functions.
pub(crate) struct ConstNames {
    names: HashSet<String>,
    functions: HashSet<String>,
}

impl ConstNames {
    pub(crate) fn of(unit: &ast::TranslationUnit) -> Self {
        let mut found = ConstNames {
            names: HashSet::new(),
            functions: HashSet::new(),
        };
        unit.visit(&mut found);
        found
    }
}

impl Visitor for ConstNames {
    fn visit_function_prototype(&mut self, prototype: &ast::FunctionPrototype) -> Visit {
        self.functions.insert(prototype.name.as_str().to_owned());
        Visit::Children
    }

    fn visit_init_declarator_list(&mut self, list: &ast::InitDeclaratorList) -> Visit {
        let constant = list.head.ty.qualifier.as_ref().is_some_and(|q| {
            q.qualifiers.iter().any(|q| {
                matches!(
                    &q.content,
                    ast::TypeQualifierSpecData::Storage(s)
                        if matches!(s.content, ast::StorageQualifierData::Const)
                )
            })
        });
        if constant {
            let head = list.head.name.iter().map(|n| n.as_str().to_owned());
            let tail = list.tail.iter().map(|t| t.ident.ident.as_str().to_owned());
            self.names.extend(head.chain(tail));
        }
        Visit::Children
    }
}

/// The calls of the stream functions: name, the call's range, the stream argument.
struct Calls(Vec<(&'static str, Range<usize>, ast::Expr)>);

impl Visitor for Calls {
    fn visit_expr(&mut self, expr: &ast::Expr) -> Visit {
        if let ExprData::FunCall(callee, arguments) = &expr.content {
            if let ast::FunIdentifierData::Expr(callee) = &callee.content {
                if let ExprData::Variable(name) = &callee.content {
                    let function = FUNCTIONS.iter().find(|f| **f == name.as_str());
                    if let (Some(function), [argument]) = (function, arguments.as_slice()) {
                        self.0
                            .push((function, span_of(&expr.span), argument.clone()));
                    }
                }
            }
        }
        Visit::Children
    }
}
