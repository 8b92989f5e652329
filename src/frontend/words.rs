//! glslang's messages said in GLSL's words and the lab's: built-in names as the student
//! writes them (`gl_Layer`, not `Layer`), types without glslang's storage words
//! (`temp`, `global`), and a hint where the lab's students often go wrong.

use std::ops::Range;

use super::gl_rules::{LogMessage, StageText};
use super::source::SourceFile;
use super::stage::Stage;

/// What the lab's OpenGL 4.5 driver accepts as a version line.
pub const VERSION_HINT: &str =
    "the lab's OpenGL 4.5 (core profile) accepts `#version` up to 450; the lab's shaders start with `#version 450 core`";

/// A message ready for a diagnostic.
#[derive(Clone, Debug, Default)]
pub struct Said {
    pub message: String,
    pub label: String,
    pub notes: Vec<String>,
    pub range: Option<Range<usize>>,
}

/// glslang's names of the built-ins, and what the student writes.
const BUILTINS: [(&str, &str); 14] = [
    ("Layer", "gl_Layer"),
    ("Position", "gl_Position"),
    ("PointSize", "gl_PointSize"),
    ("ClipDistance", "gl_ClipDistance"),
    ("InstanceId", "gl_InstanceID"),
    ("InstanceIndex", "gl_InstanceID"),
    ("VertexId", "gl_VertexID"),
    ("VertexIndex", "gl_VertexID"),
    ("InvocationID", "gl_InvocationID"),
    ("PrimitiveID", "gl_PrimitiveIDIn"),
    ("FragCoord", "gl_FragCoord"),
    ("FragDepth", "gl_FragDepth"),
    ("FrontFacing", "gl_FrontFacing"),
    ("ViewportIndex", "gl_ViewportIndex"),
];

/// Rewrites glslang's type strings (`' temp uint'`, `' out int Layer'`) as GLSL types.
pub fn plain_types(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find('\'') {
        let Some(len) = rest[start + 1..].find('\'') else {
            break;
        };
        out.push_str(&rest[..start]);
        let inner = &rest[start + 1..start + 1 + len];
        out.push_str(&plain_type(inner));
        rest = &rest[start + len + 2..];
    }
    out.push_str(rest);
    out
}

fn plain_type(inner: &str) -> String {
    // `layout( stream=0) out int Layer`: the layout says nothing the student wrote.
    let mut without_layout = String::new();
    let mut rest = inner;
    while let Some(start) = rest.find("layout(") {
        without_layout.push_str(&rest[..start]);
        rest = rest[start..].split_once(')').map_or("", |(_, after)| after);
    }
    without_layout.push_str(rest);
    let inner = without_layout.as_str();
    const STORAGE: [&str; 14] = [
        "temp",
        "global",
        "const",
        "(constant)",
        "in",
        "out",
        "inout",
        "uniform",
        "smooth",
        "flat",
        "noperspective",
        "highp",
        "mediump",
        "lowp",
    ];
    let words: Vec<&str> = inner.split_whitespace().collect();
    let mut kept: Vec<String> = Vec::new();
    let mut builtin = None;
    for word in &words {
        if STORAGE.contains(word) {
            continue;
        }
        if let Some((_, gl)) = BUILTINS.iter().find(|(name, _)| name == word) {
            builtin = Some(*gl);
            continue;
        }
        kept.push(word.to_string());
    }
    let ty = glsl_type_name(&kept.join(" "));
    match builtin {
        Some(name) if !ty.is_empty() => format!("`{name}` (an `{ty}`)"),
        Some(name) => format!("`{name}`"),
        // Nothing but qualifiers (`'const'`, `'out'`): they are what the message is about.
        None if ty.is_empty() => format!("`{}`", inner.trim()),
        None => format!("`{ty}`"),
    }
}

/// glslang's type descriptions as GLSL writes them: `3-component vector of float` is a
/// `vec3`, `4X4 matrix of float` a `mat4`.
fn glsl_type_name(described: &str) -> String {
    let prefix = |scalar: &str| match scalar {
        "float" => Some(""),
        "int" => Some("i"),
        "uint" => Some("u"),
        "bool" => Some("b"),
        "double" => Some("d"),
        _ => None,
    };
    if let Some((n, scalar)) = described.split_once("-component vector of ") {
        if let (Ok(n), Some(p)) = (n.trim().parse::<u32>(), prefix(scalar.trim())) {
            return format!("{p}vec{n}");
        }
    }
    if let Some((size, scalar)) = described.split_once(" matrix of ") {
        if let Some((c, r)) = size.trim().split_once('X') {
            let p = if scalar.trim() == "double" { "d" } else { "" };
            return if c == r {
                format!("{p}mat{c}")
            } else {
                format!("{p}mat{c}x{r}")
            };
        }
    }
    described.to_owned()
}

