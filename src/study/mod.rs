//! `grade study`: the speed/accuracy trade, measured.
//!
//! The fidelity corpus (`tests/fidelity/TASK/cases.toml`: seeded bugs that must fail and
//! correct solutions that must pass) is graded at every cube size and tolerance preset
//! asked for; each combination reports the time per grading, the bugs caught and the false
//! failures. The cheapest setting that catches every bug with no false failure is the one
//! a task's defaults should use.

mod plot;

use std::path::Path;
use std::time::Instant;

pub use plot::plot;

use crate::grading::corpus;
use crate::grading::task::TaskSpec;
use crate::grading::{Expected, Grader, Status};

/// The settings a study tries: every combination of a cube size, a sample count and a
/// tolerance preset.
pub struct StudyGrid<'a> {
    pub sizes: &'a [u32],
    pub samples: &'a [u32],
    pub presets: &'a [(&'a str, f32)],
}

/// Multipliers on a task's thresholds.
pub const PRESETS: [(&str, f32); 3] = [("strict", 0.5), ("default", 1.0), ("lenient", 2.0)];

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudyRow {
    pub task: String,
    pub cube_size: u32,
    pub view_size: u32,
    pub samples: u32,
    pub preset: String,
    pub bugs: usize,
    pub bugs_caught: usize,
    pub correct: usize,
    pub false_failures: usize,
    pub ms_per_grading: f64,
    /// The bugs that passed (misses) and the correct solutions that failed.
    pub misses: Vec<String>,
    pub false_failure_cases: Vec<String>,
}

/// The task at another size, sample count and preset.
pub fn variant(task: &TaskSpec, cube_size: u32, samples: u32, preset: f32) -> TaskSpec {
    let mut task = task.clone();
    task.render.samples = samples;
    // Views scale with the cube so that a texel covers the same share of a view.
    task.render.view_size =
        (task.render.view_size * cube_size / task.render.cube_size.max(1)).max(16);
    task.render.cube_size = cube_size;
    let t = &mut task.thresholds;
    t.pixel_error *= preset;
    t.max_bad_share *= preset;
    t.max_bad_cluster_px = ((t.max_bad_cluster_px as f32) * preset).round() as u32;
    t.max_mean_error *= preset;
    t.max_flip_mean *= preset;
    task
}

