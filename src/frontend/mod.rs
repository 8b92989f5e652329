//! The GLSL front end: load the lab's OpenGL GLSL, rewrite it into the GLSL naga reads,
//! validate it with naga, and report every error on the student's own file and line.
//!
//! The stages of this module, in order: [`limits`] (raw bytes), [`parse`] (glsl-lang),
//! [`declarations`] (what the shader declares), [`geometry`] (a geometry shader's layout),
//! [`rewrite`] (edits spliced into the original by [`splice`]), naga's parser and
//! validator, [`diagnostic`] (errors mapped back) and [`reflect`] (names for the renderer).
//! [`unroll`] and [`passthrough`] serve the emulation: loops unrolled for speed, and a
//! geometry shader recognised as a pass-through.

pub mod bindings;
pub mod contained;
pub mod declarations;
pub mod diagnostic;
pub mod geometry;
pub mod gl_rules;
pub mod inert;
pub mod interfaces;
pub mod lexer;
pub mod limits;
pub mod naga_ir;
pub mod parse;
pub mod passthrough;
pub mod reflect;
pub mod rewrite;
pub mod source;
pub mod splice;
pub mod stage;
pub mod streams;
pub mod types;
pub mod unroll;
pub mod words;

use std::path::{Path, PathBuf};
use std::sync::mpsc;

pub use diagnostic::{Diagnostic, Diagnostics, Position};
pub use geometry::GeometryLayout;
pub use limits::InputLimits;
pub use reflect::Reflection;
pub use rewrite::{LinkPlan, StageForm};
pub use source::SourceFile;
pub use splice::Spliced;
pub use stage::Stage;

use declarations::{Declarations, Direction, Refusal, VersionLine};

/// Everything that can go wrong between a file name and a validated shader.
#[derive(Debug, thiserror::Error)]
pub enum FrontendError {
    #[error("cannot read `{path}`: {source}")]
    Read {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "`{path}`: cannot tell the shader stage from the file name; name it {}",
        Stage::accepted_suffixes()
    )]
    UnknownStage { path: String },
    /// The student's shader is wrong; the diagnostics say where and why.
    #[error("{}", .0.render(false))]
    Invalid(Diagnostics),
    /// Every stage compiles, but OpenGL does not link them into one program.
    #[error("{}", .0.render(false))]
    Unlinked(Diagnostics),
    /// OpenGL accepts the shader, but the grader cannot translate it: the grader's
    /// limitation, never the student's mistake.
    #[error("OpenGL accepts `{}`, but shadergrade cannot translate it (a limitation of the grader, not a mistake in the shader; please report it):\n{}", .0.file.name, .0.render(false))]
    Unsupported(Diagnostics),
    /// The grader's own rewrite produced something naga rejects: a bug in shadergrade.
    #[error("internal error in shadergrade while compiling `{path}`: {message}{}", .generated.as_ref().map(|p| format!(" (generated text saved to {})", p.display())).unwrap_or_default())]
    Internal {
        path: String,
        message: String,
        generated: Option<PathBuf>,
    },
    #[error("`{path}` took longer than {seconds} s to compile; the grader stopped it")]
    TimedOut { path: String, seconds: u64 },
}

impl FrontendError {
    /// True when the student's file is at fault (rather than the disk or the grader).
    pub fn is_student_error(&self) -> bool {
        matches!(
            self,
            FrontendError::Invalid(_)
                | FrontendError::Unlinked(_)
                | FrontendError::UnknownStage { .. }
                | FrontendError::TimedOut { .. }
        )
    }
}

/// A shader parsed and checked at the level of its declarations, ready to be linked.
#[derive(Debug)]
pub struct ParsedShader {
    pub file: SourceFile,
    pub stage: Stage,
    unit: glsl_lang::ast::TranslationUnit,
    pub declarations: Declarations,
    version: VersionLine,
    pub geometry: Option<GeometryLayout>,
    /// Whether glslang accepted the program this shader belongs to: a refusal after that
    /// is the grader's limitation ([`FrontendError::Unsupported`]), not the student's.
    accepted_by_gl: bool,
    /// Whether a student wrote it (a program's framework files are the grader's own): a
    /// link error goes on the file where the fix belongs.
    pub student: bool,
}

