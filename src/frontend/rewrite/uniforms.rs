//! The uniforms: texture units and uniform-block bindings as GL would assign them, loose
//! uniforms gathered into one std140 block, combined samplers split into a texture and a
//! sampler.

use std::collections::BTreeMap;

use super::{newlines_in, sampler_variable, FreeNumbers, Rewriter, LOOSE_BLOCK};
use crate::frontend::bindings;
use crate::frontend::declarations::{BindingInsert, LooseUniform, Refusal, SamplerUniform};
use crate::frontend::splice::Origin;

impl Rewriter<'_, '_> {
    pub(super) fn texture_units(&mut self) {
        let declarations = self.parts.declarations;
        let plan = self.plan;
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
                self.refusals.push(Refusal {
                    range: sampler.name_range.clone(),
                    message: format!(
                        "texture unit {unit} is over the grader's {} units",
                        bindings::MAX_TEXTURE_UNITS
                    ),
                    note: None,
                });
            }
            if !sampler.array_text.is_empty() {
                self.refusals.push(Refusal {
                    range: sampler.name_range.clone(),
                    message: "arrays of samplers are not supported".into(),
                    note: Some("declare one sampler per texture".into()),
                });
            }
            self.resolved
                .texture_units
                .insert(sampler.name.clone(), unit);
        }
    }

    pub(super) fn block_bindings(&mut self) {
        let declarations = self.parts.declarations;
        let plan = self.plan;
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
                    let origin = Origin::Rewrite(block.declaration.clone());
                    match block.binding_insert {
                        BindingInsert::AfterLayoutParen(at) => {
                            self.splicer.insert(at, format!("{insert}, "), origin)
                        }
                        BindingInsert::AtStart(at) => {
                            self.splicer
                                .insert(at, format!("layout({insert}) "), origin)
                        }
                    }
                    b
                }
            };
            if binding >= bindings::MAX_BLOCK_BINDINGS {
                self.refusals.push(Refusal {
                    range: block.declaration.clone(),
                    message: format!(
                        "uniform block binding {binding} is over the grader's {} bindings",
                        bindings::MAX_BLOCK_BINDINGS
                    ),
                    note: None,
                });
            }
            self.resolved
                .block_bindings
                .insert(block.name.clone(), binding);
        }
    }

    /// Loose uniforms, gathered into one std140 block where the first of them stood.
    pub(super) fn loose_uniforms(&mut self) {
        let declarations = self.parts.declarations;
        let text = self.parts.text;
        let loose_binding = bindings::loose_block_binding(self.parts.stage);
        let mut by_declaration: BTreeMap<usize, Vec<&LooseUniform>> = BTreeMap::new();
        for uniform in &declarations.loose_uniforms {
            by_declaration
                .entry(uniform.declaration.start)
                .or_default()
                .push(uniform);
        }
        let member = |uniform: &LooseUniform, origin: Origin| {
            let ty = uniform
                .ty
                .host_shareable_bool()
                .unwrap_or(&uniform.type_text);
            (
                format!("{ty} {}{}; ", uniform.name, uniform.array_text),
                origin,
            )
        };
        let mut first_loose = true;
        for uniforms in by_declaration.values() {
            let declaration = uniforms[0].declaration.clone();
            if !first_loose {
                self.splicer.delete(declaration);
                continue;
            }
            first_loose = false;
            let mut pieces = vec![(
                format!(
                    "layout(std140, set = 0, binding = {loose_binding}) uniform {LOOSE_BLOCK} {{ "
                ),
                Origin::Synthetic,
            )];
            for uniform in uniforms {
                pieces.push(member(uniform, Origin::Rewrite(declaration.clone())));
            }
            // The rest of the loose uniforms join this block: the block is closed after the
            // last of them, so its members keep the students' declaration order.
            for uniform in declarations
                .loose_uniforms
                .iter()
                .filter(|u| u.declaration.start != declaration.start)
            {
                pieces.push(member(
                    uniform,
                    Origin::Rewrite(uniform.declaration.clone()),
                ));
            }
            pieces.push(("};".into(), Origin::Synthetic));
            pieces.push((
                newlines_in(&text[declaration.clone()]),
                Origin::Rewrite(declaration.clone()),
            ));
            self.splicer.replace_pieces(declaration, pieces);
        }
        if !declarations.loose_uniforms.is_empty() {
            self.resolved.loose_block_binding = Some(loose_binding);
        }
    }

    /// Combined samplers, split into a texture and a sampler.
    pub(super) fn combined_samplers(&mut self) {
        let declarations = self.parts.declarations;
        let text = self.parts.text;
        let mut by_declaration: BTreeMap<usize, Vec<&SamplerUniform>> = BTreeMap::new();
        for sampler in &declarations.samplers {
            by_declaration
                .entry(sampler.declaration.start)
                .or_default()
                .push(sampler);
        }
        for samplers in by_declaration.values() {
            let declaration = samplers[0].declaration.clone();
            let mut replacement = String::new();
            for sampler in samplers {
                let unit = self.resolved.texture_units[&sampler.name];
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
            self.splicer
                .rewrite(declaration, replacement.trim_start().to_owned());
        }
    }
}
