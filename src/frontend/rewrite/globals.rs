//! Global variables with initialisers: GLSL runs a global's initialiser when the stage
//! starts (a uniform may be read there: `float k = reflectivity;`), where naga takes it for
//! a constant and loses a value it cannot fold. Each such global keeps its declaration,
//! its initialiser becomes the body of a function beside it (in place, so that what other
//! passes change in it stays), and `main` calls those functions first, in declaration order.

use glsl_lang::ast::{self, DeclarationData, ExternalDeclarationData};

use super::Rewriter;
use crate::frontend::declarations::span_of;
use crate::frontend::splice::Origin;

impl Rewriter<'_, '_> {
    pub(super) fn global_initialisers(&mut self) {
        let text = self.parts.text;
        let mut assignments = String::new();
        let mut main_body = None;
        for external in &self.parts.unit.0 {
            match &external.content {
                ExternalDeclarationData::FunctionDefinition(f)
                    if f.prototype.name.as_str() == "main" =>
                {
                    main_body = Some(span_of(&f.statement.span).start);
                }
                ExternalDeclarationData::Declaration(declaration) => {
                    let DeclarationData::InitDeclaratorList(list) = &declaration.content else {
                        continue;
                    };
                    let Some(global) = initialised_global(list, text) else {
                        continue;
                    };
                    let function = format!("_sg_initial_{}", global.name);
                    self.splicer.rewrite(
                        global.equals,
                        format!("; {} {function}() {{ return ", global.ty),
                    );
                    self.splicer.rewrite(global.semicolon, "; }");
                    assignments.push_str(&format!(" {} = {function}();", global.name));
                }
                _ => {}
            }
        }
        let Some(body) = main_body else { return };
        // The `{` of main's body.
        if !assignments.is_empty() && text[body..].starts_with('{') {
            self.splicer
                .insert(body + 1, assignments, Origin::Synthetic);
        }
    }
}

/// A global (no storage qualifier) declared alone with an initialiser: its name, its type
/// as a return type, the ` = ` after its name and the `;` after its initialiser.
struct Initialised {
    name: String,
    ty: String,
    equals: std::ops::Range<usize>,
    semicolon: std::ops::Range<usize>,
}

fn initialised_global(list: &ast::InitDeclaratorList, text: &str) -> Option<Initialised> {
    let head = &list.head;
    if !list.tail.is_empty() {
        return None;
    }
    // `const`, `in`, `uniform`... are not private variables; a precision or `invariant`
    // qualifier would not be a return type's either.
    if head.ty.qualifier.is_some() {
        return None;
    }
    let name = head.name.as_ref()?;
    let initializer = head.initializer.as_ref()?;
    let own_array = head.array_specifier.as_ref();
    let open_sized = |a: &ast::ArraySpecifier| {
        a.dimensions
            .iter()
            .any(|d| matches!(d.content, ast::ArraySpecifierDimensionData::Unsized))
    };
    if own_array.is_some_and(open_sized)
        || head.ty.ty.array_specifier.as_ref().is_some_and(open_sized)
    {
        return None;
    }
    let declared_end = own_array.map_or(span_of(&name.span).end, |a| span_of(&a.span).end);
    let value = span_of(&initializer.span);
    let equals = declared_end..value.start;
    if !text.get(equals.clone())?.contains('=') {
        return None;
    }
    let semicolon = value.end + text[value.end..].find(';')?;
    if !text[value.end..semicolon].trim().is_empty() {
        return None;
    }
    let ty = format!(
        "{}{}",
        &text[span_of(&head.ty.ty.span)],
        own_array.map_or("", |a| &text[span_of(&a.span)])
    );
    Some(Initialised {
        name: name.as_str().to_owned(),
        ty,
        equals,
        semicolon: semicolon..semicolon + 1,
    })
}
