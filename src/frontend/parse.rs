//! Parsing the original text with glsl-lang, which reads GLSL 4.6 (geometry-shader layouts
//! included) and keeps byte spans through the preprocessor.

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use glsl_lang::ast::TranslationUnit;
use glsl_lang::lexer::full::fs::PreprocessorExt;
use glsl_lang::parse::IntoParseBuilderExt;
use glsl_lang_pp::exts::names::ExtNameAtom;
use glsl_lang_pp::exts::{ExtensionSpec, Registry};
use glsl_lang_pp::processor::fs::{FileSystem, Processor};

/// A syntax error, at a byte range of the original text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntaxError {
    pub message: String,
    pub range: std::ops::Range<usize>,
}

/// The lab uses GL_ARB_shader_viewport_layer_array (task 5), which glsl-lang's default
/// registry does not know; the rest of its registry is kept as it is.
use super::rewrite::LAYER_EXTENSIONS as LAB_EXTENSIONS;

fn registry() -> &'static Registry {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    REGISTRY.get_or_init(|| {
        let mut registry = Registry::default();
        for name in LAB_EXTENSIONS {
            registry.add(ExtensionSpec::new(ExtNameAtom::from(name), vec![]));
        }
        registry
    })
}

/// A file system that holds nothing: `#include` is refused without reading anything,
/// because a student's shader must not reach other files on the grading machine.
struct NoFiles;

#[derive(Debug, thiserror::Error)]
#[error("#include is not supported: the grader never reads files a shader names")]
struct IncludeRefused;

impl FileSystem for NoFiles {
    type Error = IncludeRefused;

    fn canonicalize(&self, _path: &Path) -> Result<PathBuf, Self::Error> {
        Err(IncludeRefused)
    }

    fn exists(&self, _path: &Path) -> bool {
        false
    }

    fn read(&self, _path: &Path) -> Result<Cow<'_, str>, Self::Error> {
        Err(IncludeRefused)
    }
}

/// Parses a whole translation unit.
pub fn parse(text: &str) -> Result<TranslationUnit, SyntaxError> {
    let mut processor = Processor::new_with_fs(NoFiles);
    let result = processor
        .open_source(text, Path::new("."))
        .with_registry(registry())
        .builder::<TranslationUnit>()
        .parse();
    match result {
        Ok((unit, _context, _lexer)) => Ok(unit),
        Err(error) => {
            let range = error.pos();
            let (start, end) = (usize::from(range.start()), usize::from(range.end()));
            let message = describe(error.inner());
            Err(SyntaxError {
                message,
                range: start..end.max(start),
            })
        }
    }
}

/// Turns glsl-lang's error into a sentence a student can act on.
fn describe<E: lang_util::error::LexicalError>(kind: &lang_util::error::ParseErrorKind<E>) -> String {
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
        Kind::UnrecognizedEof { expected: e } => {
            format!("unexpected end of file{}", expected(e))
        }
        Kind::UnrecognizedToken { token, expected: e } => {
            format!("unexpected `{}`{}", token.formatted, expected(e))
        }
        Kind::ExtraToken { token } => format!("unexpected `{}`", token.formatted),
        Kind::LexicalError { error } => error.to_string(),
    }
}
