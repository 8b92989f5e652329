//! Verdicts by OpenGL's rules. tests/gl_rules/: submissions whose verdict Mesa's own GL
//! compiler decided (compile error, link error, or accepted near miss); every one must get
//! the same verdict from the grader, a compile error on Mesa's file and line.
//! tests/unusual/: correct solutions in unusual but legal GLSL, each rendered natively; every
//! one must be graded and pass.

use std::path::{Path, PathBuf};

use shadergrade::grading::outcome::ProblemKind;
use shadergrade::grading::{corpus, Expected, Grader, GraderData, Status, TaskResult, TaskSpec};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[derive(serde::Deserialize)]
struct RuleCases {
    case: Vec<RuleCase>,
}

#[derive(serde::Deserialize)]
struct RuleCase {
    name: String,
    task: String,
    expect: String,
    file: Option<String>,
    line: Option<usize>,
    mesa: String,
    /// A known, deliberate difference: what the grader does instead (`unsupported`: exit 2
    /// as the grader's limitation; `refuses`: a compile or link failure), and `why`.
    grader: Option<String>,
    why: Option<String>,
    /// For an accepted case that draws other pictures than the reference: "wrong".
    renders: Option<String>,
}

#[derive(serde::Deserialize)]
struct UnusualCases {
    case: Vec<UnusualCase>,
}

#[derive(serde::Deserialize)]
struct UnusualCase {
    name: String,
    expect: String,
    description: String,
    /// A known limitation of the translation: `unsupported` (exit 2, said as the grader's).
    grader: Option<String>,
    why: Option<String>,
}

fn grader(backend: BackendChoice) -> Grader {
    Grader::new(
        backend,
        GraderData::locate(Some(&root().join("grader"))).unwrap(),
    )
    .unwrap()
}

fn task(grader: &Grader, name: &str) -> TaskSpec {
    grader
        .data
        .tasks()
        .unwrap()
        .into_iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("no task {name}"))
}

fn grade_case(grader: &Grader, task: &TaskSpec, folder: &Path, tag: &str) -> TaskResult {
    let name = folder.file_name().unwrap().to_str().unwrap();
    let staged = std::env::temp_dir()
        .join(format!("shadergrade-{tag}-{}", std::process::id()))
        .join(&task.name)
        .join(name);
    let dir = corpus::stage_case(task, folder, &root().join("reference_shaders"), &staged).unwrap();
    grader.grade(
        task,
        &dir,
        &Expected::Reference(root().join("reference_shaders")),
    )
}

/// Whether the grader said it cannot translate an OpenGL-valid program (exit 2): in its
/// own words, or as the device's refusal of what it translated.
fn is_unsupported(result: &TaskResult) -> bool {
    result.status == Status::Error
        && result.problems.iter().any(|p| {
            (p.kind == ProblemKind::Internal && p.message.contains("cannot translate"))
                || p.message.contains("the device refused")
        })
}

/// What is wrong with the grader's verdict on a case, if anything.
fn disagreement(case: &RuleCase, result: &TaskResult) -> Option<String> {
    match case.grader.as_deref() {
        None => mesas_verdict(case, result),
        Some(mark) => {
            let why = case.why.as_deref().unwrap_or("no reason given");
            if mesas_verdict(case, result).is_none() && !(mark == "refuses" && case.expect != "ok")
            {
                return Some(format!(
                    "now agrees with Mesa: remove its `grader` mark ({why})"
                ));
            }
            let as_marked = match mark {
                "unsupported" => is_unsupported(result),
                "refuses" => {
                    result.status == Status::Failed
                        && result
                            .problems
                            .iter()
                            .any(|p| matches!(p.kind, ProblemKind::Compile | ProblemKind::Link))
                }
                other => panic!("{}: unknown grader mark `{other}`", case.name),
            };
            (!as_marked).then(|| {
                format!(
                    "marked `{mark}` ({why}), but: {:?}: {}",
                    result.status, result.summary
                )
            })
        }
    }
}