/// Runs the study; `progress` hears each row as it is finished.
pub fn run(
    grader: &Grader,
    tasks: &[TaskSpec],
    corpus: &Path,
    reference: &Path,
    grid: &StudyGrid<'_>,
    done: Vec<StudyRow>,
    progress: &mut dyn FnMut(&StudyRow),
) -> Vec<StudyRow> {
    let StudyGrid {
        sizes,
        samples,
        presets,
    } = grid;
    // Rows of an earlier run are kept and their settings not graded again, so a long study
    // can be run in parts (or resumed) into one table.
    let mut rows = done;
    for task in tasks {
        let folder = corpus.join(&task.name);
        let Ok(Some(cases)) = corpus::cases(&folder) else {
            continue;
        };
        let grid = sizes.iter().flat_map(|&size| {
            samples.iter().flat_map(move |&count| {
                presets
                    .iter()
                    .map(move |&(preset, factor)| (size, count, preset, factor))
            })
        });
        for (size, samples, preset, factor) in grid {
            let already = rows.iter().any(|r| {
                r.task == task.name
                    && r.cube_size == size
                    && r.samples == samples
                    && r.preset == preset
            });
            if already {
                continue;
            }
            let graded = variant(task, size, samples, factor);
            let expected = Expected::Reference(reference.to_path_buf());
            // Render the reference once before timing, as a batch does.
            let _ = grader.grade(&graded, reference, &expected);
            let mut row = StudyRow {
                task: task.name.clone(),
                cube_size: size,
                // Only the reflection tasks render main views; a layered task's faces are all.
                view_size: task
                    .method
                    .implementation()
                    .view_size(&graded.render)
                    .unwrap_or(0),
                samples,
                preset: preset.to_owned(),
                bugs: 0,
                bugs_caught: 0,
                correct: 0,
                false_failures: 0,
                ms_per_grading: 0.0,
                misses: Vec::new(),
                false_failure_cases: Vec::new(),
            };
            let staging =
                std::env::temp_dir().join(format!("shadergrade-study-{}", std::process::id()));
            let started = Instant::now();
            for case in &cases {
                let Ok(dir) = corpus::stage_case(
                    task,
                    &folder.join(&case.name),
                    reference,
                    &staging.join(&task.name).join(&case.name),
                ) else {
                    continue;
                };
                let result = grader.grade(&graded, &dir, &expected);
                if case.is_bug() {
                    row.bugs += 1;
                    if result.status == Status::Failed {
                        row.bugs_caught += 1;
                    } else {
                        row.misses.push(case.name.clone());
                    }
                } else {
                    row.correct += 1;
                    if result.status != Status::Passed {
                        row.false_failures += 1;
                        row.false_failure_cases.push(case.name.clone());
                    }
                }
            }
            row.ms_per_grading =
                started.elapsed().as_secs_f64() * 1000.0 / cases.len().max(1) as f64;
            progress(&row);
            rows.push(row);
        }
    }
    // One order whatever order the parts ran in: by task, size, samples, preset.
    let task_index = |name: &str| tasks.iter().position(|t| t.name == name);
    let preset_index = |name: &str| PRESETS.iter().position(|(p, _)| *p == name);
    rows.sort_by_key(|r| {
        (
            task_index(&r.task),
            r.cube_size,
            r.samples,
            preset_index(&r.preset),
        )
    });
    rows
}

/// How a setting ranks by cost: the pixels drawn (face size squared times samples), then the
/// default preset before the others at the same cost.
fn cost(row: &StudyRow) -> (u64, bool) {
    (
        u64::from(row.cube_size).pow(2) * u64::from(row.samples),
        row.preset != "default",
    )
}

fn clean(row: &StudyRow) -> bool {
    row.bugs_caught == row.bugs && row.false_failures == 0
}

/// The cheapest setting of `task` that catches every seeded bug with no false failure.
pub fn cheapest_clean<'a>(rows: &'a [StudyRow], task: &str) -> Option<&'a StudyRow> {
    rows.iter()
        .filter(|r| r.task == task && clean(r))
        .min_by_key(|r| cost(r))
}

/// Whether a default-preset row is clean with a margin: correct solutions still pass with
/// the thresholds halved (strict) and every bug still fails with them doubled (lenient),
/// at the same size and sample count.
fn clean_with_margin(rows: &[StudyRow], row: &StudyRow) -> bool {
    let twin = |preset: &str| {
        rows.iter().find(|r| {
            r.task == row.task
                && r.cube_size == row.cube_size
                && r.samples == row.samples
                && r.preset == preset
        })
    };
    row.preset == "default"
        && clean(row)
        && twin("strict").is_some_and(|r| r.false_failures == 0)
        && twin("lenient").is_some_and(|r| r.bugs_caught == r.bugs)
}

/// The cheapest default-preset setting of `task` that is clean with a margin.
pub fn cheapest_with_margin<'a>(rows: &'a [StudyRow], task: &str) -> Option<&'a StudyRow> {
    rows.iter()
        .filter(|r| r.task == task && clean_with_margin(rows, r))
        .min_by_key(|r| cost(r))
}

