//! Known mistakes: the seeded bugs of a task's fidelity corpus, rendered beside the goldens,
//! so that a student whose pictures are exactly a known mistake's reads its cause.
//!
//! They are a cache, not sources (a few megabytes per task): `grade bless` and `grade kit`
//! write them, and a grading against the reference solutions (or against goldens the
//! reference passes against here, blessed on another device) writes them when they are
//! missing or stale. Stale means rendered for other expected images, or from another
//! corpus: the folder is named by the [`fingerprint`] of the expected images they were
//! rendered beside, so that they are invalidated with the expected images, and
//! `mistakes.toml` keeps the [`corpus_fingerprint`], which a grading that has the corpus
//! checks.
//!
//! Layout, under a goldens folder: `TASK/mistakes/FINGERPRINT/mistakes.toml` names each
//! mistake, its hint and the images it changes; `TASK/mistakes/FINGERPRINT/NAME/STEM.png`
//! holds each of those images, as a golden does but with alpha 0 (and black) where a pixel is the expected
//! one's, so that what a mistake leaves alone costs almost nothing to keep (no criterion
//! reads alpha). An image a mistake does not change is the expected one. A bug that does
//! not build, or whose pictures are all the reference's, is left out: pictures cannot
//! name it. A folder is written beside and renamed into place, and never changed after,
//! so that gradings that run at once (on several devices, whose expected images differ)
//! never read half of one; `grade bless` removes the stale ones.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::corpus;
use super::golden::{self, quantised};
use super::outcome::file_stem;
use super::run::{Grader, Rendered};
use super::sets;
use super::task::TaskSpec;
use crate::compare::{self, FloatImage};

const INDEX: &str = "mistakes.toml";

#[derive(Debug, thiserror::Error)]
pub enum MistakeError {
    #[error("cannot read the known mistakes {path}: {message}")]
    Read { path: String, message: String },
    #[error("cannot write the known mistakes {path}: {message}")]
    Write { path: String, message: String },
    #[error(
        "cannot render the known mistakes: the reference in {path} does not render: {message}"
    )]
    Render { path: String, message: String },
    #[error("cannot read the expected images the known mistakes go beside: {message}")]
    Expected { message: String },
    #[error("cannot stage the seeded bug {case}: {message}")]
    Stage { case: String, message: String },
    #[error(transparent)]
    Golden(#[from] golden::GoldenError),
    #[error(transparent)]
    Corpus(#[from] corpus::CorpusError),
}

#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
struct Index {
    /// The [`fingerprint`] of the expected images the mistakes were rendered beside.
    expected: String,
    /// The [`corpus_fingerprint`] of the corpus they were rendered from.
    #[serde(default)]
    corpus: String,
    #[serde(default)]
    mistake: Vec<Entry>,
}

/// A known mistake as `mistakes.toml` lists it.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Entry {
    pub name: String,
    pub description: String,
    pub hint: String,
    /// The images whose pictures differ from the expected ones, by name.
    pub images: Vec<String>,
}

/// A known mistake with its pictures.
#[derive(Debug)]
pub struct Mistake {
    pub entry: Entry,
    images: HashMap<String, FloatImage>,
}

/// A failed grading's pictures recognised as a known mistake's (in the task's result).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NamedMistake {
    pub name: String,
    pub description: String,
    pub hint: String,
}

fn folder(root: &Path, task: &str, fingerprint: &str) -> PathBuf {
    root.join(task).join("mistakes").join(fingerprint)
}

fn image_path(folder: &Path, mistake: &str, image: &str) -> PathBuf {
    folder
        .join(mistake)
        .join(format!("{}.png", file_stem(image)))
}

/// A fingerprint of expected images as goldens keep them (names, and RGB in 16 bits), the
/// same for a reference rendering and the goldens saved from it.
pub fn fingerprint(expected: &[Rendered]) -> String {
    let mut hasher = crc32fast::Hasher::new();
    for image in expected {
        hasher.update(image.name.as_bytes());
        hasher.update(&[0]);
        for pixel in &image.image.pixels {
            for value in &pixel[..3] {
                hasher.update(&quantised(*value).to_le_bytes());
            }
        }
    }
    format!("{}-{:08x}", expected.len(), hasher.finalize())
}

/// The index in `folder`, None where there is none.
fn load_index(folder: &Path) -> Result<Option<Index>, MistakeError> {
    let path = folder.join(INDEX);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(MistakeError::Read {
                path: path.display().to_string(),
                message: e.to_string(),
            })
        }
    };
    toml::from_str(&text)
        .map(Some)
        .map_err(|e| MistakeError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })
}

