//! Tasks as data: a TOML file under `grader/tasks/` says which scene, which building block
//! (method), which shader files, the points and the comparison thresholds.

use std::path::Path;

use crate::compare::Thresholds;

pub use super::method::{DrawSet, Layered, Method, Reflection};

/// Where a shader file comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShaderRef {
    /// Shipped with the grader (`grader/shaders/`), never taken from a student's folder.
    Framework(String),
    /// Written by the student (or, for the expected images, by the teacher).
    Student(String),
}

impl ShaderRef {
    pub fn file_name(&self) -> &str {
        match self {
            ShaderRef::Framework(f) | ShaderRef::Student(f) => f,
        }
    }
}

impl<'de> serde::Deserialize<'de> for ShaderRef {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        match text.split_once(':') {
            Some(("framework", file)) => Ok(ShaderRef::Framework(file.to_owned())),
            Some(("student", file)) => Ok(ShaderRef::Student(file.to_owned())),
            _ => Err(serde::de::Error::custom(format!(
                "`{text}`: write `framework:FILE` or `student:FILE`"
            ))),
        }
    }
}

impl serde::Serialize for ShaderRef {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            ShaderRef::Framework(f) => serializer.serialize_str(&format!("framework:{f}")),
            ShaderRef::Student(f) => serializer.serialize_str(&format!("student:{f}")),
        }
    }
}

/// The stages of one program.
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramSpec {
    pub vertex: ShaderRef,
    #[serde(default)]
    pub geometry: Option<ShaderRef>,
    pub fragment: ShaderRef,
}

impl ProgramSpec {
    pub fn files(&self) -> Vec<&ShaderRef> {
        std::iter::once(&self.vertex)
            .chain(self.geometry.as_ref())
            .chain(std::iter::once(&self.fragment))
            .collect()
    }
}

/// The framework programs that draw the surroundings (skybox and objects).
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SurroundingsSpec {
    pub skybox: ProgramSpec,
    pub object: ProgramSpec,
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct RenderSettings {
    /// Texels per cube face.
    pub cube_size: u32,
    /// Width and height of each main view.
    #[serde(default = "default_view_size")]
    pub view_size: u32,
    /// Samples per pixel of every target (1 or 4): four smooth the edges of objects and
    /// of the faces' seams, at about the cost of drawing four times the pixels.
    #[serde(default = "default_samples")]
    pub samples: u32,
}

fn default_samples() -> u32 {
    1
}

fn default_view_size() -> u32 {
    160
}

#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    pub name: String,
    pub title: String,
    #[serde(default)]
    pub description: String,
    #[serde(default = "default_points")]
    pub points: f32,
    /// The scenes the task is graded in (`grader/scenes/NAME.toml`); it passes when it
    /// passes in every one. The first names the images a student knows (no prefix).
    pub scenes: Vec<String>,
    /// The building block that draws the task's images, with its settings.
    pub method: Method,
    /// The name `grade bench` times this task's method under (a layered task drawing the
    /// objects), as the lab names the cube-map update methods.
    #[serde(default)]
    pub bench: Option<String>,
    pub program: ProgramSpec,
    pub surroundings: SurroundingsSpec,
    pub render: RenderSettings,
    pub thresholds: Thresholds,
    /// The student's outputs graded directly (layered tasks): each is drawn, in every scene,
    /// through a framework fragment shader that writes it as a colour.
    #[serde(default)]
    pub varyings: Vec<VaryingCheck>,
}

/// One output of the student's stages graded on its own: the framework fragment shader
/// `fragment` reads it (with the task's fragment shader's interface) and writes it as a
/// colour, so a wrong value shows even where the lit picture hides it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct VaryingCheck {
    /// The output's name, as the lab writes it (`position_ws`).
    pub name: String,
    pub fragment: ShaderRef,
    /// Said to a student whose value differs: what the value should be.
    #[serde(default)]
    pub hint: String,
}

fn default_points() -> f32 {
    10.0
}

#[derive(Debug, thiserror::Error)]
#[error("cannot read task {path}: {message}")]
pub struct TaskError {
    pub path: String,
    pub message: String,
}

