//! Parsing the original text with glsl-lang, which reads GLSL 4.6 (geometry-shader layouts
//! included) and keeps byte spans through the preprocessor.

use glsl_lang::ast::TranslationUnit;
use glsl_lang::parse::IntoParseBuilderExt;

/// A syntax error, at a byte range of the original text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntaxError {
    pub message: String,
    pub range: std::ops::Range<usize>,
}

/// Blanks every `#extension` line with spaces of the same length.
///
/// glsl-lang's preprocessor refuses extensions its registry does not list, and the lab
/// uses GL_ARB_shader_viewport_layer_array, which it does not. Its file-system lexer takes
/// a custom registry but panics on some errors at the end of a file; the in-memory lexer
/// does not, but always uses the default registry. The AST does not need the directives,
/// so they are blanked here and checked by [`super::declarations::find_extensions`].
/// Offsets do not move, so every span still points into the original text.
fn without_extension_directives(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let is_extension = super::lexer::directive_name(line) == Some("extension");
        if is_extension {
            for c in line.chars() {
                if c == '\n' || c == '\r' {
                    out.push(c);
                } else {
                    out.extend(std::iter::repeat_n(' ', c.len_utf8()));
                }
            }
        } else {
            out.push_str(line);
        }
    }
    debug_assert_eq!(out.len(), text.len());
    out
}

/// Parses a whole translation unit. `#include` is refused by glsl-lang's in-memory
/// preprocessor without reading anything.
pub fn parse(text: &str) -> Result<TranslationUnit, SyntaxError> {
    let cleaned = without_extension_directives(text);
    let result = cleaned.as_str().builder::<TranslationUnit>().parse();
    match result {
        Ok((unit, _context, _lexer)) => Ok(unit),
        Err(error) => {
            let range = error.pos();
            let (start, end) = (usize::from(range.start()), usize::from(range.end()));
            Err(SyntaxError {
                message: describe(error.inner()),
                range: start..end.max(start),
            })
        }
    }
}

/// Turns glsl-lang's error into a sentence a student can act on.
fn describe<E: lang_util::error::LexicalError>(
    kind: &lang_util::error::ParseErrorKind<E>,
) -> String {
    use lang_util::error::ParseErrorKind as Kind;
    let expected = |list: &[String]| -> String {
        let shown: Vec<&str> = list.iter().take(6).map(String::as_str).collect();
        if shown.is_empty() {
            String::new()
        } else {
            format!("; expected {}", shown.join(", "))
        }
    };
    match kind {
        Kind::InvalidToken => "invalid token".to_owned(),
        Kind::UnrecognizedEof { expected: e } => format!("unexpected end of file{}", expected(e)),
        Kind::UnrecognizedToken { token, expected: e } => {
            format!("unexpected `{}`{}", token.formatted, expected(e))
        }
        Kind::ExtraToken { token } => format!("unexpected `{}`", token.formatted),
        Kind::LexicalError { error } => error.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extension_lines_are_blanked_in_place() {
        let text = "#version 450 core\n#extension GL_ARB_shader_viewport_layer_array : require\nvoid main() {}\n";
        let cleaned = without_extension_directives(text);
        assert_eq!(cleaned.len(), text.len());
        assert_eq!(cleaned.lines().nth(1).unwrap().trim(), "");
        assert!(parse(text).is_ok());
    }
}