/// A fingerprint of a task's corpus as bless reads it: `cases.toml` and every case's files,
/// so that a changed hint, case or shader makes the mistakes rendered from it stale.
pub fn corpus_fingerprint(corpus_dir: &Path) -> String {
    let mut hasher = crc32fast::Hasher::new();
    let mut files = vec![corpus_dir.join("cases.toml")];
    if let Ok(cases) = std::fs::read_dir(corpus_dir) {
        for case in cases.flatten().map(|e| e.path()).filter(|p| p.is_dir()) {
            if let Ok(entries) = std::fs::read_dir(&case) {
                files.extend(entries.flatten().map(|e| e.path()));
            }
        }
    }
    files.sort();
    for file in &files {
        hasher.update(
            file.strip_prefix(corpus_dir)
                .unwrap_or(file)
                .to_string_lossy()
                .as_bytes(),
        );
        hasher.update(&std::fs::read(file).unwrap_or_default());
    }
    format!("{:08x}", hasher.finalize())
}

/// The task's known mistakes under the goldens folder `root`, in the corpus's order, where
/// they were rendered beside expected images of this `fingerprint` (and, where `corpus` is
/// given, from a corpus of that [`corpus_fingerprint`]); None where they are missing or
/// stale.
pub fn load(
    root: &Path,
    task: &str,
    fingerprint: &str,
    corpus: Option<&str>,
) -> Result<Option<Vec<Mistake>>, MistakeError> {
    let folder = folder(root, task, fingerprint);
    let current = |i: &Index| i.expected == fingerprint && corpus.is_none_or(|c| i.corpus == c);
    let Some(index) = load_index(&folder)?.filter(current) else {
        return Ok(None);
    };
    index
        .mistake
        .into_iter()
        .map(|entry| {
            let images = entry
                .images
                .iter()
                .map(|name| {
                    let image = golden::load(&image_path(&folder, &entry.name, name))?;
                    Ok((name.clone(), image))
                })
                .collect::<Result<_, MistakeError>>()?;
            Ok(Mistake { entry, images })
        })
        .collect::<Result<_, _>>()
        .map(Some)
}

/// The known mistakes whose pictures `actual`'s all match, by the task's criteria: each
/// image against the mistake's own where it changes it, else against the expected (which
/// the grading has judged already: `passed`, per image). Several mistakes can draw the
/// same pictures (nothing drawn, for one): then each is a candidate, and naming only one
/// would mislead.
pub fn recognise<'a>(
    task: &TaskSpec,
    mistakes: &'a [Mistake],
    expected: &[Rendered],
    actual: &[Rendered],
    passed: &[bool],
) -> Vec<&'a Mistake> {
    if actual.len() != expected.len() || passed.len() != expected.len() {
        return Vec::new();
    }
    let thresholds: HashMap<&str, compare::Thresholds> = expected
        .iter()
        .map(|e| (e.set.as_str(), sets::thresholds(task, &e.set)))
        .collect();
    let images = || expected.iter().zip(actual).zip(passed);
    mistakes
        .iter()
        .filter(|mistake| {
            let unchanged_pass = images()
                .filter(|((expected, _), _)| !mistake.images.contains_key(&expected.name))
                .all(|(_, passed)| *passed);
            unchanged_pass
                && images().all(|((expected, actual), _)| {
                    let Some(changes) = mistake.images.get(&expected.name) else {
                        return true;
                    };
                    let picture = over(changes, &expected.image);
                    let thresholds = &thresholds[expected.set.as_str()];
                    actual.name == expected.name
                        && compare::matches(&actual.image, &picture, thresholds)
                })
        })
        .collect()
}

/// `image` with alpha 0 (and black) where its pixel is kept as `expected`'s would be.
fn changes_from(image: &FloatImage, expected: &FloatImage) -> FloatImage {
    let mut changes = image.clone();
    for (pixel, expected) in changes.pixels.iter_mut().zip(&expected.pixels) {
        let same = (0..3).all(|c| quantised(pixel[c]) == quantised(expected[c]));
        *pixel = if same {
            [0.0; 4]
        } else {
            [pixel[0], pixel[1], pixel[2], 1.0]
        };
    }
    changes
}

/// The mistake's picture: its `changes` over the `expected` picture.
fn over(changes: &FloatImage, expected: &FloatImage) -> FloatImage {
    if changes.pixels.len() != expected.pixels.len() {
        return changes.clone();
    }
    let mut picture = expected.clone();
    for (pixel, change) in picture.pixels.iter_mut().zip(&changes.pixels) {
        if change[3] > 0.0 {
            *pixel = *change;
        }
    }
    picture
}

