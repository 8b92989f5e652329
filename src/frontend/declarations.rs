//! The first pass over a parsed shader: what it declares at global scope.
//!
//! Everything the rewrite needs to know before it edits a single byte is gathered here:
//! the version line, loose uniforms, combined samplers, uniform blocks, `in`/`out`
//! variables and interface blocks, geometry-shader layouts and the user's functions.

use std::collections::{BTreeSet, HashMap};
use std::ops::Range;

use glsl_lang::ast::{self, DeclarationData, ExternalDeclarationData, NodeSpan};

use super::types::GlslType;

/// The byte range of an AST node in the original text.
pub fn span_of(span: &Option<NodeSpan>) -> Range<usize> {
    span.map_or(0..0, |s| {
        usize::from(s.start().offset)..usize::from(s.end().offset)
    })
}

/// `#version N [profile]`, found in the text since glsl-lang keeps directives apart.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VersionLine {
    /// Range of everything after `#version` on that line (number and profile).
    pub range: Range<usize>,
    pub number: Option<u32>,
    pub profile: Option<String>,
}

/// Finds the first `#version` directive, skipping comments and blank lines.
pub fn find_version(text: &str) -> Option<VersionLine> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if let Some(rest) = trimmed.strip_prefix('#') {
            let after_hash = rest.trim_start();
            if let Some(arguments) = after_hash.strip_prefix("version") {
                let start = offset + indent + 1 + (rest.len() - after_hash.len()) + "version".len();
                let body = arguments.split("//").next().unwrap_or("").trim_end();
                let mut words = body.split_whitespace();
                let number = words.next().and_then(|w| w.parse().ok());
                let profile = words.next().map(str::to_owned);
                return Some(VersionLine {
                    range: start..start + body.len(),
                    number,
                    profile,
                });
            }
            return None.or_else(|| find_version_after(text, offset + line.len()));
        }
        offset += line.len();
        if !trimmed.trim().is_empty() && !trimmed.starts_with("//") {
            return None;
        }
    }
    None
}

/// `#version` must come first; a directive before it (e.g. `#extension`) is an error the
/// caller reports, so looking further is only for a better message.
fn find_version_after(_text: &str, _offset: usize) -> Option<VersionLine> {
    None
}

/// The names of every `#extension NAME : behaviour` directive in the text.
pub fn find_extensions(text: &str) -> Vec<String> {
    text.lines()
        .filter(|line| super::lexer::directive_name(line) == Some("extension"))
        .filter_map(|line| {
            let rest = line.split_once("extension")?.1;
            let name = rest.split(':').next()?.trim();
            (!name.is_empty()).then(|| name.to_owned())
        })
        .collect()
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    In,
    Out,
}

/// The layout qualifiers of one declaration, as name = value pairs.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Layout {
    pub entries: Vec<(String, Option<i64>, Range<usize>)>,
}

impl Layout {
    pub fn get(&self, name: &str) -> Option<Option<i64>> {
        self.entries
            .iter()
            .find(|(n, _, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v, _)| *v)
    }

    pub fn value(&self, name: &str) -> Option<i64> {
        self.get(name).flatten()
    }

    pub fn range(&self, name: &str) -> Option<Range<usize>> {
        self.entries
            .iter()
            .find(|(n, _, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, _, r)| r.clone())
    }
}

/// The qualifiers of a declaration that the rewrite cares about.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Qualifiers {
    pub uniform: bool,
    pub buffer: bool,
    pub direction: Option<Direction>,
    pub patch: bool,
    pub constant: bool,
    pub shared: bool,
    /// Interpolation and auxiliary qualifiers carried over verbatim (`flat`, `centroid`...).
    pub interpolation: Vec<&'static str>,
    pub layout: Layout,
}

/// The integral constants a layout qualifier may name (GLSL 4.40+ allows constant
/// expressions there): the shader's global `const int`s so far, and `gl_in.length()` once
/// the input primitive is known.
#[derive(Clone, Debug, Default)]
pub struct Constants {
    pub values: HashMap<String, i64>,
    pub gl_in_length: Option<i64>,
}

