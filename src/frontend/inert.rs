//! Words that change nothing the grader measures, blanked out of a shader that OpenGL has
//! accepted before the grader's own parser and naga read it: `invariant` and `precise`
//! (they only forbid optimisations that could change a value in its last bits),
//! precision qualifiers and `precision` statements (no effect in desktop GLSL), `smooth`
//! (the default interpolation), the identity swizzle `.xyzw`, and
//! stream 0 written out (`layout(stream = 0)`, `EmitStreamVertex(0)`,
//! `EndStreamPrimitive(0)`: without transform feedback stream 0 is the only stream, and
//! the same as `EmitVertex()` and `EndPrimitive()`), `column_major` in a layout (the
//! default), and `const` on a function parameter (it only forbids writes, which OpenGL's
//! compiler has already checked).
//!
//! Every edit keeps the text's length and line breaks, so every byte offset, and so every
//! line and column of a later diagnostic, stays where the student wrote it.

use std::ops::Range;

use super::lexer::{tokens, Kind, Token};

/// The text with every inert word blanked, or `None` when there is none.
pub fn blank_inert(text: &str) -> Option<String> {
    let tokens = tokens(text);
    let word = |t: &Token| (t.kind == Kind::Word).then(|| &text[t.range.clone()]);
    let punct = |t: Option<&Token>, c: &str| {
        t.is_some_and(|t| t.kind == Kind::Punct && &text[t.range.clone()] == c)
    };
    // (range, replacement); a replacement shorter than its range is padded with spaces.
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    let mut i = 0;
    let (mut braces, mut parens) = (0i32, 0i32);
    while i < tokens.len() {
        let t = &tokens[i];
        match &text[t.range.clone()] {
            "{" => braces += 1,
            "}" => braces -= 1,
            "(" => parens += 1,
            ")" => parens -= 1,
            _ => {}
        }
        match word(t) {
            // A parameter of a function prototype: `void f(const in vec3 p)`.
            Some("const") if braces == 0 && parens > 0 => {
                edits.push((t.range.clone(), String::new()))
            }
            Some("precision") => {
                // `precision highp float;` as a whole.
                let end = (i..tokens.len()).find(|&j| punct(tokens.get(j), ";"));
                if let Some(end) = end {
                    edits.push((t.range.start..tokens[end].range.end, String::new()));
                    i = end + 1;
                    continue;
                }
            }
            Some("invariant") => {
                // `invariant gl_Position;` redeclares; `invariant out vec4 x;` qualifies.
                // A redeclaration names variables, one word between commas; a declaration
                // has a type and a name, two words in a row.
                let redeclaration = (i + 1..tokens.len())
                    .take_while(|&j| word(&tokens[j]).is_some() || punct(tokens.get(j), ","))
                    .last()
                    .filter(|&j| punct(tokens.get(j + 1), ";"))
                    .filter(|&j| {
                        (i + 1..=j).all(|k| (k - i) % 2 == 1 || punct(tokens.get(k), ","))
                            && (i + 1..=j).all(|k| (k - i) % 2 == 0 || word(&tokens[k]).is_some())
                    });
                match redeclaration {
                    Some(j) if word(&tokens[j]).is_some() => {
                        edits.push((t.range.start..tokens[j + 1].range.end, String::new()));
                        i = j + 2;
                        continue;
                    }
                    _ => edits.push((t.range.clone(), String::new())),
                }
            }
            // `smooth` is the default interpolation; written out, naga reads it as another
            // sampling than the unqualified output of the previous stage.
            Some("precise" | "highp" | "mediump" | "lowp" | "smooth") => {
                edits.push((t.range.clone(), String::new()))
            }
            Some(name @ ("EmitStreamVertex" | "EndStreamPrimitive")) => {
                let stream_zero = punct(tokens.get(i + 1), "(")
                    && tokens
                        .get(i + 2)
                        .is_some_and(|z| matches!(&text[z.range.clone()], "0" | "0u" | "0U"))
                    && punct(tokens.get(i + 3), ")");
                if stream_zero {
                    let plain = if name == "EmitStreamVertex" {
                        "EmitVertex()"
                    } else {
                        "EndPrimitive()"
                    };
                    edits.push((t.range.start..tokens[i + 3].range.end, plain.to_owned()));
                    i += 4;
                    continue;
                }
            }
            // `.xyzw` (or `.rgba`, `.stpq`) of a vec4 is the vec4 itself; naga cannot store
            // through it (`r[2].xyzw = v`).
            Some("xyzw" | "rgba" | "stpq") if i > 0 && punct(tokens.get(i - 1), ".") => {
                edits.push((tokens[i - 1].range.start..t.range.end, String::new()));
            }
            Some("layout") if punct(tokens.get(i + 1), "(") => {
                if let Some((edit, next)) = layout_without_inert_entries(text, &tokens, i) {
                    edits.push(edit);
                    i = next;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    if edits.is_empty() {
        return None;
    }
    let mut out = text.to_owned();
    for (range, replacement) in edits.into_iter().rev() {
        let original = &text[range.clone()];
        // Keep the line breaks of what is replaced (a statement may span lines).
        let mut padded = replacement;
        // One space per byte: the text keeps its length whatever the characters.
        for c in original.chars().skip(padded.chars().count()) {
            match c {
                '\n' | '\r' => padded.push(c),
                _ => padded.push_str(&" ".repeat(c.len_utf8())),
            }
        }
        if padded.len() == original.len() {
            out.replace_range(range, &padded);
        }
    }
    Some(out)
}

/// `layout(stream = 0, column_major, ...)` without its inert entries: the whole qualifier
/// blanked when nothing else is in it, and a declaration of nothing but it
/// (`layout(stream = 0) out;`) blanked too. Returns the edit and the index of the token
/// after it.
fn layout_without_inert_entries(
    text: &str,
    tokens: &[Token],
    at: usize,
) -> Option<((Range<usize>, String), usize)> {
    let close = (at + 2..tokens.len()).find(|&j| &text[tokens[j].range.clone()] == ")")?;
    let inner = &tokens[at + 2..close];
    let mut entries: Vec<&[Token]> = inner.split(|t| &text[t.range.clone()] == ",").collect();
    let before = entries.len();
    entries.retain(|entry| {
        let words: Vec<&str> = entry.iter().map(|t| &text[t.range.clone()]).collect();
        words != ["stream", "=", "0"] && words != ["column_major"]
    });
    if entries.len() == before {
        return None;
    }
    let start = tokens[at].range.start;
    if entries.is_empty() {
        // `layout(stream = 0) out;` declares nothing else.
        let words: Vec<&str> = tokens[close + 1..]
            .iter()
            .take(2)
            .map(|t| &text[t.range.clone()])
            .collect();
        if words == ["out", ";"] || words == ["uniform", ";"] {
            return Some((
                (start..tokens[close + 2].range.end, String::new()),
                close + 3,
            ));
        }
        return Some(((start..tokens[close].range.end, String::new()), close + 1));
    }
    let kept: Vec<String> = entries
        .iter()
        .map(|entry| {
            let first = entry.first().map_or(0, |t| t.range.start);
            let last = entry.last().map_or(0, |t| t.range.end);
            text[first..last].to_owned()
        })
        .collect();
    let replacement = format!("layout({})", kept.join(", "));
    Some(((start..tokens[close].range.end, replacement), close + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blanked(text: &str) -> String {
        let out = blank_inert(text).unwrap_or_else(|| text.to_owned());
        assert_eq!(out.len(), text.len(), "{text:?}");
        out.split_whitespace().collect::<Vec<_>>().join(" ")
    }

    #[test]
    fn inert_words_are_blanked_in_place() {
        assert_eq!(
            blanked("precision highp float;\nvoid main() {}"),
            "void main() {}"
        );
        assert_eq!(
            blanked("layout(location = 0) invariant out highp vec4 c;"),
            "layout(location = 0) out vec4 c;"
        );
        assert_eq!(
            blanked("invariant gl_Position;\nout vec4 x;"),
            "out vec4 x;"
        );
        assert_eq!(blanked("precise vec4 p = a * b;"), "vec4 p = a * b;");
        assert_eq!(blanked("smooth in vec3 n;"), "in vec3 n;");
        assert_eq!(blanked("r[2].xyzw = v.xyzw;"), "r[2] = v ;");
        assert_eq!(
            blanked("// highp in a comment\nfloat x;"),
            "// highp in a comment float x;"
        );
        assert_eq!(
            blanked("EmitStreamVertex(0); EndStreamPrimitive(0);"),
            "EmitVertex() ; EndPrimitive() ;"
        );
        assert_eq!(
            blanked("layout(stream = 0) out;\nvoid main() {}"),
            "void main() {}"
        );
        assert_eq!(
            blanked("layout(stream = 0) out Data { vec3 n; } d;"),
            "out Data { vec3 n; } d;"
        );
        assert_eq!(
            blanked("layout(triangle_strip, stream = 0, max_vertices = 3) out;"),
            "layout(triangle_strip, max_vertices = 3) out;"
        );
    }

    #[test]
    fn const_parameters_and_column_major_are_blanked() {
        assert_eq!(
            blanked("void f(const in vec3 p, in const int n) { const float k = 1.0; }"),
            "void f( in vec3 p, in int n) { const float k = 1.0; }"
        );
        assert_eq!(
            blanked("layout(std140, binding = 2, column_major) uniform B { mat4 m; };"),
            "layout(std140, binding = 2) uniform B { mat4 m; };"
        );
        assert!(
            blank_inert("const int N = 3;\nlayout(row_major) uniform B { mat4 m; };").is_none()
        );
    }

    #[test]
    fn other_streams_and_plain_text_are_left_alone() {
        assert!(blank_inert("EmitStreamVertex(1);").is_none());
        assert!(blank_inert("layout(stream = 1) out;").is_none());
        assert!(blank_inert("#define P highp\nvoid main() {}").is_none());
        assert!(blank_inert("float highpass;").is_none());
    }

    #[test]
    fn line_breaks_stay() {
        let text = "precision\r\n highp float;\nvoid main() {}";
        let out = blank_inert(text).unwrap();
        assert_eq!(out.matches('\n').count(), text.matches('\n').count());
        assert!(out.contains("\r\n"));
    }
}
