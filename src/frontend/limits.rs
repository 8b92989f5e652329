//! Input limits, checked on the raw bytes before any parser sees them.
//!
//! Mesa's own GLSL compiler hangs for tens of seconds on a 40-level macro bomb and on a
//! 1 MB line. The grader reads files it did not write, so it bounds everything a parser
//! could choke on here, cheaply and before the real work starts: size, line length,
//! bytes that are not text, bracket nesting, and how far the macros would expand.

use std::collections::HashMap;
use std::time::Duration;

/// The bounds applied to every shader file.
#[derive(Clone, Debug, PartialEq)]
pub struct InputLimits {
    pub max_file_bytes: usize,
    pub max_line_bytes: usize,
    /// Deepest nesting of `(`, `[` and `{`; parsers recurse on it.
    pub max_nesting: usize,
    /// Tokens the source may grow to once every macro is expanded.
    pub max_expanded_tokens: usize,
    /// Deepest chain of macros expanding into macros.
    pub max_macro_depth: usize,
    /// Wall time for parsing and validating one file.
    pub time_limit: Duration,
}

impl Default for InputLimits {
    fn default() -> Self {
        InputLimits {
            // The lab's largest shader is about 3 KB; a hundred times that is still a shader.
            max_file_bytes: 256 * 1024,
            max_line_bytes: 4096,
            max_nesting: 64,
            max_expanded_tokens: 200_000,
            max_macro_depth: 32,
            time_limit: Duration::from_secs(5),
        }
    }
}

/// Why a file was refused before parsing, with the byte offset it concerns where one applies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputProblem {
    pub message: String,
    pub offset: Option<usize>,
    pub note: Option<String>,
}

impl InputProblem {
    fn at(offset: usize, message: impl Into<String>) -> Self {
        InputProblem {
            message: message.into(),
            offset: Some(offset),
            note: None,
        }
    }

    fn whole_file(message: impl Into<String>) -> Self {
        InputProblem {
            message: message.into(),
            offset: None,
            note: None,
        }
    }

    fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = Some(note.into());
        self
    }
}

/// Checks the raw bytes and returns them as text. Bytes that are not UTF-8 are accepted
/// inside comments (students paste accented names there) and become spaces, which keeps
/// every byte offset, and so every line and column, where it was.
pub fn check_bytes(bytes: &[u8], limits: &InputLimits) -> Result<String, InputProblem> {
    if bytes.len() > limits.max_file_bytes {
        return Err(InputProblem::whole_file(format!(
            "the file is {} bytes; a shader may have at most {} bytes",
            bytes.len(),
            limits.max_file_bytes
        )));
    }
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(InputProblem::whole_file("the file is empty"));
    }
    // OpenGL's compiler (Mesa's and glslang alike) reads the mark as a stray character.
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        return Err(InputProblem::at(
            0,
            "the file was saved with a byte-order mark (BOM); save it as UTF-8 without BOM",
        )
        .with_note(
            "OpenGL's compiler refuses the three invisible bytes a BOM puts before `#version`",
        ));
    }
    if let Some(nul) = bytes.iter().position(|&b| b == 0) {
        return Err(
            InputProblem::at(nul, "the file contains a NUL byte").with_note(
                "this looks like a binary file, not GLSL source text; save the shader as plain text",
            ),
        );
    }
    let mut line_start = 0;
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'\n' {
            line_start = i + 1;
        } else if i - line_start >= limits.max_line_bytes {
            return Err(InputProblem::at(
                line_start,
                format!("this line is longer than {} bytes", limits.max_line_bytes),
            ));
        }
    }
    let text = text_with_comment_bytes_blanked(bytes)?;
    if text
        .chars()
        .any(|c| c.is_control() && !matches!(c, '\n' | '\r' | '\t' | '\x0c' | '\x0b'))
    {
        let offset = text
            .char_indices()
            .find(|(_, c)| c.is_control() && !matches!(c, '\n' | '\r' | '\t' | '\x0c' | '\x0b'))
            .map(|(i, _)| i)
            .unwrap_or(0);
        return Err(
            InputProblem::at(offset, "the file contains a control character")
                .with_note("this looks like a binary file, not GLSL source text"),
        );
    }
    Ok(text)
}