/// The value of an integral constant expression, where it is one.
pub fn const_int(expr: &ast::Expr, constants: &Constants) -> Option<i64> {
    use ast::BinaryOpData as B;
    match &expr.content {
        ast::ExprData::IntConst(v) => Some(i64::from(*v)),
        ast::ExprData::UIntConst(v) => Some(i64::from(*v)),
        ast::ExprData::Unary(op, inner) => {
            let v = const_int(inner, constants)?;
            match op.content {
                ast::UnaryOpData::Minus => Some(-v),
                ast::UnaryOpData::Add => Some(v),
                _ => None,
            }
        }
        ast::ExprData::Binary(op, a, b) => {
            let (a, b) = (const_int(a, constants)?, const_int(b, constants)?);
            match op.content {
                B::Add => a.checked_add(b),
                B::Sub => a.checked_sub(b),
                B::Mult => a.checked_mul(b),
                B::Div => a.checked_div(b),
                B::Mod => a.checked_rem(b),
                _ => None,
            }
        }
        ast::ExprData::Variable(name) => constants.values.get(name.as_str()).copied(),
        ast::ExprData::FunCall(
            ast::FunIdentifier {
                content: ast::FunIdentifierData::Expr(callee),
                ..
            },
            args,
        ) if args.is_empty() => match &callee.content {
            ast::ExprData::Dot(object, method)
                if method.as_str() == "length"
                    && matches!(&object.content, ast::ExprData::Variable(v) if v.as_str() == "gl_in") =>
            {
                constants.gl_in_length
            }
            _ => None,
        },
        _ => None,
    }
}

pub fn qualifiers(qualifier: &Option<ast::TypeQualifier>) -> Qualifiers {
    qualifiers_with(qualifier, &Constants::default())
}

/// [`qualifiers`], with layout values that name the shader's constants.
pub fn qualifiers_with(
    qualifier: &Option<ast::TypeQualifier>,
    constants: &Constants,
) -> Qualifiers {
    use ast::StorageQualifierData as S;
    use ast::TypeQualifierSpecData as Q;
    let mut result = Qualifiers::default();
    let Some(qualifier) = qualifier else {
        return result;
    };
    for spec in &qualifier.qualifiers {
        match &spec.content {
            Q::Storage(storage) => match &storage.content {
                S::Uniform => result.uniform = true,
                S::Buffer => result.buffer = true,
                S::In | S::Attribute => result.direction = Some(Direction::In),
                S::Out => result.direction = Some(Direction::Out),
                S::Varying => result.direction = Some(Direction::Out),
                S::Patch => result.patch = true,
                S::Const => result.constant = true,
                S::Shared => result.shared = true,
                S::Centroid => result.interpolation.push("centroid"),
                S::Sample => result.interpolation.push("sample"),
                _ => {}
            },
            Q::Layout(layout) => {
                for id in &layout.ids {
                    match &id.content {
                        ast::LayoutQualifierSpecData::Identifier(name, value) => {
                            result.layout.entries.push((
                                name.as_str().to_owned(),
                                value.as_deref().and_then(|v| const_int(v, constants)),
                                span_of(&id.span),
                            ));
                        }
                        ast::LayoutQualifierSpecData::Shared => result.layout.entries.push((
                            "shared".to_owned(),
                            None,
                            span_of(&id.span),
                        )),
                    }
                }
            }
            Q::Interpolation(interpolation) => {
                result.interpolation.push(match interpolation.content {
                    ast::InterpolationQualifierData::Flat => "flat",
                    ast::InterpolationQualifierData::Smooth => "smooth",
                    ast::InterpolationQualifierData::NoPerspective => "noperspective",
                })
            }
            Q::Invariant | Q::Precise | Q::Precision(_) => {}
        }
    }
    result
}

/// A uniform declared outside any block, as the lab's GL code does.
#[derive(Clone, Debug)]
pub struct LooseUniform {
    pub name: String,
    pub ty: GlslType,
    /// The type as written, e.g. `vec3`, with any array part written after the name.
    pub type_text: String,
    pub array_text: String,
    pub declaration: Range<usize>,
    pub name_range: Range<usize>,
    pub initializer: Option<String>,
}

/// A combined sampler uniform (`uniform samplerCube env;`), split into texture + sampler.
#[derive(Clone, Debug)]
pub struct SamplerUniform {
    pub name: String,
    pub ty: super::types::SamplerType,
    pub unit: Option<u32>,
    pub declaration: Range<usize>,
    pub name_range: Range<usize>,
    pub array_text: String,
}

