//! Which files of a submission intake reads: containment, limits, and how a file the program
//! names is found.
//!
//! A submission is its root: the folder or the single file the user names. Nothing outside it
//! is ever read (DESIGN.md, Inputs: containment), so a student cannot make the grader show
//! another file's bytes in the feedback, on Gradescope or in the report:
//! - a folder is walked recursively in sorted order (hidden entries skipped), so every run sees
//!   the files in the same order;
//! - a symbolic link is followed only when its target resolves inside the root; a link that
//!   leaves it (`phong.vert -> /etc/passwd`) or dangles is not read, and a note names the link,
//!   never its target's content; a link to a folder is not walked (the folder itself is, when
//!   it lies inside the root);
//! - only regular files are opened (a FIFO would block, `/dev/zero` never ends), each at most
//!   [`MAX_FILE_BYTES`], at most [`MAX_ENTRIES`] entries walked and [`MAX_TOTAL_BYTES`] read
//!   per submission; what is skipped gets a note;
//! - a single-file submission is that file alone: the files it `#include`s or opens are looked
//!   for among the submission's own files, so a class folder of single files never lets one
//!   student's program read another's.
//!
//! A file the program names (`fopen("Shaders\\Phong.VERT")`, `#include "shaders.h"`) is matched
//! by its last path component, ignoring case: students write absolute Windows paths and rely on
//! case-insensitive file systems. Tests: `tests/intake.rs` (containment: `containment_*`).

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Severity};
use crate::source::SourceFile;

/// C and C++ sources and headers.
const C_EXTENSIONS: [&str; 13] =
    ["c", "cc", "cpp", "cxx", "c++", "h", "hh", "hpp", "hxx", "inl", "ino", "m", "mm"];

/// Shader files, some of which may turn out to be C (a `.vsh` holding `STRINGIFY(...)`).
const SHADER_EXTENSIONS: [&str; 17] = [
    "vert", "frag", "vs", "fs", "glsl", "vsh", "fsh", "shader", "geom", "gs", "gsh", "comp",
    "tesc", "tese", "glslv", "glslf", "glslg",
];

/// Files larger than this are not source code a student wrote (models, dumps).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// At most this many bytes are read from one submission's files in all (a few hundred C files
/// of [`MAX_FILE_BYTES`] each would otherwise fill a worker's memory).
pub const MAX_TOTAL_BYTES: u64 = 64 << 20;

/// At most this many folder entries are looked at per submission (a homework is a few files;
/// an unpacked `node_modules` or a deep tree is not walked to the end).
pub const MAX_ENTRIES: usize = 10_000;

/// How deep a folder is walked.
const MAX_DEPTH: usize = 16;

/// The lowercase extension of a path or name, empty when it has none.
pub(crate) fn extension_of(path: impl AsRef<Path>) -> String {
    path.as_ref()
        .extension()
        .map(|extension| extension.to_string_lossy().to_lowercase())
        .unwrap_or_default()
}

pub(crate) fn is_c_extension(extension: &str) -> bool {
    C_EXTENSIONS.contains(&extension)
}

pub(crate) fn is_shader_extension(extension: &str) -> bool {
    SHADER_EXTENSIONS.contains(&extension)
}

/// The last component of a path as a program writes it, with `/` or `\` separators.
pub(crate) fn base_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path).trim()
}

/// The file name of a path, for messages and shader names.
pub(crate) fn file_name(path: &Path) -> String {
    path.file_name()
        .map_or_else(|| path.display().to_string(), |name| name.to_string_lossy().into_owned())
}

/// What a submission may read: everything that resolves inside its root, within the limits.
#[derive(Debug)]
pub struct Root {
    /// The root as the user named it: file paths in messages and results start with it.
    given: PathBuf,
    /// The root with every link resolved: what containment is decided against.
    canonical: PathBuf,
    /// Bytes read so far, against [`MAX_TOTAL_BYTES`].
    bytes_read: u64,
    /// Whether the note about [`MAX_TOTAL_BYTES`] was given.
    total_noted: bool,
}

