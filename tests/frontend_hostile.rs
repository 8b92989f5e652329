//! Bad input never hangs or crashes the front end.

use std::time::{Duration, Instant};

use proptest::prelude::*;
use shadergrade::frontend::{self, FrontendError, InputLimits, Stage};

fn validate_bytes(bytes: &[u8], stage: Stage) -> Result<frontend::CompiledShader, FrontendError> {
    let limits = InputLimits::default();
    let file = frontend::source_from_bytes("test_shader.glsl".into(), bytes, &limits)?;
    frontend::validate_source(file, stage, &limits)
}

fn first_message(result: Result<frontend::CompiledShader, FrontendError>) -> String {
    match result {
        Err(FrontendError::Invalid(d)) => d.items[0].message.clone(),
        Err(other) => panic!("expected a student error, got {other}"),
        Ok(_) => panic!("expected an error"),
    }
}

fn macro_bomb(levels: usize) -> String {
    let mut text = String::from("#version 450 core\nout vec4 c;\n#define A0 1.0\n");
    for level in 1..=levels {
        text.push_str(&format!(
            "#define A{level} A{} + A{}\n",
            level - 1,
            level - 1
        ));
    }
    text.push_str(&format!("void main() {{ c = vec4(A{levels}); }}\n"));
    text
}

#[test]
fn a_forty_level_macro_bomb_is_refused_fast() {
    // Mesa's GLSL compiler spends over 20 s on this file.
    let started = Instant::now();
    let message = first_message(validate_bytes(macro_bomb(40).as_bytes(), Stage::Fragment));
    assert!(message.contains("macro `A40` expands"), "{message}");
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "{:?}",
        started.elapsed()
    );
    // Twenty levels stay within the depth bound but would expand to a million tokens.
    let message = first_message(validate_bytes(macro_bomb(20).as_bytes(), Stage::Fragment));
    assert!(
        message.contains("expands to more than 200000 tokens"),
        "{message}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn a_one_megabyte_line_is_refused_fast() {
    let mut text = b"#version 450 core\nvoid main() { float x = 1.0".to_vec();
    text.extend(
        std::iter::repeat_n(b'+', 1 << 20)
            .flat_map(|_| *b"+1.0")
            .take(1 << 20),
    );
    text.extend_from_slice(b"; }\n");
    let started = Instant::now();
    let message = first_message(validate_bytes(&text, Stage::Fragment));
    assert!(message.contains("bytes"), "{message}");
    assert!(started.elapsed() < Duration::from_secs(1));
}

#[test]
fn a_long_expression_within_limits_does_not_overflow_the_stack() {
    // 200 KB of `+1.0` on 50-term lines: within every limit, deep for a recursive parser.
    let mut text = String::from(
        "#version 450 core\nlayout(location = 0) out vec4 c;\nvoid main() { float x = 1.0\n",
    );
    for _ in 0..1000 {
        text.push_str(&"+1.0".repeat(50));
        text.push('\n');
    }
    text.push_str("; c = vec4(x); }\n");
    match validate_bytes(text.as_bytes(), Stage::Fragment) {
        Ok(_) | Err(FrontendError::Invalid(_)) | Err(FrontendError::TimedOut { .. }) => {}
        Err(other) => panic!("{other}"),
    }
}

#[test]
fn include_is_refused_without_reading_anything() {
    let text = "#version 450 core\n#include \"/etc/passwd\"\nvoid main() {}\n";
    let message = first_message(validate_bytes(text.as_bytes(), Stage::Fragment));
    assert!(message.contains("include"), "{message}");
}

#[test]
fn empty_binary_and_non_utf8_files() {
    assert!(first_message(validate_bytes(b"", Stage::Fragment)).contains("empty"));
    assert!(first_message(validate_bytes(
        b"\x7fELF\x02\x01\x01\0\0\0",
        Stage::Fragment
    ))
    .contains("NUL"));
    assert!(first_message(validate_bytes(
        b"#version 450 core\nvoid m\xe9in() {}\n",
        Stage::Fragment
    ))
    .contains("UTF-8"));
    // Latin-1 in a comment is fine.
    validate_bytes(
        b"#version 450 core\n// autor: Ji\xf8\xed\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n",
        Stage::Fragment,
    )
    .unwrap();
}

const REFLECTION: &str = include_str!("../reference_shaders/reflection_fragment.glsl");
const GEOMETRY: &str = include_str!("../reference_shaders/texture_to_cube_geometry.glsl");

fn assert_graceful(result: Result<frontend::CompiledShader, FrontendError>) {
    if let Err(FrontendError::Internal { message, .. }) = &result {
        assert!(
            !message.contains("panicked"),
            "the front end panicked: {message}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        assert_graceful(validate_bytes(&bytes, Stage::Fragment));
    }

    #[test]
    fn mutated_lab_shaders_never_panic(
        which in 0usize..2,
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
        cut in any::<prop::sample::Index>(),
    ) {
        let (text, stage) = [(REFLECTION, Stage::Fragment), (GEOMETRY, Stage::Geometry)][which];
        let mut bytes = text.as_bytes().to_vec();
        for (index, byte) in edits {
            let at = index.index(bytes.len());
            // Mostly printable characters that matter to GLSL, sometimes anything.
            const GLSL_PUNCTUATION: &[u8] = b"(){}[];,.=+-*/<>!&|#\n \"_aZ09";
            bytes[at] = if byte < 200 { GLSL_PUNCTUATION[usize::from(byte) % GLSL_PUNCTUATION.len()] } else { byte };
        }
        if cut.index(4) == 0 {
            bytes.truncate(cut.index(bytes.len().max(1)));
        }
        assert_graceful(validate_bytes(&bytes, stage));
    }
}
