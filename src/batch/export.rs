//! The exports of a batch, all derived from the records: `grades.csv`, `grades-long.csv`,
//! a Gradescope and a PrairieLearn `results.json` per submission, `junit.xml` and the HTML
//! class overview. Each file is written to a temporary name and renamed, so a reader never
//! sees half a file.

use std::collections::BTreeMap;
use std::path::Path;

use base64::Engine;

use super::{BatchConfig, BatchError, FileNote, Record, RecordStatus};

fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), BatchError> {
    let error = |source| BatchError::Write {
        path: path.display().to_string(),
        source,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(error)?;
    }
    let temporary = path.with_extension("tmp-write");
    std::fs::write(&temporary, bytes).map_err(error)?;
    std::fs::rename(&temporary, path).map_err(error)
}

/// Records grouped by submission id (unique, unlike names that decode alike), in class
/// order.
fn by_submission(records: &[Record]) -> BTreeMap<&str, Vec<&Record>> {
    let mut map: BTreeMap<&str, Vec<&Record>> = BTreeMap::new();
    for record in records {
        map.entry(record.id.as_str()).or_default().push(record);
    }
    map
}

/// A cell a spreadsheet would run as a formula (`=`, `+`, `-`, `@`, a tab or a carriage
/// return first), quoted with a leading `'` as OWASP advises against CSV injection. Numbers
/// (`-0.5`) stay numbers.
pub fn neutralised(cell: &str) -> String {
    let risky = cell.starts_with(['=', '+', '-', '@', '\t', '\r']);
    if risky && cell.parse::<f64>().is_err() {
        format!("'{cell}")
    } else {
        cell.to_owned()
    }
}

/// Writes `rows` as CSV to `path`, every cell neutralised (see [`neutralised`]).
fn write_csv(path: &Path, rows: Vec<Vec<String>>) -> Result<(), BatchError> {
    let error = |e: csv::Error| BatchError::Write {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    };
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        let row: Vec<String> = row.iter().map(|cell| neutralised(cell)).collect();
        writer.write_record(&row).map_err(error)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| error(e.into_error().into()))?;
    atomic_write(path, &bytes)
}

/// A number of points to two decimals.
fn cents(points: f32) -> f64 {
    (f64::from(points) * 100.0).round() / 100.0
}

/// The total of `earned` to two decimals, and each share to two decimals so that the
/// shares add up to that total exactly (largest remainder first).
fn in_cents(earned: &[f32]) -> (f64, Vec<f64>) {
    let exact: Vec<f64> = earned.iter().map(|&p| f64::from(p) * 100.0).collect();
    let total = exact.iter().sum::<f64>().round() as i64;
    let mut shares: Vec<i64> = exact.iter().map(|e| e.floor() as i64).collect();
    let mut order: Vec<usize> = (0..exact.len()).collect();
    order.sort_by(|&a, &b| {
        let fraction = |i: usize| exact[i] - exact[i].floor();
        fraction(b).total_cmp(&fraction(a))
    });
    let missing = total - shares.iter().sum::<i64>();
    for &i in order.iter().cycle().take(missing.max(0) as usize) {
        shares[i] += 1;
    }
    (
        total as f64 / 100.0,
        shares.into_iter().map(|c| c as f64 / 100.0).collect(),
    )
}

fn points(p: f32) -> String {
    // `+ 0.0` turns a negative zero (the sum of nothing) into a plain zero.
    format!("{:.2}", p + 0.0)
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// A small strip of the student's images of one task, as a data URL, for feedback that
/// must stay small (PrairieLearn's 1 MB): the sheet the worker wrote beside the report's
/// pictures, else made from its `*-actual.png` pictures (a report an earlier build wrote,
/// kept by `--resume`, has no sheet).
fn contact_sheet(out: &Path, record: &Record) -> Option<String> {
    let pictures = out.join(record.report.as_ref()?).parent()?.join("images");
    let png = match std::fs::read(pictures.join(crate::report::images::CONTACT_SHEET)) {
        Ok(png) => png,
        Err(_) => {
            let mut files: Vec<_> = std::fs::read_dir(&pictures)
                .ok()?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.to_string_lossy().ends_with("-actual.png"))
                .collect();
            files.sort();
            let decoded: Vec<image::RgbaImage> = files
                .iter()
                .filter_map(|p| image::open(p).ok())
                .map(|i| i.into_rgba8())
                .collect();
            crate::report::images::contact_sheet(&decoded)?
        }
    };
    Some(format!(
        "data:image/png;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(png)
    ))
}

/// Gradescope's `results.json` (its autograder specification's fields).
#[derive(serde::Serialize)]
struct GradescopeResults<'a> {
    score: f64,
    tests: Vec<GradescopeTest<'a>>,
    execution_time: u64,
    output: String,
    output_format: &'static str,
    visibility: &'static str,
    stdout_visibility: &'static str,
    extra_data: ExtraData<'a>,
}

