//! The second pass: the edits that turn the lab's OpenGL GLSL into GLSL naga reads.
//!
//! Every edit is spliced into the original text (see [`super::splice`]); nothing is
//! re-printed from the AST except the handful of global declarations that must change
//! shape, and each of those is anchored to the student's own declaration. [`rewrite`] runs
//! the passes in order, each in a module of its own: the uniforms (texture units, block
//! bindings, loose uniforms, combined samplers), the in and out variables, the function
//! bodies, and the generated declarations.

mod arrays;
mod bodies;
mod globals;
mod prelude;
mod uniforms;
mod varyings;

use std::collections::{BTreeMap, BTreeSet, HashMap};

use glsl_lang::ast;

use super::declarations::{Declarations, Refusal, VersionLine};
use super::geometry::GeometryLayout;
use super::splice::{Spliced, Splicer};
use super::stage::Stage;

pub(crate) use bodies::run_ons_into_default;
pub use bodies::LAYER_EXTENSIONS;
pub use varyings::assign_locations;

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

/// The parsed shader the rewrite works on.
#[derive(Clone, Copy)]
pub struct ShaderParts<'a> {
    pub text: &'a str,
    pub unit: &'a ast::TranslationUnit,
    pub declarations: &'a Declarations,
    pub version: &'a VersionLine,
    pub stage: Stage,
    pub geometry: Option<&'a GeometryLayout>,
}

/// The rewrite of one shader as its passes go: the edits so far, what was decided, and
/// what was refused.
struct Rewriter<'a, 'p> {
    parts: ShaderParts<'a>,
    plan: &'p LinkPlan,
    form: &'p StageForm,
    splicer: Splicer<'a>,
    resolved: Resolved,
    refusals: Vec<Refusal>,
}

pub fn rewrite(
    shader: &ShaderParts<'_>,
    plan: &LinkPlan,
    form: &StageForm,
) -> Result<Rewrite, Vec<Refusal>> {
    let mut rewriter = Rewriter {
        parts: *shader,
        plan,
        form,
        splicer: Splicer::new(shader.text),
        resolved: Resolved::default(),
        refusals: Vec::new(),
    };
    rewriter.version_line();
    rewriter.array_sizes();
    rewriter.global_initialisers();
    rewriter.texture_units();
    rewriter.block_bindings();
    rewriter.loose_uniforms();
    rewriter.combined_samplers();
    let globals = rewriter.varyings();
    rewriter.bodies();
    rewriter.prelude(globals);
    rewriter.finish()
}

impl Rewriter<'_, '_> {
    /// naga reads 440, 450 and 460 core; the lab's 330 to 430 core code means the same
    /// thing for everything the lab uses.
    fn version_line(&mut self) {
        let version = self.parts.version;
        if !matches!(version.number, Some(450 | 460))
            || version.profile.as_deref().is_some_and(|p| p != "core")
        {
            self.splicer.rewrite(version.range.clone(), " 450 core");
        }
    }

    fn finish(self) -> Result<Rewrite, Vec<Refusal>> {
        if !self.refusals.is_empty() {
            return Err(self.refusals);
        }
        let spliced = self.splicer.finish().map_err(|conflict| {
            vec![Refusal {
                range: conflict.second.clone(),
                message: format!(
                    "internal error: the grader's rewrite collided with itself ({conflict})"
                ),
                note: Some(
                    "this is a bug in shadergrade, not in your shader; please report it".into(),
                ),
            }]
        })?;
        Ok(Rewrite {
            spliced,
            resolved: self.resolved,
        })
    }
}

fn newlines_in(text: &str) -> String {
    text.chars().filter(|&c| c == '\n').collect()
}
