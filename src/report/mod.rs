//! Reports: a terminal summary, `report.json`, and an HTML page with the expected, actual
//! and difference images of every view and face (the faces also as a cube cross). The
//! library writes files and returns text; only the CLI prints.

pub mod html;
pub mod images;
pub mod terminal;

use std::path::{Path, PathBuf};

use crate::grading::TaskResult;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("cannot write the report in {path}: {message}")]
    Write { path: String, message: String },
}

fn write_error(path: &Path, error: impl std::fmt::Display) -> ReportError {
    ReportError::Write {
        path: path.display().to_string(),
        message: error.to_string(),
    }
}

/// The hints of the known mistakes a result's pictures are, each once (two seeded bugs can
/// be the same mistake written twice).
pub fn distinct_hints(result: &TaskResult) -> Vec<&str> {
    let mut hints: Vec<&str> = Vec::new();
    for mistake in &result.mistakes {
        if !hints.contains(&mistake.hint.as_str()) {
            hints.push(&mistake.hint);
        }
    }
    hints
}

/// Which pictures a report writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pictures {
    /// Every image's expected, actual and difference pictures, and each set's cube cross.
    All,
    /// A passing image's own picture only (what the student drew), and the cube crosses of
    /// sets with a failing face: a batch writes a report per student and task, and the
    /// expected pictures are the same in every one. Also the contact sheet of what the
    /// student drew ([`images::CONTACT_SHEET`]), for the batch's feedback.
    Failures,
}

/// Writes the pictures, `report.json` and `index.html` of one task into `dir`; returns the
/// page's path. `template` is the page's minijinja template.
pub fn write_task_report(
    result: &mut TaskResult,
    dir: &Path,
    template: &str,
    pictures: Pictures,
) -> Result<PathBuf, ReportError> {
    write_report(result, dir, template, None, pictures)
}

/// [`write_task_report`] for `grade watch`: the page reloads itself when a report with
/// another `stamp` lands. A page opened from disk cannot fetch, but it can load a script:
/// it loads `stamp.js` every half second, which says the latest stamp. The page and then
/// the stamp are renamed into place, so a reload never reads half a page.
pub fn write_live_task_report(
    result: &mut TaskResult,
    dir: &Path,
    template: &str,
    stamp: u64,
) -> Result<PathBuf, ReportError> {
    let index = write_report(result, dir, template, Some(stamp), Pictures::All)?;
    let written = dir.join(".stamp.js");
    std::fs::write(&written, format!("window.shadergradeStamp = {stamp};\n"))
        .map_err(|e| write_error(&written, e))?;
    let stamp_file = dir.join("stamp.js");
    std::fs::rename(&written, &stamp_file).map_err(|e| write_error(&stamp_file, e))?;
    Ok(index)
}

/// Saves `image` as `images/NAME.png` in `dir`: the file, relative to `dir`, and the
/// picture as written.
fn save_picture(
    dir: &Path,
    name: &str,
    image: &crate::compare::FloatImage,
) -> Result<(String, image::RgbaImage), ReportError> {
    let file = format!("images/{name}.png");
    let picture = images::to_rgba8(image);
    images::save_rgba8(&dir.join(&file), &picture).map_err(|e| write_error(&dir.join(&file), e))?;
    Ok((file, picture))
}