/// A compile message of one stage.
pub fn compile_message(message: &LogMessage, stage: Stage) -> Said {
    let token = message.token.trim();
    let text = plain_types(&message.text);
    let mut notes = Vec::new();
    let message_text = match text.as_str() {
        "undeclared identifier" if is_builtin(token) => {
            notes.extend(builtin_home(token));
            format!("`{token}` does not exist in a {stage} shader")
        }
        "undeclared identifier" => format!("`{token}` is not declared"),
        _ if token == "assign" && text.starts_with("l-value required") => {
            // `l-value required "fs_normal" (can't modify shader input)`
            let name = text.split('"').nth(1).unwrap_or(token);
            let what = text
                .rsplit_once('(')
                .map(|(_, w)| {
                    w.trim_end_matches(')')
                        .trim_start_matches("can't modify ")
                        .to_owned()
                })
                .unwrap_or_default();
            let what = if what.starts_with("a ") || what.is_empty() {
                what
            } else {
                format!("a {what}")
            };
            format!("cannot assign to `{name}`: it is {what}, which a shader only reads")
        }
        _ if (token == "assign" || token == "=") && text.starts_with("cannot convert from ") => {
            let (from, to) = text["cannot convert from ".len()..]
                .split_once(" to ")
                .unwrap_or((&text, ""));
            let scalar =
                |t: &str| ["`int`", "`uint`", "`float`", "`bool`", "`double`"].contains(&t.trim());
            if scalar(from) && scalar(to) {
                notes.push("GLSL converts implicitly only from int and uint to float (and to double); write the conversion, e.g. `int(x)`".into());
            }
            format!("cannot assign {from} to {to}")
        }
        "redefinition" => format!("`{token}` is declared twice"),
        "no matching overloaded function found" if is_builtin(token) => {
            notes.extend(builtin_home(token));
            format!("`{token}` does not exist in a {stage} shader")
        }
        "no matching overloaded function found" => {
            format!("no function `{token}` takes these arguments")
        }
        _ if token == "filename-based #line" => {
            notes.push("OpenGL's `#line` takes a line number and, optionally, a source-string number: `#line 5` or `#line 5 0` (GLSL 4.50, section 3.3); a file name needs GL_ARB_shading_language_include".into());
            "`#line` with a file name is not GLSL".to_owned()
        }
        _ if text.starts_with("required extension not requested") => {
            let extension = message
                .details
                .first()
                .map(|d| d.trim().to_owned())
                .unwrap_or_default();
            if extension.is_empty() {
                format!("`{token}` needs an extension the shader does not enable")
            } else {
                notes.push(format!(
                    "add `#extension {extension} : require` right after `#version`"
                ));
                format!(
                    "`{token}` needs the extension `{extension}`, which the shader does not enable"
                )
            }
        }
        _ if text.starts_with("redeclaration only allowed for") && text.ends_with("gl_Layer") => {
            notes.push("a built-in output is written where it is needed, never declared (only `gl_PerVertex` may be redeclared, as a block)".into());
            "`gl_Layer` is built in: it may not be declared".to_owned()
        }
        "not supported in this stage: fragment" if token == "output block" => {
            "an `out` block is not allowed in a fragment shader".to_owned()
        }
        _ if token.is_empty() => text.clone(),
        _ => format!("`{token}`: {text}"),
    };
    Said {
        message: message_text,
        label: String::new(),
        notes,
        range: None,
    }
}

fn is_builtin(token: &str) -> bool {
    token.starts_with("gl_")
        || [
            "EmitVertex",
            "EndPrimitive",
            "EmitStreamVertex",
            "EndStreamPrimitive",
        ]
        .contains(&token)
}

/// Where a built-in a stage lacks belongs, as a note.
fn builtin_home(token: &str) -> Option<String> {
    let home = match token {
        "gl_InstanceID" | "gl_VertexID" => {
            "it is an input of the vertex shader; pass it on to the next stage as an output"
        }
        "gl_InvocationID" | "gl_PrimitiveIDIn" | "EmitVertex" | "EndPrimitive"
        | "EmitStreamVertex" | "EndStreamPrimitive" | "gl_in" => {
            "it belongs to the geometry shader"
        }
        "gl_Layer" => {
            "a vertex shader writes it only with `#extension GL_ARB_shader_viewport_layer_array : require`; it is an output of the geometry shader"
        }
        _ => return None,
    };
    Some(home.to_owned())
}