/// Decodes UTF-8, turning each byte of an invalid sequence into a space when it lies in a
/// comment. Outside comments an invalid byte is an error at its position.
fn text_with_comment_bytes_blanked(bytes: &[u8]) -> Result<String, InputProblem> {
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok(text.to_owned());
    }
    let comments = comment_ranges(bytes);
    let mut cleaned = bytes.to_vec();
    let mut rest = bytes;
    let mut base = 0;
    while let Err(error) = std::str::from_utf8(rest) {
        let bad_start = base + error.valid_up_to();
        let bad_len = error
            .error_len()
            .unwrap_or(rest.len() - error.valid_up_to());
        let in_comments =
            (bad_start..bad_start + bad_len).all(|o| comments.iter().any(|r| r.contains(&o)));
        if !in_comments {
            return Err(
                InputProblem::at(bad_start, "this byte is not UTF-8 text").with_note(
                    "save the shader as UTF-8; other encodings are accepted only inside comments",
                ),
            );
        }
        cleaned[bad_start..bad_start + bad_len].fill(b' ');
        base = bad_start + bad_len;
        rest = &bytes[base..];
    }
    Ok(String::from_utf8(cleaned).expect("every invalid byte was replaced by a space"))
}

/// The bytes as text for showing a problem: every byte that is not UTF-8 text, and every
/// NUL, becomes one `?`, so byte offsets stay where they were.
pub fn text_keeping_offsets(bytes: &[u8]) -> String {
    let mut cleaned: Vec<u8> = bytes
        .iter()
        .map(|&b| if b == 0 { b'?' } else { b })
        .collect();
    let mut base = 0;
    while let Err(error) = std::str::from_utf8(&cleaned[base..]) {
        let bad_start = base + error.valid_up_to();
        let bad_len = error.error_len().unwrap_or(cleaned.len() - bad_start);
        cleaned[bad_start..bad_start + bad_len].fill(b'?');
        base = bad_start + bad_len;
    }
    String::from_utf8(cleaned).expect("every invalid byte was replaced")
}

/// Byte ranges of `//` and `/* */` comments, found without decoding the text.
fn comment_ranges(bytes: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut ranges = Vec::new();
    let mut i = 0;
    while i + 1 < bytes.len() {
        match (bytes[i], bytes[i + 1]) {
            (b'/', b'/') => {
                let end = bytes[i..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(bytes.len(), |p| i + p);
                ranges.push(i..end);
                i = end;
            }
            (b'/', b'*') => {
                let end = bytes[i + 2..]
                    .windows(2)
                    .position(|w| w == b"*/")
                    .map_or(bytes.len(), |p| i + 2 + p + 2);
                ranges.push(i..end);
                i = end;
            }
            _ => i += 1,
        }
    }
    ranges
}

/// A token for the cheap pre-scan: enough to follow brackets and macros, nothing more.
#[derive(Clone, Debug, PartialEq, Eq)]
struct ScanToken<'a> {
    text: &'a str,
    offset: usize,
}

/// One line of the pre-scan: either a preprocessor directive or ordinary source tokens.
struct ScanLine<'a> {
    directive: bool,
    tokens: Vec<ScanToken<'a>>,
}

fn scan_lines(text: &str) -> Vec<ScanLine<'_>> {
    let bytes = text.as_bytes();
    let mut lines = Vec::new();
    let mut current = ScanLine {
        directive: false,
        tokens: Vec::new(),
    };
    let mut at_line_start = true;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\\' && bytes.get(i + 1) == Some(&b'\n') {
            i += 2;
            continue;
        }
        if b == b'\n' {
            lines.push(std::mem::replace(
                &mut current,
                ScanLine {
                    directive: false,
                    tokens: Vec::new(),
                },
            ));
            at_line_start = true;
            i += 1;
            continue;
        }
        if b.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if b == b'/' && bytes.get(i + 1) == Some(&b'/') {
            i = bytes[i..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(bytes.len(), |p| i + p);
            continue;
        }
        if b == b'/' && bytes.get(i + 1) == Some(&b'*') {
            i = bytes[i + 2..]
                .windows(2)
                .position(|w| w == b"*/")
                .map_or(bytes.len(), |p| i + 2 + p + 2);
            continue;
        }
        if at_line_start && b == b'#' {
            current.directive = true;
        }
        at_line_start = false;
        let start = i;
        if b.is_ascii_alphanumeric() || b == b'_' || b >= 0x80 {
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_' || bytes[i] >= 0x80)
            {
                i += 1;
            }
        } else {
            i += 1;
        }
        // Stay on character boundaries even for odd bytes in identifiers.
        while !text.is_char_boundary(i) {
            i += 1;
        }
        current.tokens.push(ScanToken {
            text: &text[start..i],
            offset: start,
        });
    }
    lines.push(current);
    lines
}

struct MacroDefinition<'a> {
    parameters: Option<Vec<&'a str>>,
    body: Vec<ScanToken<'a>>,
}

