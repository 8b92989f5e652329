//! The second pass: the edits that turn the lab's OpenGL GLSL into GLSL naga reads.
//!
//! Every edit is spliced into the original text (see [`super::splice`]); nothing is
//! re-printed from the AST except the handful of global declarations that must change
//! shape, and each of those is anchored to the student's own declaration.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::ops::Range;

use glsl_lang::ast::{self, ExprData, ExternalDeclarationData, FunIdentifierData};
use glsl_lang::visitor::{Host, Visit, Visitor};

use super::bindings;
use super::declarations::{span_of, BindingInsert, Declarations, Direction, Refusal, VersionLine};
use super::geometry::GeometryLayout;
use super::splice::{Origin, Spliced, Splicer};
use super::stage::Stage;
use super::types::{GlslType, SamplerType};

/// Locations and bindings decided by linking, by name; anything not named here is
/// assigned in declaration order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LinkPlan {
    pub input_locations: HashMap<String, u32>,
    pub output_locations: HashMap<String, u32>,
    /// Outputs whose interpolation the next stage decides: GLSL 4.40+ lets the two stages
    /// differ (the fragment shader's qualifier applies), wgpu wants them equal.
    pub output_interpolation: HashMap<String, Vec<&'static str>>,
    /// Inputs the previous stage does not write and this stage never reads: GL links
    /// them (they stay undefined); they become plain globals, since wgpu would not.
    pub unlinked_inputs: BTreeSet<String>,
    pub block_bindings: HashMap<String, u32>,
    pub texture_units: HashMap<String, u32>,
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

/// Which form the generated code takes.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum StageForm {
    /// The stage as wgpu runs it. A geometry shader, which wgpu cannot run, becomes a
    /// compute shader whose `EmitVertex()`/`EndPrimitive()` do nothing: enough for naga to
    /// type-check the student's code.
    #[default]
    Native,
    /// A vertex or geometry shader run as a compute shader by the renderer's emulated
    /// stages: inputs and outputs become private globals, `prelude` (written by the
    /// renderer) declares the buffers and the generated functions, the student's `main` is
    /// renamed to [`STUDENT_MAIN`], and `epilogue` holds the real `main`. With `unroll`,
    /// the module compiled has its constant loops unrolled ([`super::unroll`]).
    Emulated {
        prelude: String,
        epilogue: String,
        unroll: bool,
    },
}

impl StageForm {
    pub fn is_emulated(&self) -> bool {
        matches!(self, StageForm::Emulated { .. })
    }
}

/// The name the student's `main` gets in the emulated form.
pub const STUDENT_MAIN: &str = "_sg_student_main";

/// What the rewrite decided, for reflection.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Resolved {
    pub input_locations: BTreeMap<String, u32>,
    pub output_locations: BTreeMap<String, u32>,
    pub block_bindings: BTreeMap<String, u32>,
    pub texture_units: BTreeMap<String, u32>,
    pub loose_block_binding: Option<u32>,
    pub builtins: BTreeSet<String>,
}

pub struct Rewrite {
    pub spliced: Spliced,
    pub resolved: Resolved,
}

/// The prefix of every name the rewrite generates; students may not use it.
pub const RESERVED_PREFIX: &str = "_sg_";

/// The name of the generated block that gathers a stage's loose uniforms.
pub const LOOSE_BLOCK: &str = "_sg_DefaultUniforms";

pub fn sampler_variable(name: &str) -> String {
    format!("_sg_{name}_sampler")
}

/// Hands out the smallest numbers not yet used (texture units, bindings, locations).
pub struct FreeNumbers {
    used: BTreeSet<u32>,
    next: u32,
}

impl FreeNumbers {
    pub fn new(used: impl IntoIterator<Item = u32>) -> Self {
        FreeNumbers {
            used: used.into_iter().collect(),
            next: 0,
        }
    }

    pub fn take(&mut self) -> u32 {
        while self.used.contains(&self.next) {
            self.next += 1;
        }
        self.used.insert(self.next);
        self.next
    }
}