/// A shader validated by naga, with its generated text and its reflection.
#[derive(Debug)]
pub struct CompiledShader {
    pub file: SourceFile,
    pub stage: Stage,
    pub generated: Spliced,
    pub module: naga::Module,
    pub info: naga::valid::ModuleInfo,
    pub reflection: Reflection,
    /// Whether `module` was compiled from the text with its constant loops unrolled.
    pub unrolled: bool,
}

/// The module of `text` with its constant loops unrolled, if there were any and naga
/// accepts the result.
fn unrolled_module(
    text: &str,
    stage: naga::ShaderStage,
) -> Option<(naga::Module, naga::valid::ModuleInfo)> {
    let unrolled = unroll::unroll_constant_loops(text)?;
    let module = naga_ir::parse(&naga::front::glsl::Options::from(stage), &unrolled).ok()?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        validation_capabilities(),
    )
    .validate(&module)
    .ok()?;
    Some((module, info))
}

fn invalid(file: &SourceFile, items: Vec<Diagnostic>) -> FrontendError {
    FrontendError::Invalid(Diagnostics {
        file: file.clone(),
        items,
    })
}

fn refusal_diagnostic(refusal: Refusal) -> Diagnostic {
    let mut diagnostic = Diagnostic::error(refusal.message).with_primary(refusal.range, "");
    if let Some(note) = refusal.note {
        diagnostic = diagnostic.with_note(note);
    }
    diagnostic
}

/// Reads a file within the input limits. The name shown in diagnostics is the path as given.
pub fn read_source(path: &Path, limits: &InputLimits) -> Result<SourceFile, FrontendError> {
    let name = path.display().to_string();
    let metadata = std::fs::metadata(path).map_err(|source| FrontendError::Read {
        path: name.clone(),
        source,
    })?;
    let empty = SourceFile::new(name.clone(), "");
    if metadata.len() > limits.max_file_bytes as u64 {
        return Err(invalid(
            &empty,
            vec![Diagnostic::error(format!(
                "the file is {} bytes; a shader may have at most {} bytes",
                metadata.len(),
                limits.max_file_bytes
            ))],
        ));
    }
    let bytes = std::fs::read(path).map_err(|source| FrontendError::Read {
        path: name.clone(),
        source,
    })?;
    source_from_bytes(name, &bytes, limits)
}

/// Checks raw bytes (from a file, an upload or a test) and makes a source file of them.
pub fn source_from_bytes(
    name: String,
    bytes: &[u8],
    limits: &InputLimits,
) -> Result<SourceFile, FrontendError> {
    match limits::check_bytes(bytes, limits) {
        Ok(text) => Ok(SourceFile::new(name, text)),
        Err(problem) => {
            // Show the problem on the file's own text where it can be shown.
            let shown =
                limits::text_keeping_offsets(&bytes[..bytes.len().min(limits.max_file_bytes)]);
            let file = SourceFile::new(
                name,
                if problem.offset.is_some() {
                    shown
                } else {
                    String::new()
                },
            );
            let mut diagnostic = Diagnostic::error(problem.message);
            if let Some(offset) = problem.offset {
                let offset = offset.min(file.text.len());
                let end = file.text[offset..]
                    .chars()
                    .next()
                    .map_or(offset, |c| offset + c.len_utf8());
                diagnostic = diagnostic.with_primary(offset..end, "");
            }
            if let Some(note) = problem.note {
                diagnostic = diagnostic.with_note(note);
            }
            Err(invalid(&file, vec![diagnostic]))
        }
    }
}

