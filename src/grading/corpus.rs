//! The fidelity corpus of a task (`tests/fidelity/TASK/cases.toml` and a folder per case):
//! seeded bugs that must fail and correct solutions written differently that must pass. The
//! study grades it; `grade bless` renders its seeded bugs as the task's known mistakes.

use std::path::{Path, PathBuf};

use super::task::TaskSpec;

#[derive(Debug, serde::Deserialize)]
struct Cases {
    case: Vec<Case>,
}

/// One case of `cases.toml`.
#[derive(Clone, Debug, serde::Deserialize)]
pub struct Case {
    pub name: String,
    /// `fail` for a seeded bug, `pass` for a correct solution.
    pub expect: String,
    #[serde(default)]
    pub description: String,
    /// What a student whose pictures are this bug's should read: the cause, in the words
    /// of GLSL and of the lab. Only a bug that draws wrong pictures has one.
    #[serde(default)]
    pub hint: Option<String>,
}

impl Case {
    pub fn is_bug(&self) -> bool {
        self.expect == "fail"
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
