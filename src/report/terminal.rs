//! The terminal summary of a task.

use crate::grading::outcome::{ProblemKind, Status, TaskResult};

fn paint(text: &str, code: &str, color: bool) -> String {
    if color {
        format!("\x1b[{code}m{text}\x1b[0m")
    } else {
        text.to_owned()
    }
}

/// A few lines per task: the verdict, the problems (compile errors rendered on the
/// student's own lines), one line per image, and where the report is.
pub fn summary(result: &TaskResult, report: Option<&std::path::Path>, color: bool) -> String {
    let mut out = String::new();
    let verdict = match result.status {
        Status::Passed => paint("PASSED", "1;32", color),
        Status::Failed => paint("FAILED", "1;31", color),
        Status::Error => paint("ERROR", "1;33", color),
    };
    out.push_str(&format!(
        "{verdict} {} ({}) {:.1}/{:.1} points: {}\n",
        result.task, result.title, result.points, result.max_points, result.summary
    ));
    for problem in &result.problems {
        match (&problem.diagnostics, problem.kind) {
            (
                Some(diagnostics),
                ProblemKind::Compile | ProblemKind::Link | ProblemKind::Undefined,
            ) => out.push_str(&diagnostics.render(color)),
            _ => out.push_str(&format!("  {}\n", problem.message)),
        }
    }
    let hint = paint("hint:", "1;36", color);
    match super::distinct_hints(result).as_slice() {
        [] => {}
        [one] => out.push_str(&format!(
            "  {hint} your pictures are exactly those of a known mistake: {one}\n"
        )),
        several => {
            out.push_str(&format!(
                "  {hint} your pictures are exactly those of {} known mistakes, which draw the same; one of them is yours:\n",
                several.len()
            ));
            for one in several {
                out.push_str(&format!("    - {one}\n"));
            }
        }
    }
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
            out.push_str(&format!(
                " [{}]",
                serde_json::to_string(diagnosis).unwrap_or_default()
            ));
        }
        out.push('\n');
    }
    for note in &result.notes {
        let place = match (&note.file, note.line) {
            (Some(file), Some(line)) => format!(" ({file}:{line})"),
            (Some(file), None) => format!(" ({file})"),
            _ => String::new(),
        };
        out.push_str(&format!("  note: {}{place}\n", note.message));
    }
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
    if let Some(report) = report {
        out.push_str(&format!("  report: {}\n", report.display()));
    }
    out
}