const GEOMETRY_ONLY_LAYOUTS: [&str; 8] = [
    "points",
    "lines",
    "triangles",
    "line_strip",
    "triangle_strip",
    "max_vertices",
    "invocations",
    "lines_adjacency",
];

/// Parses a shader and checks its declarations; nothing is compiled yet.
pub fn parse_shader(
    file: SourceFile,
    stage: Stage,
    limits: &InputLimits,
) -> Result<ParsedShader, FrontendError> {
    check_structure_of(&file, limits)?;
    let Some(version) = declarations::find_version(&file.text) else {
        return Err(invalid(
            &file,
            vec![
                Diagnostic::error("the shader does not start with a `#version` line")
                    .with_primary(
                        0..file.text.find('\n').unwrap_or(file.text.len()).min(1),
                        "",
                    )
                    .with_note(words::VERSION_HINT),
            ],
        ));
    };
    match (version.number, version.profile.as_deref()) {
        (Some(n), None | Some("core")) if (130..=460).contains(&n) => {}
        (Some(n), Some(profile)) if (130..=460).contains(&n) => {
            return Err(invalid(
                &file,
                vec![
                    Diagnostic::error(format!("the `{profile}` profile is not supported"))
                        .with_primary(version.range.clone(), "")
                        .with_note("the lab uses the core profile: `#version 450 core`"),
                ],
            ))
        }
        _ => {
            return Err(invalid(
                &file,
                vec![Diagnostic::error("unsupported GLSL version")
                    .with_primary(version.range.clone(), "")
                    .with_note(words::VERSION_HINT)],
            ))
        }
    }
    let unit = parse::parse(&file.text).map_err(|error| {
        let range = if error.range.is_empty() {
            let start = error.range.start.min(file.text.len());
            let end = file.text[start..]
                .chars()
                .next()
                .map_or(start, |c| start + c.len_utf8());
            start..end
        } else {
            error.range.clone()
        };
        invalid(
            &file,
            vec![Diagnostic::error(error.message).with_primary(range, "")],
        )
    })?;
    let declarations = Declarations::collect(&unit, &file.text);
    let mut problems: Vec<Refusal> = declarations.refusals.clone();
    if !declarations.has_main {
        problems.push(Refusal {
            range: file.text.len()..file.text.len(),
            message: "the shader has no `main` function".into(),
            note: None,
        });
    }
    if stage != Stage::Geometry {
        for layout in &declarations.layouts {
            for (name, _, range) in &layout.layout.entries {
                if GEOMETRY_ONLY_LAYOUTS.contains(&name.as_str()) {
                    problems.push(Refusal {
                        range: if range.is_empty() { layout.declaration.clone() } else { range.clone() },
                        message: format!("`{name}` is a geometry-shader layout, but this is a {stage} shader"),
                        note: Some(format!(
                            "name the file `*_geometry.glsl` if it is a geometry shader; the stage comes from the file name ({})",
                            Stage::accepted_suffixes()
                        )),
                    });
                }
            }
        }
    }
    let geometry = if stage == Stage::Geometry {
        match GeometryLayout::from_declarations(&declarations, file.text.len()) {
            Ok(layout) => Some(layout),
            Err(mut refusals) => {
                problems.append(&mut refusals);
                None
            }
        }
    } else {
        None
    };
    if !problems.is_empty() {
        problems.sort_by_key(|p| p.range.start);
        return Err(invalid(
            &file,
            problems.into_iter().map(refusal_diagnostic).collect(),
        ));
    }
    Ok(ParsedShader {
        file,
        stage,
        unit,
        declarations,
        version,
        geometry,
        accepted_by_gl: false,
        student: false,
    })
}

/// One file of a program, read but not yet parsed.
#[derive(Clone, Debug)]
pub struct StageFile {
    pub file: SourceFile,
    pub stage: Stage,
    /// Whether a student wrote it; the framework's files are the grader's own.
    pub student: bool,
}

