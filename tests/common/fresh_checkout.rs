//! A checkout as a fresh clone has it: the grader's data without the known mistakes (a
//! cache, not committed), with the reference solutions and the fidelity corpus beside it.
//! Shared by the library's tests and the binary's (`#[path]`): it needs nothing but std.

use std::path::{Path, PathBuf};

/// Makes the checkout in `base/checkout` from the repository at `repository` (its data
/// copied, the reference and the corpus linked) and returns its root.
#[cfg(unix)]
pub fn fresh_checkout(base: &Path, repository: &Path) -> PathBuf {
    fn copy_without_mistakes(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for entry in std::fs::read_dir(from).unwrap() {
            let path = entry.unwrap().path();
            let target = to.join(path.file_name().unwrap());
            if path.is_dir() && path.file_name().is_some_and(|n| n != "mistakes") {
                copy_without_mistakes(&path, &target);
            } else if path.is_file() {
                std::fs::copy(&path, &target).unwrap();
            }
        }
    }
    let checkout = base.join("checkout");
    copy_without_mistakes(&repository.join("grader"), &checkout.join("grader"));
    std::fs::create_dir_all(checkout.join("tests")).unwrap();
    let link = std::os::unix::fs::symlink::<PathBuf, PathBuf>;
    link(
        repository.join("reference_shaders"),
        checkout.join("reference_shaders"),
    )
    .unwrap();
    link(
        repository.join("tests/fidelity"),
        checkout.join("tests/fidelity"),
    )
    .unwrap();
    checkout
}
