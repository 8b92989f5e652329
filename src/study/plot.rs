//! The study's plot, all tasks together: on the left the errors (seeded bugs missed plus
//! correct solutions failed) against cube size, one line per preset and sample count; on
//! the right the mean time per grading against cube size, one line per sample count (the
//! default preset). Together they show the trade: the cheapest size whose errors are zero.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{StudyRow, PRESETS};
use crate::plot::{dotted_line, legend, register_font};

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;
type Failure = Box<dyn std::error::Error>;

const COLORS: [RGBColor; 3] = [
    RGBColor(214, 39, 40),
    RGBColor(30, 30, 30),
    RGBColor(31, 119, 180),
];

/// Sums over tasks, per setting.
struct Totals<'r> {
    rows: &'r [StudyRow],
    sizes: Vec<u32>,
    sample_counts: Vec<u32>,
    labelled: bool,
}

impl Totals<'_> {
    /// (errors, mean ms per grading, cases) of one setting, or None where the study did not
    /// run it.
    fn at(&self, size: u32, samples: u32, preset: &str) -> Option<(usize, f64, usize)> {
        let part: Vec<&StudyRow> = self
            .rows
            .iter()
            .filter(|r| r.cube_size == size && r.samples == samples && r.preset == preset)
            .collect();
        if part.is_empty() {
            return None;
        }
        let errors = part
            .iter()
            .map(|r| r.bugs - r.bugs_caught + r.false_failures)
            .sum();
        let cases: usize = part.iter().map(|r| r.bugs + r.correct).sum();
        let ms = part
            .iter()
            .map(|r| r.ms_per_grading * (r.bugs + r.correct) as f64)
            .sum::<f64>()
            / cases.max(1) as f64;
        Some((errors, ms, cases))
    }

    /// The cube sizes' axis range.
    fn sizes_range(&self) -> std::ops::Range<f64> {
        let low = f64::from(*self.sizes.first().unwrap_or(&64));
        let high = f64::from(*self.sizes.last().unwrap_or(&1024));
        low * 0.8..high * 1.25
    }

    fn chart<'a, 'b>(
        &self,
        area: &'a Area<'b>,
        caption: &str,
    ) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(16)
            .x_label_area_size(if self.labelled { 40 } else { 8 })
            .y_label_area_size(if self.labelled { 50 } else { 8 });
        if self.labelled {
            builder.caption(caption, ("sans-serif", 15));
        }
        builder
    }
}

fn samples_label(samples: u32) -> String {
    format!("{samples} sample{}", if samples > 1 { "s" } else { "" })
}

pub fn plot(rows: &[StudyRow], path: &Path) -> Result<bool, Failure> {
    let distinct = |f: fn(&StudyRow) -> u32| -> Vec<u32> {
        let mut v: Vec<u32> = rows.iter().map(f).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let totals = Totals {
        rows,
        sizes: distinct(|r| r.cube_size),
        sample_counts: distinct(|r| r.samples),
        labelled: register_font(),
    };
    let root = BitMapBackend::new(path, (1000, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(520);
    errors_panel(&totals, &left)?;
    times_panel(&totals, &right)?;
    root.present()?;
    Ok(totals.labelled)
}

/// Errors against cube size, one line per preset and sample count.
fn errors_panel(totals: &Totals<'_>, area: &Area<'_>) -> Result<(), Failure> {
    let labelled = totals.labelled;
    let mut max_errors = 1;
    for (preset, _) in PRESETS {
        for &size in &totals.sizes {
            for &samples in &totals.sample_counts {
                if let Some((errors, _, _)) = totals.at(size, samples, preset) {
                    max_errors = max_errors.max(errors);
                }
            }
        }
    }
    let y: RangedCoordf64 = (-0.2..(max_errors as f64 + 0.5)).into();
    let mut chart = totals
        .chart(area, "errors: bugs missed + false failures")
        .build_cartesian_2d(totals.sizes_range().log_scale(), y)?;
    let mut mesh = chart.configure_mesh();
    if labelled {
        mesh.x_desc("cube face size")
            .y_desc("errors")
            .x_labels(5)
            .y_labels(max_errors + 2)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"));
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw()?;
    for (index, (preset, _)) in PRESETS.iter().enumerate() {
        for &samples in &totals.sample_counts {
            let points: Vec<(f64, f64)> = totals
                .sizes
                .iter()
                .filter_map(|&size| {
                    let (errors, _, _) = totals.at(size, samples, preset)?;
                    Some((f64::from(size), errors as f64))
                })
                .collect();
            if points.is_empty() {
                continue;
            }
            let color = COLORS[index % COLORS.len()];
            let width = if samples > 1 { 4 } else { 2 };
            let label = labelled.then(|| format!("{preset}, {}", samples_label(samples)));
            dotted_line(&mut chart, points, color, width, label)?;
        }
    }
    if labelled {
        legend(&mut chart, SeriesLabelPosition::UpperRight, 12)?;
    }
    Ok(())
}

/// The mean time per grading against cube size, one line per sample count (the default
/// preset).
fn times_panel(totals: &Totals<'_>, area: &Area<'_>) -> Result<(), Failure> {
    let labelled = totals.labelled;
    let times: Vec<(u32, u32, f64)> = totals
        .sizes
        .iter()
        .flat_map(|&size| {
            totals.sample_counts.iter().filter_map(move |&n| {
                let (_, ms, _) = totals.at(size, n, "default")?;
                Some((size, n, ms))
            })
        })
        .collect();
    let max_ms = times.iter().map(|t| t.2).fold(1.0, f64::max);
    let min_ms = times
        .iter()
        .map(|t| t.2)
        .fold(f64::INFINITY, f64::min)
        .max(0.1);
    let y = (min_ms * 0.7..max_ms * 1.4).log_scale();
    let mut chart = totals
        .chart(area, "mean time per grading (default preset)")
        .build_cartesian_2d(totals.sizes_range().log_scale(), y)?;
    let mut mesh = chart.configure_mesh();
    if labelled {
        mesh.x_desc("cube face size")
            .y_desc("ms")
            .x_labels(5)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"));
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw()?;
    for &samples in &totals.sample_counts {
        let points: Vec<(f64, f64)> = times
            .iter()
            .filter(|t| t.1 == samples)
            .map(|t| (f64::from(t.0), t.2))
            .collect();
        let color = if samples > 1 { COLORS[2] } else { COLORS[1] };
        let label = labelled.then(|| samples_label(samples));
        dotted_line(&mut chart, points, color, 2, label)?;
    }
    if labelled {
        legend(&mut chart, SeriesLabelPosition::UpperLeft, 12)?;
    }
    Ok(())
}