/// Reads one file of a program: its stage from its name, its text within `limits`.
pub fn read_stage(
    path: &Path,
    student: bool,
    limits: &InputLimits,
) -> Result<StageFile, FrontendError> {
    let stage = Stage::from_path(path).ok_or_else(|| FrontendError::UnknownStage {
        path: path.display().to_string(),
    })?;
    Ok(StageFile {
        file: read_source(path, limits)?,
        stage,
        student,
    })
}

/// Checks a whole program by OpenGL's rules (glslang compiles every stage and links
/// them), then parses each stage for the rewrite. A refusal by glslang is the student's
/// error on the student's file; a refusal by the grader's own parser after glslang
/// accepted is [`FrontendError::Unsupported`]. Runs in a guarded thread.
pub fn parse_program(
    files: Vec<StageFile>,
    limits: &InputLimits,
) -> Result<Vec<ParsedShader>, FrontendError> {
    let name = files
        .iter()
        .find(|f| f.student)
        .or(files.first())
        .map(|f| f.file.name.clone())
        .unwrap_or_default();
    let limits_for_thread = limits.clone();
    guarded(&name, limits, move || {
        parse_program_unguarded(files, &limits_for_thread)
    })
}

fn parse_program_unguarded(
    files: Vec<StageFile>,
    limits: &InputLimits,
) -> Result<Vec<ParsedShader>, FrontendError> {
    // No parser, glslang's included, sees a file before the limits have bounded it.
    for stage in &files {
        check_structure_of(&stage.file, limits)?;
    }
    let texts: Vec<gl_rules::StageText<'_>> = files
        .iter()
        .map(|f| gl_rules::StageText {
            file: &f.file,
            stage: f.stage,
            student: f.student,
        })
        .collect();
    let judged =
        gl_rules::check_program(&texts).map_err(|refused| refused_error(&files, refused))?;
    let student: Vec<bool> = files.iter().map(|f| f.student).collect();
    let mut parsed = files
        .into_iter()
        .zip(judged.preprocessed)
        .map(|(f, preprocessed)| parse_accepted(f.file, f.stage, preprocessed, limits))
        .collect::<Result<Vec<_>, _>>()?;
    for (shader, student) in parsed.iter_mut().zip(&student) {
        shader.student = *student;
    }
    interfaces::link_keys(&mut parsed);
    interfaces::check(&parsed)?;
    Ok(parsed)
}

/// What glslang's refusal means: the student's error, or the grader's own bug when a
/// framework file is what does not compile.
fn refused_error(files: &[StageFile], refused: gl_rules::Refused) -> FrontendError {
    match refused {
        gl_rules::Refused::Compile { stage, diagnostics } => {
            let student = files
                .iter()
                .find(|f| f.stage == stage && f.file.name == diagnostics.file.name)
                .is_none_or(|f| f.student);
            if student {
                FrontendError::Invalid(diagnostics)
            } else {
                FrontendError::Internal {
                    path: diagnostics.file.name.clone(),
                    message: format!(
                        "a framework shader does not compile:\n{}",
                        diagnostics.render(false)
                    ),
                    generated: None,
                }
            }
        }
        gl_rules::Refused::Link(diagnostics) => FrontendError::Unlinked(diagnostics),
        gl_rules::Refused::Unavailable => FrontendError::Internal {
            path: files
                .first()
                .map(|f| f.file.name.clone())
                .unwrap_or_default(),
            message: "glslang, the compiler that checks OpenGL's rules, could not be started"
                .into(),
            generated: None,
        },
    }
}

