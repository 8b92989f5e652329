//! Habits of the code base that a test holds, as rust-analyzer's tidy tests do: no
//! function outside tests longer than a reader can hold in their head.

use std::path::{Path, PathBuf};

/// The longest a function may be, in lines from `fn` to its closing brace.
const MAX_FUNCTION_LINES: usize = 150;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, files: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

/// The text with comments and the insides of string and character literals blanked out
/// (newlines kept), so that braces count as code only.
fn code_only(text: &str) -> Vec<char> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = chars.clone();
    let blank = |out: &mut Vec<char>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != '\n' {
                *c = ' ';
            }
        }
    };
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut i = 0;
    while i < chars.len() {
        let next = chars.get(i + 1).copied();
        let start = i;
        match chars[i] {
            '/' if next == Some('/') => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
                blank(&mut out, start, i);
                continue;
            }
            '/' if next == Some('*') => {
                let mut depth = 0;
                while i < chars.len() {
                    if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                        depth += 1;
                        i += 2;
                    } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
                blank(&mut out, start, i);
                continue;
            }
            'r' if (i == 0 || !ident(chars[i - 1]) || chars[i - 1] == 'b')
                && matches!(next, Some('"' | '#')) =>
            {
                let mut j = i + 1;
                let mut hashes = 0;
                while chars.get(j) == Some(&'#') {
                    hashes += 1;
                    j += 1;
                }
                if chars.get(j) == Some(&'"') {
                    j += 1;
                    loop {
                        if j >= chars.len() {
                            break;
                        }
                        if chars[j] == '"' && (1..=hashes).all(|k| chars.get(j + k) == Some(&'#')) {
                            j += 1 + hashes;
                            break;
                        }
                        j += 1;
                    }
                    blank(&mut out, start, j);
                    i = j;
                    continue;
                }
            }
            '"' => {
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    i += if chars[i] == '\\' { 2 } else { 1 };
                }
                i += 1;
                blank(&mut out, start, i.min(chars.len()));
                continue;
            }
            '\'' => {
                // A character literal ('{', '\n', '\u{7b}'), else a lifetime or a label.
                let end = if next == Some('\\') {
                    (i + 2..chars.len()).find(|&j| chars[j] == '\'')
                } else if chars.get(i + 2) == Some(&'\'') {
                    Some(i + 2)
                } else {
                    None
                };
                if let Some(end) = end {
                    blank(&mut out, start, end + 1);
                    i = end + 1;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// Where the block opened at `open` closes.
fn closing(code: &[char], open: usize) -> usize {
    let mut depth = 0;
    for (i, &c) in code.iter().enumerate().skip(open) {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return i;
                }
            }
            _ => {}
        }
    }
    code.len() - 1
}

fn word_at(code: &[char], i: usize, word: &str) -> bool {
    let ident = |c: &char| c.is_alphanumeric() || *c == '_';
    starts_at(code, i, word)
        && (i == 0 || !ident(&code[i - 1]))
        && !code.get(i + word.len()).is_some_and(ident)
}

/// Every function outside `#[cfg(test)]` modules: (name, first line, lines).
fn functions(text: &str) -> Vec<(String, usize, usize)> {
    let code = code_only(text);
    let line_of = |at: usize| code[..at].iter().filter(|&&c| c == '\n').count() + 1;
    let mut found = Vec::new();
    let mut i = 0;
    while i < code.len() {
        if starts_at(&code, i, "#[cfg(test)]") {
            // Skip the item it marks: up to its block's end, or its `;`.
            let next = (i..code.len()).find(|&j| code[j] == '{' || code[j] == ';');
            i = match next {
                Some(j) if code[j] == '{' => closing(&code, j) + 1,
                Some(j) => j + 1,
                None => code.len(),
            };
            continue;
        }
        if word_at(&code, i, "fn") {
            let mut j = i + 2;
            while j < code.len() && code[j].is_whitespace() {
                j += 1;
            }
            let name: String = code[j..]
                .iter()
                .take_while(|c| c.is_alphanumeric() || **c == '_')
                .collect();
            if !name.is_empty() {
                if let Some(open) = (j..code.len()).find(|&k| code[k] == '{' || code[k] == ';') {
                    if code[open] == '{' {
                        let close = closing(&code, open);
                        found.push((name, line_of(i), line_of(close) - line_of(i) + 1));
                    }
                }
            }
        }
        i += 1;
    }
    found
}

fn starts_at(code: &[char], i: usize, text: &str) -> bool {
    text.chars()
        .enumerate()
        .all(|(k, c)| code.get(i + k) == Some(&c))
}

#[test]
fn the_counter_sees_code_only() {
    let text = "fn a() {\n    let s = \"{{{\";\n    let c = '{';\n    // {\n    let r = r#\"}\"#;\n}\n\n#[cfg(test)]\nmod tests {\n    fn long() {\n    }\n}\nfn b<'x>(v: &'x str) -> &'x str {\n    v\n}\n";
    assert_eq!(
        functions(text),
        vec![("a".to_owned(), 1, 6), ("b".to_owned(), 13, 3)]
    );
}

#[test]
fn no_function_is_longer_than_a_reader_can_hold() {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    rust_files(&root().join("grader/src"), &mut files);
    let mut long = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        for (name, line, lines) in functions(&text) {
            if lines > MAX_FUNCTION_LINES {
                let at = path.strip_prefix(root()).unwrap_or(path);
                long.push(format!("{}:{line} {name}: {lines} lines", at.display()));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines; split them into named steps:\n{}",
        long.join("\n")
    );
}