/// One entry of a submission, as [`Root::walk`] finds it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Entry {
    /// A regular file inside the root (perhaps reached through a link that stays inside).
    File {
        /// The path as the submission shows it (the root as given, then the names inside it).
        path: PathBuf,
        /// Its path relative to the root, `/`-separated.
        relative: String,
        size: u64,
    },
    /// An entry that is not read: a link out of the root or to nothing, a FIFO, a device.
    Skipped { relative: String, why: &'static str },
}

impl Root {
    /// The root of a submission at `path` (a folder or a file). `Err` when it cannot be
    /// resolved (it does not exist).
    pub fn new(path: &Path) -> std::io::Result<Root> {
        let canonical = std::fs::canonicalize(path)?;
        Ok(Root { given: path.to_owned(), canonical, bytes_read: 0, total_noted: false })
    }

    /// Whether the root is a folder (else a single file).
    pub fn is_folder(&self) -> bool {
        self.canonical.is_dir()
    }

    /// Every entry under the root in sorted order, hidden ones skipped, at most
    /// [`MAX_ENTRIES`] looked at (a note says when the walk stopped early). A single-file root
    /// is one entry.
    pub fn walk(&self, diagnostics: &mut Vec<Diagnostic>) -> Vec<Entry> {
        let mut entries = Vec::new();
        if self.is_folder() {
            let mut budget = MAX_ENTRIES;
            self.walk_folder(&self.canonical, "", 0, &mut budget, &mut entries);
            if budget == 0 {
                diagnostics.push(Diagnostic::general(
                    Severity::Warning,
                    format!(
                        "the submission has more than {MAX_ENTRIES} files and folders; only the \
                         first {MAX_ENTRIES} in name order were looked at"
                    ),
                ));
            }
        } else {
            let relative = file_name(&self.given);
            entries.push(self.classify(&self.given, relative));
        }
        entries
    }

    fn walk_folder(
        &self,
        folder: &Path,
        relative: &str,
        depth: usize,
        budget: &mut usize,
        entries: &mut Vec<Entry>,
    ) {
        let Ok(listing) = std::fs::read_dir(folder) else { return };
        let mut names: Vec<std::ffi::OsString> =
            listing.filter_map(|entry| entry.ok().map(|entry| entry.file_name())).collect();
        names.sort();
        for name in names {
            if *budget == 0 {
                return;
            }
            *budget -= 1;
            let name_text = name.to_string_lossy();
            if name_text.starts_with('.') || name_text == "__MACOSX" {
                continue;
            }
            let child_relative = if relative.is_empty() {
                name_text.into_owned()
            } else {
                format!("{relative}/{name_text}")
            };
            let path = folder.join(&name);
            let Ok(metadata) = std::fs::symlink_metadata(&path) else { continue };
            if metadata.is_dir() {
                if depth < MAX_DEPTH {
                    self.walk_folder(&path, &child_relative, depth + 1, budget, entries);
                }
                continue;
            }
            let shown = self.given.join(&child_relative);
            entries.push(self.classify(&shown, child_relative));
        }
    }

    /// What an entry that is not a real folder is: a readable file, or skipped and why.
    fn classify(&self, shown: &Path, relative: String) -> Entry {
        match self.resolve(shown) {
            Ok((_, size)) => Entry::File { path: shown.to_owned(), relative, size },
            Err(why) => Entry::Skipped { relative, why },
        }
    }