/// Parses a shader that glslang has accepted. Where the file uses the preprocessor beyond
/// `#version`, `#extension` and `#pragma`, the grader reads glslang's preprocessed text
/// (same lines, macros expanded); its own diagnostics then still name the student's lines.
fn parse_accepted(
    file: SourceFile,
    stage: Stage,
    preprocessed: Option<String>,
    limits: &InputLimits,
) -> Result<ParsedShader, FrontendError> {
    let text = preprocessed.unwrap_or_else(|| file.text.clone());
    let text = match inert::blank_inert(&text) {
        Some(blanked) => SourceFile::new(file.name.clone(), blanked),
        None => SourceFile::new(file.name.clone(), text),
    };
    match parse_shader(text, stage, limits) {
        Ok(mut parsed) => {
            if let Some(diagnostic) = duplicate_block(&parsed) {
                return Err(invalid(&parsed.file, vec![diagnostic]));
            }
            if stage == Stage::Geometry {
                let output = parsed.geometry.as_ref().map(|g| g.output);
                let constants = &parsed.declarations.constants;
                if let Some(diagnostic) = streams::stream_rules(&parsed.unit, constants, output) {
                    return Err(invalid(&parsed.file, vec![diagnostic]));
                }
            }
            if let Some(diagnostic) = fall_through(&parsed) {
                return Err(FrontendError::Unsupported(Diagnostics {
                    file: parsed.file.clone(),
                    items: vec![diagnostic],
                }));
            }
            parsed.accepted_by_gl = true;
            Ok(parsed)
        }
        // The driver's limits, which glslang does not check, are still the student's.
        Err(FrontendError::Invalid(diagnostics))
            if diagnostics
                .items
                .iter()
                .all(|d| d.message.contains("(GL_MAX_")) =>
        {
            Err(FrontendError::Invalid(diagnostics))
        }
        Err(FrontendError::Invalid(diagnostics)) => Err(FrontendError::Unsupported(diagnostics)),
        Err(other) => Err(other),
    }
}

/// A `case` whose statements run on into `default` (`case 1: t = x; default: ...`):
/// valid GLSL, but the SPIR-V the grader hands lavapipe for it loses the device, so it is
/// refused as the grader's limitation on every backend alike.
fn fall_through(parsed: &ParsedShader) -> Option<Diagnostic> {
    use glsl_lang::visitor::{Host, Visit, Visitor};
    struct Finder(Option<std::ops::Range<usize>>);
    impl Visitor for Finder {
        fn visit_switch_statement(&mut self, switch: &glsl_lang::ast::SwitchStatement) -> Visit {
            // A run-on into `default: break;` the rewrite turns into a `break;`.
            if self.0.is_none() {
                self.0 = rewrite::run_ons_into_default(&switch.body)
                    .into_iter()
                    .find(|run_on| !run_on.trivial)
                    .map(|run_on| run_on.label);
            }
            Visit::Children
        }
    }
    let mut finder = Finder(None);
    parsed.unit.visit(&mut finder);
    finder.0.map(|range| {
        Diagnostic::error("a `case` that runs on into `default:` is not supported by the grader yet")
            .with_primary(range, "the statements above run on into this label")
            .with_note("end the case with `break;` (OpenGL accepts this shader; this is the grader's limitation)")
    })
}

/// Mesa refuses an interface block name used twice for the same storage in one stage
/// (GLSL 4.50 section 4.3.9); glslang lets it through.
fn duplicate_block(parsed: &ParsedShader) -> Option<Diagnostic> {
    let blocks = &parsed.declarations.interface_blocks;
    blocks.iter().enumerate().find_map(|(i, block)| {
        let first = blocks[..i]
            .iter()
            .find(|b| b.name == block.name && b.direction == block.direction)?;
        let word = match block.direction {
            Direction::In => "in",
            Direction::Out => "out",
        };
        Some(
            Diagnostic::error(format!(
                "the `{word}` block `{}` is declared twice",
                block.name
            ))
            .with_primary(block.declaration.clone(), "declared again here")
            .with_secondary(first.declaration.clone(), "first declared here")
            .with_note("GLSL 4.50, section 4.3.9: a block name may be used once per storage qualifier in a shader"),
        )
    })
}

