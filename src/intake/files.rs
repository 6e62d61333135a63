//! Which files of a submission intake reads, and how it finds a file the program names.
//!
//! A folder is walked recursively in sorted order (hidden entries skipped), so every run sees
//! the files in the same order. A file the program names (`fopen("Shaders\\Phong.VERT")`,
//! `#include "shaders.h"`) is matched by its last path component, ignoring case: students
//! write absolute Windows paths and rely on case-insensitive file systems.
//! Tests: `tests/intake.rs`.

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
const MAX_FILE_BYTES: u64 = 16 << 20;

/// How deep a folder is walked (a link cycle cannot loop forever).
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

/// Every file under `root`, sorted by name at each level, hidden entries skipped.
pub(crate) fn list_folder(root: &Path, diagnostics: &mut Vec<Diagnostic>) -> Vec<PathBuf> {
    let mut files = Vec::new();
    walk(root, 0, &mut files, diagnostics);
    files
}

fn walk(folder: &Path, depth: usize, files: &mut Vec<PathBuf>, diagnostics: &mut Vec<Diagnostic>) {
    let entries = match std::fs::read_dir(folder) {
        Ok(entries) => entries,
        Err(error) => {
            diagnostics.push(Diagnostic::general(
                Severity::Warning,
                format!("cannot read folder {}: {error}", folder.display()),
            ));
            return;
        }
    };
    let mut paths: Vec<PathBuf> =
        entries.filter_map(|entry| entry.ok().map(|entry| entry.path())).collect();
    paths.sort();
    for path in paths {
        let name = file_name(&path);
        if name.starts_with('.') || name == "__MACOSX" {
            continue;
        }
        // Follows links; a link to nowhere is skipped.
        let Ok(metadata) = std::fs::metadata(&path) else { continue };
        if metadata.is_dir() {
            if depth < MAX_DEPTH {
                walk(&path, depth + 1, files, diagnostics);
            }
        } else if metadata.is_file() {
            files.push(path);
        }
    }
}

/// Reads and decodes one file. A file that cannot be read, is too large, or is binary (has a
/// NUL byte) is skipped with a note, and `None` comes back.
pub(crate) fn read_text(path: &Path, diagnostics: &mut Vec<Diagnostic>) -> Option<SourceFile> {
    let size = std::fs::metadata(path).map(|metadata| metadata.len()).unwrap_or(0);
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
    match std::fs::read(path) {
        Ok(bytes) => text_of(path, &bytes, diagnostics),
        Err(error) => {
            diagnostics.push(Diagnostic::general(
                Severity::Warning,
                format!("cannot read {}: {error}", path.display()),
            ));
            None
        }
    }
}

/// Decodes bytes read from `path`, or notes that they are binary.
pub(crate) fn text_of(
    path: &Path,
    bytes: &[u8],
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<SourceFile> {
    if bytes.contains(&0) {
        diagnostics.push(Diagnostic::general(
            Severity::Note,
            format!("{} is a binary file (it has NUL bytes); skipped", path.display()),
        ));
        return None;
    }
    Some(SourceFile::from_bytes(path, bytes))
}

/// The file a program in `folder` names as `written`: that relative path if it exists, else a
/// file in `folder` with the same last component, ignoring case.
pub(crate) fn find_next_to(folder: &Path, written: &str) -> Option<PathBuf> {
    let relative = written.replace('\\', "/");
    let relative_path = Path::new(&relative);
    if relative_path.is_relative() {
        let candidate = folder.join(relative_path);
        if candidate.is_file() {
            return Some(candidate);
        }
    }
    let wanted = base_name(written).to_lowercase();
    let mut entries: Vec<PathBuf> = std::fs::read_dir(folder)
        .ok()?
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .collect();
    entries.sort();
    entries.into_iter().find(|path| path.is_file() && file_name(path).to_lowercase() == wanted)
}