#[derive(serde::Serialize)]
struct GradescopeTest<'a> {
    name: String,
    score: f64,
    max_score: f64,
    status: &'static str,
    output: &'a str,
    output_format: &'static str,
    tags: [&'a str; 1],
    visibility: &'static str,
}

#[derive(serde::Serialize)]
struct ExtraData<'a> {
    submission: &'a str,
    grader_version: &'static str,
}

fn passed_word(passed: bool) -> &'static str {
    if passed {
        "passed"
    } else {
        "failed"
    }
}

/// A submission's Gradescope `results.json`: a test per task image (or per task without
/// images), scores to two decimals that add up to the top-level score, and HTML feedback
/// with each task's contact sheet.
fn gradescope_results<'a>(
    records: &[&'a Record],
    sheets: &[Option<String>],
) -> GradescopeResults<'a> {
    // Gradescope shows each test's score as written: two decimals that add up to the
    // top-level score, never 3.3333332538604736.
    let earned: Vec<f32> = records
        .iter()
        .flat_map(|r| {
            if r.images.is_empty() {
                vec![r.points]
            } else {
                r.images.iter().map(|i| i.points).collect()
            }
        })
        .collect();
    let (score, shares) = in_cents(&earned);
    let mut shares = shares.into_iter();
    let mut tests = Vec::new();
    for record in records {
        let test =
            |name: String, max: f32, passed: bool, output: &'a str, score: f64| GradescopeTest {
                name,
                score,
                max_score: cents(max),
                status: passed_word(passed),
                output,
                output_format: "text",
                tags: [record.task.as_str()],
                visibility: "visible",
            };
        if record.images.is_empty() {
            let passed = record.status == RecordStatus::Passed;
            let score = shares.next().unwrap_or(0.0);
            tests.push(test(
                record.task.clone(),
                record.max_points,
                passed,
                &record.reason,
                score,
            ));
        }
        for image in &record.images {
            let name = format!("{}: {}", record.task, image.name);
            let score = shares.next().unwrap_or(0.0);
            tests.push(test(
                name,
                image.max_points,
                image.passed,
                &image.reason,
                score,
            ));
        }
    }
    let seconds: f64 = records.iter().map(|r| r.seconds).sum();
    // The overall feedback as HTML: each task's line and the contact sheet of its images.
    let mut html = String::new();
    for (record, sheet) in records.iter().zip(sheets) {
        html.push_str(&format!(
            "<p><strong>{}</strong>: {:.1}/{:.1} {}</p>",
            xml_escape(&record.task),
            record.points,
            record.max_points,
            xml_escape(&record.reason)
        ));
        if let Some(url) = sheet {
            html.push_str(&format!(
                "<img alt=\"{} images\" src=\"{url}\">",
                xml_escape(&record.task)
            ));
        }
    }
    GradescopeResults {
        score,
        tests,
        execution_time: seconds.round() as u64,
        output: html,
        output_format: "html",
        visibility: "visible",
        stdout_visibility: "hidden",
        extra_data: ExtraData {
            submission: &records[0].submission,
            grader_version: env!("CARGO_PKG_VERSION"),
        },
    }
}

/// PrairieLearn's `results.json` (its external grader's fields).
#[derive(serde::Serialize)]
struct PrairieLearnResults<'a> {
    gradable: bool,
    score: f64,
    format_errors: BTreeMap<String, String>,
    message: String,
    output: String,
    tests: Vec<PrairieLearnTest<'a>>,
    images: Vec<PrairieLearnImage>,
}

#[derive(serde::Serialize)]
struct PrairieLearnTest<'a> {
    name: &'a str,
    description: &'a str,
    points: f64,
    max_points: f64,
    message: &'a str,
    output: String,
}

#[derive(serde::Serialize)]
struct PrairieLearnImage {
    label: String,
    url: String,
}

/// Writes every export of the batch: grades.csv, grades-long.csv, per submission
/// Gradescope's and PrairieLearn's results.json, junit.xml and the class overview.
pub fn write_all(
    config: &BatchConfig,
    records: &[Record],
    notes: &BTreeMap<String, (String, Vec<FileNote>)>,
) -> Result<(), BatchError> {
    let out = &config.out;
    let grouped = by_submission(records);
    grades_csv(config, &grouped, notes)?;
    grades_long_csv(out, records)?;
    for (id, records) in &grouped {
        // Each task's contact sheet, read once for both formats.
        let sheets: Vec<Option<String>> = records.iter().map(|r| contact_sheet(out, r)).collect();
        let gradescope = gradescope_results(records, &sheets);
        atomic_write(
            &out.join("gradescope").join(id).join("results.json"),
            serde_json::to_string_pretty(&gradescope)
                .unwrap_or_default()
                .as_bytes(),
        )?;
        atomic_write(
            &out.join("prairielearn").join(id).join("results.json"),
            prairielearn_results(records, &sheets).as_bytes(),
        )?;
    }
    junit_xml(out, &grouped)?;
    class_overview(config, &grouped, notes)
}

