//! A failed grading names the known mistake whose pictures it drew: the seeded bugs of the
//! fidelity corpus, written again by other hands in other styles (tests/named_mistakes/),
//! are each named as their corpus case, so the match is on pictures, not on text. Each
//! case's pictures were checked against its corpus case's natively, with Mesa's own GL
//! (`tests/named_mistakes/native_compare.py`). A control with two mistakes at once names
//! none.

use std::path::PathBuf;

use shadergrade::grading::{corpus, Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

#[path = "common/fresh_checkout.rs"]
mod fresh_checkout;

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

/// A checkout as a fresh clone has it (the known mistakes are a cache, not committed),
/// graded against the committed goldens on both backends: goldens blessed on one device
/// are not another's pixels, and the mistakes are rendered on this one beside them.
#[cfg(unix)]
#[test]
fn a_mistake_is_named_against_goldens_without_a_cache() {
    let base = std::env::temp_dir().join(format!("shadergrade-fresh-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let case = root().join("tests/fidelity/task1/bug_mix_reversed");
    for backend in [BackendChoice::Vulkan, BackendChoice::Gl] {
        let checkout = fresh_checkout::fresh_checkout(&base.join(backend.to_string()), &root());
        let data = GraderData::locate(Some(&checkout.join("grader"))).unwrap();
        let grader = Grader::new(backend, data).unwrap();
        let task = grader.data.task("task1").unwrap();
        let dir = corpus::stage_case(
            &task,
            &case,
            &root().join("reference_shaders"),
            &base.join(format!("staged-{backend}")),
        )
        .unwrap();
        let result = grader.grade(&task, &dir, &Expected::Goldens);
        let named: Vec<&str> = result.mistakes.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(
            result.status,
            Status::Failed,
            "{backend}: {}",
            result.summary
        );
        assert_eq!(named, ["bug_mix_reversed"], "{backend}: {}", result.summary);
    }
    let _ = std::fs::remove_dir_all(&base);
}
