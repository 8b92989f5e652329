//! OpenGL's rules, judged by glslang, the Khronos reference front end.
//!
//! naga's GLSL front end is far more lenient than an OpenGL driver, and the rewrite that
//! feeds it refuses some valid GLSL. So before anything else reads a program, every stage
//! of it (the student's files and the framework's) is compiled and the stages linked by
//! glslang with OpenGL semantics (`Target::None`: the GL GLSL rules, without the
//! GL-SPIR-V rules that demand locations on loose uniforms). Its verdict decides what
//! compiles and links; its messages are put on the student's own file and line. What it
//! accepts and the grader cannot translate is the grader's limitation, not the student's
//! mistake (see [`super::FrontendError::Unsupported`]).
//!
//! glslang does not depend on the GPU driver, so Vulkan, GL, a GPU or none give the same
//! verdict.

use std::ops::Range;
use std::sync::{Mutex, OnceLock};

use glslang::{
    CompilerOptions, ShaderInput, ShaderMessage, ShaderSource, ShaderStage, SourceLanguage, Target,
};

use super::diagnostic::{Diagnostic, Diagnostics};
use super::lexer;
use super::source::SourceFile;
use super::stage::Stage;
use super::words;

/// One stage of a program, as glslang is to judge it.
#[derive(Clone, Copy, Debug)]
pub struct StageText<'a> {
    pub file: &'a SourceFile,
    pub stage: Stage,
    /// Whether a student wrote it (the framework's own files are the grader's).
    pub student: bool,
}

/// What glslang said against a program.
#[derive(Clone, Debug)]
pub enum Refused {
    /// A stage does not compile; its diagnostics are on that stage's file.
    Compile {
        stage: Stage,
        diagnostics: Diagnostics,
    },
    /// The stages compile but do not link; the diagnostics are on the student's file.
    Link(Diagnostics),
    /// glslang itself could not be started: the grader's problem.
    Unavailable,
}

impl Refused {
    pub fn into_diagnostics(self) -> Diagnostics {
        match self {
            Refused::Compile { diagnostics, .. } | Refused::Link(diagnostics) => diagnostics,
            Refused::Unavailable => Diagnostics {
                file: SourceFile::new("", ""),
                items: vec![Diagnostic::error("glslang could not be started")],
            },
        }
    }
}

fn compiler() -> Option<&'static glslang::Compiler> {
    glslang::Compiler::acquire()
}

fn glslang_stage(stage: Stage) -> ShaderStage {
    match stage {
        Stage::Vertex => ShaderStage::Vertex,
        Stage::Geometry => ShaderStage::Geometry,
        Stage::Fragment => ShaderStage::Fragment,
        Stage::Compute => ShaderStage::Compute,
    }
}

/// Macros the lab's driver predefines for extensions it has and glslang does not define.
const DRIVER_MACROS: [(&str, Option<&str>); 1] =
    [("GL_ARB_shader_viewport_layer_array", Some("1"))];

/// The limits of the lab's driver where they differ from glslang's defaults (Mesa's
/// llvmpipe: 1024 output vertices; it does not hold a geometry shader to its total output
/// components at compile or link time).
fn driver_limits() -> &'static glslang::limits::ResourceLimits {
    static LIMITS: OnceLock<glslang::limits::ResourceLimits> = OnceLock::new();
    LIMITS.get_or_init(|| {
        let mut limits = glslang::limits::ResourceLimits::default();
        limits.set_max_geometry_output_vertices(1024);
        limits.set_max_geometry_total_output_components(1 << 20);
        limits
    })
}

fn input<'a>(
    source: &'a ShaderSource,
    stage: Stage,
    options: &CompilerOptions,
) -> Result<ShaderInput<'a>, glslang::error::GlslangError> {
    ShaderInput::new_with_limits(
        source,
        driver_limits(),
        glslang_stage(stage),
        options,
        Some(&DRIVER_MACROS[..]),
        None,
    )
}

fn options() -> CompilerOptions {
    CompilerOptions {
        source_language: SourceLanguage::GLSL,
        target: Target::None(None),
        version_profile: None,
        messages: ShaderMessage::DEFAULT
            | ShaderMessage::DISPLAY_ERROR_COLUMN
            | ShaderMessage::SUPPRESS_WARNINGS,
    }
}

static WARM: OnceLock<Mutex<Option<std::thread::JoinHandle<()>>>> = OnceLock::new();

