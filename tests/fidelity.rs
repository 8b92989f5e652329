//! The grader as a measuring instrument: for every task, seeded bugs that must fail and
//! correct solutions written differently that must pass (tests/fidelity/TASK/cases.toml),
//! on lavapipe (Vulkan) and llvmpipe (GL). A case folder holds only the files it changes.

use std::path::PathBuf;

use shadergrade::grading::{study, Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[derive(serde::Deserialize)]
struct Cases {
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    expect: String,
    description: String,
}

fn corpus(backend: BackendChoice) {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(backend, data).unwrap();
    let reference = Expected::Reference(root().join("reference_shaders"));
    let mut wrong = Vec::new();
    let mut counted = 0;
    for task in grader.data.tasks().unwrap() {
        let folder = root().join("tests/fidelity").join(&task.name);
        let Ok(text) = std::fs::read_to_string(folder.join("cases.toml")) else {
            continue;
        };
        let cases: Cases = toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", task.name));
        let bugs = cases.case.iter().filter(|c| c.expect == "fail").count();
        let correct = cases.case.iter().filter(|c| c.expect == "pass").count();
        assert!(
            bugs >= 8 && correct >= 3,
            "{}: {bugs} bugs and {correct} correct solutions",
            task.name
        );
        for case in &cases.case {
            counted += 1;
            let staged = std::env::temp_dir()
                .join(format!(
                    "shadergrade-fidelity-{}-{:?}",
                    std::process::id(),
                    backend
                ))
                .join(&task.name)
                .join(&case.name);
            let dir = study::stage_case(
                &task,
                &folder.join(&case.name),
                &root().join("reference_shaders"),
                &staged,
            )
            .unwrap();
            let result = grader.grade(&task, &dir, &reference);
            let expected = if case.expect == "pass" {
                Status::Passed
            } else {
                Status::Failed
            };
            if result.status != expected {
                wrong.push(format!(
                    "{}/{} ({}): expected {:?}, got {:?}: {}",
                    task.name, case.name, case.description, expected, result.status, result.summary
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

#[test]
fn fidelity_corpus_on_vulkan() {
    corpus(BackendChoice::Vulkan);
}

#[test]
fn fidelity_corpus_on_gl() {
    corpus(BackendChoice::Gl);
}
