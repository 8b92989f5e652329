//! What the binary's tests share: the repository's root, and a submission made of shaders.

use std::path::{Path, PathBuf};

/// The repository's root (the grader's data, the reference solutions, the corpora).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Copies the `.glsl` files of `from` into `to` (a submission folder).
#[allow(dead_code)]
pub fn copy_shaders(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "glsl") {
            std::fs::copy(&path, to.join(path.file_name().unwrap())).unwrap();
        }
    }
}