#[derive(Clone, Debug)]
pub struct UniformBlock {
    pub name: String,
    pub instance: Option<String>,
    pub binding: Option<u32>,
    pub declaration: Range<usize>,
    /// Where `binding = N` can be added when the block has none: just after `layout(`,
    /// or the start of the declaration when it has no layout at all.
    pub binding_insert: BindingInsert,
    pub storage_buffer: bool,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BindingInsert {
    AfterLayoutParen(usize),
    AtStart(usize),
}

/// One `in` or `out` variable, or one member of an interface block.
#[derive(Clone, Debug)]
pub struct Varying {
    pub direction: Direction,
    /// The name GL links by: the variable's name, or `Block.member` for a block member.
    pub key: String,
    /// The name the generated code gives the variable.
    pub variable: String,
    /// The type of one element where the variable is an array.
    pub ty: GlslType,
    /// The type as written; a block member's own array part is written after it, its
    /// sizes evaluated (`float[2]` for `float uv[2];`), so that the member's type stays
    /// whole where the block's instance is an array.
    pub type_text: String,
    /// The array part after the name, e.g. `[]` for a geometry-shader input (for a block
    /// member, the instance's).
    pub array_text: String,
    /// The sizes of every array dimension of the variable, outermost first (a geometry
    /// shader's per-vertex one included): None where unsized or not a constant.
    pub lengths: Vec<Option<u32>>,
    pub interpolation: Vec<&'static str>,
    pub location: Option<u32>,
    /// The range this varying stands for in the original (the declarator or block member).
    pub range: Range<usize>,
    pub block: Option<usize>,
}

impl Varying {
    /// Its own name: a block member's without the block (`tex_coord` of
    /// `VertexData.tex_coord`), a plain variable's as it is.
    pub fn member_name(&self) -> &str {
        self.key.rsplit('.').next().unwrap_or(&self.key)
    }
}

/// One declarator of a list of variables (`vec3 a, b[2] = ...;`).
struct Declarator {
    name: String,
    name_range: Range<usize>,
    /// The array part: the type's, then the declarator's own.
    array_text: String,
    initializer: Option<String>,
    /// The array sizes: the declarator's own dimensions, then the type's.
    lengths: Vec<Option<u32>>,
}

/// A struct the shader declares at global scope (`struct Name { ... };`), for laying out
/// the varyings of its type.
#[derive(Clone, Debug)]
pub struct StructDefinition {
    pub name: String,
    pub members: Vec<StructMember>,
    pub declaration: Range<usize>,
}

/// One member of a [`StructDefinition`].
#[derive(Clone, Debug)]
pub struct StructMember {
    pub name: String,
    /// The type of one element where the member is an array.
    pub ty: GlslType,
    /// As [`Varying::lengths`].
    pub lengths: Vec<Option<u32>>,
}

/// The sizes of an array specifier's dimensions, in order: None where unsized or not a
/// constant.
fn array_lengths(
    specifier: Option<&ast::ArraySpecifier>,
    constants: &Constants,
) -> Vec<Option<u32>> {
    specifier.map_or_else(Vec::new, |specifier| {
        specifier
            .dimensions
            .iter()
            .map(|dimension| match &dimension.content {
                ast::ArraySpecifierDimensionData::Unsized => None,
                ast::ArraySpecifierDimensionData::ExplicitlySized(size) => {
                    const_int(size, constants).and_then(|v| u32::try_from(v).ok())
                }
            })
            .collect()
    })
}

/// An array specifier's text with its sizes evaluated where they are constants (`[2]` for
/// `[ N ]`), so that two stages' texts of the same type are equal.
fn array_text_evaluated(
    specifier: Option<&ast::ArraySpecifier>,
    text: &str,
    constants: &Constants,
) -> String {
    let Some(specifier) = specifier else {
        return String::new();
    };
    specifier
        .dimensions
        .iter()
        .map(|dimension| match &dimension.content {
            ast::ArraySpecifierDimensionData::Unsized => "[]".to_owned(),
            ast::ArraySpecifierDimensionData::ExplicitlySized(size) => {
                match const_int(size, constants) {
                    Some(value) => format!("[{value}]"),
                    None => format!("[{}]", text[span_of(&size.span)].trim()),
                }
            }
        })
        .collect()
}

/// An `in`/`out` interface block; its members are in [`Declarations::varyings`].
#[derive(Clone, Debug)]
pub struct InterfaceBlock {
    pub direction: Direction,
    pub name: String,
    pub instance: Option<String>,
    pub instance_is_array: bool,
    /// The block's own `layout(location = N)`.
    pub location: Option<u32>,
    pub declaration: Range<usize>,
    pub members: Vec<usize>,
}

/// A global declaration of ordinary `in`/`out` variables (possibly several declarators).
#[derive(Clone, Debug)]
pub struct VaryingDeclaration {
    pub declaration: Range<usize>,
    pub members: Vec<usize>,
}

/// `layout(...) in;` or `layout(...) out;` with no variable: geometry and compute layouts.
#[derive(Clone, Debug)]
pub struct LayoutDeclaration {
    pub direction: Option<Direction>,
    pub layout: Layout,
    pub declaration: Range<usize>,
}

/// Something the front end cannot express, with where it was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    pub range: Range<usize>,
    pub message: String,
    pub note: Option<String>,
}

