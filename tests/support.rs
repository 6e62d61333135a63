//! What several test areas share: the corpus of real student files beside the project, and
//! the binary run as a user runs it on classes copied from `submissions/`.
//!
//! `../shared/corpus` holds other people's work, kept only as test input: a newcomer's clone
//! does not have it. Where it is missing, each test that uses it prints that it skipped and
//! why; with `SHADEGRADE_REQUIRE_CORPUS=1` (set by `.ci/run`), a missing corpus fails instead,
//! and a present one must hold the 32 submission folders and 6 models its MANIFEST.tsv lists.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The environment variable that makes a missing corpus a failure.
pub const REQUIRE_CORPUS: &str = "SHADEGRADE_REQUIRE_CORPUS";

/// The corpus folder (`../shared/corpus`), checked against its manifest; `None`, after a line
/// saying that `test` skipped, when this checkout has none and it is not required.
pub fn corpus(test: &str) -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus");
    if !root.join("MANIFEST.tsv").is_file() {
        let required = std::env::var(REQUIRE_CORPUS).is_ok_and(|value| value == "1");
        assert!(
            !required,
            "{test}: {REQUIRE_CORPUS}=1 but there is no corpus at {}",
            root.display()
        );
        eprintln!(
            "{test}: skipped, there is no corpus at {} (set {REQUIRE_CORPUS}=1 to require it)",
            root.display()
        );
        return None;
    }
    static CHECKED: OnceLock<()> = OnceLock::new();
    CHECKED.get_or_init(|| check_manifest(&root));
    Some(root)
}

/// The corpus's submission folders, sorted (see [`corpus`]).
pub fn corpus_submissions(test: &str) -> Option<Vec<PathBuf>> {
    let root = corpus(test)?.join("submissions");
    let mut folders: Vec<PathBuf> =
        std::fs::read_dir(&root).unwrap().map(|entry| entry.unwrap().path()).collect();
    folders.sort();
    Some(folders)
}

/// Every row of MANIFEST.tsv exists, and there are 32 submission folders and 6 models, no
/// more and no fewer on disk.
fn check_manifest(root: &Path) {
    let manifest = std::fs::read_to_string(root.join("MANIFEST.tsv")).unwrap();
    let rows: Vec<&str> =
        manifest.lines().skip(1).filter_map(|line| line.split('\t').next()).collect();
    for row in &rows {
        assert!(root.join(row).exists(), "MANIFEST.tsv lists {row}, which is missing");
    }
    let count = |prefix: &str| rows.iter().filter(|row| row.starts_with(prefix)).count();
    assert_eq!(count("submissions/"), 32, "MANIFEST.tsv submission folders");
    assert_eq!(count("models/"), 6, "MANIFEST.tsv models");
    for (folder, expected) in [("submissions", 32), ("models", 6)] {
        let on_disk = std::fs::read_dir(root.join(folder)).unwrap().count();
        assert_eq!(on_disk, expected, "entries of corpus/{folder}");
    }
}

/// piglit's GLSL execution tests (`../shared/piglit`, other people's work kept only as test
/// input, like the corpus): `None`, after a line saying that `test` skipped, when this checkout
/// has none and [`REQUIRE_CORPUS`] is not `1`; a present folder must hold the 494 glsl-1.10 and
/// 183 glsl-1.20 `.shader_test` files its README counts.
pub fn piglit(test: &str) -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/piglit");
    if !root.join("README.md").is_file() {
        let required = std::env::var(REQUIRE_CORPUS).is_ok_and(|value| value == "1");
        assert!(
            !required,
            "{test}: {REQUIRE_CORPUS}=1 but there are no piglit tests at {}",
            root.display()
        );
        eprintln!(
            "{test}: skipped, there are no piglit tests at {} (set {REQUIRE_CORPUS}=1 to require \
             them)",
            root.display()
        );
        return None;
    }
    for (folder, expected) in [("glsl-1.10", 494), ("glsl-1.20", 183)] {
        let mut count = 0;
        let mut folders = vec![root.join(folder)];
        while let Some(folder) = folders.pop() {
            for entry in std::fs::read_dir(&folder).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    folders.push(path);
                } else if path.extension().is_some_and(|extension| extension == "shader_test") {
                    count += 1;
                }
            }
        }
        assert_eq!(count, expected, "piglit/{folder}: .shader_test files");
    }
    Some(root)
}

/// The shadegrade binary the tests run.
pub const BINARY: &str = env!("CARGO_BIN_EXE_shadegrade");

/// A fresh folder for one test of `area`, under the target folder.
pub fn scratch(area: &str, name: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{area}-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    folder
}

/// Copies the example class's `example` to `to`.
pub fn copy_example(example: &str, to: &Path) {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions").join(example);
    std::fs::copy(&from, to).unwrap_or_else(|error| panic!("{}: {error}", from.display()));
}

/// The binary run with `args` in the project folder, without colour.
pub fn shadegrade(args: &[&str]) -> std::process::Output {
    std::process::Command::new(BINARY)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs")
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

pub fn path_arg(path: &Path) -> &str {
    path.to_str().expect("test paths are UTF-8")
}

/// The submission `id` of a results.json document.
pub fn submission<'a>(json: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    json["submissions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|submission| submission["id"] == id)
        .unwrap_or_else(|| panic!("no submission {id} in {json:#}"))
}

/// Every file under `folder`, recursively, with its bytes.
pub fn every_file(folder: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(folder).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            found.extend(every_file(&path));
        } else {
            found.push((path.clone(), std::fs::read(&path).unwrap()));
        }
    }
    found
}

/// Whether `haystack` holds the bytes of `needle`.
pub fn bytes_contain(haystack: &[u8], needle: &str) -> bool {
    haystack.windows(needle.len()).any(|window| window == needle.as_bytes())
}
