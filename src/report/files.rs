//! Writing the reports of a batch to disk: `results.json`, `grades.csv`, `report.html` (and
//! `changes.json` with `grade --compare`) in the output folder, and `feedback.txt`, the
//! Gradescope `results.json` and the measured curves (`curve-*.svg`) in each submission's own
//! folder. Every file is written atomically (to `NAME.tmp`, then renamed), so a reader
//! never sees half a report and an interrupted run leaves the previous one in place.
//!
//! Tests: `tests/report.rs`.

use std::ffi::OsString;
use std::fs;
use std::io::{self, Write};
use std::path::{Component, Path, PathBuf};

use crate::result::{BatchResult, ChangesResult};

use super::{csv, feedback, gradescope, html, json};

/// Writes `bytes` to `path` by writing `path.tmp` and renaming it over `path`.
/// The parent folder must exist.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_replacing(path, bytes, true)
}

/// [`write_atomic`] without waiting for the disk: what a killed run leaves is still the old
/// file or the new one, but after the operating system itself stops (a power cut) the file may
/// be empty. For the images, which a run makes again: `grade --resume` regrades a submission
/// whose images are missing or empty. Syncing the images took 19 ms a submission here (0.3 s
/// for a class of 16, `perf trace`), more on a network home folder.
pub fn write_unsynced(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_replacing(path, bytes, false)
}

/// `path.tmp`, where a file is made before it is renamed to `path`.
fn temporary_of(path: &Path) -> PathBuf {
    let mut temporary = OsString::from(path.as_os_str());
    temporary.push(".tmp");
    PathBuf::from(temporary)
}

fn write_replacing(path: &Path, bytes: &[u8], sync: bool) -> io::Result<()> {
    let temporary = temporary_of(path);
    let written = (|| {
        let mut file = fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        if sync {
            file.sync_all()?;
        }
        fs::rename(&temporary, path)
    })();
    if written.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    written
}

/// Puts at `path` the same bytes as `original` (a file written before, which holds `bytes`)
/// as a second name for it: a hard link made as `path.tmp` and renamed over `path`, so that
/// nothing reads half of it. A link allocates no inode and writes no data (file creation was
/// an eighth of `grade --out`'s time on this machine's ext4); where links cannot be made,
/// `bytes` are written as [`write_unsynced`] does.
pub fn link_atomic(original: &Path, path: &Path, bytes: &[u8]) -> io::Result<()> {
    let temporary = temporary_of(path);
    let _ = fs::remove_file(&temporary);
    let linked = fs::hard_link(original, &temporary).and_then(|()| fs::rename(&temporary, path));
    // A rename between two names of one file does nothing and leaves `path.tmp` (`path` was a
    // link to `original` already, from an earlier pass): it goes either way.
    let _ = fs::remove_file(&temporary);
    if linked.is_err() {
        return write_unsynced(path, bytes);
    }
    linked
}

/// The file in an output folder that a run holds locked while it writes there.
pub const LOCK_FILE: &str = ".shadegrade.lock";

/// An output folder held by one run: a second `grade` or `check` into the same folder is
/// refused while the first runs, instead of interleaving their files. The lock is the
/// operating system's (`flock`), so it ends with the process however it ends, and a stale
/// lock file from a killed run never blocks the next one.
#[derive(Debug)]
pub struct OutputLock {
    _file: fs::File,
}

/// Why an output folder cannot be held.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    #[error(
        "another shadegrade run is writing into {0}; wait for it to finish, or choose another \
         output folder"
    )]
    Busy(PathBuf),
    #[error("cannot lock the output folder {path}: {source}")]
    Io { path: PathBuf, source: io::Error },
}

impl OutputLock {
    /// Creates `out` when missing and locks it for this process.
    pub fn acquire(out: &Path) -> Result<OutputLock, LockError> {
        let failed = |source| LockError::Io { path: out.to_owned(), source };
        fs::create_dir_all(out).map_err(failed)?;
        let file = fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(out.join(LOCK_FILE))
            .map_err(failed)?;
        match file.try_lock() {
            Ok(()) => Ok(OutputLock { _file: file }),
            Err(fs::TryLockError::WouldBlock) => Err(LockError::Busy(out.to_owned())),
            Err(fs::TryLockError::Error(source)) => Err(failed(source)),
        }
    }
}

/// Writes `curve-QUANTITY.svg` in `folder` for each of the submission's measured curves
/// (`curve-diffuse.svg`, `curve-attenuation.svg`).
pub fn write_curves(folder: &Path, submission: &crate::result::SubmissionResult) -> io::Result<()> {
    for curve in &submission.curves {
        let name = format!("curve-{}.svg", curve.quantity);
        write_atomic(&folder.join(name), super::curves::svg(curve).as_bytes())?;
    }
    Ok(())
}

/// Whether `id` names one folder inside the output folder (not `..`, no separators).
fn is_single_component(id: &str) -> bool {
    let mut components = Path::new(id).components();
    matches!(components.next(), Some(Component::Normal(_))) && components.next().is_none()
}

/// Writes every report of `batch` under `out` (created when missing): `results.json`,
/// `grades.csv`, `report.html`, and `<id>/feedback.txt` and `<id>/results.json` (Gradescope)
/// for each submission. A submission whose id is not a plain folder name gets no folder of
/// its own; the error that says so comes after everything else was written.
pub fn write_all(out: &Path, batch: &BatchResult) -> io::Result<()> {
    write_all_with_changes(out, batch, None)
}

/// [`write_all`], and with `changes` (`grade --compare`) also `changes.json` and their section
/// of `report.html`.
pub fn write_all_with_changes(
    out: &Path,
    batch: &BatchResult,
    changes: Option<&ChangesResult>,
) -> io::Result<()> {
    fs::create_dir_all(out)?;
    write_atomic(&out.join("results.json"), json::to_json(batch).as_bytes())?;
    write_atomic(&out.join("grades.csv"), csv::grades_csv(batch).as_bytes())?;
    match changes {
        Some(changes) => {
            write_atomic(&out.join("changes.json"), super::changes::to_json(changes).as_bytes())?
        }
        // A changes.json of an earlier run with --compare would describe another run.
        None => match fs::remove_file(out.join("changes.json")) {
            Err(error) if error.kind() != io::ErrorKind::NotFound => return Err(error),
            _ => {}
        },
    }
    write_atomic(
        &out.join("report.html"),
        html::report_html_with_changes(batch, changes).as_bytes(),
    )?;
    let mut refused = Vec::new();
    for submission in &batch.submissions {
        if !is_single_component(&submission.id) {
            refused.push(submission.id.clone());
            continue;
        }
        let folder = out.join(&submission.id);
        fs::create_dir_all(&folder)?;
        write_atomic(&folder.join("feedback.txt"), feedback::feedback_text(submission).as_bytes())?;
        write_atomic(&folder.join("results.json"), gradescope::to_json(submission).as_bytes())?;
        write_curves(&folder, submission)?;
    }
    if refused.is_empty() {
        Ok(())
    } else {
        Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("submission ids that are not folder names got no folder: {refused:?}"),
        ))
    }
}
