//! Diagnostics on the student's own file, rendered codespan-style like naga's own.

use std::ops::Range;

use codespan_reporting::diagnostic::{Diagnostic as Codespan, Label as CodespanLabel};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, termcolor};

use super::source::SourceFile;
use super::splice::{Mapped, Spliced};

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    Error,
    Warning,
}

/// A labelled range of the original file.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Label {
    pub range: Range<usize>,
    pub message: String,
    pub primary: bool,
}

/// One problem in one file.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Diagnostic {
    pub severity: Severity,
    pub message: String,
    pub labels: Vec<Label>,
    pub notes: Vec<String>,
}

impl Diagnostic {
    pub fn error(message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            labels: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn with_primary(mut self, range: Range<usize>, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            range,
            message: message.into(),
            primary: true,
        });
        self
    }

    pub fn with_secondary(mut self, range: Range<usize>, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            range,
            message: message.into(),
            primary: false,
        });
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// The first primary label's range.
    pub fn primary_range(&self) -> Option<Range<usize>> {
        self.labels
            .iter()
            .find(|l| l.primary)
            .map(|l| l.range.clone())
    }
}

/// A file's diagnostics together with the file, so they can be rendered on its lines.
#[derive(Clone, Debug)]
pub struct Diagnostics {
    pub file: SourceFile,
    pub items: Vec<Diagnostic>,
}

/// Where a diagnostic points, as 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

impl Diagnostics {
    /// Line and column of each diagnostic's primary label.
    pub fn positions(&self) -> Vec<Option<Position>> {
        self.items
            .iter()
            .map(|d| {
                d.primary_range().map(|r| {
                    let (line, column) = self.file.line_col(r.start);
                    Position { line, column }
                })
            })
            .collect()
    }

    /// One line per diagnostic, `FILE:LINE:COL: error: MESSAGE` (the form of gcc's messages,
    /// which VS Code's `$gcc` problem matcher and vim's quickfix read); a diagnostic that
    /// points nowhere is `FILE: error: MESSAGE`.
    pub fn render_short(&self) -> String {
        let mut out = String::new();
        for (item, position) in self.items.iter().zip(self.positions()) {
            let place = match position {
                Some(Position { line, column }) => format!("{}:{line}:{column}", self.file.name),
                None => self.file.name.clone(),
            };
            let severity = match item.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            out.push_str(&format!("{place}: {severity}: {}\n", item.message));
        }
        out
    }

    /// One JSON object per diagnostic (for tools): the file, the primary position, the
    /// severity, the message, every label with its position, and the notes.
    pub fn to_json(&self) -> Vec<serde_json::Value> {
        self.items
            .iter()
            .zip(self.positions())
            .map(|(item, position)| {
                let labels: Vec<serde_json::Value> = item
                    .labels
                    .iter()
                    .map(|label| {
                        let (line, column) = self.file.line_col(label.range.start);
                        serde_json::json!({
                            "line": line, "column": column, "message": label.message,
                            "primary": label.primary,
                        })
                    })
                    .collect();
                serde_json::json!({
                    "reason": "diagnostic",
                    "file": self.file.name,
                    "line": position.map(|p| p.line),
                    "column": position.map(|p| p.column),
                    "severity": item.severity,
                    "message": item.message,
                    "labels": labels,
                    "notes": item.notes,
                })
            })
            .collect()
    }

    /// Renders every diagnostic as codespan does (`┌─ file.glsl:12:5` with the line shown).
    pub fn render(&self, color: bool) -> String {
        let files = SimpleFile::new(self.file.name.as_str(), self.file.text.as_str());
        let config = term::Config::default();
        let mut buffer = if color {
            termcolor::Buffer::ansi()
        } else {
            termcolor::Buffer::no_color()
        };
        for item in &self.items {
            let severity = match item.severity {
                Severity::Error => Codespan::error(),
                Severity::Warning => Codespan::warning(),
            };
            let text_len = self.file.text.len();
            let labels = item
                .labels
                .iter()
                .map(|l| {
                    let start = l.range.start.min(text_len);
                    let end = l.range.end.clamp(start, text_len);
                    let label = if l.primary {
                        CodespanLabel::primary((), start..end)
                    } else {
                        CodespanLabel::secondary((), start..end)
                    };
                    label.with_message(l.message.clone())
                })
                .collect();
            let diagnostic = severity
                .with_message(item.message.clone())
                .with_labels(labels)
                .with_notes(item.notes.clone());
            // Rendering into memory cannot fail; a failure would only lose the picture.
            let _ = term::emit_to_write_style(&mut buffer, &config, &files, &diagnostic);
        }
        String::from_utf8_lossy(buffer.as_slice()).into_owned()
    }
}

