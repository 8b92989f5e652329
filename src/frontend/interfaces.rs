//! How one stage's outputs meet the next stage's inputs, by the rules of the lab's driver
//! (Mesa), which glslang's linker does not check for a desktop program:
//!
//! - an input block is found among the previous stage's output blocks by its
//!   `layout(location)` where it has one, else by its block name, and an output block is
//!   found so only by the same key: a block read with no such output does not link;
//! - blocks that meet have the same members, in order, of the same types, with the same
//!   `centroid` and `sample` (`flat` and `noperspective` may differ);
//! - a plain input with a location links only to the output with that location, one
//!   without only to an output without, of its name;
//! - a plain output and the input it links to agree on `sample`;
//! - a nameless output block's members link to the next stage's plain inputs of their
//!   names (not the other way round), and an input with a location links to the output
//!   with that location, whatever their names: such an input takes the output's key, by
//!   which the grader links.
//!
//! Each verdict was checked natively: `tests/gl_rules/interface_probes.py`.

use std::collections::HashMap;
use std::ops::Range;

use super::declarations::{Declarations, Direction, InterfaceBlock, Varying};
use super::diagnostic::{Diagnostic, Diagnostics};
use super::{lexer, FrontendError, ParsedShader};

/// Refuses, as OpenGL's linker does, the first pair of neighbouring stages whose blocks or
/// `sample` qualifiers do not meet; the diagnostic goes on the file of the pair where the
/// fix belongs, a student's.
pub fn check(stages: &[ParsedShader]) -> Result<(), FrontendError> {
    for next in 1..stages.len() {
        let (producer, consumer) = (&stages[next - 1], &stages[next]);
        let mismatch = blocks_meet(producer, consumer)
            .or_else(|| locations_meet(producer, consumer))
            .or_else(|| samples_agree(producer, consumer));
        let Some(mismatch) = mismatch else {
            continue;
        };
        let on_producer = mismatch
            .on_producer
            .filter(|_| producer.student && (mismatch.at_producer || !consumer.student));
        let (shader, diagnostic) = match on_producer {
            Some(diagnostic) => (producer, diagnostic),
            None => (consumer, mismatch.on_consumer),
        };
        return Err(FrontendError::Unlinked(Diagnostics {
            file: shader.file.clone(),
            items: vec![diagnostic],
        }));
    }
    Ok(())
}

/// Two stages that do not meet, said on the consumer's file, and where it can be said so on
/// the producer's; `at_producer`: the producer's side is where it differs from the usual.
struct Mismatch {
    on_consumer: Diagnostic,
    on_producer: Option<Diagnostic>,
    at_producer: bool,
}

/// Where a block is looked for: its location, else its name.
#[derive(PartialEq, Eq, Hash)]
enum BlockKey<'a> {
    Location(u32),
    Name(&'a str),
}

fn key(block: &InterfaceBlock) -> BlockKey<'_> {
    match block.location {
        Some(location) => BlockKey::Location(location),
        None => BlockKey::Name(&block.name),
    }
}

fn blocks(shader: &ParsedShader, direction: Direction) -> impl Iterator<Item = &InterfaceBlock> {
    shader
        .declarations
        .interface_blocks
        .iter()
        .filter(move |b| b.direction == direction)
}

fn members<'a>(shader: &'a ParsedShader, block: &InterfaceBlock) -> Vec<&'a Varying> {
    block
        .members
        .iter()
        .map(|&i| &shader.declarations.varyings[i])
        .collect()
}

/// The first input block of `consumer` that does not meet `producer`'s outputs.
fn blocks_meet(producer: &ParsedShader, consumer: &ParsedShader) -> Option<Mismatch> {
    let outputs: HashMap<BlockKey<'_>, &InterfaceBlock> = blocks(producer, Direction::Out)
        .map(|b| (key(b), b))
        .collect();
    let (from, to) = (producer.stage, consumer.stage);
    for input in blocks(consumer, Direction::In) {
        let Some(output) = outputs.get(&key(input)) else {
            if !block_is_read(consumer, input) {
                continue;
            }
            let mut diagnostic = Diagnostic::error(format!(
                "the {to} shader reads the block `{}`, which the {from} shader does not output",
                input.name
            ))
            .with_primary(
                input.declaration.clone(),
                "no output block of the previous stage matches this",
            );
            let same_name = blocks(producer, Direction::Out).find(|b| b.name == input.name);
            let mut on_producer = None;
            if let Some(output) = same_name {
                let note = format!(
                    "an input block with `layout(location = N)` matches only an output block with the same location, and one without only one without (GLSL 4.50, section 4.4.1): the {to} shader's `{}` has {}, the {from} shader's has {}; give both the same location, or neither",
                    input.name,
                    location_words(input.location),
                    location_words(output.location)
                );
                diagnostic = diagnostic.with_note(note.clone());
                on_producer = Some(
                    Diagnostic::error(diagnostic.message.clone())
                        .with_primary(output.declaration.clone(), "its location differs")
                        .with_note(note),
                );
            } else if let Some(renamed) = same_members(producer, consumer, input) {
                on_producer = Some(
                    Diagnostic::error(diagnostic.message.clone())
                        .with_primary(
                            renamed.declaration.clone(),
                            format!("the {to} shader reads this block as `{}`", input.name),
                        )
                        .with_note("blocks link by their block names (GLSL 4.50, section 4.3.9): give this one the name the next stage reads"),
                );
            }
            return Some(Mismatch {
                on_consumer: diagnostic,
                on_producer,
                at_producer: false,
            });
        };
        if let Some(mismatch) = members_differ(producer, output, consumer, input) {
            return Some(mismatch);
        }
    }
    None
}