fn check_structure_of(file: &SourceFile, limits: &InputLimits) -> Result<(), FrontendError> {
    limits::check_structure(&file.text, limits).map_err(|problem| {
        let mut diagnostic = Diagnostic::error(problem.message);
        if let Some(offset) = problem.offset {
            let end = (offset + 1).min(file.text.len());
            diagnostic = diagnostic.with_primary(offset..end, "");
        }
        if let Some(note) = problem.note {
            diagnostic = diagnostic.with_note(note);
        }
        invalid(file, vec![diagnostic])
    })
}

impl ParsedShader {
    /// The linkage keys of this stage's outputs or inputs, in declaration order.
    pub fn varying_keys(&self, direction: Direction) -> Vec<String> {
        self.declarations
            .varyings(direction)
            .map(|v| v.key.clone())
            .collect()
    }

    /// Rewrites the shader for naga with the given link plan, then parses and validates it.
    pub fn compile(
        &self,
        plan: &LinkPlan,
        form: &StageForm,
    ) -> Result<CompiledShader, FrontendError> {
        match self.compile_unjudged(plan, form) {
            Err(FrontendError::Invalid(diagnostics)) if self.accepted_by_gl => {
                Err(FrontendError::Unsupported(diagnostics))
            }
            other => other,
        }
    }

    fn compile_unjudged(
        &self,
        plan: &LinkPlan,
        form: &StageForm,
    ) -> Result<CompiledShader, FrontendError> {
        let parts = rewrite::ShaderParts {
            text: &self.file.text,
            unit: &self.unit,
            declarations: &self.declarations,
            version: &self.version,
            stage: self.stage,
            geometry: self.geometry.as_ref(),
        };
        let rewritten = rewrite::rewrite(&parts, plan, form).map_err(|refusals| {
            let mut refusals = refusals;
            refusals.sort_by_key(|r| r.range.start);
            invalid(
                &self.file,
                refusals.into_iter().map(refusal_diagnostic).collect(),
            )
        })?;
        let generated = rewritten.spliced;
        let naga_stage = if form.is_emulated() {
            naga::ShaderStage::Compute
        } else {
            self.stage.naga_stage()
        };
        let options = naga::front::glsl::Options::from(naga_stage);
        let module = naga_ir::parse(&options, &generated.text).map_err(|errors| {
            let translated = errors
                .errors
                .iter()
                .map(|e| {
                    let spans: Vec<_> = e
                        .meta
                        .to_range()
                        .map(|r| (r, String::new()))
                        .into_iter()
                        .collect();
                    diagnostic::translate(&self.file, &generated, &e.kind.to_string(), &spans, &[])
                })
                .collect();
            self.collect_translated(translated, &generated)
        })?;
        let mut validator = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            validation_capabilities(),
        );
        let info = validator.validate(&module).map_err(|error| {
            let spans: Vec<_> = error
                .spans()
                .filter_map(|(span, label)| span.to_range().map(|r| (r, label.clone())))
                .collect();
            let mut notes = Vec::new();
            let mut source: &dyn std::error::Error = error.as_inner();
            while let Some(next) = source.source() {
                notes.push(next.to_string());
                source = next;
            }
            let translated = diagnostic::translate(
                &self.file,
                &generated,
                &error.as_inner().to_string(),
                &spans,
                &notes,
            );
            self.collect_translated(vec![translated], &generated)
        })?;
        // A stage run as compute may get its constant loops unrolled (see [`unroll`]); the
        // diagnostics above came from the text as written, and a text that naga does not
        // take after unrolling is simply not used.
        let unrolled = matches!(form, StageForm::Emulated { unroll: true, .. })
            .then(|| unrolled_module(&generated.text, naga_stage))
            .flatten();
        let (module, info, unrolled) = match unrolled {
            Some((module, info)) => (module, info, true),
            None => (module, info, false),
        };
        let reflection = reflect::reflect(
            self.stage,
            &module,
            &self.declarations,
            &rewritten.resolved,
            self.geometry.as_ref(),
        );
        Ok(CompiledShader {
            file: self.file.clone(),
            stage: self.stage,
            generated,
            module,
            info,
            reflection,
            unrolled,
        })
    }

    fn collect_translated(
        &self,
        translated: Vec<diagnostic::Translated>,
        generated: &Spliced,
    ) -> FrontendError {
        let mut student = Vec::new();
        for item in translated {
            match item {
                diagnostic::Translated::Student(d) => student.push(d),
                diagnostic::Translated::Internal(message) => {
                    return FrontendError::Internal {
                        path: self.file.name.clone(),
                        message,
                        generated: save_generated(&self.file.name, &generated.text),
                    }
                }
            }
        }
        invalid(&self.file, student)
    }
}

