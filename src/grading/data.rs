//! Where the grader's data lives: tasks, scenes, framework shaders, skeletons, goldens and
//! the report template, all under one folder (`grader/` in the repository).

use std::path::{Path, PathBuf};

use super::task::{ShaderRef, TaskError, TaskSpec};
use crate::render::SceneSpec;

#[derive(Clone, Debug)]
pub struct GraderData {
    pub root: PathBuf,
}

#[derive(Debug, thiserror::Error)]
pub enum DataError {
    #[error("cannot find the grader's data folder (with tasks/ and scenes/); looked in {looked}. Pass --data DIR or set SHADERGRADE_DATA")]
    NotFound { looked: String },
    #[error("no task named `{name}`; the tasks are: {known}")]
    UnknownTask { name: String, known: String },
    #[error(transparent)]
    Task(#[from] TaskError),
    #[error(transparent)]
    Scene(#[from] crate::render::scene::SceneError),
}

impl GraderData {
    /// Finds the data folder: an explicit one, then `SHADERGRADE_DATA`, then `grader/` in
    /// the current folder or above, then `grader/` above the executable.
    pub fn locate(explicit: Option<&Path>) -> Result<GraderData, DataError> {
        let mut candidates: Vec<PathBuf> = Vec::new();
        if let Some(path) = explicit {
            candidates.push(path.to_path_buf());
        } else {
            if let Some(env) = std::env::var_os("SHADERGRADE_DATA") {
                candidates.push(PathBuf::from(env));
            }
            if let Ok(cwd) = std::env::current_dir() {
                candidates.extend(cwd.ancestors().map(|a| a.join("grader")));
            }
            if let Ok(exe) = std::env::current_exe() {
                candidates.extend(exe.ancestors().skip(1).map(|a| a.join("grader")));
            }
            candidates.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("grader"));
        }
        for candidate in &candidates {
            if candidate.join("tasks").is_dir() && candidate.join("scenes").is_dir() {
                return Ok(GraderData {
                    root: candidate.clone(),
                });
            }
        }
        Err(DataError::NotFound {
            looked: candidates
                .iter()
                .map(|c| c.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
    }

    pub fn tasks(&self) -> Result<Vec<TaskSpec>, DataError> {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(self.root.join("tasks"))
            .map_err(|e| TaskError {
                path: self.root.join("tasks").display().to_string(),
                message: e.to_string(),
            })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        paths.sort();
        let mut tasks = paths
            .iter()
            .map(|p| TaskSpec::load(p))
            .collect::<Result<Vec<_>, _>>()?;
        tasks.sort_by_key(|t| natural_key(&t.name));
        Ok(tasks)
    }

    pub fn task(&self, name: &str) -> Result<TaskSpec, DataError> {
        let tasks = self.tasks()?;
        let known = tasks
            .iter()
            .map(|t| t.name.clone())
            .collect::<Vec<_>>()
            .join(", ");
        tasks
            .into_iter()
            .find(|t| t.name == name)
            .ok_or(DataError::UnknownTask {
                name: name.to_owned(),
                known,
            })
    }

    pub fn scene(&self, name: &str) -> Result<SceneSpec, DataError> {
        Ok(SceneSpec::load(
            &self.root.join("scenes").join(format!("{name}.toml")),
        )?)
    }

    pub fn framework_shader(&self, file: &str) -> PathBuf {
        self.root.join("shaders").join(file)
    }

    /// Where a program's file is read from: the framework's from here, never from
    /// `student_dir`; the student's from `student_dir`.
    pub fn shader_path(&self, reference: &ShaderRef, student_dir: &Path) -> PathBuf {
        match reference {
            ShaderRef::Framework(file) => self.framework_shader(file),
            ShaderRef::Student(file) => student_dir.join(file),
        }
    }

    pub fn skeleton(&self, file: &str) -> PathBuf {
        self.root.join("skeletons").join(file)
    }

    pub fn goldens(&self, task: &str) -> PathBuf {
        self.root.join("goldens").join(task)
    }

    pub fn template(&self, name: &str) -> PathBuf {
        self.root.join("templates").join(name)
    }

    /// The fidelity corpus (`tests/fidelity/` beside the data folder: a folder per task),
    /// if this checkout has it.
    pub fn default_corpus_dir(&self) -> Option<PathBuf> {
        let dir = self.root.parent()?.join("tests").join("fidelity");
        dir.is_dir().then_some(dir)
    }

    /// The teacher's reference solutions, if this checkout has them (`reference_shaders/`
    /// beside the data folder).
    pub fn default_reference_dir(&self) -> Option<PathBuf> {
        let dir = self.root.parent()?.join("reference_shaders");
        dir.is_dir().then_some(dir)
    }
}

/// Sorts `task2-skybox` after `task2` and `task10` after `task9`.
fn natural_key(name: &str) -> (String, u64, String) {
    let prefix: String = name.chars().take_while(|c| !c.is_ascii_digit()).collect();
    let digits: String = name[prefix.len()..]
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect();
    let rest = name[prefix.len() + digits.len()..].to_owned();
    (prefix, digits.parse().unwrap_or(0), rest)
}