/// An output block of `producer` with the members of `input`, under another name.
fn same_members<'a>(
    producer: &'a ParsedShader,
    consumer: &ParsedShader,
    input: &InterfaceBlock,
) -> Option<&'a InterfaceBlock> {
    let names = |shader: &ParsedShader, block: &InterfaceBlock| -> Vec<String> {
        members(shader, block)
            .iter()
            .map(|m| m.member_name().to_owned())
            .collect()
    };
    let wanted = names(consumer, input);
    blocks(producer, Direction::Out).find(|b| names(producer, b) == wanted)
}

fn location_words(location: Option<u32>) -> String {
    match location {
        Some(n) => format!("`layout(location = {n})`"),
        None => "no location".to_owned(),
    }
}

/// Whether `consumer` reads the block anywhere outside its declaration: its instance's
/// name, or for a nameless block one of its members' names.
fn block_is_read(consumer: &ParsedShader, block: &InterfaceBlock) -> bool {
    let names: Vec<&str> = match &block.instance {
        Some(instance) => vec![instance.as_str()],
        None => members(consumer, block)
            .iter()
            .map(|m| m.member_name())
            .collect(),
    };
    is_read(consumer, &names, &block.declaration)
}

/// Whether `shader` names one of `names` outside `declaration` (comments do not count):
/// the driver links an input nothing reads whether or not anything writes it. A token
/// test, as Mesa's is a test of any reference, dead code's too.
pub fn is_read(shader: &ParsedShader, names: &[&str], declaration: &Range<usize>) -> bool {
    let text = &shader.file.text;
    lexer::tokens(text)
        .iter()
        .any(|t| !overlaps(&t.range, declaration) && names.contains(&&text[t.range.clone()]))
}

fn overlaps(a: &Range<usize>, b: &Range<usize>) -> bool {
    a.start < b.end && b.start < a.end
}

/// The location an output links by: its own, or for a member of a nameless block without
/// one its block's plus its place (a member takes one location, as the lab's types do).
fn linking_location(declarations: &Declarations, index: usize) -> Option<u32> {
    let output = &declarations.varyings[index];
    let block = output.block.map(|b| &declarations.interface_blocks[b]);
    match block {
        Some(block) if output.location.is_none() && block.instance.is_none() => {
            let place = block.members.iter().position(|&m| m == index)?;
            block.location.map(|l| l + place as u32)
        }
        _ => output.location,
    }
}

/// The outputs of `producer` that link as plain variables: its plain outputs and the
/// members of its nameless blocks, each with the location it links by.
fn loose_outputs(producer: &ParsedShader) -> Vec<(&Varying, Option<u32>)> {
    let declarations = &producer.declarations;
    declarations
        .varyings
        .iter()
        .enumerate()
        .filter(|(_, v)| v.direction == Direction::Out)
        .filter(|(_, v)| {
            v.block
                .is_none_or(|b| declarations.interface_blocks[b].instance.is_none())
        })
        .map(|(index, v)| (v, linking_location(declarations, index)))
        .collect()
}

/// The qualifiers Mesa holds blocks that meet to.
fn auxiliary(member: &Varying) -> Vec<&'static str> {
    ["centroid", "sample"]
        .into_iter()
        .filter(|q| member.interpolation.contains(q))
        .collect()
}

fn plain_type(member: &Varying) -> String {
    member.type_text.split_whitespace().collect()
}