/// What bless did with one seeded bug: the images it changes, or why it is left out.
pub struct Blessed {
    pub name: String,
    pub outcome: Result<usize, String>,
}

/// Makes the known mistakes of `task` beside `expected` current in `root`: rendered from the
/// reference and the corpus where they are missing or stale. `expected` is the reference's
/// rendering here, or goldens it matches (see [`same_pictures`]) that were blessed on
/// another device: the mistakes are rendered here and compared with `expected`, so that
/// they are kept under its fingerprint, where a grading against it looks.
pub fn ensure_current(
    grader: &Grader,
    task: &TaskSpec,
    expected: &[Rendered],
    (reference_dir, corpus_dir): (&Path, &Path),
    root: &Path,
) -> Result<(), MistakeError> {
    if !current(root, task, expected, corpus_dir)? {
        bless_beside(
            grader,
            task,
            expected,
            (reference_dir, corpus_dir),
            root,
            false,
        )?;
    }
    Ok(())
}

/// Whether the known mistakes of `task` beside `expected` are in `root`, rendered from the
/// corpus in `corpus_dir` as it is now.
pub fn current(
    root: &Path,
    task: &TaskSpec,
    expected: &[Rendered],
    corpus_dir: &Path,
) -> Result<bool, MistakeError> {
    let corpus = corpus_fingerprint(corpus_dir);
    Ok(load(root, &task.name, &fingerprint(expected), Some(&corpus))?.is_some())
}

/// Whether every image of `rendering` passes against `expected`'s by the task's thresholds
/// (a reference's rendering on this device against goldens blessed on another, say).
pub fn same_pictures(task: &TaskSpec, rendering: &[Rendered], expected: &[Rendered]) -> bool {
    rendering.len() == expected.len() && changed_images(task, rendering, expected).is_empty()
}

/// Renders each seeded bug with a hint of the task's corpus in `corpus_dir` (its cases over
/// the reference in `reference_dir`) and writes the task's known mistakes under `root`,
/// replacing those of the same expected images rendered from another corpus; with `prune`,
/// also removes those rendered beside other expected images.
pub fn bless(
    grader: &Grader,
    task: &TaskSpec,
    reference_dir: &Path,
    corpus_dir: &Path,
    root: &Path,
    prune: bool,
) -> Result<Vec<Blessed>, MistakeError> {
    let expected = grader
        .reference_rendering(task, reference_dir)
        .map_err(|p| MistakeError::Render {
            path: reference_dir.display().to_string(),
            message: p.message,
        })?;
    bless_beside(
        grader,
        task,
        &expected.images,
        (reference_dir, corpus_dir),
        root,
        prune,
    )
}

/// [`bless`] beside `expected`, the reference's rendering or goldens it matches.
fn bless_beside(
    grader: &Grader,
    task: &TaskSpec,
    expected: &[Rendered],
    (reference_dir, corpus_dir): (&Path, &Path),
    root: &Path,
    prune: bool,
) -> Result<Vec<Blessed>, MistakeError> {
    let mut index = Index {
        expected: fingerprint(expected),
        corpus: corpus_fingerprint(corpus_dir),
        mistake: Vec::new(),
    };
    let folder = folder(root, &task.name, &index.expected);
    // Unique among the writers that may share the goldens folder (several processes, and
    // machines sharing a disk).
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let unique = format!("{}-{nanos}-{}", std::process::id(), task.name);
    let fresh = folder.with_file_name(format!(".{}-{unique}", index.expected));
    let staging = std::env::temp_dir().join(format!("shadergrade-bless-{unique}"));
    let rendered = render_mistakes(
        grader,
        task,
        (reference_dir, corpus_dir),
        expected,
        (&staging, &fresh),
        &mut index,
    );
    let _ = std::fs::remove_dir_all(&staging);
    let blessed = match rendered.and_then(|blessed| write_index(&fresh, &index).map(|()| blessed)) {
        Ok(blessed) => blessed,
        Err(error) => {
            let _ = std::fs::remove_dir_all(&fresh);
            return Err(error);
        }
    };
    put_in_place(&fresh, &folder, &index.corpus)?;
    if prune {
        keep_only(root, &task.name, &index.expected)?;
    }
    Ok(blessed)
}