/// Everything declared at global scope that the rewrite needs.
#[derive(Clone, Debug, Default)]
pub struct Declarations {
    pub loose_uniforms: Vec<LooseUniform>,
    pub samplers: Vec<SamplerUniform>,
    pub uniform_blocks: Vec<UniformBlock>,
    pub varyings: Vec<Varying>,
    pub varying_declarations: Vec<VaryingDeclaration>,
    pub interface_blocks: Vec<InterfaceBlock>,
    /// The structs declared at global scope, in order.
    pub structs: Vec<StructDefinition>,
    pub per_vertex_redeclarations: Vec<Range<usize>>,
    pub layouts: Vec<LayoutDeclaration>,
    pub functions: BTreeSet<String>,
    /// Global variables of the shader's own (neither uniform, nor an input or output, nor
    /// `const`): each invocation has fresh ones.
    pub private_globals: Vec<String>,
    pub has_main: bool,
    /// The global integral constants, for layout qualifiers that name them.
    pub constants: Constants,
    /// Where generated declarations go: just before the first global declaration, or,
    /// where a varying's type is a struct of the shader's, just before the first
    /// declaration after that struct's (the varying's generated variable names it).
    pub first_declaration: Option<usize>,
    pub refusals: Vec<Refusal>,
}

impl Declarations {
    pub fn collect(unit: &ast::TranslationUnit, text: &str) -> Declarations {
        let mut declarations = Declarations::default();
        for external in &unit.0 {
            let range = span_of(&external.span);
            match &external.content {
                ExternalDeclarationData::Preprocessor(_) => continue,
                ExternalDeclarationData::FunctionDefinition(definition) => {
                    let name = definition.prototype.name.as_str().to_owned();
                    declarations.has_main |= name == "main";
                    declarations.functions.insert(name);
                }
                ExternalDeclarationData::Declaration(declaration) => {
                    declarations.collect_declaration(declaration, range.clone(), text);
                }
            }
            if declarations.first_declaration.is_none() {
                declarations.first_declaration = Some(range.start);
            }
        }
        declarations.after_varying_structs(unit);
        declarations
    }

    /// Moves [`Declarations::first_declaration`] after the definitions of the structs
    /// that varyings are of (it stays where it is for every other shader).
    fn after_varying_structs(&mut self, unit: &ast::TranslationUnit) {
        let Some(end) = self
            .varyings
            .iter()
            .filter_map(|v| match &v.ty {
                GlslType::Named(name) => self.structs.iter().find(|s| s.name == *name),
                _ => None,
            })
            .map(|s| s.declaration.end)
            .max()
        else {
            return;
        };
        let next = unit
            .0
            .iter()
            .map(|external| span_of(&external.span).start)
            .filter(|&start| start >= end)
            .min();
        if let Some(next) = next {
            self.first_declaration = self.first_declaration.map(|first| first.max(next));
        }
    }

    /// Remembers a global `struct Name { ... }` (declared alone or with variables).
    fn collect_struct(&mut self, specifier: &ast::StructSpecifier, range: Range<usize>) {
        let Some(name) = &specifier.name else {
            return;
        };
        let mut members = Vec::new();
        for field in &specifier.fields {
            let ty = GlslType::from_ast(&field.ty.ty.content);
            for identifier in &field.identifiers {
                let mut lengths = array_lengths(identifier.array_spec.as_ref(), &self.constants);
                lengths.extend(array_lengths(
                    field.ty.array_specifier.as_ref(),
                    &self.constants,
                ));
                members.push(StructMember {
                    name: identifier.ident.as_str().to_owned(),
                    ty: ty.clone(),
                    lengths,
                });
            }
        }
        self.structs.push(StructDefinition {
            name: name.as_str().to_owned(),
            members,
            declaration: range,
        });
    }

