//! Unrolling loops with a constant trip count, for the stages the renderer runs as compute.
//!
//! The lab's 18-vertex geometry shader walks the six faces in a loop. Run as compute on a
//! CPU driver, every iteration then does at run time what a constant loop counter would
//! let the compiler do once: count emitted vertices, test the strip and the limit, and
//! compute slot addresses. llvmpipe does not unroll a loop that large, so the emulation
//! does it in the source: `for (int face = 0; face < 6; face++) BODY` becomes six copies of
//! `{ const int face = K; BODY }`. (Line numbers move; nothing maps this text back to the
//! student's, since it is only compiled once the text as written has been.) Measured on lavapipe (docs/performance.md), the 18-vertex
//! geometry stage takes 18 ms instead of 31.
//!
//! Only loops that cannot tell the difference are unrolled: the counter is declared in the
//! loop, starts at a literal, is compared with a literal and stepped by a literal, the body
//! never writes it, passes it to a user function (which might take it `inout`) or
//! `break`s or `continue`s, and the copies stay small. The input is generated text that
//! naga has already accepted, so diagnostics come from the loop as the student wrote it;
//! the caller compiles the unrolled text and keeps it only if naga accepts it too.

use std::collections::BTreeSet;
use std::ops::Range;

use glsl_lang::ast::{self, ExprData, StatementData};
use glsl_lang::visitor::{Host, Visit, Visitor};

use super::declarations::span_of;

/// More iterations than this stay a loop.
pub const MAX_TRIP_COUNT: i64 = 32;
/// Unrolled copies of one loop may add at most this many bytes.
pub const MAX_UNROLLED_BYTES: usize = 32 * 1024;

/// One loop to unroll: where it is, its counter and the counter's values.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Unrollable {
    range: Range<usize>,
    body: Range<usize>,
    counter: String,
    unsigned: bool,
    values: Vec<i64>,
}

/// The text with every unrollable loop unrolled, or `None` when there is none (or the text
/// does not parse, which leaves it as it is).
pub fn unroll_constant_loops(text: &str) -> Option<String> {
    let unit = super::parse::parse(text).ok()?;
    let functions: BTreeSet<String> = unit
        .0
        .iter()
        .filter_map(|declaration| match &declaration.content {
            ast::ExternalDeclarationData::FunctionDefinition(f) => {
                Some(f.prototype.name.as_str().to_owned())
            }
            _ => None,
        })
        .collect();
    let mut finder = LoopFinder {
        text,
        functions: &functions,
        found: Vec::new(),
    };
    unit.visit(&mut finder);
    if finder.found.is_empty() {
        return None;
    }
    let mut out = String::with_capacity(text.len() * 2);
    let mut cursor = 0;
    for lp in &finder.found {
        out.push_str(&text[cursor..lp.range.start]);
        let body = &text[lp.body.clone()];
        let ty = if lp.unsigned { "uint" } else { "int" };
        let suffix = if lp.unsigned { "u" } else { "" };
        for value in &lp.values {
            out.push_str(&format!(
                "{{ const {ty} {} = {value}{suffix}; {body} }} ",
                lp.counter
            ));
        }
        cursor = lp.range.end;
    }
    out.push_str(&text[cursor..]);
    Some(out)
}

struct LoopFinder<'t, 'f> {
    text: &'t str,
    functions: &'f BTreeSet<String>,
    found: Vec<Unrollable>,
}

impl Visitor for LoopFinder<'_, '_> {
    fn visit_iteration_statement(&mut self, statement: &ast::IterationStatement) -> Visit {
        match self.unrollable(statement) {
            Some(lp) => {
                self.found.push(lp);
                // Loops inside stay loops; a small inner loop the driver unrolls itself.
                Visit::Parent
            }
            None => Visit::Children,
        }
    }
}

fn literal(expr: &ast::Expr) -> Option<(i64, bool)> {
    match &expr.content {
        ExprData::IntConst(v) => Some((i64::from(*v), false)),
        ExprData::UIntConst(v) => Some((i64::from(*v), true)),
        _ => None,
    }
}

fn is_variable(expr: &ast::Expr, name: &str) -> bool {
    matches!(&expr.content, ExprData::Variable(v) if v.as_str() == name)
}