fn task_names(config: &BatchConfig) -> Vec<String> {
    config.tasks.iter().map(|t| t.name.clone()).collect()
}

/// grades.csv: one row per submission.
fn grades_csv(
    config: &BatchConfig,
    grouped: &BTreeMap<&str, Vec<&Record>>,
    notes: &BTreeMap<String, (String, Vec<FileNote>)>,
) -> Result<(), BatchError> {
    let task_names = task_names(config);
    let mut rows = vec![{
        let mut header = vec![
            "submission".to_owned(),
            "total".to_owned(),
            "max_total".to_owned(),
        ];
        header.extend(task_names.iter().map(|t| t.to_string()));
        header.push("reason".to_owned());
        header
    }];
    for (id, (name, _)) in notes {
        let records = grouped.get(id.as_str()).cloned().unwrap_or_default();
        let total: f32 = records.iter().map(|r| r.points).sum();
        let max: f32 = config
            .tasks
            .iter()
            .map(|t| config.rubric.task_points(t))
            .sum();
        let mut row = vec![name.clone(), points(total), points(max)];
        for task in &task_names {
            row.push(
                records
                    .iter()
                    .find(|r| r.task == *task)
                    .map_or(String::new(), |r| points(r.points)),
            );
        }
        let reasons: Vec<String> = records
            .iter()
            .filter(|r| r.status != RecordStatus::Passed)
            .map(|r| format!("{}: {}", r.task, r.reason))
            .collect();
        row.push(reasons.join("; "));
        rows.push(row);
    }
    write_csv(&config.out.join("grades.csv"), rows)
}

/// grades-long.csv: one row per submission, task and image.
fn grades_long_csv(out: &Path, records: &[Record]) -> Result<(), BatchError> {
    let mut rows = vec![[
        "submission",
        "task",
        "image",
        "status",
        "points",
        "max_points",
        "max_abs_error",
        "mean_abs_error",
        "bad_share",
        "flip_mean",
        "nan_count",
        "adapter",
        "grader_version",
        "reason",
    ]
    .map(str::to_owned)
    .to_vec()];
    for record in records {
        let status = serde_json::to_value(record.status)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        if record.images.is_empty() {
            rows.push(vec![
                record.submission.clone(),
                record.task.clone(),
                String::new(),
                status.clone(),
                points(record.points),
                points(record.max_points),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                record.adapter.clone(),
                record.grader_version.clone(),
                record.reason.clone(),
            ]);
        }
        for image in &record.images {
            rows.push(vec![
                record.submission.clone(),
                record.task.clone(),
                image.name.clone(),
                if image.passed {
                    "passed".into()
                } else {
                    "failed".into()
                },
                points(image.points),
                points(image.max_points),
                format!("{:.5}", image.max_abs_error),
                format!("{:.6}", image.mean_abs_error),
                format!("{:.5}", image.bad_share),
                format!("{:.5}", image.flip_mean),
                image.nan_count.to_string(),
                record.adapter.clone(),
                record.grader_version.clone(),
                image.reason.clone(),
            ]);
        }
    }
    write_csv(&out.join("grades-long.csv"), rows)
}

/// PrairieLearn's results.json of one submission.
fn prairielearn_results(records: &[&Record], sheets: &[Option<String>]) -> String {
    let summary: Vec<String> = records
        .iter()
        .map(|r| {
            format!(
                "{}: {:.1}/{:.1} {}",
                r.task, r.points, r.max_points, r.reason
            )
        })
        .collect();
    // Points to the cent, as Gradescope's: a task of 48 images is worth 10, not 9.999999.
    let total: f64 = records.iter().map(|r| cents(r.points)).sum();
    let max: f64 = records.iter().map(|r| cents(r.max_points)).sum();
    let images = records
        .iter()
        .zip(sheets)
        .filter_map(|(record, sheet)| {
            Some(PrairieLearnImage {
                label: format!("{}: your images", record.task),
                url: sheet.clone()?,
            })
        })
        .collect();
    let tests = records
        .iter()
        .map(|r| PrairieLearnTest {
            name: &r.task,
            description: &r.reason,
            points: cents(r.points),
            max_points: cents(r.max_points),
            message: &r.reason,
            output: r
                .images
                .iter()
                .map(|i| format!("{}: {}", i.name, i.reason))
                .collect::<Vec<_>>()
                .join("\n"),
        })
        .collect();
    let mut results = PrairieLearnResults {
        gradable: true,
        score: if max > 0.0 { total / max } else { 0.0 },
        format_errors: BTreeMap::new(),
        message: summary.join("\n"),
        output: summary.join("\n"),
        tests,
        images,
    };
    // PrairieLearn refuses results over 1 MB: drop pictures until it fits.
    let mut text = serde_json::to_string(&results).unwrap_or_default();
    while text.len() >= 1_000_000 && results.images.pop().is_some() {
        text = serde_json::to_string(&results).unwrap_or_default();
    }
    text
}

