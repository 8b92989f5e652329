//! A failed grading names the known mistake whose pictures it drew: the seeded bugs of the
//! fidelity corpus, written again by other hands in other styles (tests/named_mistakes/),
//! are each named as their corpus case, so the match is on pictures, not on text. Each
//! case's pictures were checked against its corpus case's natively, with Mesa's own GL
//! (`tests/named_mistakes/native_compare.py`). A control with two mistakes at once names
//! none.

use std::path::PathBuf;

use shadergrade::grading::{corpus, Expected, Grader, GraderData, Status};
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
    task: String,
    name: String,
    /// The corpus case whose pictures these are; empty for a control that names none.
    same_as: String,
}

#[test]
fn mistakes_written_in_another_style_are_named_by_their_pictures() {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
    let reference = Expected::Reference(root().join("reference_shaders"));
    let folder = root().join("tests/named_mistakes");
    let text = std::fs::read_to_string(folder.join("cases.toml")).unwrap();
    let cases: Cases = toml::from_str(&text).unwrap();
    let named = cases.case.iter().filter(|c| !c.same_as.is_empty()).count();
    assert!(named >= 10, "only {named} restyled mistakes");
    let staging = std::env::temp_dir().join(format!("shadergrade-named-{}", std::process::id()));
    let mut wrong = Vec::new();
    for case in &cases.case {
        let task = grader.data.task(&case.task).unwrap();
        let dir = corpus::stage_case(
            &task,
            &folder.join(&case.task).join(&case.name),
            &root().join("reference_shaders"),
            &staging.join(&case.task).join(&case.name),
        )
        .unwrap();
        let result = grader.grade(&task, &dir, &reference);
        let got: Vec<&str> = result.mistakes.iter().map(|m| m.name.as_str()).collect();
        let named = if case.same_as.is_empty() {
            got.is_empty()
        } else {
            got.contains(&case.same_as.as_str())
        };
        let want = &case.same_as;
        if result.status != Status::Failed || !named {
            wrong.push(format!(
                "{}/{}: {:?}, named {got:?}, expected {want:?}: {}",
                case.task, case.name, result.status, result.summary
            ));
        }
        let said = shadergrade::report::terminal::summary(
            &result,
            None,
            false,
            shadergrade::report::terminal::Detail::Short,
        );
        for mistake in &result.mistakes {
            assert!(said.contains(&mistake.hint), "{said}");
        }
    }
    let _ = std::fs::remove_dir_all(&staging);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