impl TaskSpec {
    pub fn load(path: &Path) -> Result<TaskSpec, TaskError> {
        let error = |message: String| TaskError {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| error(e.to_string()))?;
        let task: TaskSpec = toml::from_str(&text).map_err(|e| error(e.to_string()))?;
        if !crate::render::target::SAMPLE_COUNTS.contains(&task.render.samples) {
            return Err(error(format!(
                "render.samples = {}: WebGPU draws with 1 or 4 samples per pixel",
                task.render.samples
            )));
        }
        if let Some(twice) = task
            .scenes
            .iter()
            .enumerate()
            .find(|(i, scene)| task.scenes[..*i].contains(scene))
        {
            return Err(error(format!("scenes: `{}` is named twice", twice.1)));
        }
        if task.scenes.is_empty() {
            return Err(error("scenes = []: name at least one scene".into()));
        }
        task.method
            .implementation()
            .validate(&task)
            .map_err(error)?;
        for (name, spec) in [
            ("skybox", &task.surroundings.skybox),
            ("object", &task.surroundings.object),
        ] {
            if spec.geometry.is_some() {
                return Err(error(format!(
                    "surroundings.{name}.geometry: the surroundings are drawn natively, without a geometry stage"
                )));
            }
        }
        for check in &task.varyings {
            if !matches!(check.fragment, ShaderRef::Framework(_)) {
                return Err(error(format!(
                    "varying `{}`: its fragment shader is the framework's (`framework:FILE`)",
                    check.name
                )));
            }
        }
        Ok(task)
    }

    /// The program that draws `check`'s output instead of the task's colour.
    pub fn varying_program(&self, check: &VaryingCheck) -> ProgramSpec {
        ProgramSpec {
            fragment: check.fragment.clone(),
            ..self.program.clone()
        }
    }

    /// The files a student writes for this task.
    pub fn student_files(&self) -> Vec<&str> {
        self.program
            .files()
            .into_iter()
            .filter_map(|f| match f {
                ShaderRef::Student(name) => Some(name.as_str()),
                ShaderRef::Framework(_) => None,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Task 2's file with `from` replaced by `to`, loaded from a file of its own.
    fn load_changed(from: &str, to: &str) -> Result<TaskSpec, TaskError> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("grader/tasks");
        let text = std::fs::read_to_string(root.join("task2.toml")).unwrap();
        assert!(text.contains(from), "task2.toml has `{from}`");
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "shadergrade-task-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.toml");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        let loaded = TaskSpec::load(&path);
        let _ = std::fs::remove_dir_all(&dir);
        loaded
    }

    fn refusal(from: &str, to: &str) -> String {
        let error = load_changed(from, to).expect_err("the task file is refused");
        assert!(error.path.ends_with("bad.toml"), "{error}");
        error.to_string()
    }

    #[test]
    fn every_task_file_loads() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("grader/tasks");
        for entry in std::fs::read_dir(root).unwrap() {
            let path = entry.unwrap().path();
            TaskSpec::load(&path).unwrap_or_else(|e| panic!("{e}"));
        }
        load_changed("instances = 1", "instances = 6").unwrap();
    }

    #[test]
    fn a_task_a_method_cannot_grade_is_refused_when_it_loads() {
        let method = "method = { kind = \"layered\", draw = \"objects\", instances = 1 }";
        let typo = refusal("instances = 1", "instance = 1");
        assert!(typo.contains("unknown field `instance`"), "{typo}");
        let zero = refusal("instances = 1", "instances = 0");
        assert!(zero.contains("method.instances = 0"), "{zero}");
        // A reflection task draws natively: its geometry shader would fail every grading.
        let native = refusal(method, "method = { kind = \"reflection\" }");
        assert!(native.contains("program.geometry"), "{native}");
        let views = refusal(method, "method = { kind = \"emulated_views\" }");
        assert!(views.contains("[[varyings]]"), "{views}");
        let surroundings = refusal(
            "skybox = { vertex = \"framework:skybox_vertex.glsl\",",
            "skybox = { geometry = \"framework:texture_to_cube_geometry.glsl\", vertex = \"framework:skybox_vertex.glsl\",",
        );
        assert!(
            surroundings.contains("surroundings.skybox.geometry"),
            "{surroundings}"
        );
        let baseline = refusal("bench = \"gs_18_vertices\"", "bench = \"six_passes\"");
        assert!(baseline.contains("six_passes"), "{baseline}");
    }
}
