//! The terminal summary of a task.

use crate::grading::outcome::{ProblemKind, Status, TaskResult};

fn paint(text: &str, code: &str, color: bool) -> String {
    if color {
        format!("\x1b[{code}m{text}\x1b[0m")
    } else {
        text.to_owned()
    }
}

/// How much the terminal says of a task.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Detail {
    /// The verdict in a line, then only what the student acts on: errors on their own
    /// lines, the known mistake, the first note, where the report is.
    #[default]
    Short,
    /// Also every image's numbers and diagnosis, every note and the timings (`-v`).
    Verbose,
}

/// The terminal summary of one task (see [`Detail`]).
pub fn summary(
    result: &TaskResult,
    report: Option<&std::path::Path>,
    color: bool,
    detail: Detail,
) -> String {
    let mut out = headline(result, color);
    let verbose = detail == Detail::Verbose;
    for (index, problem) in result.problems.iter().enumerate() {
        match (&problem.diagnostics, problem.kind) {
            // A diagnostic on the student's line says what the message only names (for
            // the grader's own limitations too: what it cannot translate, and where).
            (Some(diagnostics), _) => out.push_str(&diagnostics.render(color)),
            // The headline says the first problem already.
            _ if index == 0 && !verbose => {}
            _ => out.push_str(&format!("  {}\n", problem.message)),
        }
    }
    out.push_str(&known_mistakes(result, color));
    if verbose {
        out.push_str(&images(result, color));
    }
    // A skeleton is one line: its notes describe the skeleton, not the student's work.
    let skeleton = result
        .problems
        .iter()
        .any(|p| p.kind == ProblemKind::Skeleton);
    let shown = match (verbose, skeleton) {
        (true, _) => result.notes.len(),
        (false, true) => 0,
        (false, false) => 1,
    };
    for note in result.notes.iter().take(shown) {
        let place = match (&note.file, note.line) {
            (Some(file), Some(line)) => format!(" ({file}:{line})"),
            (Some(file), None) => format!(" ({file})"),
            _ => String::new(),
        };
        out.push_str(&format!("  note: {}{place}\n", note.message));
    }
    if !verbose && !skeleton && result.notes.len() > shown {
        let more = result.notes.len() - shown;
        let notes = if more == 1 { "note" } else { "notes" };
        out.push_str(&format!("  ({more} more {notes}: -v, or the report)\n"));
    }
    if verbose {
        out.push_str(&timings(result));
    }
    let worth_a_look = result.status != Status::Passed && !skeleton;
    if let Some(report) = report.filter(|_| verbose || worth_a_look) {
        out.push_str(&format!("  report: {}\n", report.display()));
    }
    out
}

/// The verdict, the task, the points and the first reason, in one line.
fn headline(result: &TaskResult, color: bool) -> String {
    let verdict = match result.status {
        Status::Passed => paint("PASSED", "1;32", color),
        Status::Failed => paint("FAILED", "1;31", color),
        Status::Error => paint("ERROR", "1;33", color),
    };
    format!(
        "{verdict} {} ({}) {:.1}/{:.1} points: {}\n",
        result.task, result.title, result.points, result.max_points, result.summary
    )
}

/// The known mistakes the pictures are, by their hints.
fn known_mistakes(result: &TaskResult, color: bool) -> String {
    let hint = paint("hint:", "1;36", color);
    match super::distinct_hints(result).as_slice() {
        [] => String::new(),
        [one] => format!("  {hint} your pictures are exactly those of a known mistake: {one}\n"),
        several => {
            let mut out = format!(
                "  {hint} your pictures are exactly those of {} known mistakes, which draw the same; one of them is yours:\n",
                several.len()
            );
            for one in several {
                out.push_str(&format!("    - {one}\n"));
            }
            out
        }
    }
}

/// One line per image: its numbers, why it failed, and what it looks like.
fn images(result: &TaskResult, color: bool) -> String {
    let mut out = String::new();
    for image in &result.images {
        let mark = if image.verdict.passed {
            paint("ok  ", "32", color)
        } else {
            paint("FAIL", "31", color)
        };
        // An image of values is judged without FLIP (`Thresholds::for_values`).
        let flip = if image.stats.flip_evaluated {
            format!("{:.4}", image.stats.flip_mean)
        } else {
            "-".to_owned()
        };
        out.push_str(&format!(
            "  {mark} {:<10} max {:.4} mean {:.5} bad {:.2}% cluster {} flip {flip}",
            image.name,
            image.stats.max_abs_error,
            image.stats.mean_abs_error,
            image.stats.bad_share * 100.0,
            image.stats.largest_bad_cluster,
        ));
        if !image.verdict.passed {
            out.push_str(&format!(": {}", image.verdict.reason));
        }
        if let Some(diagnosis) = &image.diagnosis {
            out.push_str(&format!(" ({})", diagnosis.in_words()));
        }
        out.push('\n');
    }
    out
}

/// The method's speed beside the six-pass update's, the device and the time taken.
fn timings(result: &TaskResult) -> String {
    let mut out = String::new();
    if let (Some(method), Some(six)) = (result.timings.method_ms, result.timings.six_pass_ms) {
        out.push_str(&format!(
            "  speed: your method {method:.2} ms, the six-pass update {six:.2} ms on the same scene ({:.2}x)\n",
            method / six.max(1e-9)
        ));
    }
    out.push_str(&format!(
        "  on {} · expected images from {} · {:.0} ms\n",
        result.adapter, result.expected_from, result.timings.total_ms
    ));
    if !result.adapter.chosen.is_empty() {
        out.push_str(&format!("  backend {}\n", result.adapter.chosen));
    }
    out
}

/// The task in the short message format: each diagnostic in a line of its own
/// ([`Diagnostics::render_short`](crate::frontend::Diagnostics::render_short)), then the
/// verdict in one.
pub fn short(result: &TaskResult) -> String {
    let mut out = String::new();
    for problem in &result.problems {
        if let Some(diagnostics) = &problem.diagnostics {
            out.push_str(&diagnostics.render_short());
        }
    }
    out.push_str(&headline(result, false));
    out
}

/// The task in the JSON message format: one object per line, each diagnostic
/// (`"reason": "diagnostic"`), then the verdict (`"reason": "verdict"`).
pub fn json_messages(result: &TaskResult) -> String {
    let mut out = String::new();
    for problem in &result.problems {
        if let Some(diagnostics) = &problem.diagnostics {
            for message in diagnostics.to_json() {
                out.push_str(&message.to_string());
                out.push('\n');
            }
        }
    }
    let verdict = serde_json::json!({
        "reason": "verdict",
        "task": result.task,
        "status": result.status,
        "points": result.points,
        "max_points": result.max_points,
        "summary": result.summary,
        "hints": super::distinct_hints(result),
    });
    out.push_str(&verdict.to_string());
    out.push('\n');
    out
}