impl LoopFinder<'_, '_> {
    fn unrollable(&self, statement: &ast::IterationStatement) -> Option<Unrollable> {
        let ast::IterationStatementData::For(init, rest, body) = &statement.content else {
            return None;
        };
        // `int i = A` (or `uint`), one declarator, no qualifier, no array.
        let ast::ForInitStatementData::Declaration(declaration) = &init.content else {
            return None;
        };
        let ast::DeclarationData::InitDeclaratorList(list) = &declaration.content else {
            return None;
        };
        if !list.tail.is_empty() {
            return None;
        }
        let head = &list.head;
        if head.ty.qualifier.is_some()
            || head.array_specifier.is_some()
            || head.ty.ty.array_specifier.is_some()
        {
            return None;
        }
        let unsigned = match head.ty.ty.ty.content {
            ast::TypeSpecifierNonArrayData::Int => false,
            ast::TypeSpecifierNonArrayData::UInt => true,
            _ => return None,
        };
        let counter = head.name.as_ref()?.as_str().to_owned();
        let ast::InitializerData::Simple(start) = &head.initializer.as_ref()?.content else {
            return None;
        };
        let (start, _) = literal(start)?;
        // `i < B`, `i <= B`, `i > B` or `i >= B`.
        let ast::ConditionData::Expr(condition) = &rest.condition.as_ref()?.content else {
            return None;
        };
        let ExprData::Binary(op, left, right) = &condition.content else {
            return None;
        };
        if !is_variable(left, &counter) {
            return None;
        }
        let (bound, _) = literal(right)?;
        let holds = |v: i64| -> bool {
            match op.content {
                ast::BinaryOpData::Lt => v < bound,
                ast::BinaryOpData::Lte => v <= bound,
                ast::BinaryOpData::Gt => v > bound,
                ast::BinaryOpData::Gte => v >= bound,
                _ => false,
            }
        };
        if !matches!(
            op.content,
            ast::BinaryOpData::Lt
                | ast::BinaryOpData::Lte
                | ast::BinaryOpData::Gt
                | ast::BinaryOpData::Gte
        ) {
            return None;
        }
        // `i++`, `++i`, `i--`, `--i`, `i += C` or `i -= C`.
        let step = match &rest.post_expr.as_ref()?.content {
            ExprData::PostInc(e) if is_variable(e, &counter) => 1,
            ExprData::PostDec(e) if is_variable(e, &counter) => -1,
            ExprData::Unary(op, e) if is_variable(e, &counter) => match op.content {
                ast::UnaryOpData::Inc => 1,
                ast::UnaryOpData::Dec => -1,
                _ => return None,
            },
            ExprData::Assignment(target, op, amount) if is_variable(target, &counter) => {
                let (amount, _) = literal(amount)?;
                match op.content {
                    ast::AssignmentOpData::Add => amount,
                    ast::AssignmentOpData::Sub => -amount,
                    _ => return None,
                }
            }
            _ => return None,
        };
        if step == 0 {
            return None;
        }
        let mut values = Vec::new();
        let mut value = start;
        loop {
            // An unsigned counter never goes below zero: GL wraps it around, so the loop
            // would not end where these values say.
            if unsigned && value < 0 {
                return None;
            }
            if !holds(value) {
                break;
            }
            if values.len() as i64 >= MAX_TRIP_COUNT {
                return None;
            }
            values.push(value);
            value += step;
        }
        if values.is_empty() {
            return None;
        }
        let range = span_of(&statement.span);
        let body_range = span_of(&body.span);
        // Spans that do not hold what they should (a macro, say) leave the loop alone.
        let text = self.text;
        if !text.get(range.clone())?.starts_with("for")
            || body_range.start < range.start
            || body_range.end != range.end
            || text.get(body_range.clone()).is_none()
        {
            return None;
        }
        if body_range.len() * values.len() > MAX_UNROLLED_BYTES {
            return None;
        }
        let mut checker = BodyChecker {
            counter: &counter,
            functions: self.functions,
            safe: true,
        };
        body.visit(&mut checker);
        if !checker.safe {
            return None;
        }
        Some(Unrollable {
            range,
            body: body_range,
            counter,
            unsigned,
            values,
        })
    }
}

/// Whether a loop body leaves its counter and its control flow alone.
struct BodyChecker<'c, 'f> {
    counter: &'c str,
    functions: &'f BTreeSet<String>,
    safe: bool,
}

impl Visitor for BodyChecker<'_, '_> {
    fn visit_jump_statement(&mut self, jump: &ast::JumpStatement) -> Visit {
        if matches!(
            jump.content,
            ast::JumpStatementData::Break | ast::JumpStatementData::Continue
        ) {
            self.safe = false;
        }
        Visit::Children
    }

    fn visit_statement(&mut self, statement: &ast::Statement) -> Visit {
        // A declaration of the counter's name inside would hide the constant from the copy
        // differently from the loop; GLSL forbids it in the body's scope, but not deeper.
        if let StatementData::Declaration(declaration) = &statement.content {
            if let ast::DeclarationData::InitDeclaratorList(list) = &declaration.content {
                let names = std::iter::once(list.head.name.as_ref())
                    .chain(list.tail.iter().map(|d| Some(&d.ident.ident)));
                if names.flatten().any(|n| n.as_str() == self.counter) {
                    self.safe = false;
                }
            }
        }
        Visit::Children
    }

