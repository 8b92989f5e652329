//! The principle of ARCHITECTURE.md, tested: every output a student's shader writes reaches
//! a graded image. For every task, each assignment to an output in each reference shader is
//! changed in turn (a float value moved by 0.5 in every component, an integer by 1,
//! `gl_Position` moved by half a unit in x), and the changed solution must fail its task.
//! The outputs are found from the reference files' own declarations, with a reader of its
//! own, not the grader's front end.

use std::path::{Path, PathBuf};

use shadergrade::grading::{Expected, Grader, GraderData, Status};
use shadergrade::render::BackendChoice;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The outputs a shader declares, with whether each is an integer: `out T name;`,
/// `out Block { T member; ... } instance;`, and the built-ins the lab writes.
fn outputs(text: &str) -> Vec<(String, bool)> {
    let code: String = text
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut found = vec![
        ("gl_Position".to_owned(), false),
        ("gl_Layer".to_owned(), true),
    ];
    let words: Vec<&str> = code
        .split(|c: char| c.is_whitespace() || c == ';')
        .filter(|w| !w.is_empty())
        .collect();
    let mut i = 0;
    while i < words.len() {
        if words[i] == "out" && i + 2 < words.len() {
            if words[i + 2].starts_with('{') || words[i + 1].ends_with('{') {
                // A block: read to its closing brace and the instance name after it.
                let rest = &code[code
                    .find(&format!("{} {}", words[i], words[i + 1]))
                    .unwrap()..];
                let body = &rest[rest.find('{').unwrap() + 1..rest.find('}').unwrap()];
                let after = rest[rest.find('}').unwrap() + 1..].trim_start();
                let instance: String = after
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                for member in body.split(';') {
                    let parts: Vec<&str> = member.split_whitespace().collect();
                    if let [.., ty, name] = parts.as_slice() {
                        let key = if instance.is_empty() {
                            name.to_string()
                        } else {
                            format!("{instance}.{name}")
                        };
                        found.push((key, ty.starts_with("int") || ty.starts_with("ivec")));
                    }
                }
            } else if !words[i + 1].ends_with(';') {
                let (ty, name) = (words[i + 1], words[i + 2]);
                found.push((name.to_owned(), ty == "int" || ty.starts_with("ivec")));
            }
        }
        i += 1;
    }
    found
}

/// Each line of `text` that assigns to one of `outputs`, changed: the line number and the
/// whole text with that line changed.
fn mutants(text: &str, outputs: &[(String, bool)]) -> Vec<(usize, String, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (index, line) in lines.iter().enumerate() {
        let trimmed = line.trim_start();
        for (name, integer) in outputs {
            let Some(rest) = trimmed.strip_prefix(name.as_str()) else {
                continue;
            };
            let Some(value) = rest.trim_start().strip_prefix('=') else {
                continue;
            };
            if value.starts_with('=') {
                continue;
            }
            let value = value.trim().trim_end_matches(';');
            let changed = if name == "gl_Position" {
                format!("({value}) + vec4(0.5, 0.0, 0.0, 0.0)")
            } else if *integer {
                format!("({value}) + 1")
            } else {
                format!("({value}) + 0.5")
            };
            let indent = &line[..line.len() - trimmed.len()];
            let mut changed_lines: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            changed_lines[index] = format!("{indent}{name} = {changed};");
            out.push((index + 1, name.clone(), changed_lines.join("\n") + "\n"));
        }
    }
    out
}

fn copy_reference(files: &[&str], into: &Path) {
    std::fs::create_dir_all(into).unwrap();
    for file in files {
        std::fs::copy(root().join("reference_shaders").join(file), into.join(file)).unwrap();
    }
}

#[test]
fn every_output_a_reference_shader_writes_is_graded() {
    let data = GraderData::locate(Some(&root().join("grader"))).unwrap();
    let grader = Grader::new(BackendChoice::Vulkan, data).unwrap();
    let reference = Expected::Reference(root().join("reference_shaders"));
    let scratch = std::env::temp_dir().join(format!("shadergrade-outputs-{}", std::process::id()));
    let mut unseen = Vec::new();
    let mut tried = 0;
    for task in grader.data.tasks().unwrap() {
        let name = task.name.clone();
        let files = task.student_files();
        for file in &files {
            let text =
                std::fs::read_to_string(root().join("reference_shaders").join(file)).unwrap();
            let declared = outputs(&text);
            let changed = mutants(&text, &declared);
            assert!(
                !changed.is_empty(),
                "{name}: no output assignment found in {file}"
            );
            for (line, output, mutant) in changed {
                tried += 1;
                let dir = scratch.join(format!("{name}-{tried}"));
                copy_reference(&files, &dir);
                std::fs::write(dir.join(file), &mutant).unwrap();
                let result = grader.grade(&task, &dir, &reference);
                if result.status != Status::Failed {
                    unseen.push(format!(
                        "{name}: {file}:{line} `{output}` changed: {:?}: {}",
                        result.status, result.summary
                    ));
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    eprintln!(
        "{tried} output assignments changed, {} unseen",
        unseen.len()
    );
    assert!(tried >= 40, "only {tried} output assignments found");
    assert!(
        unseen.is_empty(),
        "{} of {tried} changed outputs were not seen:\n{}",
        unseen.len(),
        unseen.join("\n")
    );
}

#[test]
fn the_output_reader_finds_blocks_and_loose_outputs() {
    let text = "#version 450 core\nout VertexData {\n    vec3 position_ws;\n    vec2 tex_coord;\n} out_data;\nflat out int vs_layer; // the face\nout vec4 final_color;\n";
    let found = outputs(text);
    for (key, integer) in [
        ("out_data.position_ws", false),
        ("out_data.tex_coord", false),
        ("vs_layer", true),
        ("final_color", false),
    ] {
        assert!(
            found.contains(&(key.to_owned(), integer)),
            "{key}: {found:?}"
        );
    }
    let changed = mutants("    vs_layer = face;\n", &found);
    assert_eq!(changed.len(), 1);
    assert_eq!(changed[0].2, "    vs_layer = (face) + 1;\n");
}