    fn refuse(&mut self, range: Range<usize>, message: impl Into<String>, note: Option<&str>) {
        self.refusals.push(Refusal {
            range,
            message: message.into(),
            note: note.map(str::to_owned),
        });
    }

    fn collect_declaration(
        &mut self,
        declaration: &ast::Declaration,
        range: Range<usize>,
        text: &str,
    ) {
        match &declaration.content {
            DeclarationData::FunctionPrototype(prototype) => {
                self.functions.insert(prototype.name.as_str().to_owned());
            }
            DeclarationData::InitDeclaratorList(list) => self.collect_variables(list, range, text),
            DeclarationData::Block(block) => self.collect_block(block, range, text),
            DeclarationData::TypeOnly(qualifier) => {
                let q = qualifiers_with(&Some(qualifier.clone()), &self.constants);
                if q.direction == Some(Direction::In) {
                    for (name, _, _) in &q.layout.entries {
                        let vertices = match name.as_str() {
                            "points" => Some(1),
                            "lines" => Some(2),
                            "triangles" => Some(3),
                            _ => None,
                        };
                        if vertices.is_some() {
                            self.constants.gl_in_length = vertices;
                        }
                    }
                }
                self.check_layout(&q.layout, &range);
                self.layouts.push(LayoutDeclaration {
                    direction: q.direction,
                    layout: q.layout,
                    declaration: range,
                });
            }
            DeclarationData::Precision(..) | DeclarationData::Invariant(_) => {}
        }
    }

    /// Refuses layout qualifiers that ask for something WebGPU cannot do at all.
    fn check_layout(&mut self, layout: &Layout, range: &Range<usize>) {
        for (name, _, entry_range) in &layout.entries {
            let lower = name.to_ascii_lowercase();
            let message = match lower.as_str() {
                "stream" => Some((
                    "several geometry-shader output streams are not supported",
                    "only stream 0 exists without transform feedback; remove `stream`",
                )),
                "xfb_buffer" | "xfb_offset" | "xfb_stride" => Some((
                    "transform feedback is not supported",
                    "the grader renders images; it never captures vertices into buffers",
                )),
                "lines_adjacency" | "triangles_adjacency" => Some((
                    "adjacency input primitives are not supported",
                    "the lab's scenes draw plain triangles; use `layout(triangles) in;`",
                )),
                "vertices" => Some((
                    "tessellation shaders are not supported",
                    "the lab has no tessellation stage",
                )),
                _ => None,
            };
            if let Some((message, note)) = message {
                let at = if entry_range.is_empty() {
                    range.clone()
                } else {
                    entry_range.clone()
                };
                self.refuse(at, message, Some(note));
            }
        }
    }

    /// Remembers a global `const int N = ...;` for the layouts that name it.
    fn collect_constants(&mut self, list: &ast::InitDeclaratorList) {
        let integral = matches!(
            list.head.ty.ty.ty.content,
            ast::TypeSpecifierNonArrayData::Int | ast::TypeSpecifierNonArrayData::UInt
        ) && list.head.ty.ty.array_specifier.is_none();
        if !integral {
            return;
        }
        let head = list
            .head
            .name
            .as_ref()
            .map(|n| (n, &list.head.array_specifier, &list.head.initializer));
        let tail = list
            .tail
            .iter()
            .map(|t| (&t.ident.ident, &t.ident.array_spec, &t.initializer));
        for (name, array, initializer) in head.into_iter().chain(tail) {
            let Some(init) = initializer else { continue };
            if array.is_some() {
                continue;
            }
            if let ast::InitializerData::Simple(expr) = &init.content {
                if let Some(value) = const_int(expr, &self.constants) {
                    self.constants
                        .values
                        .insert(name.as_str().to_owned(), value);
                }
            }
        }
    }

