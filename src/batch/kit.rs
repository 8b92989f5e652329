//! Kits: what a teacher hands out or uploads.
//!
//! - the students' kit (a folder): skeletons, framework shaders, goldens, no solutions;
//! - a Gradescope autograder bundle (a zip): `setup.sh`, `run_autograder`, the `grade`
//!   binary and the grader's data; `run_autograder` grades `/autograder/submission/` with
//!   `grade batch` and writes `/autograder/results/results.json`;
//! - a PrairieLearn external grader (a folder): a Dockerfile on a stock image and
//!   `entrypoint.sh`, which grades `/grade/student/` the same way and writes
//!   `/grade/results/results.json`.
//!
//! Both engines go through `grade batch` for one submission, so their scores are the scores
//! a local batch gives.

use std::io::Write;
use std::path::Path;

use crate::grading::GraderData;

#[derive(Debug, thiserror::Error)]
pub enum KitError {
    #[error("cannot write the kit at {path}: {message}")]
    Write { path: String, message: String },
}

fn error(path: &Path, e: impl std::fmt::Display) -> KitError {
    KitError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The grader's data parts a kit carries. Reference solutions were never among them.
const DATA_PARTS: [&str; 6] = [
    "tasks",
    "scenes",
    "shaders",
    "skeletons",
    "goldens",
    "templates",
];

pub fn copy_tree(from: &Path, to: &Path) -> Result<(), KitError> {
    copy_tree_except(from, to, &|_| false)
}

fn copy_tree_except(from: &Path, to: &Path, skip: &dyn Fn(&Path) -> bool) -> Result<(), KitError> {
    std::fs::create_dir_all(to).map_err(|e| error(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| error(from, e))? {
        let path = entry.map_err(|e| error(from, e))?.path();
        if skip(&path) {
            continue;
        }
        let target = to.join(path.file_name().expect("a directory entry has a name"));
        if path.is_dir() {
            copy_tree_except(&path, &target, skip)?;
        } else {
            std::fs::copy(&path, &target).map_err(|e| error(&target, e))?;
        }
    }
    Ok(())
}

/// The known mistakes a kit carries: for each task named, only the cache of its goldens'
/// fingerprint (the kit grades against its goldens; caches of other devices' renderings
/// stay in the data folder, where other gradings may be using them). None carries every
/// cache there is.
pub type KeptMistakes = Option<std::collections::BTreeMap<String, String>>;

fn copy_data(data: &GraderData, to: &Path, kept: &KeptMistakes) -> Result<(), KitError> {
    let goldens = data.root.join("goldens");
    // goldens/TASK/mistakes/FINGERPRINT
    let other_fingerprint = |path: &Path| -> bool {
        let Some(kept) = kept else { return false };
        let Ok(relative) = path.strip_prefix(&goldens) else {
            return false;
        };
        let parts: Vec<String> = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        match parts.as_slice() {
            [task, mistakes, fingerprint] if mistakes == "mistakes" => {
                kept.get(task).is_some_and(|keep| keep != fingerprint)
            }
            _ => false,
        }
    };
    for part in DATA_PARTS {
        copy_tree_except(&data.root.join(part), &to.join(part), &other_fingerprint)?;
    }
    Ok(())
}

fn write_executable(path: &Path, text: &str) -> Result<(), KitError> {
    std::fs::write(path, text).map_err(|e| error(path, e))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
            .map_err(|e| error(path, e))?;
    }
    Ok(())
}

/// The students' kit.
pub fn students(data: &GraderData, out: &Path, kept: &KeptMistakes) -> Result<(), KitError> {
    copy_tree(&data.root.join("skeletons"), &out.join("student_shaders"))?;
    if let Some(readme) = data
        .root
        .parent()
        .map(|p| p.join("student_shaders/README.md"))
        .filter(|p| p.is_file())
    {
        std::fs::copy(&readme, out.join("student_shaders/README.md"))
            .map_err(|e| error(&readme, e))?;
    }
    copy_data(data, &out.join("grader"), kept)?;
    let readme = data.template("kit/README.md");
    std::fs::copy(&readme, out.join("README.md")).map_err(|e| error(&readme, e))?;
    Ok(())
}

/// Mesa's CPU drivers and a font for the plots: what the grader needs on a stock image.
const PACKAGES: &str = "mesa-vulkan-drivers libegl1 libegl-mesa0 libgl1-mesa-dri fonts-dejavu-core";

/// A kit file from `grader/templates/kit/`, rendered with `context`.
fn kit_template(
    data: &GraderData,
    name: &str,
    context: minijinja::Value,
) -> Result<String, KitError> {
    let path = data.template(&format!("kit/{name}"));
    let text = std::fs::read_to_string(&path).map_err(|e| error(&path, e))?;
    let mut rendered = minijinja::Environment::new()
        .render_str(&text, context)
        .map_err(|e| error(&path, e))?;
    // minijinja drops a template's last newline; a script keeps it.
    if text.ends_with('\n') && !rendered.ends_with('\n') {
        rendered.push('\n');
    }
    Ok(rendered)
}

/// The script both engines run (`kit/grade_one.sh`): one submission graded by `grade
/// batch`, its export copied.
fn grade_one_script(
    data: &GraderData,
    (engine, root_variable, default_root): (&str, &str, &str),
    submission: &str,
    results: &str,
    export: &str,
) -> Result<String, KitError> {
    let results_dir = Path::new(results)
        .parent()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    kit_template(
        data,
        "grade_one.sh",
        minijinja::context! {
            engine, root_variable, default_root, submission, results, results_dir, export,
        },
    )
}

/// Writes a Gradescope autograder bundle (zip) using the `grade` binary at `binary`.
pub fn gradescope(
    data: &GraderData,
    binary: &Path,
    zip_path: &Path,
    kept: &KeptMistakes,
) -> Result<(), KitError> {
    let staging = zip_path.with_extension("staging");
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(staging.join("bin")).map_err(|e| error(&staging, e))?;
    std::fs::copy(binary, staging.join("bin/grade")).map_err(|e| error(binary, e))?;
    copy_data(data, &staging.join("grader"), kept)?;
    let packages = PACKAGES;
    write_executable(
        &staging.join("setup.sh"),
        &kit_template(data, "setup.sh", minijinja::context! { packages })?,
    )?;
    write_executable(
        &staging.join("run_autograder"),
        &grade_one_script(
            data,
            ("Gradescope", "AUTOGRADER_ROOT", "/autograder"),
            "submission",
            "results/results.json",
            "gradescope",
        )?,
    )?;
    zip_folder(&staging, zip_path)?;
    let _ = std::fs::remove_dir_all(&staging);
    Ok(())
}

/// Writes a PrairieLearn external-grader folder using the `grade` binary at `binary`.
pub fn prairielearn(
    data: &GraderData,
    binary: &Path,
    out: &Path,
    kept: &KeptMistakes,
) -> Result<(), KitError> {
    std::fs::create_dir_all(out.join("bin")).map_err(|e| error(out, e))?;
    std::fs::copy(binary, out.join("bin/grade")).map_err(|e| error(binary, e))?;
    copy_data(data, &out.join("grader"), kept)?;
    write_executable(
        &out.join("entrypoint.sh"),
        &grade_one_script(
            data,
            ("PrairieLearn", "GRADE_ROOT", "/grade"),
            "student",
            "results/results.json",
            "prairielearn",
        )?,
    )?;
    let packages = PACKAGES;
    let dockerfile = kit_template(data, "Dockerfile", minijinja::context! { packages })?;
    std::fs::write(out.join("Dockerfile"), dockerfile).map_err(|e| error(out, e))
}

fn zip_folder(folder: &Path, zip_path: &Path) -> Result<(), KitError> {
    let file = std::fs::File::create(zip_path).map_err(|e| error(zip_path, e))?;
    let mut zip = zip::ZipWriter::new(file);
    let mut stack = vec![folder.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let mut entries: Vec<_> = std::fs::read_dir(&dir)
            .map_err(|e| error(&dir, e))?
            .filter_map(Result::ok)
            .map(|e| e.path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let name = path
                .strip_prefix(folder)
                .expect("inside the folder")
                .to_string_lossy()
                .replace('\\', "/");
            let executable = name == "setup.sh" || name == "run_autograder" || name == "bin/grade";
            let options = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .unix_permissions(if executable { 0o755 } else { 0o644 });
            zip.start_file(name, options)
                .map_err(|e| error(zip_path, e))?;
            let bytes = std::fs::read(&path).map_err(|e| error(&path, e))?;
            zip.write_all(&bytes).map_err(|e| error(zip_path, e))?;
        }
    }
    zip.finish().map_err(|e| error(zip_path, e))?;
    Ok(())
}
