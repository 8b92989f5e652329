//! A small GLSL lexer for the checks that read tokens rather than the AST: identifiers,
//! numbers and punctuation outside comments, and the preprocessor directives, each with
//! its byte range. A comment opened on a directive's line or after code runs on as GLSL
//! says, so nothing inside one is taken for code or for a directive.

use std::ops::Range;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Word,
    Number,
    Punct,
}

#[derive(Clone, Debug)]
pub struct Token {
    pub kind: Kind,
    pub range: Range<usize>,
}

/// The tokens of `text` outside comments and preprocessor lines.
pub fn tokens(text: &str) -> Vec<Token> {
    scan(text).0
}

/// The byte ranges of the preprocessor directives (from `#` to the end of the line), outside
/// comments.
pub fn directives(text: &str) -> Vec<Range<usize>> {
    scan(text).1
}

/// The name of the directive a line holds (`version` for `  # version 450`, the empty
/// word for a null directive `#`); None where the line is not a directive. One reading of a
/// directive's name for every check that looks at lines.
pub fn directive_name(line: &str) -> Option<&str> {
    let rest = line.trim_start().strip_prefix('#')?.trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    Some(&rest[..end])
}

/// The words of a directive's text (as [`directives`] gives it), after its `#`.
pub fn directive_words(directive: &str) -> Vec<&str> {
    directive
        .trim_start_matches(|c: char| c == '#' || c.is_whitespace())
        .split_whitespace()
        .collect()
}

/// One open conditional: whether its current branch is taken, and whether one was.
struct Branch {
    taken: Option<bool>,
    any: Option<bool>,
}

/// Whether the directives of `open` conditionals are active: false where one branch is
/// not taken, whatever the others are; else None where one is unknown.
fn active(open: &[Branch]) -> Option<bool> {
    if open.iter().any(|b| b.taken == Some(false)) {
        return Some(false);
    }
    open.iter().try_fold(true, |all, b| Some(all && b.taken?))
}

/// A conditional's value where it can be told without a preprocessor: `#if 0`, `#if 1`,
/// `#ifdef` and `#ifndef` of a name the file defined (or never did) before.
fn condition(words: &[&str], defined: &[String], unknown: &[String]) -> Option<bool> {
    // The implementation defines names of its own (`GL_core_profile`, `__VERSION__`, an
    // extension's `GL_ARB_...`): whether one is defined is not the file's to say.
    let predefined = |name: &str| name.starts_with("GL_") || name.starts_with("__");
    let is_defined = |name: &str| {
        (!predefined(name) && !unknown.iter().any(|u| u == name))
            .then(|| defined.iter().any(|d| d == name))
    };
    match words {
        [_, "0"] => Some(false),
        [_, "1"] => Some(true),
        ["ifdef", name] => is_defined(name),
        ["ifndef", name] => is_defined(name).map(|d| !d),
        _ => None,
    }
}

/// Each directive with whether the preprocessor reads it: false inside a block it skips
/// (`#if 0`, the `#else` of `#if 1`, `#ifdef` of a name never defined, ...), None where
/// that cannot be told here (an expression, or a name defined in such a block). A
/// conditional directive itself is as active as the block around it.
pub fn directive_activity(text: &str) -> Vec<(Range<usize>, Option<bool>)> {
    let (mut defined, mut unknown): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    let mut open: Vec<Branch> = Vec::new();
    let mut out = Vec::new();
    for range in directives(text) {
        let words = directive_words(&text[range.clone()]);
        let name = |word: &str| word.split('(').next().unwrap_or(word).to_owned();
        let activity = match words.first().copied() {
            Some("if" | "ifdef" | "ifndef") => {
                let around = active(&open);
                let taken = condition(&words, &defined, &unknown);
                open.push(Branch { taken, any: taken });
                around
            }
            Some(word @ ("elif" | "else")) => {
                let around = active(&open[..open.len().saturating_sub(1)]);
                let this = if word == "else" {
                    Some(true)
                } else {
                    condition(&words, &defined, &unknown)
                };
                if let Some(branch) = open.last_mut() {
                    branch.taken = match branch.any {
                        Some(true) => Some(false),
                        Some(false) => this,
                        None => None,
                    };
                    branch.any = branch.any.zip(this).map(|(a, t)| a || t);
                }
                around
            }
            Some("endif") => {
                open.pop();
                active(&open)
            }
            _ => {
                let here = active(&open);
                match (here, words.as_slice()) {
                    (Some(true), ["define", n, ..]) => defined.push(name(n)),
                    (Some(true), ["undef", n]) => defined.retain(|d| *d != name(n)),
                    (None, ["define" | "undef", n, ..]) => unknown.push(name(n)),
                    _ => {}
                }
                here
            }
        };
        out.push((range, activity));
    }
    out
}

