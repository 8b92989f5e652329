//! The front end against the shader corpus: every valid lab shader validates, every broken
//! one fails on the line and column its first comment names, and the spliced text and the
//! rendered diagnostics are pinned by snapshots.

use std::path::{Path, PathBuf};

use shadergrade::frontend::{self, FrontendError, InputLimits, Stage};

fn glsl_files(dir: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "glsl"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no shaders in {dir}");
    files
}

/// Paths shown in diagnostics are relative to the repository, so snapshots do not depend
/// on where the checkout lives.
fn relative(path: &Path) -> PathBuf {
    path.strip_prefix(env!("CARGO_MANIFEST_DIR"))
        .unwrap()
        .to_path_buf()
}

fn validate(path: &Path) -> Result<frontend::CompiledShader, FrontendError> {
    let limits = InputLimits::default();
    let stage = Stage::from_path(path).expect("corpus files are named by stage");
    let file = frontend::read_source(
        &relative(&Path::new(env!("CARGO_MANIFEST_DIR")).join(relative(path))),
        &limits,
    )
    .or_else(|_| frontend::read_source(path, &limits))
    .unwrap();
    let file = frontend::SourceFile::new(relative(path).display().to_string(), file.text);
    frontend::validate_source(file, stage, &limits)
}

#[test]
fn every_lab_shader_validates() {
    let mut files = glsl_files("tests/corpus/valid");
    files.extend(glsl_files("grader/shaders"));
    files.extend(glsl_files("reference_shaders"));
    files.extend(glsl_files("student_shaders"));
    let mut failures = Vec::new();
    for path in &files {
        if let Err(error) = validate(path) {
            failures.push(format!("{}:\n{error}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `// expect-error: LINE:COL description` on the first line.
fn expected_position(text: &str) -> (usize, usize) {
    let first = text.lines().next().unwrap();
    let spec = first
        .strip_prefix("// expect-error: ")
        .unwrap_or_else(|| panic!("first line must be `// expect-error: L:C ...`: {first}"));
    let position = spec.split_whitespace().next().unwrap();
    let (line, column) = position.split_once(':').unwrap();
    (line.parse().unwrap(), column.parse().unwrap())
}

#[test]
fn every_broken_shader_fails_on_the_expected_line_and_column() {
    let mut problems = Vec::new();
    for path in glsl_files("tests/corpus/invalid") {
        let text = std::fs::read_to_string(&path).unwrap();
        let (line, column) = expected_position(&text);
        match validate(&path) {
            Ok(_) => problems.push(format!(
                "{}: validated, expected an error at {line}:{column}",
                path.display()
            )),
            Err(FrontendError::Invalid(diagnostics)) => {
                let first = &diagnostics.items[0];
                let range = first.primary_range().expect("a primary label");
                let (start_line, start_column) = diagnostics.file.line_col(range.start);
                let (end_line, end_column) = diagnostics
                    .file
                    .line_col(range.end.max(range.start + 1) - 1);
                // The expected column is where a person would point; the label may cover
                // more (a whole `max_vertices = 300`), so the expected column must lie in it.
                let on_line = start_line == line;
                let covers = start_column <= column && (end_line > line || column <= end_column);
                if !(on_line && covers) {
                    problems.push(format!(
                        "{}: expected {line}:{column}, got {start_line}:{start_column}..{end_line}:{end_column}\n{}",
                        path.display(),
                        diagnostics.render(false)
                    ));
                }
            }
            Err(other) => problems.push(format!("{}: {other}", path.display())),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn diagnostics_snapshots() {
    for path in glsl_files("tests/corpus/invalid") {
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let rendered = match validate(&path) {
            Err(FrontendError::Invalid(diagnostics)) => diagnostics.render(false),
            other => panic!("{name}: {other:?}"),
        };
        insta::assert_snapshot!(format!("diagnostic_{name}"), rendered);
    }
}

#[test]
fn spliced_text_snapshots() {
    let files = [
        "reference_shaders/reflection_fragment.glsl",
        "reference_shaders/texture_to_cube_geometry.glsl",
        "reference_shaders/texture_to_cube_invocations_geometry.glsl",
        "reference_shaders/texture_to_cube_instancing_vertex.glsl",
        "reference_shaders/texture_to_cube_instancing_no_gs_vertex.glsl",
        "grader/shaders/object_vertex.glsl",
        "grader/shaders/texture_to_cube_fragment.glsl",
        "tests/corpus/valid/03_loose_bool_uniform_fragment.glsl",
        "tests/corpus/valid/05_sampler_function_parameter_fragment.glsl",
        "tests/corpus/valid/06_interface_blocks_vertex.glsl",
        "tests/corpus/valid/10_texture_in_vertex_shader_vertex.glsl",
        "tests/corpus/valid/15_gl_in_redeclaration_invocations_geometry.glsl",
    ];
    for file in files {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let compiled = validate(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        let original_lines = compiled.file.text.lines().count();
        let generated_lines = compiled.generated.text.lines().count();
        // Splicing keeps the student's line numbers: the generated text has the same lines.
        assert_eq!(
            original_lines, generated_lines,
            "{file}: line count changed"
        );
        let name = Path::new(file)
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .to_owned();
        insta::assert_snapshot!(format!("spliced_{name}"), compiled.generated.text);
    }
}

#[test]
fn reflection_of_the_reflection_shaders() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fragment = validate(&dir.join("reference_shaders/reflection_fragment.glsl")).unwrap();
    let vertex = validate(&dir.join("grader/shaders/reflection_vertex.glsl")).unwrap();
    insta::assert_json_snapshot!("reflection_reflection_fragment", fragment.reflection);
    insta::assert_json_snapshot!("reflection_reflection_vertex", vertex.reflection);
    let (block, member) = fragment
        .reflection
        .uniform("reflectivity")
        .expect("a loose uniform");
    assert!(block.loose);
    assert_eq!(member.ty, "float");
    let camera = fragment
        .reflection
        .block("CameraData")
        .expect("the camera block");
    assert_eq!(camera.binding, 0);
    let eye = camera
        .members
        .iter()
        .find(|m| m.name == "eye_position")
        .unwrap();
    // std140: two mat4 before it.
    assert_eq!(eye.offset, 128);
}

#[test]
fn geometry_shaders_are_described() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let compiled =
        validate(&dir.join("reference_shaders/texture_to_cube_invocations_geometry.glsl")).unwrap();
    let layout = compiled
        .reflection
        .geometry
        .clone()
        .expect("a geometry layout");
    insta::assert_json_snapshot!("geometry_texture_to_cube_invocations", layout);
    assert_eq!(layout.invocations, 6);
    assert_eq!(layout.max_vertices, 3);
    let compiled = validate(&dir.join("reference_shaders/texture_to_cube_geometry.glsl")).unwrap();
    let layout = compiled.reflection.geometry.unwrap();
    assert_eq!((layout.invocations, layout.max_vertices), (1, 18));
}

#[test]
fn the_stage_comes_from_the_file_name() {
    let error = frontend::validate_file(
        Path::new("tests/corpus/valid/shader.glsl"),
        &InputLimits::default(),
    )
    .unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("_fragment.glsl") && message.contains(".comp"),
        "{message}"
    );
}
