//! The sets of images a task is graded on: in each of its scenes, the colour images (main
//! views or cube faces) and, for a layered task, each varying check's faces. A task passes
//! when every image of every set passes.

use super::task::TaskSpec;
use crate::compare::Thresholds;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImageSet {
    pub scene: String,
    /// The output drawn as a colour; None for the task's own colour images.
    pub varying: Option<String>,
    /// Whether `scene` is the task's first: its colour images keep their plain names
    /// ("front", "+X"), the pictures a student knows from the lab.
    pub first_scene: bool,
}

impl ImageSet {
    /// Every set of `task`, in the order they are rendered and reported.
    pub fn of(task: &TaskSpec) -> Vec<ImageSet> {
        let mut sets = Vec::new();
        for (index, scene) in task.scenes.iter().enumerate() {
            sets.push(ImageSet {
                scene: scene.clone(),
                varying: None,
                first_scene: index == 0,
            });
            for check in &task.varyings {
                sets.push(ImageSet {
                    scene: scene.clone(),
                    varying: Some(check.name.clone()),
                    first_scene: index == 0,
                });
            }
        }
        sets
    }

    /// The set's label: the scene, then the varying (`probe position_ws`).
    pub fn label(&self) -> String {
        match &self.varying {
            Some(varying) => format!("{} {varying}", self.scene),
            None => self.scene.clone(),
        }
    }

    /// The name of the set's image `name` (a camera or a face): `probe +X`,
    /// `position_ws +X` in the first scene, `probe position_ws +X`.
    pub fn image_name(&self, name: &str) -> String {
        let scene = (!self.first_scene).then_some(self.scene.as_str());
        scene
            .into_iter()
            .chain(self.varying.as_deref())
            .chain(std::iter::once(name))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The thresholds the images of the set labelled `label` are judged by: a varying check's
/// images are values ([`Thresholds::for_values`]), the others pictures.
pub fn thresholds(task: &TaskSpec, label: &str) -> Thresholds {
    let values = ImageSet::of(task)
        .iter()
        .any(|set| set.varying.is_some() && set.label() == label);
    if values {
        task.thresholds.for_values()
    } else {
        task.thresholds.clone()
    }
}