    /// The canonical path and size of a file that may be read, or why it may not.
    fn resolve(&self, path: &Path) -> Result<(PathBuf, u64), &'static str> {
        let canonical = std::fs::canonicalize(path).map_err(|_| "a link to nothing")?;
        let inside = canonical == self.canonical || canonical.starts_with(&self.canonical);
        if !inside {
            return Err("a link to a file outside the submission");
        }
        let metadata = std::fs::metadata(&canonical).map_err(|_| "unreadable")?;
        if metadata.is_dir() {
            return Err("a link to a folder");
        }
        if !metadata.is_file() {
            return Err("not a regular file (a FIFO, socket or device)");
        }
        Ok((canonical, metadata.len()))
    }

    /// Reads and decodes one file of the submission. A file outside the root, not regular,
    /// too large, binary (it has a NUL byte), past the submission's byte limit, or unreadable
    /// is skipped with a note naming it, and `None` comes back.
    pub fn read_text(
        &mut self,
        path: &Path,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<SourceFile> {
        let bytes = self.read_bytes(path, diagnostics)?;
        // NUL is looked for after decoding: UTF-16 text has NUL bytes, not NUL characters.
        let file = SourceFile::from_bytes(path, &bytes);
        if file.text.contains('\0') {
            diagnostics.push(Diagnostic::general(
                Severity::Note,
                format!("{} is a binary file (it has NUL bytes); skipped", path.display()),
            ));
            return None;
        }
        if file.is_legacy_encoding() {
            // Named inside the submission (`shaders/phong.frag`), as the student knows it.
            let inside = path
                .strip_prefix(&self.given)
                .ok()
                .filter(|inside| !inside.as_os_str().is_empty())
                .or_else(|| path.file_name().map(Path::new))
                .unwrap_or(path);
            diagnostics.push(Diagnostic::general(
                Severity::Note,
                format!(
                    "{} is not UTF-8; it was read as {}{}",
                    inside.display(),
                    file.encoding,
                    if file.encoding == "EUC-KR" { " (CP949)" } else { "" }
                ),
            ));
        }
        Some(file)
    }

    fn read_bytes(&mut self, path: &Path, diagnostics: &mut Vec<Diagnostic>) -> Option<Vec<u8>> {
        let (canonical, size) = match self.resolve(path) {
            Ok(found) => found,
            Err(why) => {
                diagnostics.push(Diagnostic::general(
                    Severity::Warning,
                    format!("{} is {why}; not read", path.display()),
                ));
                return None;
            }
        };
        if size > MAX_FILE_BYTES {
            diagnostics.push(Diagnostic::general(
                Severity::Note,
                format!(
                    "{} is {} MiB, too large to be source code; skipped",
                    path.display(),
                    size >> 20
                ),
            ));
            return None;
        }
        if self.bytes_read + size > MAX_TOTAL_BYTES {
            if !self.total_noted {
                self.total_noted = true;
                diagnostics.push(Diagnostic::general(
                    Severity::Warning,
                    format!(
                        "the submission's source files pass {} MiB in all; {} and the files \
                         after it were not read",
                        MAX_TOTAL_BYTES >> 20,
                        path.display()
                    ),
                ));
            }
            return None;
        }
        // Read at most one byte more than the limit, whatever the file grew to since.
        let mut bytes = Vec::with_capacity(size as usize);
        let read = std::fs::File::open(&canonical)
            .and_then(|file| file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes));
        match read {
            Ok(_) if bytes.len() as u64 > MAX_FILE_BYTES => {
                diagnostics.push(Diagnostic::general(
                    Severity::Note,
                    format!("{} is too large to be source code; skipped", path.display()),
                ));
                None
            }
            Ok(_) => {
                self.bytes_read += bytes.len() as u64;
                Some(bytes)
            }
            Err(error) => {
                diagnostics.push(Diagnostic::general(
                    Severity::Warning,
                    format!("cannot read {}: {error}", path.display()),
                ));
                None
            }
        }
    }

    /// The bytes of a file for fingerprinting (`grade --resume`): the same rules as
    /// [`Root::read_text`], without notes.
    pub fn read_for_fingerprint(&mut self, path: &Path) -> Option<Vec<u8>> {
        self.read_bytes(path, &mut Vec::new())
    }
}

/// The note for an entry [`Root::walk`] skipped, naming the entry (never its target).
pub(crate) fn skipped_note(relative: &str, why: &str) -> Diagnostic {
    Diagnostic::general(Severity::Warning, format!("{relative} is {why}; not read"))
}

/// The name of a regular file in `folder` whose name is `base_name` ignoring case, if there is
/// one: for telling a student that the file their single-file submission opens lies beside it.
/// Only names are compared; nothing is read.
pub(crate) fn exists_beside(folder: &Path, base_name: &str) -> Option<String> {
    let wanted = base_name.to_lowercase();
    let mut names: Vec<String> = std::fs::read_dir(folder)
        .ok()?
        .take(MAX_ENTRIES)
        .filter_map(|entry| entry.ok())
        .filter(|entry| entry.file_type().is_ok_and(|kind| kind.is_file()))
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names.into_iter().find(|name| name.to_lowercase() == wanted)
}
