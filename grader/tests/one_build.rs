//! The README's two commands build the heavy crates once: `cargo run` (the `grade` binary)
//! and `cargo test` (every package with its dev-dependencies) resolve every crate they
//! share with the same features, so cargo compiles naga, wgpu, glslang and glsl-lang once
//! for both. A dev-dependency that turns on a feature of a shared crate (proptest once
//! turned on `bitflags/std`, which rebuilt wgpu and naga) fails this test.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// Each crate of the tree with its features, as `cargo tree` resolves them.
fn features(args: &[&str]) -> BTreeMap<String, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let output = Command::new(cargo)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap())
        .args([
            "tree",
            "--offline",
            "--prefix",
            "none",
            "--format",
            "{p}|{f}",
        ])
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "cargo tree: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| {
            let (package, features) = line.split_once('|')?;
            // `name vX.Y.Z (path)` or `name vX.Y.Z (*)`: the name and version name it.
            let package: Vec<&str> = package.split_whitespace().take(2).collect();
            let features = features.trim_end_matches(" (*)").to_owned();
            Some((package.join(" "), features))
        })
        .collect()
}

#[test]
fn run_and_test_share_one_build_of_every_crate() {
    let run = features(&["-p", "grade", "-e", "normal,build"]);
    let test = features(&["--workspace", "-e", "normal,build,dev"]);
    let differing: Vec<String> = run
        .iter()
        .filter_map(|(package, features)| {
            let other = test.get(package)?;
            (other != features).then(|| format!("{package}: run [{features}], test [{other}]"))
        })
        .collect();
    assert!(run.keys().any(|p| p.starts_with("wgpu ")), "{run:?}");
    assert!(
        differing.is_empty(),
        "crates built twice (ask for the test's features in the normal build, Cargo.toml):\n{}",
        differing.join("\n")
    );
}