fn write_report(
    result: &mut TaskResult,
    dir: &Path,
    template: &str,
    live: Option<u64>,
    choice: Pictures,
) -> Result<PathBuf, ReportError> {
    let pictures_dir = dir.join("images");
    // A report's pictures are this grading's only: an earlier grading's (which may have
    // failed where this one passes) would still be read, by the contact sheets too.
    match std::fs::remove_dir_all(&pictures_dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(write_error(&pictures_dir, e));
        }
        _ => {}
    }
    std::fs::create_dir_all(&pictures_dir).map_err(|e| write_error(&pictures_dir, e))?;
    let task = result.task.clone();
    // The faces of each set, in the sets' order: one cube cross per set.
    let mut faces: Vec<(String, Vec<usize>)> = Vec::new();
    // What the student drew, by file name, for a batch report's contact sheet.
    let mut drawn_pictures: Vec<(String, image::RgbaImage)> = Vec::new();
    for (index, pictures) in result.pictures.iter().enumerate() {
        let name = result
            .images
            .get(index)
            .map(|i| i.name.clone())
            .unwrap_or_else(|| format!("image{index}"));
        let stem = crate::grading::outcome::file_stem(&name);
        let mut files = crate::grading::outcome::ImageFiles::default();
        let save =
            |suffix: &str, image| save_picture(dir, &format!("{task}-{stem}-{suffix}"), image);
        let passed = result.images.get(index).is_some_and(|i| i.verdict.passed);
        let all = choice == Pictures::All || !passed;
        if all {
            files.expected = save("expected", &pictures.expected)?.0;
        }
        if let Some(actual) = &pictures.actual {
            let (file, picture) = save("actual", actual)?;
            if choice == Pictures::Failures {
                drawn_pictures.push((file.clone(), picture));
            }
            files.actual = file;
        }
        if let (true, Some(difference)) = (all, &pictures.difference) {
            files.difference = save("difference", difference)?.0;
        }
        if let Some(image) = result.images.get_mut(index) {
            if matches!(image.kind, crate::grading::outcome::ImageKind::Face(_)) {
                match faces.iter_mut().find(|(set, _)| *set == image.set) {
                    Some((_, indices)) => indices.push(index),
                    None => faces.push((image.set.clone(), vec![index])),
                }
            }
            image.files = files;
        }
    }
    let mut crosses = Vec::new();
    let drawn = |indices: &Vec<usize>| {
        choice == Pictures::All || indices.iter().any(|&i| !result.images[i].verdict.passed)
    };
    for (set, indices) in faces
        .iter()
        .filter(|(_, indices)| indices.len() == 6 && drawn(indices))
    {
        let pick = |f: &dyn Fn(
            &crate::grading::outcome::Pictures,
        ) -> Option<&crate::compare::FloatImage>|
         -> Option<Vec<crate::compare::FloatImage>> {
            indices
                .iter()
                .map(|&i| f(&result.pictures[i]).cloned())
                .collect()
        };
        let mut row = Vec::new();
        for (label, pictures) in [
            ("expected", pick(&|p| Some(&p.expected))),
            ("actual", pick(&|p| p.actual.as_ref())),
            ("difference", pick(&|p| p.difference.as_ref())),
        ] {
            if let Some(pictures) = pictures {
                let stem = crate::grading::outcome::file_stem(set);
                let name = format!("{task}-{stem}-cube-{label}");
                let (file, picture) = save_picture(dir, &name, &images::cube_cross(&pictures))?;
                if label == "actual" && choice == Pictures::Failures {
                    drawn_pictures.push((file.clone(), picture));
                }
                row.push((label.to_owned(), file));
            }
        }
        crosses.push((set.clone(), row));
    }
    if choice == Pictures::Failures {
        // The batch's feedback shows this strip; made here, where the pictures are at
        // hand, rather than decoded again from the files by the export.
        drawn_pictures.sort_by(|a, b| a.0.cmp(&b.0));
        let pictures: Vec<image::RgbaImage> = drawn_pictures.into_iter().map(|(_, p)| p).collect();
        if let Some(png) = images::contact_sheet(&pictures) {
            let file = pictures_dir.join(images::CONTACT_SHEET);
            std::fs::write(&file, png).map_err(|e| write_error(&file, e))?;
        }
    }
    let json = serde_json::to_string_pretty(result).map_err(|e| write_error(dir, e))?;
    std::fs::write(dir.join("report.json"), json)
        .map_err(|e| write_error(&dir.join("report.json"), e))?;
    let page = html::render(template, result, &crosses, live).map_err(|e| write_error(dir, e))?;
    let index = dir.join("index.html");
    let written = dir.join(".index.html");
    std::fs::write(&written, page).map_err(|e| write_error(&written, e))?;
    std::fs::rename(&written, &index).map_err(|e| write_error(&index, e))?;
    Ok(index)
}