/// junit.xml: one test case per task and image.
fn junit_xml(out: &Path, grouped: &BTreeMap<&str, Vec<&Record>>) -> Result<(), BatchError> {
    let mut xml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"shadergrade\">\n",
    );
    for records in grouped.values() {
        let name = &records[0].submission;
        let cases: usize = records.iter().map(|r| r.images.len().max(1)).sum();
        let failures: usize = records
            .iter()
            .map(|r| {
                if r.images.is_empty() {
                    usize::from(r.status != RecordStatus::Passed)
                } else {
                    r.images.iter().filter(|i| !i.passed).count()
                }
            })
            .sum();
        xml.push_str(&format!(
            "  <testsuite name=\"{}\" tests=\"{cases}\" failures=\"{failures}\">\n",
            xml_escape(name)
        ));
        for record in records {
            let attachments = record
                .report
                .as_ref()
                .map(|r| format!("[[ATTACHMENT|{}]]", xml_escape(r)))
                .unwrap_or_default();
            let cases: Vec<(String, bool, String)> = if record.images.is_empty() {
                vec![(
                    record.task.clone(),
                    record.status == RecordStatus::Passed,
                    record.reason.clone(),
                )]
            } else {
                record
                    .images
                    .iter()
                    .map(|i| {
                        (
                            format!("{}: {}", record.task, i.name),
                            i.passed,
                            i.reason.clone(),
                        )
                    })
                    .collect()
            };
            for (case, passed, reason) in cases {
                xml.push_str(&format!(
                    "    <testcase classname=\"{}\" name=\"{}\">",
                    xml_escape(&record.task),
                    xml_escape(&case)
                ));
                if !passed {
                    xml.push_str(&format!(
                        "<failure message=\"{}\">{}</failure>",
                        xml_escape(&reason),
                        xml_escape(&record.reason)
                    ));
                }
                xml.push_str(&format!(
                    "<system-out>{attachments}</system-out></testcase>\n"
                ));
            }
        }
        xml.push_str("  </testsuite>\n");
    }
    xml.push_str("</testsuites>\n");
    atomic_write(&out.join("junit.xml"), xml.as_bytes())
}

/// index.html: the class overview.
fn class_overview(
    config: &BatchConfig,
    grouped: &BTreeMap<&str, Vec<&Record>>,
    notes: &BTreeMap<String, (String, Vec<FileNote>)>,
) -> Result<(), BatchError> {
    let task_names = task_names(config);
    let rows: Vec<serde_json::Value> = notes
        .iter()
        .map(|(id, (name, file_notes))| {
            let records = grouped.get(id.as_str()).cloned().unwrap_or_default();
            let tasks: Vec<serde_json::Value> = task_names
                .iter()
                .map(|t| {
                    let record = records.iter().find(|r| r.task == *t);
                    serde_json::json!({
                        "task": t,
                        "points": record.map(|r| points(r.points)),
                        "max_points": record.map(|r| points(r.max_points)),
                        "status": record.map(|r| serde_json::to_value(r.status).unwrap_or_default()),
                        "reason": record.map(|r| r.reason.clone()),
                        "report": record.and_then(|r| r.report.clone()),
                    })
                })
                .collect();
            serde_json::json!({
                "submission": name,
                "total": points(records.iter().map(|r| r.points).sum()),
                "tasks": tasks,
                "notes": file_notes,
            })
        })
        .collect();
    let mut environment = minijinja::Environment::new();
    let page = environment
        .add_template("class.html", &config.class_template)
        .and_then(|_| environment.get_template("class.html"))
        .and_then(|t| {
            t.render(minijinja::context! {
                tasks => task_names,
                rows => minijinja::Value::from(minijinja::value::Serde(&rows)),
                max_total => points(config.tasks.iter().map(|t| config.rubric.task_points(t)).sum()),
            })
        })
        .map_err(|e| BatchError::Write {
            path: config.out.join("index.html").display().to_string(),
            source: std::io::Error::other(e.to_string()),
        })?;
    atomic_write(&config.out.join("index.html"), page.as_bytes())
}
