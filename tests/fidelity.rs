//! The grader as a measuring instrument: for every task, seeded bugs that must fail and
//! correct solutions written differently that must pass (tests/fidelity/TASK/cases.toml),
//! on lavapipe (Vulkan) and llvmpipe (GL). A case folder holds only the files it changes.

use std::path::{Path, PathBuf};

use shadergrade::grading::corpus::{self, Case};
use shadergrade::grading::{Expected, Grader, GraderData, Status, TaskSpec};
use shadergrade::render::emulate::Tuning;
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A case's files over the reference solution, staged in a folder of its own (`tag` keeps
/// the tests that run at once apart).
fn staged(task: &TaskSpec, folder: &Path, case: &Case, tag: &str) -> PathBuf {
    let staged = std::env::temp_dir()
        .join(format!("shadergrade-{tag}-{}", std::process::id()))
        .join(&task.name)
        .join(&case.name);
    corpus::stage_case(
        task,
        &folder.join(&case.name),
        &root().join("reference_shaders"),
        &staged,
    )
    .unwrap()
}

fn corpus(backend: BackendChoice) {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(backend, data).unwrap();
    let reference = Expected::Reference(root().join("reference_shaders"));
    let mut wrong = Vec::new();
    let mut counted = 0;
    for task in grader.data.tasks().unwrap() {
        let folder = root().join("tests/fidelity").join(&task.name);
        let Some(cases) = corpus::cases(&folder).unwrap() else {
            continue;
        };
        let bugs = cases.iter().filter(|c| c.is_bug()).count();
        let correct = cases.iter().filter(|c| !c.is_bug()).count();
        assert!(
            bugs >= 8 && correct >= 3,
            "{}: {bugs} bugs and {correct} correct solutions",
            task.name
        );
        for case in &cases {
            counted += 1;
            let dir = staged(&task, &folder, case, &format!("fidelity-{backend:?}"));
            let result = grader.grade(&task, &dir, &reference);
            let expected = if case.is_bug() {
                Status::Failed
            } else {
                Status::Passed
            };
            if result.status != expected {
                wrong.push(format!(
                    "{}/{} ({}): expected {:?}, got {:?}: {}",
                    task.name, case.name, case.description, expected, result.status, result.summary
                ));
            }
            // A seeded bug with a hint is a known mistake, and its own pictures name it (or
            // a case of the same files), with any that draw the same: this also holds the
            // known mistakes to the corpus.
            let named: Vec<&str> = result.mistakes.iter().map(|m| m.name.as_str()).collect();
            let own = named
                .iter()
                .any(|name| *name == case.name || same_files(&folder, name, &case.name));
            if case.hint.is_some() != own {
                wrong.push(format!(
                    "{}/{}: named as the known mistakes {named:?}",
                    task.name, case.name
                ));
            }
        }
    }
    assert!(counted > 0, "no fidelity cases found");
    assert!(
        wrong.is_empty(),
        "{} on {}:\n{}",
        wrong.len(),
        grader.gpu.adapter,
        wrong.join("\n")
    );
}

/// Whether two case folders hold the same files, byte for byte.
fn same_files(folder: &Path, one: &str, other: &str) -> bool {
    let files = |name: &str| -> Vec<(std::ffi::OsString, Vec<u8>)> {
        let mut files: Vec<_> = std::fs::read_dir(folder.join(name))
            .unwrap()
            .map(|e| {
                let path = e.unwrap().path();
                (
                    path.file_name().unwrap().to_owned(),
                    std::fs::read(&path).unwrap(),
                )
            })
            .collect();
        files.sort();
        files
    };
    files(one) == files(other)
}

#[test]
fn fidelity_corpus_on_vulkan() {
    corpus(BackendChoice::Vulkan);
}

#[test]
fn fidelity_corpus_on_gl() {
    corpus(BackendChoice::Gl);
}

/// `grade bench` builds its programs with constant loops unrolled, grading without: every
/// layered case of the corpus (a hundred students' ways of writing the same shaders, loops
/// of every shape among them) must draw the same pictures and reach the same verdict both
/// ways. On Vulkan only: the unrolling happens before any backend sees the shader.
#[test]
fn unrolling_changes_no_picture_in_the_corpus() {
    let data = || GraderData::locate(Some(&root().join("grader"))).unwrap();
    let graded = Grader::new(BackendChoice::Vulkan, data()).unwrap();
    let mut unrolled = Grader::new(BackendChoice::Vulkan, data()).unwrap();
    unrolled.tuning = Tuning::throughput();
    let reference = Expected::Reference(root().join("reference_shaders"));
    let mut compared = 0;
    for task in graded.data.tasks().unwrap() {
        let folder = root().join("tests/fidelity").join(&task.name);
        let Some(cases) = corpus::cases(&folder).unwrap() else {
            continue;
        };
        if task.method.layered().is_none() {
            continue;
        }
        for case in &cases {
            let dir = staged(&task, &folder, case, "unrolled");
            let one = graded.grade(&task, &dir, &reference);
            let other = unrolled.grade(&task, &dir, &reference);
            let what = format!("{}/{}", task.name, case.name);
            assert_eq!(one.status, other.status, "{what}");
            assert_eq!(one.pictures.len(), other.pictures.len(), "{what}");
            for (a, b) in one.pictures.iter().zip(&other.pictures) {
                assert!(a.actual == b.actual, "{what}: the pictures differ");
            }
            compared += 1;
        }
    }
    assert!(compared >= 90, "only {compared} layered cases");
}
