//! Global variables with initialisers: GLSL runs a global's initialiser when the stage
//! starts (a uniform may be read there: `float k = reflectivity;`), where naga takes it for
//! a constant and loses a value it cannot fold. Each initialised global keeps its
//! declaration, its initialiser becomes the body of a function beside it (in place, so
//! that what the other passes change in it stays), and `main` calls those functions
//! first, in declaration order. A list of several declarators becomes one declaration per
//! initialised one (`float a = x, b;` is `float a; float _sg_initial_a() { return x; }
//! float b;`).

use std::ops::Range;

use glsl_lang::ast::{self, DeclarationData, ExternalDeclarationData};

use super::Rewriter;
use crate::frontend::declarations::{span_of, Refusal};
use crate::frontend::splice::Origin;
use crate::frontend::streams::{is_constant, ConstNames};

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
                    let initialised = initialised_globals(list, text);
                    if main_body.is_some() {
                        // `main` could not call what is declared after it; naga folds
                        // a constant initialiser right.
                        let constants = ConstNames::of(self.parts.unit);
                        let initializers = std::iter::once(&list.head.initializer)
                            .chain(list.tail.iter().map(|t| &t.initializer));
                        let folded = initializers.flatten().all(|i| match &i.content {
                            ast::InitializerData::Simple(e) => is_constant(e, &constants),
                            _ => false,
                        });
                        if let Some(global) = initialised.first().filter(|_| !folded) {
                            self.refusals.push(Refusal {
                                range: global.equals.clone(),
                                message: "a global variable initialised after `main` is not supported by the grader".into(),
                                note: Some("declare it before `main` (OpenGL accepts this shader; this is the grader's limitation)".into()),
                            });
                        }
                        continue;
                    }
                    for global in initialised {
                        let function = format!("_sg_initial_{}", global.name);
                        self.splicer.rewrite(
                            global.equals,
                            format!("; {} {function}() {{ return ", global.ty),
                        );
                        let after = match global.next {
                            Some(base) => format!("; }} {base} "),
                            None => "; }".to_owned(),
                        };
                        self.splicer.rewrite(global.separator, after);
                        assignments.push_str(&format!(" {} = {function}();", global.name));
                    }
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

/// An initialised declarator of a global (no storage qualifier): its name, its type as a
/// return type, the ` = ` after its name, the `,` or `;` after its initialiser, and where
/// a `,` follows, the type the next declarator's own declaration starts with.
pub(super) struct Initialised {
    name: String,
    ty: String,
    equals: Range<usize>,
    separator: Range<usize>,
    next: Option<String>,
}

/// The initialised declarators of `list` where it declares private globals; none for
/// `const`, `in`, `uniform`... (not private variables) or a list the grader cannot read.
pub(super) fn initialised_globals(list: &ast::InitDeclaratorList, text: &str) -> Vec<Initialised> {
    let head = &list.head;
    if head.ty.qualifier.is_some() {
        return Vec::new();
    }
    let base = text[span_of(&head.ty.ty.span)].to_owned();
    let head_part = head.name.as_ref().map(|name| {
        (
            name.as_str(),
            span_of(&name.span).end,
            head.array_specifier.as_ref(),
            head.initializer.as_ref(),
        )
    });
    let tail = list.tail.iter().map(|t| {
        let own = t.ident.array_spec.as_ref();
        (
            t.ident.ident.as_str(),
            own.map_or(span_of(&t.ident.ident.span).end, |a| span_of(&a.span).end),
            own,
            t.initializer.as_ref(),
        )
    });
    let declarators: Vec<_> = head_part.into_iter().chain(tail).collect();
    let mut found = Vec::new();
    for (name, name_end, own_array, initializer) in declarators {
        let Some(initializer) = initializer else {
            continue;
        };
        let declared_end = own_array.map_or(name_end, |a| span_of(&a.span).end);
        let value = span_of(&initializer.span);
        let equals = declared_end..value.start;
        let Some(between) = text.get(equals.clone()) else {
            return Vec::new();
        };
        let after = &text[value.end..];
        let Some(offset) = after.find([',', ';']) else {
            return Vec::new();
        };
        if !between.contains('=') || !after[..offset].trim().is_empty() {
            return Vec::new();
        }
        let separator = value.end + offset..value.end + offset + 1;
        let Some(ty) = return_type(&base, own_array, initializer, text) else {
            return Vec::new();
        };
        let next = (&text[separator.clone()] == ",").then(|| base.clone());
        found.push(Initialised {
            name: name.to_owned(),
            ty,
            equals,
            separator,
            next,
        });
    }
    found
}

/// The declared type as a function's return type: the type specifier (with its own array
/// part) and the declarator's array part, an unsized one given its initialiser's length.
fn return_type(
    base: &str,
    own_array: Option<&ast::ArraySpecifier>,
    initializer: &ast::Initializer,
    text: &str,
) -> Option<String> {
    // `float[] a = float[](...)`: the type's own `[]` takes the length.
    let base = if base.contains("[]") {
        base.replacen(
            "[]",
            &format!("[{}]", super::arrays::constructed_length(initializer)?),
            1,
        )
    } else {
        base.to_owned()
    };
    let Some(array) = own_array else {
        return Some(base);
    };
    let mut own = String::new();
    for dimension in &array.dimensions {
        match &dimension.content {
            ast::ArraySpecifierDimensionData::Unsized => {
                own.push_str(&format!(
                    "[{}]",
                    super::arrays::constructed_length(initializer)?
                ));
            }
            ast::ArraySpecifierDimensionData::ExplicitlySized(size) => {
                own.push_str(&format!("[{}]", &text[span_of(&size.span)]));
            }
        }
    }
    Some(format!("{base}{own}"))
}