fn scan(text: &str) -> (Vec<Token>, Vec<Range<usize>>) {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut directives = Vec::new();
    let mut i = 0;
    let mut line_start = true;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\n' {
            line_start = true;
            i += 1;
            continue;
        }
        if b.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if line_start && b == b'#' {
            // A directive runs to the end of its line, continuations included; a block
            // comment opened on it runs on past the line, as comments do.
            let start = i;
            while i < bytes.len() && bytes[i] != b'\n' {
                if bytes[i] == b'\\' && bytes.get(i + 1) == Some(&b'\n') {
                    i += 1;
                } else if bytes[i] == b'\\' && bytes.get(i + 1) == Some(&b'\r') {
                    i += 2;
                } else if bytes[i] == b'/' && bytes.get(i + 1) == Some(&b'/') {
                    while i < bytes.len() && bytes[i] != b'\n' {
                        i += 1;
                    }
                    break;
                } else if bytes[i] == b'/' && bytes.get(i + 1) == Some(&b'*') {
                    i += 2;
                    while i < bytes.len() && !(bytes[i] == b'*' && bytes.get(i + 1) == Some(&b'/'))
                    {
                        i += 1;
                    }
                    i = (i + 1).min(bytes.len());
                }
                i += 1;
            }
            let end = text[start..i.min(bytes.len())].trim_end().len() + start;
            directives.push(start..end);
            continue;
        }
        line_start = false;
        if b == b'/' && bytes.get(i + 1) == Some(&b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if b == b'/' && bytes.get(i + 1) == Some(&b'*') {
            i += 2;
            while i < bytes.len() && !(bytes[i] == b'*' && bytes.get(i + 1) == Some(&b'/')) {
                i += 1;
            }
            i = (i + 2).min(bytes.len());
            continue;
        }
        let start = i;
        let kind = if b.is_ascii_alphabetic() || b == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            Kind::Word
        } else if b.is_ascii_digit() {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'.') {
                i += 1;
            }
            Kind::Number
        } else {
            // One character (a multi-byte one is never part of GLSL outside comments).
            i += text[i..].chars().next().map_or(1, char::len_utf8);
            Kind::Punct
        };
        out.push(Token {
            kind,
            range: start..i,
        });
    }
    (out, directives)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_hide_code_and_directives() {
        let text = "#version 450 core\n#define N 4 /* lights\n #extension X : require */\nout vec4 c; /* old:\n#extension Y : require\n*/\n";
        let words: Vec<&str> = tokens(text)
            .iter()
            .map(|t| &text[t.range.clone()])
            .collect();
        assert_eq!(words, ["out", "vec4", "c", ";"]);
        let directives: Vec<&str> = directives(text).iter().map(|r| &text[r.clone()]).collect();
        assert_eq!(directives.len(), 2, "{directives:?}");
        assert!(directives[0].starts_with("#version"));
        assert!(directives[1].starts_with("#define N 4"));
    }

    #[test]
    fn skipped_blocks_are_told_apart_from_unknown_ones() {
        let text = "#version 450 core\n#define A\n#if 0\n#extension X : require\n#else\n#line 10\n#endif\n#ifdef A\n#pragma a\n#endif\n#ifndef A\n#pragma b\n#endif\n#if N > 2\n#define B\n#endif\n#ifdef B\n#pragma c\n#endif\n";
        let activity: Vec<(&str, Option<bool>)> = directive_activity(text)
            .into_iter()
            .map(|(range, active)| (text[range].trim_end(), active))
            .collect();
        let of = |directive: &str| {
            activity
                .iter()
                .find(|(d, _)| *d == directive)
                .map(|(_, a)| *a)
                .unwrap()
        };
        assert_eq!(of("#extension X : require"), Some(false));
        assert_eq!(of("#line 10"), Some(true));
        assert_eq!(of("#pragma a"), Some(true));
        assert_eq!(of("#pragma b"), Some(false));
        // Inside a condition that needs the preprocessor, and what it may have defined.
        assert_eq!(of("#define B"), None);
        assert_eq!(of("#pragma c"), None);
        // The implementation's own names, and a skipped block inside an unknown one.
        let text = "#ifdef GL_ARB_shader_viewport_layer_array\n#pragma d\n#endif\n#if N\n#if 0\n#pragma e\n#endif\n#endif\n";
        let activity: Vec<Option<bool>> = directive_activity(text)
            .into_iter()
            .filter(|(range, _)| text[range.clone()].starts_with("#pragma"))
            .map(|(_, active)| active)
            .collect();
        assert_eq!(activity, [None, Some(false)]);
    }
}
