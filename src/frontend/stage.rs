//! The pipeline stage of a shader file, told from its file name as the lab names them.

use std::fmt;
use std::path::Path;

/// A programmable stage of the lab's OpenGL pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    Vertex,
    Geometry,
    Fragment,
    Compute,
}

/// The file-name endings that name a stage, in the order they are tried.
pub const STAGE_SUFFIXES: [(&str, Stage); 8] = [
    ("_vertex.glsl", Stage::Vertex),
    ("_geometry.glsl", Stage::Geometry),
    ("_fragment.glsl", Stage::Fragment),
    ("_compute.glsl", Stage::Compute),
    (".vert", Stage::Vertex),
    (".geom", Stage::Geometry),
    (".frag", Stage::Fragment),
    (".comp", Stage::Compute),
];

impl Stage {
    /// Tells the stage from a file name such as `reflection_fragment.glsl` or `sky.vert`.
    /// Returns `None` when the name ends in none of [`STAGE_SUFFIXES`].
    pub fn from_path(path: &Path) -> Option<Stage> {
        let name = path.file_name()?.to_str()?;
        STAGE_SUFFIXES
            .iter()
            .find(|(suffix, _)| name.len() > suffix.len() && name.ends_with(suffix))
            .map(|&(_, stage)| stage)
    }

    /// The accepted suffixes as one human-readable list, for error messages.
    pub fn accepted_suffixes() -> String {
        STAGE_SUFFIXES
            .iter()
            .map(|(suffix, _)| format!("`*{suffix}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The naga stage that runs this shader's code. A geometry shader runs as compute,
    /// because wgpu has no geometry stage and shadergrade emulates it.
    pub fn naga_stage(self) -> naga::ShaderStage {
        match self {
            Stage::Vertex => naga::ShaderStage::Vertex,
            Stage::Fragment => naga::ShaderStage::Fragment,
            Stage::Geometry | Stage::Compute => naga::ShaderStage::Compute,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Stage::Vertex => "vertex",
            Stage::Geometry => "geometry",
            Stage::Fragment => "fragment",
            Stage::Compute => "compute",
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_from_lab_file_names() {
        let cases = [
            ("reflection_fragment.glsl", Some(Stage::Fragment)),
            ("texture_to_cube_geometry.glsl", Some(Stage::Geometry)),
            (
                "dir/skybox_to_cube_instancing_vertex.glsl",
                Some(Stage::Vertex),
            ),
            ("blur_compute.glsl", Some(Stage::Compute)),
            ("a.vert", Some(Stage::Vertex)),
            ("a.geom", Some(Stage::Geometry)),
            ("a.frag", Some(Stage::Fragment)),
            ("a.comp", Some(Stage::Compute)),
            ("reflection.glsl", None),
            ("_vertex.glsl", None),
            ("notes.txt", None),
        ];
        for (name, expected) in cases {
            assert_eq!(Stage::from_path(Path::new(name)), expected, "{name}");
        }
    }
}