/// Checks bracket nesting and the size of the macro expansion without expanding anything
/// beyond the budget.
pub fn check_structure(text: &str, limits: &InputLimits) -> Result<(), InputProblem> {
    let lines = scan_lines(text);
    let mut definitions: HashMap<&str, MacroDefinition<'_>> = HashMap::new();
    let mut source: Vec<ScanToken<'_>> = Vec::new();
    for line in &lines {
        if !line.directive {
            source.extend(line.tokens.iter().cloned());
            continue;
        }
        let words: Vec<&str> = line.tokens.iter().map(|t| t.text).collect();
        if words.get(1) == Some(&"define") {
            if let Some(name) = line.tokens.get(2) {
                let function_like = line
                    .tokens
                    .get(3)
                    .is_some_and(|t| t.text == "(" && t.offset == name.offset + name.text.len());
                let (parameters, body_start) = if function_like {
                    let close = line.tokens[3..]
                        .iter()
                        .position(|t| t.text == ")")
                        .map_or(line.tokens.len(), |p| 3 + p);
                    let parameters = line.tokens[4..close.min(line.tokens.len())]
                        .iter()
                        .map(|t| t.text)
                        .filter(|t| *t != ",")
                        .collect();
                    (Some(parameters), close + 1)
                } else {
                    (None, 3)
                };
                let body = line.tokens.get(body_start..).unwrap_or(&[]).to_vec();
                definitions.insert(name.text, MacroDefinition { parameters, body });
            }
        }
    }

    let mut depth = 0usize;
    for token in &source {
        match token.text {
            "(" | "[" | "{" => {
                depth += 1;
                if depth > limits.max_nesting {
                    return Err(InputProblem::at(
                        token.offset,
                        format!(
                            "brackets are nested more than {} deep here",
                            limits.max_nesting
                        ),
                    ));
                }
            }
            ")" | "]" | "}" => depth = depth.saturating_sub(1),
            _ => {}
        }
    }

    let mut expansion = Expansion {
        definitions: &definitions,
        budget: limits.max_expanded_tokens,
        max_depth: limits.max_macro_depth,
        disabled: Vec::new(),
    };
    let texts: Vec<&str> = source.iter().map(|t| t.text).collect();
    expansion.expand(&texts, 0).map(drop).map_err(|failure| {
        let offset = source
            .iter()
            .find(|t| t.text == failure.macro_name)
            .map(|t| t.offset)
            .unwrap_or(0);
        let message = match failure.kind {
            ExpansionFailure::TooLarge => format!(
                "macro `{}` expands to more than {} tokens",
                failure.macro_name, limits.max_expanded_tokens
            ),
            ExpansionFailure::TooDeep => format!(
                "macro `{}` expands through more than {} levels of macros",
                failure.macro_name, limits.max_macro_depth
            ),
        };
        InputProblem::at(offset, message)
            .with_note("the grader bounds macro expansion so that no file can make it hang")
    })
}

#[derive(Clone, Copy, Debug)]
enum ExpansionFailure {
    TooLarge,
    TooDeep,
}

struct Failure<'a> {
    kind: ExpansionFailure,
    macro_name: &'a str,
}

struct Expansion<'d, 'a> {
    definitions: &'d HashMap<&'a str, MacroDefinition<'a>>,
    budget: usize,
    max_depth: usize,
    disabled: Vec<&'a str>,
}

impl<'a> Expansion<'_, 'a> {
    /// Expands `tokens` as the preprocessor would (arguments first, then the body rescanned
    /// with the macro disabled), counting every token produced, intermediate ones included,
    /// against the budget: the work is bounded by the budget however the macros are built.
    fn expand(&mut self, tokens: &[&'a str], depth: usize) -> Result<Vec<&'a str>, Failure<'a>> {
        let mut out = Vec::new();
        let mut i = 0;
        while i < tokens.len() {
            let token = tokens[i];
            i += 1;
            let definition = match self.definitions.get(token) {
                Some(d) if !self.disabled.contains(&token) => d,
                _ => {
                    self.spend(token)?;
                    out.push(token);
                    continue;
                }
            };
            if depth >= self.max_depth {
                return Err(Failure {
                    kind: ExpansionFailure::TooDeep,
                    macro_name: token,
                });
            }
            let replacement: Vec<&'a str> = match &definition.parameters {
                None => definition.body.iter().map(|t| t.text).collect(),
                Some(parameters) => {
                    if tokens.get(i) != Some(&"(") {
                        self.spend(token)?;
                        out.push(token);
                        continue;
                    }
                    let (arguments, next) = split_arguments(tokens, i);
                    i = next;
                    let expanded = arguments
                        .iter()
                        .map(|a| self.expand(a, depth + 1))
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(|mut failure| {
                            if depth == 0 {
                                failure.macro_name = token;
                            }
                            failure
                        })?;
                    let mut replacement = Vec::new();
                    for body_token in &definition.body {
                        match parameters.iter().position(|p| *p == body_token.text) {
                            Some(index) => {
                                let argument = expanded.get(index).map_or(&[][..], |a| &a[..]);
                                for t in argument {
                                    self.spend(token)?;
                                    replacement.push(*t);
                                }
                            }
                            None => replacement.push(body_token.text),
                        }
                    }
                    replacement
                }
            };
            self.disabled.push(token);
            let result = self.expand(&replacement, depth + 1);
            self.disabled.pop();
            let expanded = result.map_err(|mut failure| {
                if depth == 0 {
                    failure.macro_name = token;
                }
                failure
            })?;
            out.extend(expanded);
        }
        Ok(out)
    }

    fn spend(&mut self, token: &'a str) -> Result<(), Failure<'a>> {
        if self.budget == 0 {
            return Err(Failure {
                kind: ExpansionFailure::TooLarge,
                macro_name: token,
            });
        }
        self.budget -= 1;
        Ok(())
    }
}

