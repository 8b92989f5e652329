//! The fidelity corpus of a task (`tests/fidelity/TASK/cases.toml` and a folder per case):
//! seeded bugs that must fail and correct solutions written differently that must pass. The
//! study grades it; `grade bless` renders its seeded bugs as the task's known mistakes.

use std::path::{Path, PathBuf};

use super::task::TaskSpec;

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Cases {
    case: Vec<Case>,
}

/// One case of `cases.toml`.
#[derive(Clone, Debug, serde::Deserialize)]
pub struct Case {
    pub name: String,
    pub expect: Expect,
    #[serde(default)]
    pub description: String,
    /// What a student whose pictures are this bug's should read: the cause, in the words
    /// of GLSL and of the lab. Only a bug that draws wrong pictures has one.
    #[serde(default)]
    pub hint: Option<String>,
}

/// A case's verdict, decided before the grader runs on it; any other word is refused when
/// the corpus is read, so that a typo never turns a bug into a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expect {
    /// A seeded bug: the task must fail.
    Fail,
    /// A correct solution written differently: the task must pass.
    Pass,
}

impl Case {
    pub fn is_bug(&self) -> bool {
        self.expect == Expect::Fail
    }
}

#[derive(Debug, thiserror::Error)]
#[error("cannot read the corpus {path}: {message}")]
pub struct CorpusError {
    pub path: String,
    pub message: String,
}

/// The cases of the corpus in `folder`, in their order; None where the task has no corpus.
pub fn cases(folder: &Path) -> Result<Option<Vec<Case>>, CorpusError> {
    let path = folder.join("cases.toml");
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(CorpusError {
                path: path.display().to_string(),
                message: e.to_string(),
            })
        }
    };
    let cases: Cases = toml::from_str(&text).map_err(|e| CorpusError {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    Ok(Some(cases.case))
}

/// A corpus case's submission: the files the case folder holds, and the reference's for the
/// task files it does not change (a case keeps only what it changes). Staged into `into`.
pub fn stage_case(
    task: &TaskSpec,
    case: &Path,
    reference: &Path,
    into: &Path,
) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(into)?;
    for file in task.student_files() {
        let own = case.join(file);
        let source = if own.is_file() {
            own
        } else {
            reference.join(file)
        };
        std::fs::copy(source, into.join(file))?;
    }
    Ok(into.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_expectation_is_refused() {
        let dir = std::env::temp_dir().join(format!("shadergrade-corpus-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |text: &str| std::fs::write(dir.join("cases.toml"), text).unwrap();
        write("[[case]]\nname = \"a\"\nexpect = \"fail\"\n[[case]]\nname = \"b\"\nexpect = \"pass\"\n");
        let read = cases(&dir).unwrap().unwrap();
        assert!(read[0].is_bug() && !read[1].is_bug());
        write("[[case]]\nname = \"a\"\nexpect = \"fial\"\n");
        let error = cases(&dir).unwrap_err().to_string();
        assert!(
            error.contains("fial") && error.contains("cases.toml"),
            "{error}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