/// Renders each seeded bug with a hint, staged in `staging`, and writes the images it
/// changes into `fresh`; `index` hears of each.
fn render_mistakes(
    grader: &Grader,
    task: &TaskSpec,
    (reference_dir, corpus_dir): (&Path, &Path),
    expected: &[Rendered],
    (staging, fresh): (&Path, &Path),
    index: &mut Index,
) -> Result<Vec<Blessed>, MistakeError> {
    let cases = corpus::cases(corpus_dir)?.unwrap_or_default();
    let mut blessed = Vec::new();
    for case in cases.iter().filter(|c| c.is_bug()) {
        let Some(hint) = &case.hint else { continue };
        let dir = corpus::stage_case(
            task,
            &corpus_dir.join(&case.name),
            reference_dir,
            &staging.join(&case.name),
        )
        .map_err(|e| MistakeError::Stage {
            case: corpus_dir.join(&case.name).display().to_string(),
            message: e.to_string(),
        })?;
        let outcome = match grader.render_dir(task, &dir) {
            Ok(rendering) => {
                let changed = changed_images(task, &rendering.images, expected);
                for (image, expected) in &changed {
                    golden::save(
                        &image_path(fresh, &case.name, &image.name),
                        &changes_from(&image.image, &expected.image),
                    )?;
                }
                if changed.is_empty() {
                    Err("its pictures are the reference's".to_owned())
                } else {
                    index.mistake.push(Entry {
                        name: case.name.clone(),
                        description: case.description.clone(),
                        hint: hint.clone(),
                        images: changed.iter().map(|(i, _)| i.name.clone()).collect(),
                    });
                    Ok(changed.len())
                }
            }
            Err(problem) => Err(format!("it does not render: {}", problem.message)),
        };
        blessed.push(Blessed {
            name: case.name.clone(),
            outcome,
        });
    }
    Ok(blessed)
}

fn write_index(fresh: &Path, index: &Index) -> Result<(), MistakeError> {
    let path = fresh.join(INDEX);
    let text = format!(
        "# Written by shadergrade from the task's fidelity corpus: each seeded bug with a hint,\n\
         # and the images whose pictures it changes. A cache: do not edit.\n\n{}",
        toml::to_string(index).expect("the index serialises")
    );
    std::fs::create_dir_all(fresh)
        .and_then(|()| std::fs::write(&path, text))
        .map_err(|e| MistakeError::Write {
            path: path.display().to_string(),
            message: e.to_string(),
        })
}

/// Renames `fresh` to `folder`. A folder already there from the same corpus may be another
/// grading's, being read: it stays, and `fresh` goes. One from another corpus is moved
/// aside first, then removed.
fn put_in_place(fresh: &Path, folder: &Path, corpus: &str) -> Result<(), MistakeError> {
    let error = |path: &Path, e: std::io::Error| MistakeError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    if folder.exists() {
        let same = matches!(load_index(folder), Ok(Some(i)) if i.corpus == corpus);
        if same {
            return std::fs::remove_dir_all(fresh).map_err(|e| error(fresh, e));
        }
        let aside = fresh.with_extension("old");
        if std::fs::rename(folder, &aside).is_ok() {
            let _ = std::fs::remove_dir_all(&aside);
        }
    }
    match std::fs::rename(fresh, folder) {
        Ok(()) => Ok(()),
        // Another writer was quicker: its folder is as good.
        Err(_) if folder.exists() => std::fs::remove_dir_all(fresh).map_err(|e| error(fresh, e)),
        Err(e) => {
            let _ = std::fs::remove_dir_all(fresh);
            Err(error(folder, e))
        }
    }
}

/// Removes the task's known mistakes rendered beside other expected images than those of
/// `fingerprint` (but none still being written).
pub fn keep_only(root: &Path, task: &str, fingerprint: &str) -> Result<(), MistakeError> {
    let keep = folder(root, task, fingerprint);
    let parent = keep.parent().expect("a mistakes folder has a parent");
    let error = |path: &Path, e: std::io::Error| MistakeError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let entries = match std::fs::read_dir(parent) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(error(parent, e)),
    };
    for entry in entries {
        let path = entry.map_err(|e| error(parent, e))?.path();
        // A hidden folder is another grading's, still being written.
        let writing = path
            .file_name()
            .is_some_and(|name| name.to_string_lossy().starts_with('.'));
        if path != keep && !writing {
            std::fs::remove_dir_all(&path).map_err(|e| error(&path, e))?;
        }
    }
    Ok(())
}

/// The images of `rendering` that do not match `expected`'s, with the expected ones.
fn changed_images<'a>(
    task: &TaskSpec,
    rendering: &'a [Rendered],
    expected: &'a [Rendered],
) -> Vec<(&'a Rendered, &'a Rendered)> {
    rendering
        .iter()
        .zip(expected)
        .filter(|(image, expected)| {
            let thresholds = sets::thresholds(task, &expected.set);
            !compare::matches(&image.image, &expected.image, &thresholds)
        })
        .collect()
}