/// Splits `NAME ( a , b )` arguments starting at the `(` at `open`; returns the arguments
/// and the index after the closing parenthesis.
fn split_arguments<'a>(tokens: &[&'a str], open: usize) -> (Vec<Vec<&'a str>>, usize) {
    let mut arguments = vec![Vec::new()];
    let mut depth = 0usize;
    let mut i = open;
    while i < tokens.len() {
        let token = tokens[i];
        i += 1;
        match token {
            "(" => {
                depth += 1;
                if depth == 1 {
                    continue;
                }
            }
            ")" => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            "," if depth == 1 => {
                arguments.push(Vec::new());
                continue;
            }
            _ => {}
        }
        if let Some(last) = arguments.last_mut() {
            last.push(token);
        }
    }
    (arguments, i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bomb(levels: usize) -> String {
        let mut text = String::from("#version 450 core\n#define A0 x x\n");
        for level in 1..=levels {
            text.push_str(&format!("#define A{level} A{} A{}\n", level - 1, level - 1));
        }
        text.push_str(&format!("void main() {{ A{levels}; }}\n"));
        text
    }

    #[test]
    fn a_macro_bomb_is_refused_quickly() {
        let started = std::time::Instant::now();
        let problem = check_structure(&bomb(40), &InputLimits::default()).unwrap_err();
        assert!(
            problem.message.contains("macro `A40` expands"),
            "{problem:?}"
        );
        let problem = check_structure(&bomb(20), &InputLimits::default()).unwrap_err();
        assert!(
            problem.message.contains("expands to more than"),
            "{problem:?}"
        );
        assert!(started.elapsed() < Duration::from_secs(1));
    }

    #[test]
    fn a_function_like_macro_bomb_is_refused() {
        let mut text = String::from("#define D(x) x x\nvoid main() { ");
        text.push_str(&"D(".repeat(30));
        text.push('y');
        text.push_str(&")".repeat(30));
        text.push_str("; }\n");
        let problem = check_structure(&text, &InputLimits::default()).unwrap_err();
        assert!(problem.message.contains("D"), "{problem:?}");
    }

    #[test]
    fn ordinary_macros_pass() {
        let text =
            "#define FACES 6\n#define SQ(x) ((x) * (x))\nvoid main() { int n = SQ(FACES); }\n";
        check_structure(text, &InputLimits::default()).unwrap();
        check_structure(&bomb(5), &InputLimits::default()).unwrap();
    }

    #[test]
    fn deep_nesting_is_refused() {
        let text = format!(
            "void main() {{ float x = {}1.0{}; }}",
            "(".repeat(100),
            ")".repeat(100)
        );
        let problem = check_structure(&text, &InputLimits::default()).unwrap_err();
        assert!(problem.message.contains("nested"));
    }

    #[test]
    fn raw_byte_checks() {
        let limits = InputLimits::default();
        assert!(check_bytes(b"", &limits)
            .unwrap_err()
            .message
            .contains("empty"));
        assert!(check_bytes(b"  \n\t", &limits)
            .unwrap_err()
            .message
            .contains("empty"));
        assert!(check_bytes(b"void\0main", &limits)
            .unwrap_err()
            .message
            .contains("NUL"));
        let long_line = vec![b'a'; 1 << 20];
        assert!(check_bytes(&long_line, &limits).is_err());
        let long_line = vec![b'a'; 8192];
        assert!(check_bytes(&long_line, &limits)
            .unwrap_err()
            .message
            .contains("longer"));
        // Latin-1 in a comment is accepted and blanked, keeping offsets.
        let text = check_bytes(b"// Ji\xf8\xed\nvoid main() {}", &limits).unwrap();
        assert_eq!(text.len(), 22);
        assert!(text.starts_with("// Ji  \n"));
        // Outside a comment it is refused at its position.
        let problem = check_bytes(b"void m\xe9in() {}", &limits).unwrap_err();
        assert_eq!(problem.offset, Some(6));
    }
}
