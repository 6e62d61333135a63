//! A class: the submissions of one or more class folders, as `grade`, `bench` and the viewer
//! list them. Every entry of a folder (a file or a folder, not hidden) is one submission, named
//! by its file name; an id met again gets `-2`, `-3`, .... The output folder is never a
//! submission, and may not lie inside one. An entry that is a link whose target leaves its
//! class folder (an unpacked archive can hold such links) is listed but refused: it is graded
//! as `invalid_input` without being read.
//!
//! Each entry also has the path the outputs show for it: the class folder's own name and the
//! entry's name in it (`submissions/alice.c`, `tuesday/same.c`), whatever path the folder was
//! given by, so that no output carries the folders above the class (an instructor's home),
//! two entries of the same name in two class folders stay apart, and the viewer finds the
//! submissions of an output folder that lies beside its class.
//!
//! Tests: `tests/batch.rs` (listing) and `tests/containment.rs` (links).

use std::path::{Path, PathBuf};

/// One submission of a class.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClassEntry {
    /// The entry's name in the class folder (a student id, or a file name).
    pub id: String,
    pub path: PathBuf,
    /// The path the outputs show instead of `path`: the class folder's name and the entry's.
    pub shown: PathBuf,
    /// Why it is not read, when it is not.
    pub refused: Option<Refusal>,
}

impl ClassEntry {
    /// An entry that is read, with this id, shown by its folder's name and its own.
    pub fn new(id: impl Into<String>, path: impl Into<PathBuf>) -> ClassEntry {
        let path = path.into();
        let shown = match path.file_name() {
            Some(name) => {
                let folder = path.parent().and_then(Path::file_name).unwrap_or_default();
                Path::new(folder).join(name)
            }
            None => path.clone(),
        };
        ClassEntry { id: id.into(), path, shown, refused: None }
    }
}

/// Why an entry of a class folder is not read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Refusal {
    #[error("{name} is a link to a file or folder outside the class folder; it was not read")]
    LinkOutOfClass { name: String },
}

/// Why a class cannot be listed.
#[derive(Debug, thiserror::Error)]
pub enum ClassError {
    #[error("cannot read the class folder {folder}: {source}")]
    Unreadable { folder: PathBuf, source: std::io::Error },
    #[error(
        "the output folder {out} is inside the submission {submission}: it would be graded as \
         part of it; choose an output folder outside the class"
    )]
    OutputInside { out: PathBuf, submission: PathBuf },
}

/// The submissions of the class folders, in order: each folder's entries sorted by name,
/// hidden ones and the output folder left out.
pub fn class_entries(dirs: &[PathBuf], out: Option<&Path>) -> Result<Vec<ClassEntry>, ClassError> {
    // The output folder may exist already (a rerun), or be made later: its canonical path is
    // its parent's, canonical, with its name.
    let out = out.and_then(|out| {
        std::fs::canonicalize(out).ok().or_else(|| {
            let parent = out.parent().filter(|parent| !parent.as_os_str().is_empty());
            Some(
                std::fs::canonicalize(parent.unwrap_or(Path::new(".")))
                    .ok()?
                    .join(out.file_name()?),
            )
        })
    });
    let mut entries: Vec<ClassEntry> = Vec::new();
    let mut taken = std::collections::HashSet::new();
    for dir in dirs {
        let unreadable = |source| ClassError::Unreadable { folder: dir.clone(), source };
        let folder = std::fs::canonicalize(dir).map_err(unreadable)?;
        // Entries are shown under the folder's own name (`.` and `..` have none as written:
        // the canonical folder's).
        let shown_folder =
            PathBuf::from(dir.file_name().or(folder.file_name()).unwrap_or_default());
        let mut names = Vec::new();
        for entry in std::fs::read_dir(dir).map_err(unreadable)? {
            names.push(entry.map_err(unreadable)?.file_name());
        }
        names.sort();
        for name in names {
            let path = dir.join(&name);
            let id = name.to_string_lossy().into_owned();
            let canonical = std::fs::canonicalize(&path).ok();
            if id.starts_with('.') || (out.is_some() && canonical == out) {
                continue;
            }
            if let (Some(out), Some(entry)) = (&out, &canonical)
                && out.starts_with(entry)
            {
                return Err(ClassError::OutputInside { out: out.clone(), submission: path });
            }
            let inside = canonical.as_ref().is_none_or(|target| target.starts_with(&folder));
            let refused = (!inside).then(|| Refusal::LinkOutOfClass { name: id.clone() });
            let mut unique = id.clone();
            let mut suffix = 2;
            while !taken.insert(unique.clone()) {
                unique = format!("{id}-{suffix}");
                suffix += 1;
            }
            let shown = shown_folder.join(&name);
            entries.push(ClassEntry { id: unique, path, shown, refused });
        }
    }
    Ok(entries)
}