/// The study as a Markdown table, with the cheapest clean setting per task marked, and the
/// cheapest that is clean with a margin.
pub fn table(rows: &[StudyRow]) -> String {
    let mut out = String::from("| task | cube | view | samples | preset | bugs caught | false failures | ms per grading | |\n|---|---|---|---|---|---|---|---|---|\n");
    for row in rows {
        let is = |found: Option<&StudyRow>| found.is_some_and(|c| std::ptr::eq(c, row));
        let marks: Vec<&str> = [
            (is(cheapest_clean(rows, &row.task)), "cheapest clean"),
            (
                is(cheapest_with_margin(rows, &row.task)),
                "cheapest clean with margin",
            ),
        ]
        .into_iter()
        .filter_map(|(marked, text)| marked.then_some(text))
        .collect();
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {}/{} | {}/{} | {:.1} | {} |\n",
            row.task,
            row.cube_size,
            if row.view_size == 0 {
                "-".to_owned()
            } else {
                row.view_size.to_string()
            },
            row.samples,
            row.preset,
            row.bugs_caught,
            row.bugs,
            row.false_failures,
            row.correct,
            row.ms_per_grading,
            marks.join(", ")
        ));
    }
    out
}

/// The study summed over tasks: per size, sample count and preset, the bugs caught, the false
/// failures, and the mean time per grading (weighted by each task's cases).
pub fn summary(rows: &[StudyRow]) -> String {
    let mut keys: Vec<(u32, u32, Option<usize>, &str)> = rows
        .iter()
        .map(|r| {
            let preset = PRESETS.iter().position(|(p, _)| *p == r.preset);
            (r.cube_size, r.samples, preset, r.preset.as_str())
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let mut out = String::from("| cube | samples | preset | bugs caught | false failures | mean ms per grading |\n|---|---|---|---|---|---|\n");
    for (size, samples, _, preset) in keys {
        let part: Vec<&StudyRow> = rows
            .iter()
            .filter(|r| r.cube_size == size && r.samples == samples && r.preset == preset)
            .collect();
        let sum = |f: fn(&StudyRow) -> usize| part.iter().map(|r| f(r)).sum::<usize>();
        let cases = sum(|r| r.bugs + r.correct).max(1);
        let ms = part
            .iter()
            .map(|r| r.ms_per_grading * (r.bugs + r.correct) as f64)
            .sum::<f64>()
            / cases as f64;
        out.push_str(&format!(
            "| {size} | {samples} | {preset} | {}/{} | {}/{} | {ms:.0} |\n",
            sum(|r| r.bugs_caught),
            sum(|r| r.bugs),
            sum(|r| r.false_failures),
            sum(|r| r.correct),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(
        size: u32,
        samples: u32,
        preset: &str,
        caught: usize,
        false_failures: usize,
    ) -> StudyRow {
        StudyRow {
            task: "t".into(),
            cube_size: size,
            view_size: size,
            samples,
            preset: preset.into(),
            bugs: 4,
            bugs_caught: caught,
            correct: 3,
            false_failures,
            ms_per_grading: 1.0,
            misses: Vec::new(),
            false_failure_cases: Vec::new(),
        }
    }

    #[test]
    fn the_cheapest_settings_are_chosen_by_pixels_drawn_and_margin() {
        let rows = vec![
            // 64: clean at the default preset only; the lenient one misses a bug.
            row(64, 1, "strict", 4, 1),
            row(64, 1, "default", 4, 0),
            row(64, 1, "lenient", 3, 0),
            // 64 with four samples costs as much as 128 with one.
            row(64, 4, "strict", 4, 0),
            row(64, 4, "default", 4, 0),
            row(64, 4, "lenient", 4, 0),
            row(128, 1, "strict", 4, 0),
            row(128, 1, "default", 4, 0),
            row(128, 1, "lenient", 4, 0),
            row(32, 1, "default", 3, 0),
        ];
        let clean = cheapest_clean(&rows, "t").unwrap();
        assert_eq!(
            (clean.cube_size, clean.samples, clean.preset.as_str()),
            (64, 1, "default")
        );
        let margin = cheapest_with_margin(&rows, "t").unwrap();
        assert_eq!((margin.cube_size, margin.samples), (64, 4));
        let table = table(&rows);
        assert_eq!(table.matches("cheapest clean with margin").count(), 1);
        assert_eq!(table.matches("cheapest clean").count(), 2);
    }
}
