//! The submission list: the paths the viewer was opened on (or that were dropped onto its
//! window) turned into one [`Entry`] per submission.
//!
//! - A file is one submission.
//! - A graded output folder (`grade --out DIR`, which holds `results.json`) lists the
//!   submissions it graded, with their stored scores and statuses.
//! - Any other folder is a class folder, each entry one submission (as `shadegrade grade DIR`
//!   takes it: sorted by name, hidden entries left out), unless it holds a shader file
//!   (`.vert`, `.frag`, ...) itself, in which case it is one student's folder. Files that can
//!   hold no shader (a `teapot.obj`, a PDF) are left out of a class folder's list.
//!
//! Tests: `tests/viewer.rs`.

use std::path::{Path, PathBuf};

use crate::grade::{BatchResult, Status, SubmissionResult};

/// Extensions of files that may hold a student's GLSL.
const SOURCE_EXTENSIONS: &[&str] = &["c", "cc", "cpp", "cxx", "h", "hpp"];
const SHADER_EXTENSIONS: &[&str] = &["vert", "frag", "vs", "fs", "glsl", "vsh", "fsh", "shader"];

/// One submission in the list.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The student id: the entry's name in its class folder, or the file name.
    pub id: String,
    pub path: PathBuf,
    /// The result stored in a graded output folder's `results.json`, if it came from one.
    pub stored: Option<SubmissionResult>,
    /// The result of grading it in this viewer (newer than `stored`).
    pub graded: Option<SubmissionResult>,
}

impl Entry {
    pub fn new(id: impl Into<String>, path: impl Into<PathBuf>) -> Entry {
        Entry { id: id.into(), path: path.into(), stored: None, graded: None }
    }

    /// The newest result: the viewer's own, else the stored one.
    pub fn result(&self) -> Option<&SubmissionResult> {
        self.graded.as_ref().or(self.stored.as_ref())
    }

    /// `17.5/20`, or `—` before grading.
    pub fn score_text(&self) -> String {
        match self.result() {
            Some(result) => format!("{}/{}", trim(result.score), trim(result.max_score)),
            None => "—".to_owned(),
        }
    }

    /// See [`status_text`].
    pub fn status_text(&self) -> &'static str {
        status_text(self.result().map(|result| result.status))
    }
}

/// The status in the words of the JSON contract (`graded`, `compile_error`, ...), or `not
/// graded`.
pub fn status_text(status: Option<Status>) -> &'static str {
    match status {
        None => "not graded",
        Some(Status::Graded) => "graded",
        Some(Status::CompileError) => "compile_error",
        Some(Status::NoShaders) => "no_shaders",
        Some(Status::Timeout) => "timeout",
        Some(Status::Crashed) => "crashed",
        Some(Status::InvalidInput) => "invalid_input",
    }
}

/// A score without a trailing `.0`: `17.5`, `20`.
pub fn trim(score: f64) -> String {
    let text = format!("{score:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Why a path cannot be listed.
#[derive(Debug, thiserror::Error)]
pub enum EntriesError {
    /// The path does not exist or cannot be read.
    #[error("cannot read {path}: {source}")]
    Unreadable { path: PathBuf, source: std::io::Error },
    /// `results.json` exists but is not a results document.
    #[error("{path} is not a shadegrade results.json: {message}")]
    Results { path: PathBuf, message: String },
}

fn extension_in(path: &Path, list: &[&str]) -> bool {
    path.extension()
        .and_then(|extension| extension.to_str())
        .is_some_and(|extension| list.iter().any(|known| known.eq_ignore_ascii_case(extension)))
}

/// Whether a file may hold a submission's GLSL (C/C++ or a shader file).
pub fn is_source_file(path: &Path) -> bool {
    extension_in(path, SOURCE_EXTENSIONS) || extension_in(path, SHADER_EXTENSIONS)
}

fn read_sorted(dir: &Path) -> Result<Vec<PathBuf>, EntriesError> {
    let unreadable = |source| EntriesError::Unreadable { path: dir.to_owned(), source };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(unreadable)? {
        let entry = entry.map_err(unreadable)?;
        if !entry.file_name().to_string_lossy().starts_with('.') {
            paths.push(entry.path());
        }
    }
    paths.sort();
    Ok(paths)
}

/// The entries of one path (see the module's documentation).
pub fn entries_of(path: &Path) -> Result<Vec<Entry>, EntriesError> {
    let metadata = std::fs::metadata(path)
        .map_err(|source| EntriesError::Unreadable { path: path.to_owned(), source })?;
    if !metadata.is_dir() {
        return Ok(vec![Entry::new(crate::intake::files::file_name(path), path)]);
    }
    let results = path.join("results.json");
    if results.is_file() {
        return graded_folder(path, &results);
    }
    let children = read_sorted(path)?;
    if children.iter().any(|child| child.is_file() && extension_in(child, SHADER_EXTENSIONS)) {
        return Ok(vec![Entry::new(crate::intake::files::file_name(path), path)]);
    }
    Ok(children
        .into_iter()
        .filter(|child| child.is_dir() || is_source_file(child))
        .map(|child| Entry::new(crate::intake::files::file_name(&child), child))
        .collect())
}

/// The submissions of a graded output folder. A stored path that no longer exists is tried
/// relative to the folder's parent (an output folder moved along with its class).
fn graded_folder(dir: &Path, results: &Path) -> Result<Vec<Entry>, EntriesError> {
    let text = std::fs::read_to_string(results)
        .map_err(|source| EntriesError::Unreadable { path: results.to_owned(), source })?;
    let batch: BatchResult = serde_json::from_str(&text).map_err(|error| {
        EntriesError::Results { path: results.to_owned(), message: error.to_string() }
    })?;
    Ok(batch
        .submissions
        .into_iter()
        .map(|result| {
            let mut path = result.path.clone();
            if !path.exists()
                && path.is_relative()
                && let Some(parent) = dir.parent()
                && parent.join(&path).exists()
            {
                path = parent.join(&path);
            }
            Entry { id: result.id.clone(), path, stored: Some(result), graded: None }
        })
        .collect())
}

/// The entries of every path in order; an id met again gets `-2`, `-3`, ... as in `grade`.
pub fn entries_of_all(paths: &[PathBuf]) -> Result<Vec<Entry>, EntriesError> {
    let mut entries = Vec::new();
    for path in paths {
        add_unique(&mut entries, entries_of(path)?);
    }
    Ok(entries)
}

/// Appends `new` to `entries`, skipping a path already listed and renaming a repeated id.
/// Returns the index of the first entry of `new` (or of the entry already there for it).
pub fn add_unique(entries: &mut Vec<Entry>, new: Vec<Entry>) -> Option<usize> {
    let mut first = None;
    for mut entry in new {
        if let Some(index) = entries.iter().position(|other| other.path == entry.path) {
            first.get_or_insert(index);
            continue;
        }
        let base = entry.id.clone();
        let mut suffix = 2;
        while entries.iter().any(|other| other.id == entry.id) {
            entry.id = format!("{base}-{suffix}");
            suffix += 1;
        }
        first.get_or_insert(entries.len());
        entries.push(entry);
    }
    first
}