fn mesas_verdict(case: &RuleCase, result: &TaskResult) -> Option<String> {
    let refused = result
        .problems
        .iter()
        .find(|p| matches!(p.kind, ProblemKind::Compile | ProblemKind::Link));
    if case.expect == "ok" {
        // Accepted by OpenGL: graded on its pictures, never refused or left ungraded.
        // A correct solution in a form that looks suspicious passes; one that draws other
        // pictures (`renders = "wrong"`) fails on them, never on GL's rules.
        let drawn = match case.renders.as_deref() {
            None => Status::Passed,
            Some("wrong") => Status::Failed,
            Some(other) => panic!("{}: unknown `renders = \"{other}\"`", case.name),
        };
        return match (refused, result.status) {
            (None, status) if status == drawn => None,
            _ => Some(format!(
                "OpenGL accepts it, but: {:?}: {}",
                result.status, result.summary
            )),
        };
    }
    let Some(problem) = refused.filter(|_| result.status == Status::Failed) else {
        return Some(format!(
            "Mesa refuses it ({}), but the grader says {:?}: {}",
            case.mesa, result.status, result.summary
        ));
    };
    if case.expect != "compile_error" {
        return None;
    }
    let (Some(file), Some(line)) = (&case.file, case.line) else {
        return None;
    };
    let diagnostics = problem.diagnostics.as_ref()?;
    let position = diagnostics.positions().into_iter().flatten().next();
    let on_file = diagnostics.file.name.ends_with(file.as_str());
    // Mesa's own line (`0:29(1): error: ...`) or the teacher's, where they differ.
    let mesa_line = case
        .mesa
        .split_once(':')
        .and_then(|(_, rest)| rest.split_once('(').map(|(l, _)| l))
        .and_then(|l| l.parse::<usize>().ok())
        .filter(|&l| l > 0);
    match position {
        Some(p) if on_file && (p.line == line || Some(p.line) == mesa_line) => None,
        _ => Some(format!(
            "Mesa points at {file}:{line} ({}), the grader at {}:{:?} ({}):\n{}",
            case.mesa,
            diagnostics.file.name,
            position.map(|p| p.line),
            problem.message,
            problem.rendered.as_deref().unwrap_or("")
        )),
    }
}

#[test]
fn every_case_gets_mesas_verdict_on_vulkan() {
    rule_corpus(BackendChoice::Vulkan);
}

#[test]
fn every_case_gets_mesas_verdict_on_gl() {
    rule_corpus(BackendChoice::Gl);
}