/// The original snippet a naga message's `[N]` handle stands for, for readable messages.
fn snippet(file: &SourceFile, range: &Range<usize>) -> Option<String> {
    let text = file.slice(range.clone()).trim();
    (!text.is_empty() && text.len() <= 100 && !text.contains('\n')).then(|| text.to_owned())
}

/// Where naga's diagnostic landed.
pub enum Translated {
    /// On the student's code.
    Student(Diagnostic),
    /// Entirely in generated code: a bug in the grader.
    Internal(String),
}

/// Turns one naga error (message, spans in the generated text, notes) into a diagnostic on
/// the original file. naga names expressions by arena handles (`[2]`); those are replaced
/// by the student's own code where the span shows it.
pub fn translate(
    file: &SourceFile,
    spliced: &Spliced,
    message: &str,
    spans: &[(Range<usize>, String)],
    notes: &[String],
) -> Translated {
    let mut labels = Vec::new();
    let mut handles: Vec<(String, String)> = Vec::new();
    let mut function_note = None;
    let mut synthetic_only = !spans.is_empty();
    for (range, label) in spans {
        let mapped = spliced.to_original(range.clone());
        let Mapped::Original(original) = mapped else {
            continue;
        };
        synthetic_only = false;
        if let Some(handle) = label.strip_prefix("naga::ir::Expression ") {
            if let Some(text) = snippet(file, &original) {
                handles.push((handle.to_owned(), format!("`{text}`")));
            }
            labels.push(Label {
                range: original,
                message: String::new(),
                primary: labels.is_empty(),
            });
        } else if label.starts_with("naga::ir::Function") {
            function_note = Some(original);
        } else {
            labels.push(Label {
                range: original,
                message: label.clone(),
                primary: labels.is_empty(),
            });
        }
    }
    // A label after the function's start is the student's expression; one before it is a
    // global declaration the expression refers to. The expression is what needs fixing.
    if let Some(function) = &function_note {
        if let Some(inside) = labels.iter().position(|l| l.range.start >= function.start) {
            for (i, label) in labels.iter_mut().enumerate() {
                label.primary = i == inside;
            }
            let primary = labels.remove(inside);
            labels.insert(0, primary);
        }
    }
    if labels.is_empty() {
        if let Some(range) = function_note.clone() {
            labels.push(Label {
                range,
                message: String::new(),
                primary: true,
            });
        }
    }
    // The most specific message is the last in naga's chain of causes.
    let mut chain: Vec<String> = std::iter::once(message.to_owned())
        .chain(notes.iter().cloned())
        .collect();
    let specific = chain.pop().unwrap_or_default();
    let readable = |text: &str| {
        let mut text = readable_types(text);
        for (handle, snippet) in &handles {
            text = text.replace(handle, snippet);
        }
        without_internal_names(&unnamed_handles(&rephrase(&text)))
    };
    let message = readable(&specific);
    // naga spans a store's target (a global's declaration) but not the stored value; the
    // student's mistake is the assignment, so point at it when the text shows one.
    let inside_function = |range: &Range<usize>| {
        function_note
            .as_ref()
            .is_some_and(|f| range.start >= f.start)
    };
    if !labels.iter().any(|l| inside_function(&l.range)) {
        if let Some(target) = message
            .split("stored in `")
            .nth(1)
            .and_then(|rest| rest.split('`').next())
            .filter(|name| !name.is_empty())
        {
            if let Some(at) = function_note
                .as_ref()
                .and_then(|f| find_assignment(&file.text, target, f.start))
            {
                for label in &mut labels {
                    label.primary = false;
                }
                labels.insert(
                    0,
                    Label {
                        range: at..at + target.len(),
                        message: "assigned here".into(),
                        primary: true,
                    },
                );
            }
        }
    }
    let mut diagnostic = Diagnostic::error(message);
    diagnostic.labels = labels;
    diagnostic.notes = chain.iter().map(|n| readable(n)).collect();
    if synthetic_only || diagnostic.labels.is_empty() && !spans.is_empty() {
        return Translated::Internal(readable(&specific));
    }
    Translated::Student(diagnostic)
}