/// Where a message is better pointed at than glslang's own position: the declaration a
/// message names, the member of a nameless block that clashes, the `#if` an `#endif` is
/// missing for.
pub fn better_range(file: &SourceFile, message: &LogMessage) -> Option<Range<usize>> {
    let text = &message.text;
    if let Some(name) = text
        .strip_prefix("inconsistent input primitive for array size of ")
        .or_else(|| text.strip_prefix("type must be an array: "))
    {
        return declaration_of(file, name.trim(), 0);
    }
    if text.starts_with("nameless block contains a member that already has a name at global scope")
    {
        return clashing_member(file, message.line?);
    }
    if text == "missing #endif" {
        return unclosed_if(file);
    }
    if text.starts_with("block redeclaration has extra members") {
        return extra_member(file, message.line?);
    }
    let line = file.line_range(message.line?)?;
    let column = message.column?;
    let at = line.start + byte_column(&file.text[line.clone()], column);
    let token = message.token.trim();
    if ["max_vertices", "invocations"].contains(&token) {
        // The qualifier with its value: `max_vertices = 1100`.
        let start = at + file.text[at..line.end].find(token)?;
        let after = &file.text[start + token.len()..line.end];
        let value = after.trim_start().strip_prefix('=')?;
        let value_start = line.end - value.len();
        let value_end = value_start + value.find([',', ')']).unwrap_or(value.len());
        return Some(start..file.text[..value_end].trim_end().len());
    }
    if text.starts_with("syntax error") {
        // glslang's column is the unexpected token's last character.
        return Some(word_around(&file.text, at));
    }
    if (token == "assign" || token == "=") && text.starts_with("cannot convert") {
        // The value that cannot be stored: the right-hand side.
        let from = at + file.text[at..].find('=')? + 1;
        let from = from + (file.text[from..].len() - file.text[from..].trim_start().len());
        let end = from + file.text[from..].find(';')?;
        return Some(from..end.max(from + 1));
    }
    if text.starts_with("wrong operand types") {
        // The whole operation: the operands on both sides of the operator.
        let left = previous_word(&file.text, at);
        let right = word_around(
            &file.text,
            next_word_start(&file.text, at + token.len().max(1)),
        );
        return Some(left.start..right.end.max(left.end));
    }
    if text.starts_with("no such field in structure") {
        let field = word_around(&file.text, at);
        let object = previous_word(&file.text, field.start);
        return Some(object.start.min(field.start)..field.end);
    }
    None
}