    fn visit_expr(&mut self, expr: &ast::Expr) -> Visit {
        match &expr.content {
            ExprData::Assignment(target, _, _) if is_variable(target, self.counter) => {
                self.safe = false;
            }
            ExprData::PostInc(e) | ExprData::PostDec(e) if is_variable(e, self.counter) => {
                self.safe = false;
            }
            ExprData::Unary(op, e)
                if is_variable(e, self.counter)
                    && matches!(op.content, ast::UnaryOpData::Inc | ast::UnaryOpData::Dec) =>
            {
                self.safe = false;
            }
            ExprData::FunCall(ast::FunIdentifier { content, .. }, arguments) => {
                let user = match content {
                    ast::FunIdentifierData::Expr(callee) => match &callee.content {
                        ExprData::Variable(v) => self.functions.contains(v.as_str()),
                        _ => false,
                    },
                    ast::FunIdentifierData::TypeSpecifier(_) => false,
                };
                if user && arguments.iter().any(|a| is_variable(a, self.counter)) {
                    self.safe = false;
                }
            }
            _ => {}
        }
        Visit::Children
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unrolled(body: &str) -> Option<String> {
        let text = format!(
            "#version 450 core\nvoid f(inout int x) {{ x = 1; }}\nvoid main() {{\n{body}\n}}\n"
        );
        unroll_constant_loops(&text).map(|t| {
            let start = t.find("void main() {").unwrap() + "void main() {".len();
            t[start..].trim().trim_end_matches('}').trim().to_owned()
        })
    }

    #[test]
    fn a_constant_loop_becomes_copies_with_a_constant_counter() {
        assert_eq!(
            unrolled("for (int face = 0; face < 3; face++) { g(face); }").as_deref(),
            Some("{ const int face = 0; { g(face); } } { const int face = 1; { g(face); } } { const int face = 2; { g(face); } }")
        );
        assert_eq!(
            unrolled("for (uint k = 4u; k >= 2u; k -= 2u) x += k;").as_deref(),
            Some("{ const uint k = 4u; x += k; } { const uint k = 2u; x += k; }")
        );
        assert_eq!(
            unrolled("for (int i = 2; i <= 2; ++i) { return; }").as_deref(),
            Some("{ const int i = 2; { return; } }")
        );
    }

    #[test]
    fn loops_that_could_tell_stay_loops() {
        for body in [
            "for (int i = 0; i < 6; i++) { if (i == 2) break; }",
            "for (int i = 0; i < 6; i++) { if (i == 2) continue; }",
            "for (int i = 0; i < 6; i++) { i += 1; }",
            "for (int i = 0; i < 6; i++) { i++; }",
            "for (int i = 0; i < 6; i++) { f(i); }",
            "for (int i = 0; i < 6; i++) { { int i = 3; } }",
            "for (int i = 0; i < n; i++) { }",
            "for (int i = 0; i < 6; i += step) { }",
            "for (int i = 0; i < 100; i++) { }",
            "for (int i = 0; i != 6; i++) { }",
            "for (int i = 0; i < 0; i++) { }",
            "for (const int i = 0; i < 6; i++) { }",
            "int i; for (i = 0; i < 6; i++) { }",
            "for (float t = 0.0; t < 1.0; t += 0.5) { }",
            "for (uint i = 1u; i >= 0u; i--) { }",
            "int j = 0; while (j < 6) { j++; }",
        ] {
            assert_eq!(unrolled(body), None, "{body}");
        }
    }

    #[test]
    fn naga_takes_a_constant_counter_as_an_index() {
        let text = "#version 450 core\nlayout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { vec4 v[6]; };\nvoid main() { for (int face = 0; face < 6; face++) { v[face] = vec4(float(face)); } }\n";
        let unrolled = unroll_constant_loops(text).unwrap();
        let module = naga::front::glsl::Frontend::default()
            .parse(
                &naga::front::glsl::Options::from(naga::ShaderStage::Compute),
                &unrolled,
            )
            .unwrap();
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap();
    }

    #[test]
    fn a_loop_inside_an_unrolled_one_stays_a_loop() {
        let text = "#version 450 core\nvoid main() {\nfor (int a = 0; a < 2; a++)\n{\n  for (int b = 0; b < 2; b++) { }\n}\nint after;\n}\n";
        let out = unroll_constant_loops(text).unwrap();
        assert_eq!(out.matches("for (int b").count(), 2, "{out}");
        assert_eq!(out.matches("const int a").count(), 2, "{out}");
        assert!(out.contains("int after;"), "{out}");
    }
}