/// Joins [`warm_up`]'s thread when dropped.
pub struct WarmUp(());

impl Drop for WarmUp {
    fn drop(&mut self) {
        finish_warm_up();
    }
}

/// Builds glslang's built-in symbol tables (the first compile in a process pays for
/// them) on a thread of its own, so that it overlaps with opening the GPU device. Keep the
/// guard while the process may still exit early.
pub fn warm_up() -> WarmUp {
    WARM.get_or_init(|| {
        let thread = std::thread::Builder::new()
            .name("shadergrade-glslang-warm-up".into())
            .spawn(|| {
                for stage in [Stage::Vertex, Stage::Geometry, Stage::Fragment] {
                    let text = if stage == Stage::Geometry {
                        "#version 450 core\nlayout(triangles) in;\nlayout(triangle_strip, max_vertices = 3) out;\nvoid main() {}\n"
                    } else {
                        "#version 450 core\nvoid main() {}\n"
                    };
                    let file = SourceFile::new("warm-up", text);
                    let _ = check_stage(&file, stage);
                }
            })
            .ok();
        Mutex::new(thread)
    });
    WarmUp(())
}

/// Waits for [`warm_up`]'s thread: a process that exits while glslang is still building
/// its tables crashes in glslang as the exit tears its statics down (a batch worker that
/// got no job did, 9 times in 10).
fn finish_warm_up() {
    let thread = WARM
        .get()
        .and_then(|slot| slot.lock().ok().and_then(|mut t| t.take()));
    if let Some(thread) = thread {
        let _ = thread.join();
    }
}

/// One message of glslang's info log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogMessage {
    pub error: bool,
    /// 1-based line and column, where glslang gave them.
    pub line: Option<usize>,
    pub column: Option<usize>,
    /// The token glslang quotes (`'tex_coord' : redefinition`), if any.
    pub token: String,
    pub text: String,
    /// The lines that follow a link message and detail it.
    pub details: Vec<String>,
}

/// Reads glslang's info log: `ERROR: 0:12:5: 'token' : message`, link messages
/// (`ERROR: Linking vertex and fragment stages: ...`) and their indented details.
pub fn parse_log(log: &str) -> Vec<LogMessage> {
    let mut messages: Vec<LogMessage> = Vec::new();
    for raw in log.lines() {
        let line = raw.trim_end();
        let (error, rest) = if let Some(rest) = line.strip_prefix("ERROR: ") {
            (true, rest)
        } else if let Some(rest) = line.strip_prefix("WARNING: ") {
            (false, rest)
        } else {
            if !line.trim().is_empty() {
                if let Some(last) = messages.last_mut() {
                    last.details.push(line.trim().to_owned());
                }
            }
            continue;
        };
        // The closing count ("1 compilation errors.  No code generated.") says nothing new.
        let (line_no, column, body) = location(rest);
        let (token, text) = match body.strip_prefix('\'') {
            Some(quoted) => match quoted.split_once("' : ") {
                Some((token, text)) => (token.to_owned(), text.trim().to_owned()),
                None => (String::new(), body.trim().to_owned()),
            },
            None => (String::new(), body.trim().to_owned()),
        };
        messages.push(LogMessage {
            error,
            line: line_no,
            column,
            token,
            text,
            details: Vec::new(),
        });
    }
    messages
}

/// Splits `0:12:5: rest` (string, line, column) off a message.
fn location(rest: &str) -> (Option<usize>, Option<usize>, &str) {
    let mut parts = rest.splitn(4, ':');
    let (Some(string), Some(line)) = (parts.next(), parts.next()) else {
        return (None, None, rest);
    };
    if string.trim().parse::<u32>().is_err() {
        return (None, None, rest);
    }
    let Ok(line) = line.trim().parse::<usize>() else {
        return (None, None, rest);
    };
    let third = parts.next().unwrap_or("");
    match third.trim().parse::<usize>() {
        Ok(column) => (
            Some(line),
            Some(column),
            parts.next().unwrap_or("").trim_start(),
        ),
        Err(_) => {
            let start = rest.len() - third.len() - parts.next().map_or(0, |p| p.len() + 1);
            (Some(line), None, rest[start..].trim_start())
        }
    }
}

