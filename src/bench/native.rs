//! `grade bench --against-native`: the like-for-like native peer (`docs/native_lab_peer.py`,
//! native OpenGL on the same machine drawing the scene `grade bench` exports, with the same
//! shaders compiled by the driver's own compiler and real geometry shaders), run right
//! after the benchmark so that both see the same stretch of a noisy machine.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::{export_scene, BenchError};
use crate::grading::GraderData;

/// A Python that has moderngl: `NATIVE_GL_PYTHON`, else the environment
/// `../shared/tools/native-gl` makes (`${XDG_CACHE_HOME:-~/.cache}/native-gl-venv`, or
/// `/tmp/native-gl-venv`), else `python3`.
fn python() -> Option<PathBuf> {
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")));
    let candidates = std::env::var_os("NATIVE_GL_PYTHON")
        .map(PathBuf::from)
        .into_iter()
        .chain(cache.map(|c| c.join("native-gl-venv/bin/python")))
        .chain([
            PathBuf::from("/tmp/native-gl-venv/bin/python"),
            PathBuf::from("python3"),
        ]);
    candidates.into_iter().find(|python| {
        Command::new(python)
            .args(["-c", "import moderngl, numpy"])
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

fn failed(message: String) -> BenchError {
    BenchError::Native { message }
}

/// The native peer's median time of each method, in milliseconds, on the scene of
/// `triangles` and faces of `size`, `runs` timed runs each, drawing `shaders`.
pub fn run(
    data: &GraderData,
    shaders: &Path,
    (triangles, size, runs): (u32, u32, u32),
) -> Result<BTreeMap<String, f64>, BenchError> {
    let python = python().ok_or_else(|| {
        failed(
            "no Python with moderngl and numpy: set NATIVE_GL_PYTHON, or let \
             ../shared/tools/native-gl make its environment once"
                .into(),
        )
    })?;
    let script = data
        .root
        .parent()
        .map(|root| root.join("docs/native_lab_peer.py"))
        .filter(|p| p.is_file())
        .ok_or_else(|| {
            failed(format!(
                "no docs/native_lab_peer.py beside {}",
                data.root.display()
            ))
        })?;
    let scene = std::env::temp_dir().join(format!("shadergrade-native-{}", std::process::id()));
    export_scene(triangles, &scene)?;
    let output = Command::new(&python)
        .arg(&script)
        .arg(&scene)
        .args(["--size", &size.to_string(), "--reps", &runs.to_string()])
        .arg("--shaders")
        .arg(shaders)
        .arg("--framework")
        .arg(data.root.join("shaders"))
        .output();
    let _ = std::fs::remove_dir_all(&scene);
    let output = output.map_err(|e| failed(format!("cannot run {}: {e}", python.display())))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let last = stderr.lines().last().unwrap_or_default();
        return Err(failed(format!("{} failed: {last}", script.display())));
    }
    Ok(medians(&String::from_utf8_lossy(&output.stdout)))
}

/// `NAME median X ms ...` lines of the peer's output.
fn medians(stdout: &str) -> BTreeMap<String, f64> {
    stdout
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            let name = words.next()?;
            (words.next()? == "median").then_some(())?;
            Some((name.to_owned(), words.next()?.parse().ok()?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_peers_lines_are_read() {
        let out = "native GL llvmpipe | shaders x | cube 256x256 | 120000 triangles | reps 5\n\
                   six_passes             median    12.50 ms  min    12.00 ms  vs six_passes  1.00x\n\
                   gs_18_vertices         median    30.25 ms  min    29.00 ms  vs six_passes  2.42x\n\
                   check gs_18_vertices   max diff 0.0000  differing px 0  lit px 1000\n";
        let medians = super::medians(out);
        assert_eq!(medians.len(), 2);
        assert_eq!(medians["six_passes"], 12.5);
        assert_eq!(medians["gs_18_vertices"], 30.25);
    }
}