/// naga prints types in its IR's debug form; students read GLSL.
fn readable_types(text: &str) -> String {
    let mut text = text.to_owned();
    // Every form below names a scalar.
    if !text.contains("Scalar") {
        return text;
    }
    let scalars = [
        ("Bool", 1, "bool", "bvec"),
        ("Sint", 4, "int", "ivec"),
        ("Uint", 4, "uint", "uvec"),
        ("Float", 4, "float", "vec"),
        ("Float", 8, "double", "dvec"),
        ("AbstractInt", 8, "int", "ivec"),
        ("AbstractFloat", 8, "float", "vec"),
    ];
    let sizes = [("Bi", 2), ("Tri", 3), ("Quad", 4)];
    for (kind, width, scalar, vector) in scalars {
        let inner = format!("Scalar {{ kind: {kind}, width: {width} }}");
        for (columns_name, columns) in sizes {
            for (rows_name, rows) in sizes {
                let matrix = format!(
                    "Matrix {{ columns: {columns_name}, rows: {rows_name}, scalar: {inner} }}"
                );
                let glsl = if columns == rows {
                    format!("mat{columns}")
                } else {
                    format!("mat{columns}x{rows}")
                };
                text = text.replace(&matrix, &glsl);
            }
        }
        for (size_name, size) in sizes {
            text = text.replace(
                &format!("Vector {{ size: {size_name}, scalar: {inner} }}"),
                &format!("{vector}{size}"),
            );
        }
        text = text.replace(&format!("Scalar({inner})"), scalar);
    }
    text
}

/// The grader's own names (`_sg_student_main`, `_sg_gl_Layer`) as the student wrote them.
fn without_internal_names(text: &str) -> String {
    text.replace("_sg_student_main", "main")
        .replace("_sg_gl_", "gl_")
        .replace("_sg_EmitVertex", "EmitVertex")
        .replace("_sg_EndPrimitive", "EndPrimitive")
}

/// Rewords naga messages that would mislead a student.
fn rephrase(text: &str) -> String {
    // naga reports a built-in called with arguments no overload takes as an unknown function.
    if let Some(name) = text
        .strip_prefix("Unknown function '")
        .and_then(|r| r.strip_suffix('\''))
    {
        if GLSL_BUILTINS.contains(&name) {
            return format!("no overload of the built-in `{name}` takes these arguments");
        }
        return format!("unknown function `{name}`, or no overload of it takes these arguments");
    }
    if let Some(rest) = text.strip_prefix("Function [") {
        if let (Some(open), true) = (rest.find('\''), rest.ends_with("' is invalid")) {
            let name = &rest[open + 1..rest.len() - "' is invalid".len()];
            return format!("in function `{name}`");
        }
    }
    text.to_owned()
}

/// GLSL built-in functions the lab's shaders call; a "not found" on one of them means the
/// arguments are wrong, not the name.
const GLSL_BUILTINS: &[&str] = &[
    "abs",
    "acos",
    "all",
    "any",
    "asin",
    "atan",
    "ceil",
    "clamp",
    "cos",
    "cross",
    "degrees",
    "determinant",
    "distance",
    "dot",
    "equal",
    "exp",
    "exp2",
    "faceforward",
    "floor",
    "fract",
    "greaterThan",
    "inverse",
    "inversesqrt",
    "length",
    "lessThan",
    "log",
    "log2",
    "matrixCompMult",
    "max",
    "min",
    "mix",
    "mod",
    "normalize",
    "not",
    "notEqual",
    "outerProduct",
    "pow",
    "radians",
    "reflect",
    "refract",
    "round",
    "sign",
    "sin",
    "smoothstep",
    "sqrt",
    "step",
    "tan",
    "texelFetch",
    "texture",
    "textureGrad",
    "textureLod",
    "textureOffset",
    "textureProj",
    "textureSize",
    "transpose",
    "trunc",
];

/// `[14] (of type bool)` where no snippet names handle 14 reads as `a bool`.
fn unnamed_handles(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        let after = &rest[open + 1..];
        let digits = after.chars().take_while(|c| c.is_ascii_digit()).count();
        let tail = &after[digits..];
        if digits > 0 {
            if let Some(typed) = tail.strip_prefix("] (of type ") {
                if let Some(close) = typed.find(')') {
                    out.push_str(&rest[..open]);
                    out.push_str(&format!("a `{}`", &typed[..close]));
                    rest = &typed[close + 1..];
                    continue;
                }
            }
        }
        if digits > 0 && tail.starts_with(']') {
            // A handle no snippet names: say what it is rather than print an arena index.
            out.push_str(&rest[..open]);
            out.push_str("this value");
            rest = &tail[1..];
            continue;
        }
        out.push_str(&rest[..open + 1]);
        rest = after;
    }
    out.push_str(rest);
    out
}

/// The first `name = ...` (not `==`) at or after `from`, as a byte offset of `name`.
fn find_assignment(text: &str, name: &str, from: usize) -> Option<usize> {
    let mut search = from.min(text.len());
    while let Some(found) = text[search..].find(name) {
        let at = search + found;
        let before = text[..at].chars().next_back();
        let after = text[at + name.len()..].trim_start();
        let is_word = |c: char| c.is_alphanumeric() || c == '_';
        if !before.is_some_and(is_word)
            && !after.starts_with(is_word)
            && after.starts_with('=')
            && !after.starts_with("==")
        {
            return Some(at);
        }
        search = at + name.len();
    }
    None
}