/// The byte range a message points at: its token on its line when the token is there,
/// else the column's character, else the whole line.
fn range_of(file: &SourceFile, message: &LogMessage) -> Range<usize> {
    let Some(line) = message.line else {
        return 0..0;
    };
    let Some(line_range) = file.line_range(line) else {
        return file.text.len()..file.text.len();
    };
    let text = &file.text[line_range.clone()];
    let from = message
        .column
        .map(|c| words::byte_column(text, c))
        .unwrap_or(0);
    let token = message.token.trim();
    if !token.is_empty() {
        let found = text[from..]
            .find(token)
            .map(|i| from + i)
            .or_else(|| text.find(token));
        if let Some(i) = found {
            return line_range.start + i..line_range.start + i + token.len();
        }
    }
    if message.column.is_some() && from < text.len() {
        let end = text[from..]
            .chars()
            .next()
            .map_or(from, |c| from + c.len_utf8());
        return line_range.start + from..line_range.start + end;
    }
    let trimmed_start = text.len() - text.trim_start().len();
    line_range.start + trimmed_start..line_range.start + text.trim_end().len()
}

/// How `file`'s lines are numbered: (the first line of a region, the number it is given),
/// in the file's order. A `#line N` numbers the line after it N (GLSL 4.50 section 3.4);
/// before version 330 it numbers the directive's own line N, as glslang counts.
fn line_regions(file: &SourceFile) -> Vec<(usize, usize)> {
    let version = lexer::directives(&file.text).first().and_then(|range| {
        let words: Vec<&str> = file.text[range.clone()]
            .trim_start_matches(|c: char| c == '#' || c.is_whitespace())
            .split_whitespace()
            .collect();
        match words.as_slice() {
            ["version", number, rest @ ..] => Some((number.parse::<u32>().ok()?, rest == ["es"])),
            _ => None,
        }
    });
    let next_line = version.is_none_or(|(number, es)| es || number >= 330);
    let mut regions = vec![(1, 1)];
    for (range, active) in lexer::directive_activity(&file.text) {
        let words: Vec<&str> = file.text[range.clone()]
            .trim_start_matches(|c: char| c == '#' || c.is_whitespace())
            .split_whitespace()
            .collect();
        if let (["line", number, ..], Some(true) | None) = (words.as_slice(), active) {
            if let Ok(number) = number.parse::<usize>() {
                let number = if next_line {
                    number
                } else {
                    number.saturating_add(1)
                };
                regions.push((file.line_col(range.start).0 + 1, number));
            }
        }
    }
    regions
}

/// The line of `file` that a message's line number means, by its [`line_regions`]: the
/// student reads the file's own lines.
fn physical_line(file: &SourceFile, regions: &[(usize, usize)], reported: usize) -> usize {
    let lines = file.text.lines().count().max(1);
    let ends = regions
        .iter()
        .skip(1)
        .map(|(start, _)| *start)
        .chain([lines + 1]);
    regions
        .iter()
        .zip(ends)
        .find(|((start, number), end)| {
            (*number..number.saturating_add(end.saturating_sub(*start))).contains(&reported)
        })
        .map_or(reported, |((start, number), _)| start + (reported - number))
}

fn diagnostics_of(file: &SourceFile, stage: Stage, log: &str) -> Diagnostics {
    let regions = line_regions(file);
    let mut items: Vec<Diagnostic> = parse_log(log)
        .into_iter()
        .map(|mut m| {
            m.line = m.line.map(|line| physical_line(file, &regions, line));
            m
        })
        .filter(|m| m.error)
        .filter(|m| !m.text.contains("compilation errors.") && m.text != "compilation terminated")
        .map(|m| {
            let said = words::compile_message(&m, stage);
            let mut diagnostic = Diagnostic::error(said.message);
            if let Some(range) = words::better_range(file, &m) {
                diagnostic = diagnostic.with_primary(range, said.label);
            } else if m.line.is_some() {
                diagnostic = diagnostic.with_primary(range_of(file, &m), said.label);
            }
            for note in said.notes {
                diagnostic = diagnostic.with_note(note);
            }
            if let Some(line) = m.line {
                for (name, definition) in macros_used_on(file, line) {
                    diagnostic =
                        diagnostic.with_secondary(definition, format!("`{name}` is defined here"));
                }
            }
            diagnostic
        })
        .collect();
    // glslang goes on after an error with a guessed type; what it then says on the same
    // line follows from the first error (`x` undeclared, then "cannot convert from float").
    let mut lines_seen = Vec::new();
    items.retain(
        |d| match d.primary_range().map(|r| file.line_col(r.start).0) {
            Some(line) if lines_seen.contains(&line) => false,
            Some(line) => {
                lines_seen.push(line);
                true
            }
            None => true,
        },
    );
    if items.is_empty() {
        items.push(Diagnostic::error(format!(
            "OpenGL does not compile this {stage} shader"
        )));
    }
    let has_version = file
        .text
        .lines()
        .any(|l| lexer::directive_name(l) == Some("version"));
    if !has_version {
        let note = "the file has no `#version` line, so OpenGL reads it as GLSL 1.10; start it with `#version 450 core`";
        items[0].notes.push(note.to_owned());
    }
    Diagnostics {
        file: file.clone(),
        items,
    }
}