/// Where the input block `input` and the output block `output` it meets differ: the first
/// member that differs, said on either side.
fn members_differ(
    producer: &ParsedShader,
    output: &InterfaceBlock,
    consumer: &ParsedShader,
    input: &InterfaceBlock,
) -> Option<Mismatch> {
    let (outs, ins) = (members(producer, output), members(consumer, input));
    let note = "blocks of two stages that meet have the same members, in the same order, of the same types, with the same `centroid` and `sample` qualifiers (GLSL 4.50, section 4.3.9)";
    let (from, to) = (producer.stage, consumer.stage);
    let title = format!(
        "the {to} shader's input block `{}` does not match the {from} shader's output block `{}`",
        input.name, output.name
    );
    let said = |range: Range<usize>, label: String| {
        Diagnostic::error(title.clone())
            .with_primary(range, label)
            .with_note(note)
    };
    let words = |m: &Varying| match auxiliary(m).as_slice() {
        [] => "no `centroid` or `sample`".to_owned(),
        qualifiers => qualifiers
            .iter()
            .map(|q| format!("`{q}`"))
            .collect::<Vec<_>>()
            .join(" and "),
    };
    for k in 0..ins.len().max(outs.len()) {
        let (inside, out) = (ins.get(k), outs.get(k));
        let (here, there) = match (inside, out) {
            (Some(_), None) => (
                format!("the {from} shader's block has no member here"),
                format!("the {to} shader's block has more members"),
            ),
            (None, Some(_)) => (
                format!("the {from} shader's block has more members"),
                format!("the {to} shader's block has no member here"),
            ),
            (Some(i), Some(o)) if o.member_name() != i.member_name() => (
                format!("the {from} shader's block has `{}` here", o.member_name()),
                format!("the {to} shader's block has `{}` here", i.member_name()),
            ),
            (Some(i), Some(o)) if plain_type(o) != plain_type(i) => (
                format!(
                    "the {from} shader's `{}` is a `{}`",
                    o.member_name(),
                    o.type_text
                ),
                format!(
                    "the {to} shader's `{}` is a `{}`",
                    i.member_name(),
                    i.type_text
                ),
            ),
            (Some(i), Some(o)) if auxiliary(o) != auxiliary(i) => (
                format!("{} here, {} in the {from} shader", words(i), words(o)),
                format!("{} here, {} in the {to} shader", words(o), words(i)),
            ),
            _ => continue,
        };
        let consumer_range = inside.map_or(input.declaration.clone(), |m| m.range.clone());
        let producer_range = out.map_or(output.declaration.clone(), |m| m.range.clone());
        return Some(Mismatch {
            on_consumer: said(consumer_range, here),
            on_producer: Some(said(producer_range, there)),
            at_producer: false,
        });
    }
    None
}

/// The first plain input of `consumer` that it reads and that does not meet its output by
/// location: one with `layout(location = N)` meets only an output with that location, one
/// without only an output without (of its name).
fn locations_meet(producer: &ParsedShader, consumer: &ParsedShader) -> Option<Mismatch> {
    let (from, to) = (producer.stage, consumer.stage);
    let loose = loose_outputs(producer);
    let outputs: Vec<&Varying> = loose
        .iter()
        .filter(|(v, _)| v.block.is_none())
        .map(|(v, _)| *v)
        .collect();
    let located = |location: u32| loose.iter().any(|(_, l)| *l == Some(location));
    let read = |input: &Varying| is_read(consumer, &[input.variable.as_str()], &input.range);
    consumer
        .declarations
        .varyings(Direction::In)
        // A nameless block's member it links to has the block's key.
        .filter(|v| v.block.is_none() && !v.key.contains('.'))
        .filter(|v| read(v))
        .find_map(|input| {
            let title = format!(
                "the {to} shader's input `{}` has no matching output in the {from} shader",
                input.key
            );
            let named = outputs.iter().find(|o| o.key == input.key);
            let said = |range: Range<usize>, label: String, note: &str| {
                Diagnostic::error(title.clone())
                    .with_primary(range, label)
                    .with_note(note.to_owned())
            };
            match input.location {
                Some(location) if !located(location) => {
                    let note = format!("an input with a location links only to the output with that location, whatever its name: give the {from} shader's output the same location, or leave both without");
                    Some(Mismatch {
                        on_consumer: said(
                            input.range.clone(),
                            format!("no output of the {from} shader has `layout(location = {location})`"),
                            &note,
                        ),
                        on_producer: named.map(|o| {
                            said(o.range.clone(), format!("the {to} shader reads this at `layout(location = {location})`"), &note)
                        }),
                        at_producer: false,
                    })
                }
                None => {
                    let output = named?;
                    let location = output.location?;
                    let note = "an input without a location links only to an output without one: give both the same location, or neither";
                    Some(Mismatch {
                        on_consumer: said(
                            input.range.clone(),
                            format!("the {from} shader's `{}` has `layout(location = {location})`, this input none", input.key),
                            note,
                        ),
                        on_producer: Some(said(
                            output.range.clone(),
                            format!("`layout(location = {location})` here, none on the {to} shader's input"),
                            note,
                        )),
                        at_producer: true,
                    })
                }
                Some(_) => None,
            }
        })
}

