//! `shadegrade gradescope package`: the Gradescope autograder zip. At the zip's root (where
//! Gradescope looks): `setup.sh` and `run_autograder` (from `gradescope/`, built into the
//! binary), `rubric.toml` (the rubric given, as written, or the built-in one), every model
//! file the rubric names at the same path relative to it, and `shadegrade`, the running
//! binary itself. Nothing else is needed on Gradescope's Ubuntu 22.04 image: the binary needs
//! glibc 2.35 or older (a release build on Debian 12 does; README), and `setup.sh` installs
//! lavapipe for the GPU backend.
//!
//! The zip is written whole to a temporary file and renamed, so a failed run leaves no half
//! zip. Entries carry fixed times (1980-01-01), so the same inputs give the same bytes.
//!
//! Tests: `tests/gradescope.rs` (unpacked into Gradescope's layout and run).

use std::io::{Cursor, Write};
use std::path::{Component, Path, PathBuf};

use anyhow::{Context, bail};
use zip::write::SimpleFileOptions;

use crate::render::BackendChoice;
use crate::scene::ModelSource;
use crate::scene::rubric::{self, HW22, Rubric};

/// `gradescope/setup.sh`, as shipped.
pub const SETUP: &str = include_str!("../gradescope/setup.sh");
/// `gradescope/run_autograder`, as shipped (its `DEADLINE=` and `BACKEND=` lines are set from
/// the options).
pub const RUN_AUTOGRADER: &str = include_str!("../gradescope/run_autograder");

/// What goes into the package.
#[derive(Debug, Clone)]
pub struct PackageOptions {
    /// The rubric file; `None`: the built-in HW#22 rubric.
    pub rubric: Option<PathBuf>,
    /// The binary to ship (the running one, `std::env::current_exe`).
    pub binary: PathBuf,
    /// `check --deadline` inside Gradescope, in seconds.
    pub deadline: u32,
    /// `check --backend` inside Gradescope.
    pub backend: BackendChoice,
}

/// One file of the zip.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// Its path in the zip, `/`-separated, relative to the root.
    pub name: String,
    pub bytes: Vec<u8>,
    pub executable: bool,
}

/// The package's files, in the zip's order. The rubric is read and validated first, so an
/// invalid rubric is refused here (at its file and line) and not on Gradescope.
pub fn entries(options: &PackageOptions) -> anyhow::Result<Vec<Entry>> {
    let (rubric, text) = match &options.rubric {
        Some(path) => {
            let rubric = rubric::load(path)?;
            let text =
                std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
            (rubric, text)
        }
        None => (Rubric::builtin(), HW22.as_bytes().to_vec()),
    };
    let binary = std::fs::read(&options.binary)
        .with_context(|| format!("cannot read the binary {}", options.binary.display()))?;
    let mut entries = vec![
        Entry { name: "setup.sh".to_owned(), bytes: SETUP.as_bytes().to_vec(), executable: true },
        Entry {
            name: "run_autograder".to_owned(),
            bytes: run_autograder(options.deadline, options.backend)?.into_bytes(),
            executable: true,
        },
        Entry { name: "rubric.toml".to_owned(), bytes: text, executable: false },
    ];
    let base = options.rubric.as_deref().and_then(Path::parent).unwrap_or(Path::new(""));
    for scene in &rubric.scenes {
        let ModelSource::File(path) = &scene.model else { continue };
        let name = model_name(base, path).with_context(|| {
            format!(
                "scene `{}`: model {} is not inside the rubric's folder; the package keeps \
                 models beside the rubric, so name it by a path below that folder",
                scene.name,
                path.display()
            )
        })?;
        if entries.iter().any(|entry| entry.name == name) {
            continue;
        }
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        entries.push(Entry { name, bytes, executable: false });
    }
    entries.push(Entry { name: "shadegrade".to_owned(), bytes: binary, executable: true });
    Ok(entries)
}

/// `run_autograder` with the deadline and backend set.
pub fn run_autograder(deadline: u32, backend: BackendChoice) -> anyhow::Result<String> {
    if deadline == 0 {
        bail!("the deadline must be at least 1 second");
    }
    let backend = crate::batch::backend_name(backend);
    let mut found = (false, false);
    let text: Vec<String> = RUN_AUTOGRADER
        .lines()
        .map(|line| {
            if line.starts_with("DEADLINE=") {
                found.0 = true;
                format!("DEADLINE={deadline}")
            } else if line.starts_with("BACKEND=") {
                found.1 = true;
                format!("BACKEND={backend}")
            } else {
                line.to_owned()
            }
        })
        .collect();
    assert!(found == (true, true), "gradescope/run_autograder sets DEADLINE= and BACKEND=");
    Ok(text.join("\n") + "\n")
}

/// A model's path in the zip: its path relative to the rubric's folder, when it is below it.
fn model_name(base: &Path, path: &Path) -> Option<String> {
    let relative = path.strip_prefix(base).ok()?;
    let parts: Vec<&str> = relative
        .components()
        .filter(|component| *component != Component::CurDir)
        .map(|component| match component {
            Component::Normal(part) => part.to_str(),
            _ => None,
        })
        .collect::<Option<_>>()?;
    (!parts.is_empty()).then(|| parts.join("/"))
}

/// The zip's bytes: every entry deflated, executables with mode 0755, others 0644.
pub fn zip_bytes(entries: &[Entry]) -> anyhow::Result<Vec<u8>> {
    let mut writer = zip::ZipWriter::new(Cursor::new(Vec::new()));
    for entry in entries {
        let options = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(if entry.executable { 0o755 } else { 0o644 })
            .large_file(entry.bytes.len() >= u32::MAX as usize);
        writer.start_file(entry.name.as_str(), options)?;
        writer.write_all(&entry.bytes)?;
    }
    Ok(writer.finish()?.into_inner())
}

/// Writes the package to `out` (atomically); returns its entries' names and sizes.
pub fn write(out: &Path, options: &PackageOptions) -> anyhow::Result<Vec<(String, usize)>> {
    let entries = entries(options)?;
    let bytes = zip_bytes(&entries)?;
    crate::report::files::write_atomic(out, &bytes)
        .with_context(|| format!("cannot write {}", out.display()))?;
    Ok(entries.into_iter().map(|entry| (entry.name, entry.bytes.len())).collect())
}