/// The `#define`s of the macros a line uses: an error glslang reports on the line of a
/// macro's use may lie in the macro's text.
fn macros_used_on(file: &SourceFile, line: usize) -> Vec<(String, Range<usize>)> {
    let Some(range) = file.line_range(line) else {
        return Vec::new();
    };
    let used: Vec<&str> = lexer::tokens(&file.text)
        .into_iter()
        .filter(|t| t.range.start >= range.start && t.range.end <= range.end)
        .map(|t| &file.text[t.range])
        .collect();
    lexer::directives(&file.text)
        .into_iter()
        .filter_map(|d| {
            let words: Vec<&str> = file.text[d.clone()]
                .trim_start_matches('#')
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .filter(|w| !w.is_empty())
                .take(2)
                .collect();
            match words.as_slice() {
                ["define", name] if used.contains(name) => Some((name.to_string(), d)),
                _ => None,
            }
        })
        .collect()
}

/// Compiles one stage on its own. Returns the diagnostics when OpenGL's rules refuse it.
pub fn check_stage(file: &SourceFile, stage: Stage) -> Result<(), Refused> {
    let compiler = compiler().ok_or(Refused::Unavailable)?;
    let source = ShaderSource::from(as_mesa_reads(file, stage));
    let options = options();
    let input =
        input(&source, stage, &options).map_err(|error| setup_refusal(file, stage, error))?;
    match compiler.create_shader(input) {
        Ok(_) => Ok(()),
        Err(error) => Err(Refused::Compile {
            stage,
            diagnostics: diagnostics_of(file, stage, &error_log(&error)),
        }),
    }
}

fn error_log(error: &glslang::error::GlslangError) -> String {
    use glslang::error::GlslangError as E;
    match error {
        E::PreprocessError(log) | E::ParseError(log) | E::MapIoError(log) | E::LinkError(log) => {
            log.log.clone()
        }
        other => other.to_string(),
    }
}

/// glslang's own checks of the `#version` line before it compiles anything.
fn setup_refusal(file: &SourceFile, stage: Stage, error: glslang::error::GlslangError) -> Refused {
    let first_line = file.line_range(1).unwrap_or(0..0);
    let diagnostic = Diagnostic::error(format!(
        "OpenGL does not accept this `#version` line ({error})"
    ))
    .with_primary(first_line, "")
    .with_note(words::VERSION_HINT);
    Refused::Compile {
        stage,
        diagnostics: Diagnostics {
            file: file.clone(),
            items: vec![diagnostic],
        },
    }
}

/// What glslang made of a program it accepts.
#[derive(Clone, Debug)]
pub struct Judged {
    /// Each stage's preprocessed text (macros expanded, lines kept), for the stages that
    /// use the preprocessor beyond `#version`, `#extension` and `#pragma`.
    pub preprocessed: Vec<Option<String>>,
}

/// Whether a shader uses the preprocessor for more than its version, extensions and
/// pragmas (a macro, a conditional, `#line`): the grader then reads glslang's
/// preprocessed text.
pub fn uses_preprocessor(text: &str) -> bool {
    text.lines().any(|line| {
        lexer::directive_name(line)
            .is_some_and(|name| !matches!(name, "version" | "extension" | "pragma" | ""))
    }) || text.contains("__LINE__")
        || text.contains("__FILE__")
        || text.contains("__VERSION__")
}