/// The first plain input of `consumer` whose output in `producer` (by key) disagrees with
/// it on `sample`; at the producer where its output is the one with `sample`.
fn samples_agree(producer: &ParsedShader, consumer: &ParsedShader) -> Option<Mismatch> {
    let (from, to) = (producer.stage, consumer.stage);
    let outputs: HashMap<&str, &Varying> = loose_outputs(producer)
        .into_iter()
        .map(|(v, _)| (v.key.as_str(), v))
        .collect();
    consumer
        .declarations
        .varyings(Direction::In)
        .filter(|v| v.block.is_none())
        .find_map(|input| {
            let output = outputs.get(input.key.as_str())?;
            let sample = |v: &Varying| v.interpolation.contains(&"sample");
            if sample(input) == sample(output) {
                return None;
            }
            let title = format!(
                "the {from} shader's output `{}` and the {to} shader's input disagree on `sample`",
                input.variable
            );
            let note = "an output and the input it links to are both `sample` or neither (the lab's OpenGL driver refuses the program otherwise)";
            let (with, without) = if sample(input) { (to, from) } else { (from, to) };
            let label = |side| {
                if side == with {
                    format!("`sample` here, not in the {without} shader")
                } else {
                    format!("no `sample` here, as in the {with} shader")
                }
            };
            let said = |range: Range<usize>, side| {
                Diagnostic::error(title.clone())
                    .with_primary(range, label(side))
                    .with_note(note)
            };
            Some(Mismatch {
                on_consumer: said(input.range.clone(), to),
                on_producer: Some(said(output.range.clone(), from)),
                at_producer: sample(output),
            })
        })
}

/// Gives each input the key of the output it links to, where GL links them by other than
/// the name the grader links by: an input with a location and the output with that
/// location, and a plain input and the member of that name of a nameless output block.
/// Stages are in pipeline order.
pub fn link_keys(stages: &mut [ParsedShader]) {
    for next in 1..stages.len() {
        let (before, after) = stages.split_at_mut(next);
        let upstream = &before[next - 1];
        let downstream = &mut after[0];
        // Every output's key with the location it links by.
        let declarations = &upstream.declarations;
        let outputs: Vec<(&str, Option<u32>)> = (0..declarations.varyings.len())
            .filter(|&i| declarations.varyings[i].direction == Direction::Out)
            .map(|i| {
                let key = declarations.varyings[i].key.as_str();
                (key, linking_location(declarations, i))
            })
            .collect();
        // By name only where the member has no location: one with a location links by it.
        let nameless: HashMap<&str, &str> = loose_outputs(upstream)
            .into_iter()
            .filter(|(v, location)| v.block.is_some() && location.is_none())
            .map(|(v, _)| (v.member_name(), v.key.as_str()))
            .collect();
        let mut renamed = Vec::new();
        // A block found by its location links member by member, whatever its name.
        let block_renames: HashMap<usize, String> = blocks(downstream, Direction::In)
            .filter_map(|input| {
                let location = input.location?;
                let output = blocks(upstream, Direction::Out)
                    .find(|b| b.location == Some(location) && b.name != input.name)?;
                let outs = members(upstream, output);
                let pairs: Vec<(usize, String)> = input
                    .members
                    .iter()
                    .zip(&outs)
                    .map(|(&i, out)| (i, out.key.clone()))
                    .collect();
                (input.members.len() == outs.len()).then_some(pairs)
            })
            .flatten()
            .collect();
        for (index, input) in downstream.declarations.varyings.iter_mut().enumerate() {
            if input.direction != Direction::In {
                continue;
            }
            if let Some(key) = block_renames.get(&index) {
                renamed.push((input.key.clone(), key.clone()));
                input.key = key.clone();
                continue;
            }
            let by_location = input
                .location
                .and_then(|location| outputs.iter().find(|(_, l)| *l == Some(location)))
                .map(|(key, _)| *key);
            let by_member = || {
                let written = outputs.iter().any(|(key, _)| *key == input.key);
                (input.block.is_none() && !written)
                    .then(|| nameless.get(input.key.as_str()).copied())
                    .flatten()
            };
            if let Some(key) = by_location.or_else(by_member) {
                if key != input.key {
                    renamed.push((input.key.clone(), key.to_owned()));
                    input.key = key.to_owned();
                }
            }
        }
        if let Some(geometry) = downstream.geometry.as_mut() {
            for input in &mut geometry.inputs {
                if let Some((_, key)) = renamed.iter().find(|(old, _)| *old == input.key) {
                    input.key = key.clone();
                }
            }
        }
    }
}
