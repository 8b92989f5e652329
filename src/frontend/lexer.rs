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
}