/// glslang's preprocessed text with the original's line structure: the same number of
/// lines, each macro's expansion on the line of its use.
fn preprocessed_text(shader: &glslang::Shader<'_>, original: &str) -> String {
    let code = shader.get_preprocessed_code();
    let wanted = original.lines().count().max(1);
    let mut lines: Vec<&str> = code.lines().collect();
    // glslang may end without the original's trailing empty lines, or add one.
    while lines.len() > wanted && lines.last().is_some_and(|l| l.trim().is_empty()) {
        lines.pop();
    }
    let mut text = lines.join("\n");
    for _ in lines.len()..wanted {
        text.push('\n');
    }
    text.push('\n');
    text
}

/// Compiles every stage and links them, as the lab's OpenGL driver would.
pub fn check_program(stages: &[StageText<'_>]) -> Result<Judged, Refused> {
    let compiler = compiler().ok_or(Refused::Unavailable)?;
    let options = options();
    let sources: Vec<ShaderSource> = stages
        .iter()
        .map(|s| ShaderSource::from(as_mesa_reads(s.file, s.stage)))
        .collect();
    let mut shaders = Vec::new();
    for (stage, source) in stages.iter().zip(&sources) {
        if let Some(diagnostic) = driver_rules(stage.file) {
            return Err(Refused::Compile {
                stage: stage.stage,
                diagnostics: Diagnostics {
                    file: stage.file.clone(),
                    items: vec![diagnostic],
                },
            });
        }
        let input = input(source, stage.stage, &options)
            .map_err(|error| setup_refusal(stage.file, stage.stage, error))?;
        match compiler.create_shader(input) {
            Ok(shader) => shaders.push(shader),
            Err(error) => {
                return Err(Refused::Compile {
                    stage: stage.stage,
                    diagnostics: diagnostics_of(stage.file, stage.stage, &error_log(&error)),
                })
            }
        }
    }
    let preprocessed = stages
        .iter()
        .zip(&shaders)
        .map(|(stage, shader)| {
            uses_preprocessor(&stage.file.text).then(|| preprocessed_text(shader, &stage.file.text))
        })
        .collect();
    let mut program = compiler.create_program();
    for shader in &shaders {
        program.add_shader(shader);
    }
    match program.link() {
        Ok(()) => Ok(Judged { preprocessed }),
        Err(error) if only_builtin_blocks_of_other_versions(&error_log(&error), stages) => {
            Ok(Judged { preprocessed })
        }
        Err(error) => Err(Refused::Link(link_diagnostics(stages, &error_log(&error)))),
    }
}

fn link_diagnostics(stages: &[StageText<'_>], log: &str) -> Diagnostics {
    let student = stages.iter().find(|s| s.student).unwrap_or(&stages[0]);
    if log.contains("must specify a layout(max_vertices") {
        let geometry = stages
            .iter()
            .find(|s| s.stage == Stage::Geometry)
            .unwrap_or(student);
        let text = &geometry.file.text;
        let range = text
            .match_indices("layout")
            .map(|(i, _)| i)
            .find(|&i| {
                text[i..]
                    .split(';')
                    .next()
                    .is_some_and(|d| d.trim_end().ends_with("out"))
            })
            .map(|i| i..i + text[i..].find(';').unwrap_or(0) + 1)
            .unwrap_or(text.len()..text.len());
        return Diagnostics {
            file: geometry.file.clone(),
            items: vec![Diagnostic::error("the geometry shader does not declare `max_vertices`")
                .with_primary(range, "")
                .with_note("declare the most vertices one invocation emits: `layout(triangle_strip, max_vertices = 3) out;`")],
        };
    }
    let items = parse_log(log)
        .into_iter()
        .filter(|m| m.error)
        .map(|m| {
            let said = words::link_message(&m, stages, student);
            let mut diagnostic = Diagnostic::error(said.message);
            if let Some(range) = said.range {
                diagnostic = diagnostic.with_primary(range, said.label);
            }
            for note in said.notes {
                diagnostic = diagnostic.with_note(note);
            }
            diagnostic
        })
        .collect();
    Diagnostics {
        file: student.file.clone(),
        items,
    }
}

/// The text glslang is to judge, where Mesa reads a construct differently: Mesa (like the
/// revised ARB_shader_viewport_layer_array) makes `gl_Layer` a member of the vertex
/// shader's `gl_PerVertex`, so a redeclaration may name it; glslang keeps it outside the
/// block. The member is blanked in place (same lines and columns) for glslang.
///
/// Mesa's preprocessor also joins a line ending in a backslash to the next in every
/// version, where glslang refuses it before GLSL 4.20: the lines are joined for glslang,
/// and as many empty lines follow the joined one, so every later line keeps its number.
/// An extension glslang does not know is named as its equivalent ([`SAME_EXTENSIONS`]), one
/// the driver lacks as one nobody offers ([`MISSING_EXTENSIONS`]), and a geometry shader's
/// unsigned literal stream as a signed one ([`signed_streams`]).
fn as_mesa_reads(file: &SourceFile, stage: Stage) -> String {
    let mut text = joined_continuations(&file.text);
    // glslang knows a missing one, the driver does not: enabling it enables nothing.
    let renamed = SAME_EXTENSIONS
        .iter()
        .copied()
        .chain(MISSING_EXTENSIONS.map(|missing| (missing, "GL_not_offered_by_the_driver")));
    for (drivers, glslangs) in renamed {
        if text.contains(drivers) {
            text = text.replace(drivers, glslangs);
        }
    }
    if stage == Stage::Geometry {
        text = signed_streams(&text);
    }
    if stage != Stage::Vertex {
        return text;
    }
    let mut from = 0;
    while let Some(found) = text[from..].find("gl_PerVertex") {
        let at = from + found;
        from = at + "gl_PerVertex".len();
        let before = text[..at].trim_end();
        if !before.ends_with("out") {
            continue;
        }
        let Some(open) = text[from..].find('{').map(|i| from + i) else {
            break;
        };
        let Some(close) = text[open..].find('}').map(|i| open + i) else {
            break;
        };
        let body = text[open + 1..close].to_owned();
        let mut offset = open + 1;
        for member in body.split_inclusive(';') {
            let words: Vec<&str> = member.trim_end_matches(';').split_whitespace().collect();
            if words.last() == Some(&"gl_Layer") {
                // One space per byte, so every later offset stays where it was.
                let blank: String = member
                    .chars()
                    .map(|c| match c {
                        '\n' | '\r' => c.to_string(),
                        _ => " ".repeat(c.len_utf8()),
                    })
                    .collect();
                text.replace_range(offset..offset + member.len(), &blank);
            }
            offset += member.len();
        }
        from = close;
    }
    text
}

/// Extensions the lab's driver offers that glslang does not know, each with the one glslang
/// knows that gives a shader the same (Mesa's llvmpipe offers both): AMD's lets a vertex
/// shader write `gl_Layer`, as ARB's does (ARB's also gives `gl_ViewportIndex`, which no
/// lab task draws with). The name is replaced for glslang (the directive's line keeps its
/// number, and `#ifdef` finds the macro).
const SAME_EXTENSIONS: [(&str, &str); 1] = [(
    "GL_AMD_vertex_shader_layer",
    "GL_ARB_shader_viewport_layer_array",
)];

/// `text` with an unsigned literal stream (`EmitStreamVertex(0u)`) written as a signed one
/// in place (`0 `): Mesa takes either, glslang only an `int`.
fn signed_streams(text: &str) -> String {
    let mut out = text.to_owned();
    for function in ["EmitStreamVertex", "EndStreamPrimitive"] {
        for (at, _) in text.match_indices(function) {
            let rest = &text[at + function.len()..];
            let open = rest.len() - rest.trim_start().len();
            let Some(inside) = rest[open..].strip_prefix('(') else {
                continue;
            };
            let lead = inside.len() - inside.trim_start().len();
            let digits = inside[lead..]
                .bytes()
                .take_while(u8::is_ascii_digit)
                .count();
            let suffix = at + function.len() + open + 1 + lead + digits;
            if digits > 0 && matches!(text.as_bytes().get(suffix), Some(b'u' | b'U')) {
                out.replace_range(suffix..suffix + 1, " ");
            }
        }
    }
    out
}

/// Extensions glslang knows that the lab's driver (Mesa's llvmpipe) does not offer: Mesa
/// refuses `#extension NAME : require` ("unsupported"), and `enable` enables nothing.
const MISSING_EXTENSIONS: [&str; 1] = ["GL_NV_viewport_array2"];

/// `text` with each backslash-newline removed, and the newlines it removed put back after
/// the end of the joined line.
fn joined_continuations(text: &str) -> String {
    if !text.contains("\\\n") && !text.contains("\\\r\n") {
        return text.to_owned();
    }
    let mut out = String::with_capacity(text.len());
    let mut owed = 0;
    let mut rest = text;
    while let Some(end) = rest.find('\n') {
        let line = &rest[..end];
        rest = &rest[end + 1..];
        let body = line.strip_suffix('\r').unwrap_or(line);
        if let Some(joined) = body.strip_suffix('\\') {
            out.push_str(joined);
            owed += 1;
            continue;
        }
        out.push_str(line);
        out.push('\n');
        for _ in 0..owed {
            out.push('\n');
        }
        owed = 0;
    }
    out.push_str(rest);
    for _ in 0..owed {
        out.push('\n');
    }
    out
}

/// Whether every error of a link log is glslang's comparison of the implicit `gl_PerVertex`
/// blocks of stages of different versions (a 4.50 vertex shader's has `gl_CullDistance`, a
/// 4.30 geometry shader's has not). Mesa links such stages, as GLSL lets the stages of one
/// program have different versions; where a stage redeclares `gl_PerVertex` the
/// comparison stands.
fn only_builtin_blocks_of_other_versions(log: &str, stages: &[StageText<'_>]) -> bool {
    let redeclares = |text: &str| {
        lexer::tokens(text)
            .iter()
            .any(|t| &text[t.range.clone()] == "gl_PerVertex")
    };
    if stages.iter().any(|s| redeclares(&s.file.text)) {
        return false;
    }
    let errors: Vec<LogMessage> = parse_log(log)
        .into_iter()
        .filter(|m| m.error && !m.text.contains("compilation errors"))
        .collect();
    !errors.is_empty()
        && errors.iter().all(|m| {
            m.text.contains("block member has no corresponding member")
                && !m.details.is_empty()
                && m.details.iter().all(|d| {
                    d.contains("Block: gl_PerVertex")
                        && d.split("Member: ")
                            .nth(1)
                            .is_some_and(|member| member.starts_with("gl_") || member == "n/a")
                })
        })
}

/// Rules of the lab's driver (Mesa) that glslang does not hold a desktop shader to: a
/// `#version` line (without one glslang reads GLSL ES 1.00), at most 450 (the lab's
/// OpenGL 4.5), no compatibility profile (the lab's context is core), and `#extension`
/// before any code (GLSL 4.50 section 3.3).
fn driver_rules(file: &SourceFile) -> Option<Diagnostic> {
    let text = &file.text;
    let directives = lexer::directives(text);
    let first_code = lexer::tokens(text).first().map(|t| t.range.start);
    let words = |range: &Range<usize>| lexer::directive_words(&text[range.clone()]);
    let Some(version) = directives
        .iter()
        .find(|d| words(d).first() == Some(&"version"))
    else {
        let first_line = file.line_range(1).unwrap_or(0..0);
        return Some(
            Diagnostic::error("the shader does not start with a `#version` line")
                .with_primary(
                    first_line.start..first_line.end.max(first_line.start + 1).min(text.len()),
                    "",
                )
                .with_note(VERSION_NOTE),
        );
    };
    let version_words = words(version);
    let number = version_words.get(1).and_then(|n| n.parse::<u32>().ok());
    if version_words.get(2) == Some(&"compatibility") {
        return Some(
            Diagnostic::error("the lab's OpenGL context has no compatibility profile")
                .with_primary(version.clone(), "")
                .with_note(VERSION_NOTE),
        );
    }
    if number.is_some_and(|n| n > 450) && version_words.get(2) != Some(&"es") {
        return Some(
            Diagnostic::error("the lab's OpenGL 4.5 does not accept this `#version`")
                .with_primary(version.clone(), "")
                .with_note(VERSION_NOTE),
        );
    }
    // One the preprocessor skips (`#if 0`) is not read at all, as Mesa does not read it.
    let skipped: Vec<Range<usize>> = lexer::directive_activity(text)
        .into_iter()
        .filter(|(_, active)| *active == Some(false))
        .map(|(range, _)| range)
        .collect();
    let missing = directives.iter().find(|d| {
        let words = words(d);
        words.first() == Some(&"extension")
            && words
                .get(1)
                .is_some_and(|name| MISSING_EXTENSIONS.contains(name))
            && words.iter().skip(2).take(2).any(|w| *w == "require")
    });
    if let Some(directive) = missing {
        let name = words(directive)
            .get(1)
            .copied()
            .unwrap_or_default()
            .to_owned();
        return Some(
            Diagnostic::error(format!("the lab's OpenGL driver does not offer `{name}`"))
                .with_primary(directive.clone(), "")
                .with_note("`gl_Layer` in a vertex shader needs `#extension GL_ARB_shader_viewport_layer_array : require`"),
        );
    }
    let late = directives.iter().find(|d| {
        words(d).first() == Some(&"extension")
            && first_code.is_some_and(|code| code < d.start)
            && !skipped.contains(d)
    })?;
    Some(
        Diagnostic::error("`#extension` must come before any code")
            .with_primary(late.clone(), "")
            .with_note("GLSL 4.50, section 3.3: extension directives go right after `#version`, before the first declaration"),
    )
}

const VERSION_NOTE: &str = words::VERSION_HINT;

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(text: &str, stage: Stage) -> Option<String> {
        let file = SourceFile::new("shader.glsl", text);
        check_program(&[StageText {
            file: &file,
            stage,
            student: true,
        }])
        .err()
        .map(|r| r.into_diagnostics().render(false))
    }

    #[test]
    fn glslang_judges_by_gl_rules() {
        assert!(refused("#version 450 core\nvoid main() {}\n", Stage::Fragment).is_none());
        let clash = refused(
            "#version 450 core\nin vec2 tex_coord;\nout Data { vec2 tex_coord; };\nvoid main() {}\n",
            Stage::Vertex,
        )
        .unwrap();
        assert!(clash.contains("shader.glsl:3"), "{clash}");
        let layer = refused(
            "#version 450 core\nlayout(triangles) in;\nlayout(triangle_strip, max_vertices = 3) out;\nvoid main() { gl_Layer = uint(2); }\n",
            Stage::Geometry,
        )
        .unwrap();
        assert!(
            layer.contains("`uint`") && layer.contains("`gl_Layer`") && !layer.contains("Layer'"),
            "{layer}"
        );
    }

    #[test]
    fn the_drivers_own_rules_hold() {
        let late = refused(
            "#version 450 core\n/* a comment */\nvoid f() {}\n#extension GL_ARB_shader_viewport_layer_array : require\nvoid main() {}\n",
            Stage::Vertex,
        )
        .unwrap();
        assert!(
            late.contains("before any code") && late.contains("shader.glsl:4"),
            "{late}"
        );
        assert!(refused(
            "#version 450 core\n// comment\n/* block\n comment */\n#extension GL_ARB_shader_viewport_layer_array : require\nvoid main() { gl_Layer = 1; }\n",
            Stage::Vertex
        )
        .is_none());
        assert!(refused(
            "#version 450 compatibility\nvoid main() {}\n",
            Stage::Fragment
        )
        .unwrap()
        .contains("compatibility"));
        // Commented out after code, or inside a comment opened on a directive's line.
        assert!(refused(
            "#version 450 core\n#define N 4 /* lights\n#extension GL_ARB_shader_viewport_layer_array : require */\nout vec4 c; /* old:\n#extension GL_ARB_shader_viewport_layer_array : require\n*/\nvoid main() { c = vec4(N); }\n",
            Stage::Fragment
        )
        .is_none());
        assert!(
            refused("#version 460 core\nvoid main() {}\n", Stage::Fragment)
                .unwrap()
                .contains("does not accept this `#version`")
        );
        assert!(refused("void main() {}\n", Stage::Fragment)
            .unwrap()
            .contains("does not start with a `#version` line"));
    }

    #[test]
    fn glslang_says_the_same_from_several_threads() {
        let text: &'static str = Box::leak(
            std::fs::read_to_string(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/gl_rules/t1_macro_redefined/reflection_fragment.glsl"
            ))
            .unwrap()
            .into_boxed_str(),
        );
        let said = move || refused(text, Stage::Fragment).unwrap();
        let first = said();
        let threads: Vec<_> = (0..8)
            .map(|_| std::thread::spawn(move || (0..40).map(|_| said()).collect::<Vec<_>>()))
            .collect();
        for thread in threads {
            for other in thread.join().unwrap() {
                assert_eq!(other, first);
            }
        }
    }

    #[test]
    fn the_drivers_extension_macro_is_defined() {
        assert!(refused(
            "#version 450 core\n#ifndef GL_ARB_shader_viewport_layer_array\n#error no layer\n#endif\nvoid main() {}\n",
            Stage::Vertex
        )
        .is_none());
    }
}