/// Assigns each name a location: the student's own, then the link plan's, then the next
/// free one in declaration order.
pub fn assign_locations<'v>(
    varyings: impl Iterator<Item = &'v super::declarations::Varying>,
    plan: &HashMap<String, u32>,
) -> BTreeMap<String, u32> {
    let varyings: Vec<_> = varyings.collect();
    let mut assigned = BTreeMap::new();
    let mut used = BTreeSet::new();
    for v in &varyings {
        if let Some(location) = v.location.or_else(|| plan.get(&v.key).copied()) {
            assigned.insert(v.key.clone(), location);
            used.insert(location);
        }
    }
    let mut free = FreeNumbers::new(used);
    for v in &varyings {
        if assigned.contains_key(&v.key) {
            continue;
        }
        assigned.insert(v.key.clone(), free.take());
    }
    assigned
}

/// The parsed shader the rewrite works on.
pub struct ShaderParts<'a> {
    pub text: &'a str,
    pub unit: &'a ast::TranslationUnit,
    pub declarations: &'a Declarations,
    pub version: &'a VersionLine,
    pub stage: Stage,
    pub geometry: Option<&'a GeometryLayout>,
}

pub fn rewrite(
    shader: &ShaderParts<'_>,
    plan: &LinkPlan,
    form: &StageForm,
) -> Result<Rewrite, Vec<Refusal>> {
    let ShaderParts {
        text,
        unit,
        declarations,
        version,
        stage,
        geometry,
    } = *shader;
    let mut splicer = Splicer::new(text);
    let mut resolved = Resolved::default();
    let mut refusals = Vec::new();

    // The version line: naga reads 440, 450 and 460 core; the lab's 330 to 430 core code
    // means the same thing for everything the lab uses.
    if !matches!(version.number, Some(450 | 460))
        || version.profile.as_deref().is_some_and(|p| p != "core")
    {
        splicer.rewrite(version.range.clone(), " 450 core");
    }

    // Texture units and uniform-block bindings.
    let mut free_units = FreeNumbers::new(
        declarations
            .samplers
            .iter()
            .filter_map(|s| s.unit)
            .chain(plan.texture_units.values().copied()),
    );
    for sampler in &declarations.samplers {
        let unit = sampler
            .unit
            .or_else(|| plan.texture_units.get(&sampler.name).copied())
            .unwrap_or_else(|| free_units.take());
        if unit >= bindings::MAX_TEXTURE_UNITS {
            refusals.push(Refusal {
                range: sampler.name_range.clone(),
                message: format!(
                    "texture unit {unit} is over the grader's {} units",
                    bindings::MAX_TEXTURE_UNITS
                ),
                note: None,
            });
        }
        if !sampler.array_text.is_empty() {
            refusals.push(Refusal {
                range: sampler.name_range.clone(),
                message: "arrays of samplers are not supported".into(),
                note: Some("declare one sampler per texture".into()),
            });
        }
        resolved.texture_units.insert(sampler.name.clone(), unit);
    }
    let mut free_bindings = FreeNumbers::new(
        declarations
            .uniform_blocks
            .iter()
            .filter_map(|b| b.binding)
            .chain(plan.block_bindings.values().copied()),
    );
    for block in &declarations.uniform_blocks {
        let binding = match block.binding {
            Some(b) => b,
            None => {
                let b = plan
                    .block_bindings
                    .get(&block.name)
                    .copied()
                    .unwrap_or_else(|| free_bindings.take());
                let insert = format!("binding = {b}");
                match block.binding_insert {
                    BindingInsert::AfterLayoutParen(at) => splicer.insert(
                        at,
                        format!("{insert}, "),
                        Origin::Rewrite(block.declaration.clone()),
                    ),
                    BindingInsert::AtStart(at) => splicer.insert(
                        at,
                        format!("layout({insert}) "),
                        Origin::Rewrite(block.declaration.clone()),
                    ),
                }
                b
            }
        };
        if binding >= bindings::MAX_BLOCK_BINDINGS {
            refusals.push(Refusal {
                range: block.declaration.clone(),
                message: format!(
                    "uniform block binding {binding} is over the grader's {} bindings",
                    bindings::MAX_BLOCK_BINDINGS
                ),
                note: None,
            });
        }
        resolved.block_bindings.insert(block.name.clone(), binding);
    }

    // Loose uniforms, gathered into one std140 block where the first of them stood.
    let loose_binding = bindings::loose_block_binding(stage);
    let mut loose_by_declaration: BTreeMap<usize, Vec<&super::declarations::LooseUniform>> =
        BTreeMap::new();
    for uniform in &declarations.loose_uniforms {
        loose_by_declaration
            .entry(uniform.declaration.start)
            .or_default()
            .push(uniform);
    }
    let mut first_loose = true;
    for uniforms in loose_by_declaration.values() {
        let declaration = uniforms[0].declaration.clone();
        let mut pieces = Vec::new();
        if first_loose {
            pieces.push((
                format!(
                    "layout(std140, set = 0, binding = {loose_binding}) uniform {LOOSE_BLOCK} {{ "
                ),
                Origin::Synthetic,
            ));
        }
        for uniform in uniforms {
            let ty = uniform
                .ty
                .host_shareable_bool()
                .unwrap_or(&uniform.type_text);
            pieces.push((
                format!("{ty} {}{}; ", uniform.name, uniform.array_text),
                Origin::Rewrite(declaration.clone()),
            ));
        }
        if first_loose {
            // The rest of the loose uniforms join this block: the block is closed after the
            // last of them, so its members keep the students' declaration order.
            let rest: Vec<_> = declarations
                .loose_uniforms
                .iter()
                .filter(|u| u.declaration.start != declaration.start)
                .collect();
            for uniform in &rest {
                let ty = uniform
                    .ty
                    .host_shareable_bool()
                    .unwrap_or(&uniform.type_text);
                pieces.push((
                    format!("{ty} {}{}; ", uniform.name, uniform.array_text),
                    Origin::Rewrite(uniform.declaration.clone()),
                ));
            }
            pieces.push(("};".into(), Origin::Synthetic));
            pieces.push((
                newlines_in(&text[declaration.clone()]),
                Origin::Rewrite(declaration.clone()),
            ));
            splicer.replace_pieces(declaration, pieces);
            first_loose = false;
        } else {
            splicer.delete(declaration);
        }
    }
    if !declarations.loose_uniforms.is_empty() {
        resolved.loose_block_binding = Some(loose_binding);
    }

    // Combined samplers, split into a texture and a sampler.
    let mut sampler_declarations: BTreeMap<usize, Vec<&super::declarations::SamplerUniform>> =
        BTreeMap::new();
    for sampler in &declarations.samplers {
        sampler_declarations
            .entry(sampler.declaration.start)
            .or_default()
            .push(sampler);
    }
    for samplers in sampler_declarations.values() {
        let declaration = samplers[0].declaration.clone();
        let mut replacement = String::new();
        for sampler in samplers {
            let unit = resolved.texture_units[&sampler.name];
            replacement.push_str(&format!(
                "layout(set = 0, binding = {}) uniform {} {}; layout(set = 0, binding = {}) uniform {} {}; ",
                bindings::texture_binding(unit),
                sampler.ty.texture,
                sampler.name,
                bindings::sampler_binding(unit),
                sampler.ty.sampler(),
                sampler_variable(&sampler.name),
            ));
        }
        replacement.push_str(&newlines_in(&text[declaration.clone()]));
        splicer.rewrite(declaration, replacement.trim_start().to_owned());
    }

    // In and out variables.
    let inputs = assign_locations(declarations.varyings(Direction::In), &plan.input_locations);
    let outputs = assign_locations(
        declarations.varyings(Direction::Out),
        &plan.output_locations,
    );
    // Varyings become private globals wherever the stage runs as compute.
    let emulated = stage == Stage::Geometry || (stage == Stage::Vertex && form.is_emulated());
    let needs_flat = |direction: Direction| match stage {
        Stage::Vertex => direction == Direction::Out,
        Stage::Fragment => direction == Direction::In,
        _ => false,
    };
    let declare = |v: &super::declarations::Varying, location: Option<u32>| -> String {
        if v.direction == Direction::In && plan.unlinked_inputs.contains(&v.key) {
            return format!("{} {}{}; ", v.type_text, v.variable, v.array_text);
        }
        let mut words = Vec::new();
        if let Some(location) = location {
            words.push(format!("layout(location = {location})"));
        }
        let mut interpolation: Vec<&str> = match plan.output_interpolation.get(&v.key) {
            Some(next_stage) if v.direction == Direction::Out => next_stage.clone(),
            _ => v.interpolation.clone(),
        };
        if v.ty.is_integer() && needs_flat(v.direction) && !interpolation.contains(&"flat") {
            // GL lets a vertex shader output an integer without `flat`; naga insists on it.
            interpolation.retain(|q| *q != "smooth" && *q != "noperspective");
            interpolation.push("flat");
        }
        words.extend(interpolation.iter().map(|s| s.to_string()));
        words.push(if v.direction == Direction::In {
            "in".into()
        } else {
            "out".into()
        });
        words.push(v.type_text.clone());
        format!("{} {}{}; ", words.join(" "), v.variable, v.array_text)
    };
    let mut geometry_globals = Vec::new();
    let gs_input_length = geometry.map_or(1, |g| g.input.vertex_count());
    let handle_members = |splicer: &mut Splicer,
                          declaration: Range<usize>,
                          members: &[usize],
                          geometry_globals: &mut Vec<(String, Origin)>| {
        if emulated {
            for &index in members {
                let v = &declarations.varyings[index];
                let array = if v.direction == Direction::In && stage == Stage::Geometry {
                    format!("[{gs_input_length}]")
                } else {
                    v.array_text.clone()
                };
                geometry_globals.push((
                    format!("{} {}{}; ", v.type_text, v.variable, array),
                    Origin::Rewrite(v.range.clone()),
                ));
            }
            splicer.delete(declaration);
            return;
        }
        let mut pieces = Vec::new();
        let mut cursor = declaration.start;
        for &index in members {
            let v = &declarations.varyings[index];
            let location = if v.direction == Direction::In {
                inputs.get(&v.key)
            } else {
                outputs.get(&v.key)
            };
            // Keep the line breaks that stood before this member so later lines keep their numbers.
            let gap_end = v.range.start.clamp(cursor, declaration.end);
            pieces.push((
                newlines_in(&text[cursor..gap_end]),
                Origin::Rewrite(declaration.clone()),
            ));
            pieces.push((
                declare(v, location.copied()),
                Origin::Rewrite(v.range.clone()),
            ));
            cursor = gap_end;
        }
        pieces.push((
            newlines_in(&text[cursor..declaration.end]),
            Origin::Rewrite(declaration.clone()),
        ));
        splicer.replace_pieces(declaration, pieces);
    };
    for group in &declarations.varying_declarations {
        handle_members(
            &mut splicer,
            group.declaration.clone(),
            &group.members,
            &mut geometry_globals,
        );
    }
    for block in &declarations.interface_blocks {
        handle_members(
            &mut splicer,
            block.declaration.clone(),
            &block.members,
            &mut geometry_globals,
        );
    }
    resolved.input_locations = if emulated { BTreeMap::new() } else { inputs };
    resolved.output_locations = if emulated { BTreeMap::new() } else { outputs };

    for range in &declarations.per_vertex_redeclarations {
        splicer.delete(range.clone());
    }
    if emulated {
        for layout in &declarations.layouts {
            if layout.direction.is_some() {
                splicer.delete(layout.declaration.clone());
            }
        }
    }

    // Function bodies and parameters.
    let context = BodyContext::new(declarations, stage, text, form.is_emulated());
    let mut walker = BodyWalker {
        splicer: &mut splicer,
        text,
        context: &context,
        parameter_samplers: HashMap::new(),
        refusals: Vec::new(),
        builtins: BTreeSet::new(),
        gs_input_length,
    };
    for external in &unit.0 {
        match &external.content {
            ExternalDeclarationData::FunctionDefinition(definition) => {
                walker.parameter_samplers.clear();
                walker.prototype(&definition.prototype);
                if form.is_emulated() && definition.prototype.name.as_str() == "main" {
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
            ExternalDeclarationData::Declaration(declaration) => {
                if let ast::DeclarationData::FunctionPrototype(prototype) = &declaration.content {
                    walker.parameter_samplers.clear();
                    walker.prototype(prototype);
                }
            }
            ExternalDeclarationData::Preprocessor(_) => {}
        }
    }
    refusals.append(&mut walker.refusals);
    resolved.builtins = std::mem::take(&mut walker.builtins);

    // Generated declarations go just before the student's first global declaration.
    let mut prelude: Vec<(String, Origin)> = Vec::new();
    match stage {
        Stage::Vertex if form.is_emulated() => {
            prelude.push((
                "vec4 _sg_gl_Position = vec4(0.0); float _sg_gl_PointSize = 1.0; int _sg_gl_Layer = 0; int _sg_gl_ViewportIndex = 0; uint _sg_vertex_index = 0u; uint _sg_instance_index = 0u; ".into(),
                Origin::Synthetic,
            ));
            prelude.append(&mut geometry_globals);
            if let StageForm::Emulated {
                prelude: generated, ..
            } = form
            {
                prelude.push((generated.clone(), Origin::Synthetic));
            }
        }
        Stage::Vertex => {
            if resolved.builtins.contains("gl_Layer") {
                prelude.push(("int _sg_gl_Layer = 0; ".into(), Origin::Synthetic));
            }
            if resolved.builtins.contains("gl_ViewportIndex") {
                prelude.push(("int _sg_gl_ViewportIndex = 0; ".into(), Origin::Synthetic));
            }
        }
        Stage::Geometry => {
            if !form.is_emulated() {
                prelude.push(("layout(local_size_x = 1) in; ".into(), Origin::Synthetic));
            }
            prelude.push((
                format!(
                    "vec4 _sg_gl_in_Position[{n}]; float _sg_gl_in_PointSize[{n}]; int _sg_gl_PrimitiveIDIn = 0; int _sg_gl_InvocationID = 0; vec4 _sg_gl_Position; float _sg_gl_PointSize; int _sg_gl_Layer = 0; int _sg_gl_ViewportIndex = 0; int _sg_gl_PrimitiveID = 0; ",
                    n = gs_input_length
                ),
                Origin::Synthetic,
            ));
            prelude.append(&mut geometry_globals);
            match form {
                StageForm::Native => prelude.push((
                    "void _sg_EmitVertex() {} void _sg_EndPrimitive() {} ".into(),
                    Origin::Synthetic,
                )),
                StageForm::Emulated {
                    prelude: generated, ..
                } => prelude.push((generated.clone(), Origin::Synthetic)),
            }
        }
        Stage::Fragment | Stage::Compute => {}
    }
    if !prelude.is_empty() {
        let at = declarations.first_declaration.unwrap_or(text.len());
        splicer.replace_pieces(at..at, prelude);
    }
    if let StageForm::Emulated { epilogue, .. } = form {
        splicer.insert(text.len(), format!("\n{epilogue}"), Origin::Synthetic);
    }

    if !refusals.is_empty() {
        return Err(refusals);
    }
    let spliced = splicer.finish().map_err(|conflict| {
        vec![Refusal {
            range: conflict.second.clone(),
            message: format!(
                "internal error: the grader's rewrite collided with itself ({conflict})"
            ),
            note: Some("this is a bug in shadergrade, not in your shader; please report it".into()),
        }]
    })?;
    Ok(Rewrite { spliced, resolved })
}

fn newlines_in(text: &str) -> String {
    text.chars().filter(|&c| c == '\n').collect()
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
            layer_extension: super::declarations::find_extensions(text)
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
