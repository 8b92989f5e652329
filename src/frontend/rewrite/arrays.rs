//! Arrays sized by their initialisers: GLSL lets `vec2 c[] = vec2[](a, b);` (or `vec2[]
//! c = ...`) take its length from the initialiser; naga wants it written. The length is
//! the constructor's arguments' count (its own size, where it has one), put in the `[]`.

use glsl_lang::ast::{self, ExprData};
use glsl_lang::visitor::{Host, Visit, Visitor};

use super::Rewriter;
use crate::frontend::declarations::span_of;
use crate::frontend::splice::Origin;

impl Rewriter<'_, '_> {
    pub(super) fn array_sizes(&mut self) {
        let mut found = Unsized(Vec::new());
        self.parts.unit.visit(&mut found);
        for (at, length) in found.0 {
            self.splicer
                .insert(at, length.to_string(), Origin::Synthetic);
        }
    }
}

/// Where a `[]` sized by its initialiser closes, and the length that goes in.
struct Unsized(Vec<(usize, usize)>);

impl Visitor for Unsized {
    fn visit_init_declarator_list(&mut self, list: &ast::InitDeclaratorList) -> Visit {
        let type_array = list.head.ty.ty.array_specifier.as_ref();
        let head = (
            list.head.array_specifier.as_ref(),
            list.head.initializer.as_ref(),
        );
        let tail = list
            .tail
            .iter()
            .map(|t| (t.ident.array_spec.as_ref(), t.initializer.as_ref()));
        for (own_array, initializer) in std::iter::once(head).chain(tail) {
            // A `[]` on the type is every declarator's: sized only where there is one.
            let Some(array) = own_array.or(type_array.filter(|_| list.tail.is_empty())) else {
                continue;
            };
            let [dimension] = array.dimensions.as_slice() else {
                continue;
            };
            if !matches!(dimension.content, ast::ArraySpecifierDimensionData::Unsized) {
                continue;
            }
            let Some(length) = initializer.and_then(constructed_length) else {
                continue;
            };
            // The `]` of `[]`: the dimension's span is the brackets.
            let brackets = span_of(&dimension.span);
            if brackets.end > brackets.start {
                self.0.push((brackets.end - 1, length));
            }
        }
        Visit::Children
    }
}

/// The length an array constructor gives: its arguments' count, which GLSL requires to be
/// its size where it has one (GLSL 4.50 section 5.4.4).
pub(super) fn constructed_length(initializer: &ast::Initializer) -> Option<usize> {
    let ast::InitializerData::Simple(expr) = &initializer.content else {
        return None;
    };
    let ExprData::FunCall(callee, arguments) = &expr.content else {
        return None;
    };
    let ast::FunIdentifierData::TypeSpecifier(ty) = &callee.content else {
        return None;
    };
    let [_] = ty.array_specifier.as_ref()?.dimensions.as_slice() else {
        return None;
    };
    Some(arguments.len())
}
