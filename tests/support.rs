//! What several test areas share: the corpus of real student files beside the project.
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