/// glslang's 1-based column, which counts bytes, as a byte offset into `line` on a
/// character boundary (a Czech comment earlier on the line has two-byte letters).
pub fn byte_column(line: &str, column: usize) -> usize {
    let mut at = column.saturating_sub(1).min(line.len());
    while !line.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The identifier or number that contains `at` (or the one character there).
fn word_around(text: &str, at: usize) -> Range<usize> {
    let bytes = text.as_bytes();
    let mut at = at.min(bytes.len().saturating_sub(1));
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    if !bytes.get(at).copied().is_some_and(is_word_byte) {
        let end = text[at..].chars().next().map_or(at, |c| at + c.len_utf8());
        return at..end;
    }
    let mut start = at;
    while start > 0 && is_word_byte(bytes[start - 1]) {
        start -= 1;
    }
    let mut end = at;
    while end < bytes.len() && is_word_byte(bytes[end]) {
        end += 1;
    }
    start..end
}

/// The word before `at`, across spaces, `.` and `[...]`.
fn previous_word(text: &str, at: usize) -> Range<usize> {
    let bytes = text.as_bytes();
    let mut i = at;
    while i > 0 && (bytes[i - 1] == b' ' || bytes[i - 1] == b'\t' || bytes[i - 1] == b'.') {
        i -= 1;
    }
    if i == 0 || !is_word_byte(bytes[i - 1]) {
        return at..at;
    }
    word_around(text, i - 1)
}

fn next_word_start(text: &str, from: usize) -> usize {
    let mut from = from.min(text.len());
    while !text.is_char_boundary(from) {
        from += 1;
    }
    from + (text[from..].len() - text[from..].trim_start_matches([' ', '\t']).len())
}

/// Where `name` is declared: the first line after `from` that names it as a word and is
/// not a use in an expression (a crude but sufficient test for global declarations).
pub fn declaration_of(file: &SourceFile, name: &str, from: usize) -> Option<Range<usize>> {
    word_positions(&file.text, name)
        .into_iter()
        .find(|&at| at >= from)
        .map(|at| at..at + name.len())
}

fn word_positions(text: &str, name: &str) -> Vec<usize> {
    super::source::word_offsets(text, name)
}

/// The member of the nameless block declared at `line` whose name a global declaration
/// also takes.
fn clashing_member(file: &SourceFile, line: usize) -> Option<Range<usize>> {
    let start = file.line_range(line)?.start;
    let open = start + file.text[start..].find('{')?;
    let close = open + file.text[open..].find('}')?;
    let body = &file.text[open + 1..close];
    for member in body.split(';') {
        let Some(name) = member
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .rfind(|w| !w.is_empty())
        else {
            continue;
        };
        // Declared elsewhere at global scope: on a line that starts a declaration.
        let elsewhere = word_positions(&file.text, name)
            .into_iter()
            .filter(|&at| at < open || at > close)
            .any(|at| {
                let line_start = file.text[..at].rfind('\n').map_or(0, |i| i + 1);
                let first = file.text[line_start..]
                    .split_whitespace()
                    .next()
                    .unwrap_or("");
                ["in", "out", "uniform", "layout(", "const", "flat"]
                    .iter()
                    .any(|w| first == *w || first.starts_with("layout"))
            });
        if elsewhere {
            let offset = open + 1 + (member.as_ptr() as usize - body.as_ptr() as usize);
            let in_member = member.rfind(name)?;
            return Some(offset + in_member..offset + in_member + name.len());
        }
    }
    None
}

/// The first member of the `gl_PerVertex` redeclared from `line` on that is not one of the
/// block's built-in members (glslang points at the block's name).
fn extra_member(file: &SourceFile, line: usize) -> Option<Range<usize>> {
    const BUILT_IN: [&str; 4] = [
        "gl_Position",
        "gl_PointSize",
        "gl_ClipDistance",
        "gl_CullDistance",
    ];
    let start = file.line_range(line)?.start;
    let tokens = super::lexer::tokens(&file.text);
    let text = |t: &super::lexer::Token| &file.text[t.range.clone()];
    let mut body = tokens
        .iter()
        .skip_while(|t| t.range.start < start)
        .skip_while(|t| text(t) != "{")
        .skip(1)
        .take_while(|t| text(t) != "}");
    let mut name = None;
    // The member's name is its last word outside brackets (`float gl_ClipDistance[N];`).
    let mut depth = 0usize;
    for token in body.by_ref() {
        match (token.kind, text(token)) {
            (_, "[") => depth += 1,
            (_, "]") => depth = depth.saturating_sub(1),
            (super::lexer::Kind::Word, _) if depth == 0 => name = Some(token.range.clone()),
            (_, ";") => match name.take() {
                Some(member) if !BUILT_IN.contains(&&file.text[member.clone()]) => {
                    return Some(member)
                }
                _ => {}
            },
            _ => {}
        }
    }
    None
}

/// The last `#if`, `#ifdef` or `#ifndef` that no `#endif` closes.
fn unclosed_if(file: &SourceFile) -> Option<Range<usize>> {
    let mut open: Vec<Range<usize>> = Vec::new();
    for line in 1..=file.text.lines().count() {
        let range = file.line_range(line)?;
        match super::lexer::directive_name(&file.text[range.clone()]) {
            Some("if" | "ifdef" | "ifndef") => open.push(range),
            Some("endif") => {
                open.pop();
            }
            _ => {}
        }
    }
    open.pop()
}

/// The function a link message about recursion names, from glslang's mangled names
/// (`bounce(vf3;vf3;i1; calling bounce(vf3;vf3;i1;`).
fn recursive_function(message: &LogMessage) -> Option<String> {
    message
        .details
        .iter()
        .find_map(|d| d.split_once('(').map(|(name, _)| name.trim().to_owned()))
        .filter(|name| !name.is_empty())
}

/// A link message, put on the student's file.
pub fn link_message(
    message: &LogMessage,
    stages: &[StageText<'_>],
    student: &StageText<'_>,
) -> Said {
    let names: Vec<String> = stages
        .iter()
        .map(|s| {
            let name = std::path::Path::new(&s.file.name)
                .file_name()
                .map_or(s.file.name.clone(), |n| n.to_string_lossy().into_owned());
            let whose = if s.student {
                "yours"
            } else {
                "the framework's"
            };
            format!("{name} ({} shader, {whose})", s.stage)
        })
        .collect();
    if message.text.contains("Recursion detected") {
        if let Some(function) = recursive_function(message) {
            // The call inside the function, else its definition.
            let places = word_positions(&student.file.text, &function);
            let definition = places
                .get(1)
                .or(places.first())
                .map(|&at| at..at + function.len());
            return Said {
                message: format!("`{function}` calls itself: GLSL does not allow recursion"),
                label: String::new(),
                notes: vec!["GLSL 4.50, section 6.1: recursion is not allowed, not even static recursion; write it as a loop".into()],
                range: definition,
            };
        }
    }
    let mut notes = vec![format!("the program links: {}", names.join(", "))];
    notes.extend(message.details.iter().map(|d| plain_types(d)));
    Said {
        message: format!(
            "OpenGL does not link the program: {}",
            plain_types(&message.text)
        ),
        label: String::new(),
        notes,
        range: None,
    }
}
