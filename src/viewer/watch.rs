//! Live reload: the viewer polls the modification times of a submission's files (every
//! [`POLL_INTERVAL`], no file-notification crate) and regrades when one changes, appears or
//! disappears. A folder's own time is watched too, so a file added to it counts.
//!
//! Tests: `tests/viewer.rs`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

/// How often the files are looked at.
pub const POLL_INTERVAL: Duration = Duration::from_millis(500);

/// The files of one submission and the times they had when it was last graded.
#[derive(Debug, Clone)]
pub struct FileWatch {
    files: Vec<(PathBuf, Option<SystemTime>)>,
    last_poll: Instant,
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|metadata| metadata.modified()).ok()
}

impl FileWatch {
    /// Watches `files` from their times now.
    pub fn new(files: impl IntoIterator<Item = PathBuf>) -> FileWatch {
        let mut paths: Vec<PathBuf> = files.into_iter().collect();
        paths.sort();
        paths.dedup();
        let files = paths
            .into_iter()
            .map(|path| {
                let time = modified(&path);
                (path, time)
            })
            .collect();
        FileWatch { files, last_poll: Instant::now() }
    }

    /// The files watched.
    pub fn files(&self) -> impl Iterator<Item = &PathBuf> {
        self.files.iter().map(|(path, _)| path)
    }

    /// Looks at the files now: true when any changed since the last look (and remembers the new
    /// times, so one change is reported once).
    pub fn changed_now(&mut self) -> bool {
        self.last_poll = Instant::now();
        let mut changed = false;
        for (path, time) in &mut self.files {
            let now = modified(path);
            if now != *time {
                *time = now;
                changed = true;
            }
        }
        changed
    }

    /// [`FileWatch::changed_now`], at most once per [`POLL_INTERVAL`]; false in between.
    pub fn poll(&mut self) -> bool {
        if self.last_poll.elapsed() < POLL_INTERVAL {
            return false;
        }
        self.changed_now()
    }
}
