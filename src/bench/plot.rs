//! The benchmark's plot: time against triangles, one line per method, per face size.

use std::path::Path;

use plotters::prelude::*;

use super::BenchReport;
use crate::plot::{dotted_line, legend, register_font};

const COLORS: [RGBColor; 5] = [
    RGBColor(30, 30, 30),
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Writes the plot as PNG; returns whether it has labels (a font was found).
pub fn write(report: &BenchReport, path: &Path) -> Result<bool, Box<dyn std::error::Error>> {
    let labelled = register_font();
    // One panel per face size and sample count.
    let sizes: Vec<(u32, u32)> = {
        let mut s: Vec<(u32, u32)> = report.runs.iter().map(|r| (r.size, r.samples)).collect();
        s.sort_unstable();
        s.dedup();
        s
    };
    let root = BitMapBackend::new(path, (900, 420 * sizes.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((sizes.len().max(1), 1));
    for (panel, &(size, samples)) in panels.iter().zip(&sizes) {
        let runs: Vec<_> = report
            .runs
            .iter()
            .filter(|r| r.size == size && r.samples == samples)
            .collect();
        let max_t = runs.iter().map(|r| r.triangles).max().unwrap_or(1) as f64;
        let min_t = runs.iter().map(|r| r.triangles).min().unwrap_or(1).max(1) as f64;
        let max_ms = runs.iter().map(|r| r.median_ms).fold(1.0, f64::max);
        let min_ms = runs
            .iter()
            .map(|r| r.median_ms)
            .fold(f64::INFINITY, f64::min)
            .max(0.01);
        let mut builder = ChartBuilder::on(panel);
        builder
            .margin(16)
            .x_label_area_size(if labelled { 40 } else { 8 })
            .y_label_area_size(if labelled { 60 } else { 8 });
        if labelled {
            builder.caption(
                format!(
                    "cube-map update, {size}x{size} faces, {samples} sample{} — {}",
                    if samples > 1 { "s" } else { "" },
                    report.device
                ),
                ("sans-serif", 16),
            );
        }
        let mut chart = builder.build_cartesian_2d(
            (min_t * 0.8..max_t * 1.25).log_scale(),
            (min_ms * 0.8..max_ms * 1.25).log_scale(),
        )?;
        let mut mesh = chart.configure_mesh();
        if labelled {
            mesh.x_desc("triangles").y_desc("median ms");
        } else {
            mesh.disable_x_axis().disable_y_axis();
        }
        mesh.draw()?;
        // One colour per method in every panel: in the order the report first names them.
        let mut methods: Vec<&str> = Vec::new();
        for run in &report.runs {
            if !methods.contains(&run.method.as_str()) {
                methods.push(&run.method);
            }
        }
        for (index, method) in methods.into_iter().enumerate() {
            let mut points: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.method == method)
                .map(|r| (r.triangles as f64, r.median_ms))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            if points.is_empty() {
                continue;
            }
            let color = COLORS[index % COLORS.len()];
            let label = labelled.then(|| method.to_string());
            dotted_line(&mut chart, points, color, 2, label)?;
        }
        if labelled {
            legend(&mut chart, SeriesLabelPosition::UpperLeft, 13)?;
        }
    }
    root.present()?;
    Ok(labelled)
}