    /// The declarators of a list of variables, `type_array` and `type_lengths` being the
    /// array part written on their type (which applies to every one).
    fn declarators(
        &self,
        list: &ast::InitDeclaratorList,
        text: &str,
        type_array: &str,
        type_lengths: &[Option<u32>],
    ) -> Vec<Declarator> {
        let head = list
            .head
            .name
            .as_ref()
            .map(|name| (name, &list.head.array_specifier, &list.head.initializer));
        let tail = list
            .tail
            .iter()
            .map(|t| (&t.ident.ident, &t.ident.array_spec, &t.initializer));
        head.into_iter()
            .chain(tail)
            .map(|(name, array, initializer)| {
                let array_text = array
                    .as_ref()
                    .map(|a| text[span_of(&a.span)].to_owned())
                    .unwrap_or_default();
                let mut lengths = array_lengths(array.as_ref(), &self.constants);
                lengths.extend(type_lengths.iter().copied());
                Declarator {
                    name: name.as_str().to_owned(),
                    name_range: span_of(&name.span),
                    array_text: format!("{type_array}{array_text}"),
                    initializer: initializer
                        .as_ref()
                        .map(|i| text[span_of(&i.span)].to_owned()),
                    lengths,
                }
            })
            .collect()
    }

    fn collect_variables(
        &mut self,
        list: &ast::InitDeclaratorList,
        range: Range<usize>,
        text: &str,
    ) {
        let head = &list.head;
        let q = qualifiers(&head.ty.qualifier);
        self.check_layout(&q.layout, &range);
        if q.constant {
            self.collect_constants(list);
        }
        let type_specifier = &head.ty.ty;
        if let ast::TypeSpecifierNonArrayData::Struct(specifier) = &type_specifier.ty.content {
            self.collect_struct(specifier, range.clone());
        }
        let type_lengths = array_lengths(type_specifier.array_specifier.as_ref(), &self.constants);
        let ty = GlslType::from_ast(&type_specifier.ty.content);
        let type_text = text[span_of(&type_specifier.ty.span)].to_owned();
        // An array part written on the type (`vec3[4] lights`) applies to every declarator.
        let type_array = type_specifier
            .array_specifier
            .as_ref()
            .map(|a| text[span_of(&a.span)].to_owned())
            .unwrap_or_default();
        if q.patch {
            self.refuse(
                range.clone(),
                "`patch` variables belong to tessellation, which is not supported",
                None,
            );
            return;
        }
        if matches!(ty, GlslType::OtherOpaque("atomic_uint")) {
            self.refuse(
                span_of(&type_specifier.span),
                "atomic counters are not supported",
                Some("the grader's emulated stages keep GL's order without atomics; shaders may not use them"),
            );
            return;
        }
        let declarators = self.declarators(list, text, &type_array, &type_lengths);
        if q.uniform {
            for Declarator {
                name,
                name_range,
                array_text,
                initializer,
                ..
            } in declarators
            {
                match &ty {
                    GlslType::Sampler(sampler) => self.samplers.push(SamplerUniform {
                        name,
                        ty: *sampler,
                        unit: q
                            .layout
                            .value("binding")
                            .and_then(|v| u32::try_from(v).ok()),
                        declaration: range.clone(),
                        name_range,
                        array_text,
                    }),
                    GlslType::OtherOpaque(what) => self.refuse(
                        span_of(&type_specifier.span),
                        format!("`{what}` uniforms are not supported"),
                        None,
                    ),
                    _ => self.loose_uniforms.push(LooseUniform {
                        name,
                        ty: ty.clone(),
                        type_text: type_text.clone(),
                        array_text,
                        declaration: range.clone(),
                        name_range,
                        initializer,
                    }),
                }
            }
            return;
        }
        if let Some(direction) = q.direction {
            if declarators.iter().any(|d| d.name.starts_with("gl_")) {
                // Redeclaring a built-in (e.g. `out vec4 gl_FragColor;`) needs no location.
                self.per_vertex_redeclarations.push(range);
                return;
            }
            let mut members = Vec::new();
            for Declarator {
                name,
                name_range,
                array_text,
                lengths,
                ..
            } in declarators
            {
                members.push(self.varyings.len());
                self.varyings.push(Varying {
                    direction,
                    key: name.clone(),
                    variable: name,
                    ty: ty.clone(),
                    type_text: type_text.clone(),
                    array_text,
                    lengths,
                    interpolation: q.interpolation.clone(),
                    location: q
                        .layout
                        .value("location")
                        .and_then(|v| u32::try_from(v).ok()),
                    range: name_range,
                    block: None,
                });
            }
            self.varying_declarations.push(VaryingDeclaration {
                declaration: range,
                members,
            });
        } else if !q.constant && !q.buffer {
            self.private_globals
                .extend(declarators.into_iter().map(|d| d.name));
        }
    }

