//! Partial credit: points per task and per image (face or view), from a rubric file.
//!
//! The default, with no rubric: a task's points come from its task file and are split
//! equally between its images, and an image earns its share when it passes. A rubric
//! (TOML) may set a task's points, weigh its images, and replace its thresholds:
//!
//! ```toml
//! [tasks.task1]
//! points = 12
//! images = { front = 6, above = 3, grazing = 3 }
//!
//! [tasks.task2.thresholds]
//! pixel_error = 0.05
//! position_tolerance_px = 1
//! max_bad_share = 0.005
//! max_bad_cluster_px = 12
//! max_mean_error = 0.006
//! max_flip_mean = 0.03
//! note = "a gentler preset for the first week"
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use crate::compare::Thresholds;
use crate::grading::TaskSpec;

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct TaskRubric {
    pub points: Option<f32>,
    #[serde(default)]
    pub images: BTreeMap<String, f32>,
    pub thresholds: Option<Thresholds>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Rubric {
    #[serde(default)]
    pub tasks: BTreeMap<String, TaskRubric>,
}

#[derive(Debug, thiserror::Error)]
#[error("cannot read the rubric {path}: {message}")]
pub struct RubricError {
    pub path: String,
    pub message: String,
}

impl Rubric {
    pub fn load(path: &Path) -> Result<Rubric, RubricError> {
        let error = |message: String| RubricError {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| error(e.to_string()))?;
        toml::from_str(&text).map_err(|e| error(e.to_string()))
    }

    pub fn task_points(&self, task: &TaskSpec) -> f32 {
        self.tasks
            .get(&task.name)
            .and_then(|t| t.points)
            .unwrap_or(task.points)
    }

    /// The points each named image is worth, in order.
    pub fn image_points<'a>(
        &self,
        task: &TaskSpec,
        names: impl Iterator<Item = &'a str>,
    ) -> Vec<f32> {
        let names: Vec<&str> = names.collect();
        let total = self.task_points(task);
        match self.tasks.get(&task.name) {
            Some(rubric) if !rubric.images.is_empty() => {
                let weights: Vec<f32> = names
                    .iter()
                    .map(|n| rubric.images.get(*n).copied().unwrap_or(0.0))
                    .collect();
                let sum: f32 = weights.iter().sum();
                if sum <= 0.0 {
                    return vec![0.0; names.len()];
                }
                weights.iter().map(|w| total * w / sum).collect()
            }
            _ => vec![total / names.len().max(1) as f32; names.len()],
        }
    }

    /// The task as graded under this rubric (its thresholds replaced where the rubric says).
    pub fn apply(&self, task: &TaskSpec) -> TaskSpec {
        let mut task = task.clone();
        if let Some(rubric) = self.tasks.get(&task.name) {
            if let Some(points) = rubric.points {
                task.points = points;
            }
            if let Some(thresholds) = &rubric.thresholds {
                task.thresholds = thresholds.clone();
            }
        }
        task
    }
}
