//! The resume store: each finished submission's result kept in `OUT/<id>/resume.json` with a
//! fingerprint of its files and of the grading configuration, so that `grade --resume` regrades
//! only what changed (an interrupted run loses nothing it had finished). The fingerprint reads
//! the submission under intake's containment rules.
//!
//! Tests: `tests/batch.rs` (`resume_*`, `a_fingerprint_*`, `fnv1a64_*`).

use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{BatchError, GradeConfig};
use crate::result::SubmissionResult;
use crate::scene::rubric;

/// The file in `OUT/<id>/` that keeps one submission's result for `resume`.
pub const STORED_RESULT: &str = "resume.json";

/// A submission's stored result: `OUT/<id>/resume.json`.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct Stored {
    /// [`fingerprint`] of the submission's files, mixed with the grading configuration.
    pub fingerprint: String,
    /// The renderer that graded it.
    pub renderer: String,
    pub result: SubmissionResult,
}

pub(super) fn read_stored(path: &Path) -> Option<Stored> {
    serde_json::from_slice(&fs::read(path).ok()?).ok()
}

pub(super) fn write_stored(out: &Path, id: &str, stored: &Stored) -> Result<(), BatchError> {
    let folder = out.join(id);
    let path = folder.join(STORED_RESULT);
    fs::create_dir_all(&folder)
        .map_err(|source| BatchError::Write { path: folder.clone(), source })?;
    let mut text = serde_json::to_string_pretty(stored)
        .map_err(|error| BatchError::Write { path: path.clone(), source: error.into() })?;
    text.push('\n');
    write_atomic(&path, text.as_bytes())
}

/// Whether the images a stored result names, and the own values' image where there is one,
/// are all in `folder` and not empty. Images are written without waiting for the disk
/// (`report::files::write_unsynced`): after a power cut one may be empty, and its submission
/// is then graded again.
pub(super) fn images_intact(folder: &Path, result: &SubmissionResult) -> bool {
    let non_empty = |name: &str| fs::metadata(folder.join(name)).is_ok_and(|file| file.len() > 0);
    let own_values = folder.join(crate::report::images::OWN_VALUES_IMAGE);
    result.images.iter().all(|images| {
        [&images.student, &images.reference, &images.difference].into_iter().all(|n| non_empty(n))
    }) && fs::metadata(own_values).ok().is_none_or(|file| file.len() > 0)
}

/// Writes a file with the crate's one atomic writer, so that a reader, or a rerun after
/// Ctrl-C, sees the old file or the new one, never half of one.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BatchError> {
    crate::report::files::write_atomic(path, bytes)
        .map_err(|source| BatchError::Write { path: path.to_owned(), source })
}

/// What a stored result depends on besides the submission's files: the tool's version, the
/// worker configuration and the rubric's text.
pub(super) fn config_key(grade: &GradeConfig) -> Vec<u8> {
    let mut key = format!("shadegrade {}\n", env!("CARGO_PKG_VERSION")).into_bytes();
    key.extend(serde_json::to_vec(grade).expect("the grade config serializes"));
    key.push(b'\n');
    match &grade.rubric {
        Some(path) => key.extend(fs::read(path).unwrap_or_default()),
        None => key.extend(rubric::HW22.as_bytes()),
    }
    key
}

pub(super) fn submission_fingerprint(config_key: &[u8], path: &Path) -> String {
    let mut hasher = Fnv1a64::new();
    hasher.write_framed(config_key);
    hash_submission(&mut hasher, path);
    format!("fnv1a64:{:016x}", hasher.finish())
}

/// A fingerprint of a submission (a file or a folder): FNV-1a over the relative paths, sizes
/// and contents of its files, in name order, read under intake's containment rules
/// (`intake::files`: nothing outside the submission is read, special files are never opened).
/// It does not depend on where the submission is, on its own name, or on modification times.
pub fn fingerprint(path: &Path) -> u64 {
    let mut hasher = Fnv1a64::new();
    hash_submission(&mut hasher, path);
    hasher.finish()
}

fn hash_submission(hasher: &mut Fnv1a64, path: &Path) {
    let Ok(mut root) = crate::intake::files::Root::new(path) else {
        hasher.write(b"unreadable");
        return;
    };
    let single_file = !root.is_folder();
    for entry in root.walk(&mut Vec::new()) {
        match entry {
            crate::intake::files::Entry::File { path, relative, size } => {
                // A single-file submission's own name is not part of what it is.
                hasher.write_framed(if single_file { b"" } else { relative.as_bytes() });
                hasher.write(b"file");
                hasher.write(&size.to_le_bytes());
                match root.read_for_fingerprint(&path) {
                    Some(bytes) => hasher.write_framed(&bytes),
                    None => hasher.write(b"unread"),
                }
            }
            crate::intake::files::Entry::Skipped { relative, why } => {
                hasher.write_framed(relative.as_bytes());
                hasher.write(b"skipped");
                hasher.write_framed(why.as_bytes());
            }
        }
    }
}

/// The rubric's hash that every result records (`Provenance::rubric_hash`): FNV-1a (64 bits)
/// over the rubric's canonical text ([`Rubric::canonical_text`](rubric::Rubric::canonical_text):
/// its values once parsed, so comments and formatting do not count), then over the bytes of
/// each model file its scenes draw, framed by their length (an unreadable one as `unread`),
/// written `fnv1a64:` and 16 lowercase hex digits. It tells two rubrics apart; it is no
/// protection against someone who makes two differ on purpose with the same hash.
pub fn rubric_hash(rubric: &rubric::Rubric) -> String {
    let mut hasher = Fnv1a64::new();
    hasher.write_framed(rubric.canonical_text().as_bytes());
    for scene in &rubric.scenes {
        if let crate::scene::ModelSource::File(path) = &scene.model {
            match fs::read(path) {
                Ok(bytes) => hasher.write_framed(&bytes),
                Err(_) => hasher.write(b"unread"),
            }
        }
    }
    format!("fnv1a64:{:016x}", hasher.finish())
}

/// The 64-bit FNV-1a hash (Fowler, Noll, Vo), written out because std's `DefaultHasher` may
/// change between Rust releases and stored fingerprints must not.
#[derive(Debug, Clone, Copy)]
pub struct Fnv1a64(u64);

impl Default for Fnv1a64 {
    fn default() -> Fnv1a64 {
        Fnv1a64::new()
    }
}

impl Fnv1a64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    pub fn new() -> Fnv1a64 {
        Fnv1a64(Fnv1a64::OFFSET_BASIS)
    }

    pub fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(Fnv1a64::PRIME);
        }
    }

    /// The length, then the bytes: two fields never run into each other.
    fn write_framed(&mut self, bytes: &[u8]) {
        self.write(&(bytes.len() as u64).to_le_bytes());
        self.write(bytes);
    }

    pub fn finish(&self) -> u64 {
        self.0
    }
}