/// The capabilities the grader's renderer asks of every device.
pub fn validation_capabilities() -> naga::valid::Capabilities {
    naga::valid::Capabilities::default() | naga::valid::Capabilities::CUBE_ARRAY_TEXTURES
}

/// Keeps the generated text of an internal error for a bug report.
fn save_generated(name: &str, text: &str) -> Option<PathBuf> {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut hasher);
    let stem = Path::new(name)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("shader");
    let path = std::env::temp_dir().join(format!(
        "shadergrade-internal-{stem}-{:016x}.glsl",
        hasher.finish()
    ));
    std::fs::write(&path, text).ok().map(|_| path)
}

/// What a caught panic said.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}

/// Runs front-end work on a thread of its own with a large stack and a time limit, so a
/// pathological file can neither overflow the caller's stack nor hang the grader. A thread
/// that runs past the limit is abandoned; the process exits without waiting for it.
pub fn guarded<T: Send + 'static>(
    name: &str,
    limits: &InputLimits,
    work: impl FnOnce() -> Result<T, FrontendError> + Send + 'static,
) -> Result<T, FrontendError> {
    let (sender, receiver) = mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("shadergrade-frontend".into())
        .stack_size(256 << 20)
        .spawn(move || {
            let _ = sender.send(contained::contained(work));
        });
    if let Err(error) = spawned {
        return Err(FrontendError::Internal {
            path: name.to_owned(),
            message: format!("cannot start the front end's thread: {error}"),
            generated: None,
        });
    }
    match receiver.recv_timeout(limits.time_limit) {
        Ok(Ok(result)) => result,
        Ok(Err(message)) => Err(FrontendError::Internal {
            path: name.to_owned(),
            message: format!("the front end panicked: {message}"),
            generated: None,
        }),
        Err(_) => Err(FrontendError::TimedOut {
            path: name.to_owned(),
            seconds: limits.time_limit.as_secs().max(1),
        }),
    }
}

/// Validates one file on its own, as `grade validate` does: the stage from the file name,
/// locations and bindings in declaration order.
pub fn validate_file(path: &Path, limits: &InputLimits) -> Result<CompiledShader, FrontendError> {
    let read = read_stage(path, true, limits)?;
    validate_source(read.file, read.stage, limits)
}

/// Validates text already read, in a guarded thread.
pub fn validate_source(
    file: SourceFile,
    stage: Stage,
    limits: &InputLimits,
) -> Result<CompiledShader, FrontendError> {
    let name = file.name.clone();
    let limits_for_thread = limits.clone();
    guarded(&name, limits, move || {
        let files = vec![StageFile {
            file,
            stage,
            student: true,
        }];
        // One stage on its own: what its link says is that stage's error.
        parse_program_unguarded(files, &limits_for_thread)
            .map_err(|error| match error {
                FrontendError::Unlinked(diagnostics) => FrontendError::Invalid(diagnostics),
                other => other,
            })?
            .remove(0)
            .compile(&LinkPlan::default(), &StageForm::Native)
    })
}

pub use declarations::Direction as VaryingDirection;
