//! The in and out variables: each declared on its own with its location (the student's,
//! the link plan's, or the next free one) and the interpolation wgpu wants; where the stage
//! runs as compute in the emulation, they become private globals instead.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::ops::Range;

use super::{newlines_in, FreeNumbers, LinkPlan, Rewriter};
use crate::frontend::declarations::{Direction, Varying};
use crate::frontend::splice::{Origin, Splicer};
use crate::frontend::stage::Stage;

/// Assigns each name a location: the student's own, then the link plan's, then the next
/// free one in declaration order.
pub fn assign_locations<'v>(
    varyings: impl Iterator<Item = &'v Varying>,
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

/// How one stage's in and out variables are declared again.
struct Redeclare<'r> {
    text: &'r str,
    varyings: &'r [Varying],
    stage: Stage,
    plan: &'r LinkPlan,
    inputs: &'r BTreeMap<String, u32>,
    outputs: &'r BTreeMap<String, u32>,
    /// The stage runs as compute: its varyings become private globals.
    emulated: bool,
    /// The length of a geometry shader's input arrays.
    gs_input_length: u32,
}

impl Redeclare<'_> {
    /// GL lets a vertex shader output an integer without `flat`; naga insists on it.
    fn needs_flat(&self, direction: Direction) -> bool {
        match self.stage {
            Stage::Vertex => direction == Direction::Out,
            Stage::Fragment => direction == Direction::In,
            _ => false,
        }
    }

    fn declare(&self, v: &Varying, location: Option<u32>) -> String {
        if v.direction == Direction::In && self.plan.unlinked_inputs.contains(&v.key) {
            return format!("{} {}{}; ", v.type_text, v.variable, v.array_text);
        }
        let mut words = Vec::new();
        if let Some(location) = location {
            words.push(format!("layout(location = {location})"));
        }
        let mut interpolation: Vec<&str> = match self.plan.output_interpolation.get(&v.key) {
            Some(next_stage) if v.direction == Direction::Out => next_stage.clone(),
            _ => v.interpolation.clone(),
        };
        if v.ty.is_integer() && self.needs_flat(v.direction) && !interpolation.contains(&"flat") {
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
    }

    /// Declares again the `members` of one declaration (a list of variables, or a block's
    /// members), or, where the stage is emulated, adds them to `globals`.
    fn members(
        &self,
        splicer: &mut Splicer,
        declaration: Range<usize>,
        members: &[usize],
        globals: &mut Vec<(String, Origin)>,
    ) {
        if self.emulated {
            for &index in members {
                let v = &self.varyings[index];
                let array = if v.direction == Direction::In && self.stage == Stage::Geometry {
                    format!("[{}]", self.gs_input_length)
                } else {
                    v.array_text.clone()
                };
                globals.push((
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
            let v = &self.varyings[index];
            let location = if v.direction == Direction::In {
                self.inputs.get(&v.key)
            } else {
                self.outputs.get(&v.key)
            };
            // Keep the line breaks that stood before this member so later lines keep their numbers.
            let gap_end = v.range.start.clamp(cursor, declaration.end);
            pieces.push((
                newlines_in(&self.text[cursor..gap_end]),
                Origin::Rewrite(declaration.clone()),
            ));
            pieces.push((
                self.declare(v, location.copied()),
                Origin::Rewrite(v.range.clone()),
            ));
            cursor = gap_end;
        }
        pieces.push((
            newlines_in(&self.text[cursor..declaration.end]),
            Origin::Rewrite(declaration.clone()),
        ));
        splicer.replace_pieces(declaration, pieces);
    }
}

impl Rewriter<'_, '_> {
    /// Whether the stage runs as compute (the emulated vertex stage, and every geometry
    /// shader).
    pub(super) fn emulated(&self) -> bool {
        self.parts.stage == Stage::Geometry
            || (self.parts.stage == Stage::Vertex && self.form.is_emulated())
    }

    /// The length of a geometry shader's input arrays (1 in other stages).
    pub(super) fn gs_input_length(&self) -> u32 {
        self.parts.geometry.map_or(1, |g| g.input.vertex_count())
    }

    /// In and out variables; returns the private globals they become where the stage is
    /// emulated, for the prelude.
    pub(super) fn varyings(&mut self) -> Vec<(String, Origin)> {
        let declarations = self.parts.declarations;
        let inputs = assign_locations(
            declarations.varyings(Direction::In),
            &self.plan.input_locations,
        );
        let outputs = assign_locations(
            declarations.varyings(Direction::Out),
            &self.plan.output_locations,
        );
        let emulated = self.emulated();
        let redeclare = Redeclare {
            text: self.parts.text,
            varyings: &declarations.varyings,
            stage: self.parts.stage,
            plan: self.plan,
            inputs: &inputs,
            outputs: &outputs,
            emulated,
            gs_input_length: self.gs_input_length(),
        };
        let mut globals = Vec::new();
        let groups = declarations
            .varying_declarations
            .iter()
            .map(|g| (&g.declaration, &g.members));
        let blocks = declarations
            .interface_blocks
            .iter()
            .map(|b| (&b.declaration, &b.members));
        for (declaration, members) in groups.chain(blocks) {
            redeclare.members(
                &mut self.splicer,
                declaration.clone(),
                members,
                &mut globals,
            );
        }
        self.resolved.input_locations = if emulated { BTreeMap::new() } else { inputs };
        self.resolved.output_locations = if emulated { BTreeMap::new() } else { outputs };

        for range in &declarations.per_vertex_redeclarations {
            self.splicer.delete(range.clone());
        }
        if emulated {
            for layout in &declarations.layouts {
                if layout.direction.is_some() {
                    self.splicer.delete(layout.declaration.clone());
                }
            }
        }
        globals
    }
}