    fn collect_block(&mut self, block: &ast::Block, range: Range<usize>, text: &str) {
        let q = qualifiers(&Some(block.qualifier.clone()));
        self.check_layout(&q.layout, &range);
        let name = block.name.as_str().to_owned();
        if name == "gl_PerVertex" {
            self.per_vertex_redeclarations.push(range);
            return;
        }
        if q.uniform || q.buffer {
            let layout_paren =
                block
                    .qualifier
                    .qualifiers
                    .iter()
                    .find_map(|spec| match &spec.content {
                        ast::TypeQualifierSpecData::Layout(layout) => {
                            let start = span_of(&layout.span).start;
                            text[start..].find('(').map(|p| start + p + 1)
                        }
                        _ => None,
                    });
            self.uniform_blocks.push(UniformBlock {
                name,
                instance: block
                    .identifier
                    .as_ref()
                    .map(|i| i.ident.as_str().to_owned()),
                binding: q
                    .layout
                    .value("binding")
                    .and_then(|v| u32::try_from(v).ok()),
                declaration: range.clone(),
                binding_insert: match layout_paren {
                    Some(at) => BindingInsert::AfterLayoutParen(at),
                    None => BindingInsert::AtStart(range.start),
                },
                storage_buffer: q.buffer,
            });
            return;
        }
        let Some(direction) = q.direction else {
            return;
        };
        if q.patch {
            self.refuse(
                range,
                "`patch` blocks belong to tessellation, which is not supported",
                None,
            );
            return;
        }
        let instance = block
            .identifier
            .as_ref()
            .map(|i| i.ident.as_str().to_owned());
        let instance_is_array = block
            .identifier
            .as_ref()
            .is_some_and(|i| i.array_spec.is_some());
        // An arrayed block (`out Corners { vec2 corner; } corners[2];`) flattens into arrayed
        // members (`corner[2]`); a geometry shader's input arrays are sized later instead.
        let instance_array = block
            .identifier
            .as_ref()
            .and_then(|i| i.array_spec.as_ref());
        let instance_array_text = instance_array
            .map(|a| text[span_of(&a.span)].to_owned())
            .unwrap_or_default();
        let instance_lengths = array_lengths(instance_array, &self.constants);
        let block_index = self.interface_blocks.len();
        let mut members = Vec::new();
        for field in &block.fields {
            let field_q = qualifiers(&field.qualifier);
            let ty = GlslType::from_ast(&field.ty.ty.content);
            let type_text = text[span_of(&field.ty.ty.span)].to_owned();
            let mut interpolation = q.interpolation.clone();
            interpolation.extend(field_q.interpolation.iter().copied());
            for identifier in &field.identifiers {
                let member = identifier.ident.as_str().to_owned();
                // The member's own array part goes with its type (`float uv[2]` is a
                // `float[2]`), the instance's after the name.
                let own_array = format!(
                    "{}{}",
                    array_text_evaluated(identifier.array_spec.as_ref(), text, &self.constants),
                    array_text_evaluated(field.ty.array_specifier.as_ref(), text, &self.constants)
                );
                let mut lengths = instance_lengths.clone();
                lengths.extend(array_lengths(
                    identifier.array_spec.as_ref(),
                    &self.constants,
                ));
                lengths.extend(array_lengths(
                    field.ty.array_specifier.as_ref(),
                    &self.constants,
                ));
                let variable = match &instance {
                    Some(instance) => format!("_sg_{instance}_{member}"),
                    None => member.clone(),
                };
                members.push(self.varyings.len());
                self.varyings.push(Varying {
                    direction,
                    key: format!("{name}.{member}"),
                    variable,
                    ty: ty.clone(),
                    type_text: format!("{type_text}{own_array}"),
                    array_text: instance_array_text.clone(),
                    lengths,
                    interpolation: interpolation.clone(),
                    location: field_q
                        .layout
                        .value("location")
                        .and_then(|v| u32::try_from(v).ok()),
                    range: span_of(&field.span),
                    block: Some(block_index),
                });
            }
        }
        self.interface_blocks.push(InterfaceBlock {
            direction,
            name,
            instance,
            instance_is_array,
            location: q
                .layout
                .value("location")
                .and_then(|v| u32::try_from(v).ok()),
            declaration: range,
            members,
        });
    }

    pub fn varyings(&self, direction: Direction) -> impl Iterator<Item = &Varying> {
        self.varyings
            .iter()
            .filter(move |v| v.direction == direction)
    }
}