fn rule_corpus(backend: BackendChoice) {
    let grader = grader(backend);
    let folder = root().join("tests/gl_rules");
    let text = std::fs::read_to_string(folder.join("cases.toml")).unwrap();
    let cases: RuleCases = toml::from_str(&text).unwrap();
    assert!(cases.case.len() >= 40, "{} cases", cases.case.len());
    let mut wrong = Vec::new();
    for case in &cases.case {
        let task = task(&grader, &case.task);
        let tag = format!("gl-rules-{backend:?}");
        let result = grade_case(&grader, &task, &folder.join(&case.name), &tag);
        if let Some(problem) = disagreement(case, &result) {
            wrong.push(format!("{} [{}]: {problem}", case.name, case.task));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of {} cases disagree with Mesa:\n{}",
        wrong.len(),
        cases.case.len(),
        wrong.join("\n\n")
    );
}

fn unusual_corpus(backend: BackendChoice) {
    let grader = grader(backend);
    let mut wrong = Vec::new();
    let mut counted = 0;
    for task in grader.data.tasks().unwrap() {
        let folder = root().join("tests/unusual").join(&task.name);
        let Ok(text) = std::fs::read_to_string(folder.join("cases.toml")) else {
            continue;
        };
        let cases: UnusualCases = toml::from_str(&text).unwrap();
        for case in &cases.case {
            assert_eq!(case.expect, "pass", "{}", case.name);
            counted += 1;
            let result = grade_case(
                &grader,
                &task,
                &folder.join(&case.name),
                &format!("unusual-{backend:?}"),
            );
            if let Some(mark) = case.grader.as_deref() {
                assert_eq!(mark, "unsupported", "{}: unknown grader mark", case.name);
                let why = case.why.as_deref().unwrap_or("no reason given");
                if result.status == Status::Passed {
                    wrong.push(format!(
                        "{}/{}: now passes: remove its `grader` mark ({why})",
                        task.name, case.name
                    ));
                } else if !is_unsupported(&result) {
                    wrong.push(format!(
                        "{}/{}: marked unsupported ({why}), but {:?}: {}",
                        task.name, case.name, result.status, result.summary
                    ));
                }
                continue;
            }
            if result.status != Status::Passed {
                wrong.push(format!(
                    "{}/{} ({}): {:?}: {}\n{}",
                    task.name,
                    case.name,
                    case.description,
                    result.status,
                    result.summary,
                    result
                        .problems
                        .iter()
                        .filter_map(|p| p.rendered.clone())
                        .collect::<Vec<_>>()
                        .join("\n")
                ));
            }
        }
    }
    assert!(counted >= 30, "{counted} unusual cases");
    assert!(
        wrong.is_empty(),
        "{} of {counted} valid programs not passed:\n{}",
        wrong.len(),
        wrong.join("\n\n")
    );
}

#[test]
fn unusual_valid_glsl_is_graded_and_passes_on_vulkan() {
    unusual_corpus(BackendChoice::Vulkan);
}

#[test]
fn unusual_valid_glsl_is_graded_and_passes_on_gl() {
    unusual_corpus(BackendChoice::Gl);
}

/// What the student reads for every case OpenGL refuses, reviewed as one snapshot: the
/// messages are in GLSL's words, on the student's lines, never the grader's internals.
#[test]
fn refused_cases_say_it_in_glsl_words() {
    let grader = grader(BackendChoice::Vulkan);
    let folder = root().join("tests/gl_rules");
    let text = std::fs::read_to_string(folder.join("cases.toml")).unwrap();
    let cases: RuleCases = toml::from_str(&text).unwrap();
    let mut said = String::new();
    for case in cases.case.iter().filter(|c| c.expect != "ok") {
        let task = task(&grader, &case.task);
        let result = grade_case(&grader, &task, &folder.join(&case.name), "gl-words");
        let rendered = result
            .problems
            .iter()
            .filter_map(|p| p.rendered.clone())
            .collect::<Vec<_>>()
            .join("\n");
        for internal in ["_sg_", "naga", "Expression [", "Compute", "Handle"] {
            assert!(
                !rendered.contains(internal),
                "{}: `{internal}` in\n{rendered}",
                case.name
            );
        }
        // The staging folder differs from run to run; the file name is what matters.
        let rendered = rendered
            .lines()
            .map(|line| match line.find("┌─ ") {
                Some(at) => {
                    let path = &line[at + "┌─ ".len()..];
                    let name = path.rsplit('/').next().unwrap_or(path);
                    format!("{}┌─ {name}", &line[..at])
                }
                None => line.to_owned(),
            })
            .collect::<Vec<_>>()
            .join("\n");
        said.push_str(&format!(
            "## {} ({})\n{}\n\n",
            case.name,
            case.task,
            rendered.trim_end()
        ));
    }
    insta::assert_snapshot!("refused_cases", said);
}

#[derive(serde::Deserialize)]
struct Probes {
    probe: Vec<Probe>,
}

/// A small program of its own (tests/gl_rules/interface_probes.toml) on how the linker
/// meets one stage's outputs with the next one's inputs, with Mesa's verdict.
#[derive(serde::Deserialize)]
struct Probe {
    name: String,
    mesa: String,
    vertex: String,
    geometry: Option<String>,
    fragment: String,
}

#[test]
fn interface_probes_get_mesas_verdict() {
    use shadergrade::frontend::{self, InputLimits, SourceFile, Stage, StageFile};
    let text =
        std::fs::read_to_string(root().join("tests/gl_rules/interface_probes.toml")).unwrap();
    let probes: Probes = toml::from_str(&text).unwrap();
    let mut wrong = Vec::new();
    for probe in &probes.probe {
        let stages = [
            (Stage::Vertex, Some(&probe.vertex)),
            (Stage::Geometry, probe.geometry.as_ref()),
            (Stage::Fragment, Some(&probe.fragment)),
        ];
        let files = stages
            .into_iter()
            .filter_map(|(stage, text)| {
                let name = format!("{}_{stage}.glsl", probe.name);
                Some(StageFile {
                    file: SourceFile::new(name, text?.clone()),
                    stage,
                    student: true,
                })
            })
            .collect();
        let linked = frontend::parse_program(files, &InputLimits::default()).and_then(|parsed| {
            let stages: Vec<_> = parsed.iter().collect();
            shadergrade::render::program::link(&stages).map(|_| ())
        });
        let agrees = match (&linked, probe.mesa.as_str()) {
            (Ok(()), "ok") => true,
            (Err(error), mesa) if mesa != "ok" => error.is_student_error(),
            _ => false,
        };
        if !agrees {
            wrong.push(format!(
                "{}: Mesa says {}, the grader {linked:?}",
                probe.name, probe.mesa
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
