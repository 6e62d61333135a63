//! A class spread over machines: `grade --shard K/N` grades the K-th of N contiguous parts of
//! the class's submissions in the class's order (sorted names, folder by folder), and
//! [`merge`] puts the shards' results back together in that order, so that the merged
//! results.json, grades.csv and report.html are those of the class graded at once. The
//! engines that run the shards (a Slurm array, a Kubernetes indexed Job, a CI matrix) do the
//! distribution; each shard is one shadegrade process.
//!
//! Contiguous parts, not every N-th submission: the merged order is then the shards' own
//! orders one after another, whatever order the folders are named in, and a shard's results
//! say where they start (`ShardResult::first`). Parts differ in size by one at most.
//!
//! Tests: `tests/batch.rs` (three shards merged against the class at once).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use crate::result::{BatchResult, ShardResult};

/// Shard `index` of `count`, 1-based as `K/N` is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `K/N` with 1 <= K <= N (`--shard 2/8`).
    fn from_str(text: &str) -> Result<Shard, String> {
        let parsed = text
            .split_once('/')
            .and_then(|(k, n)| Some((k.trim().parse::<usize>().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) if index >= 1 && index <= count => Ok(Shard { index, count }),
            _ => Err(format!("`{text}` is not K/N with 1 <= K <= N (such as 1/4)")),
        }
    }
}

impl Shard {
    /// The positions of this shard's submissions in a class of `size`.
    pub fn range(self, size: usize) -> std::ops::Range<usize> {
        let bound = |index: usize| index * size / self.count;
        bound(self.index - 1)..bound(self.index)
    }

    /// What the shard's results.json records.
    pub fn result(self, size: usize) -> ShardResult {
        ShardResult {
            index: self.index,
            count: self.count,
            class_size: size,
            first: self.range(size).start,
        }
    }
}

/// The shards' documents (each from an output folder, named for the errors) as one, in the
/// class's order: every shard of one run exactly once, each whole, all graded by the same
/// version and rubric with the same backend. The renderer is every shard's, each once.
pub fn merge(shards: &[(PathBuf, BatchResult)]) -> anyhow::Result<BatchResult> {
    let Some((first_path, first)) = shards.first() else { bail!("no shard to merge") };
    let Some(first_shard) = first.shard else {
        bail!("{}: not a shard (it was not graded with --shard K/N)", first_path.display())
    };
    let mut slots: Vec<Option<&(PathBuf, BatchResult)>> = vec![None; first_shard.count];
    for entry in shards {
        let (path, batch) = entry;
        let Some(shard) = batch.shard else {
            bail!("{}: not a shard (it was not graded with --shard K/N)", path.display())
        };
        if (shard.count, shard.class_size) != (first_shard.count, first_shard.class_size) {
            bail!(
                "{} is shard {}/{} of a class of {}, {} shard {}/{} of a class of {}: not one run",
                path.display(),
                shard.index,
                shard.count,
                shard.class_size,
                first_path.display(),
                first_shard.index,
                first_shard.count,
                first_shard.class_size
            );
        }
        for (what, this, theirs) in [
            ("version", &batch.version, &first.version),
            ("rubric", &batch.rubric, &first.rubric),
            ("rubric hash", &batch.rubric_hash, &first.rubric_hash),
            ("backend", &batch.backend, &first.backend),
        ] {
            if this != theirs {
                bail!(
                    "{} was graded with {what} {this}, {} with {theirs}: grade every shard alike",
                    path.display(),
                    first_path.display()
                );
            }
        }
        let expected = Shard { index: shard.index, count: shard.count }.range(shard.class_size);
        if shard.first != expected.start || batch.submissions.len() != expected.len() {
            bail!(
                "{}: shard {}/{} should hold {} submissions from position {}, and holds {} from {}",
                path.display(),
                shard.index,
                shard.count,
                expected.len(),
                expected.start,
                batch.submissions.len(),
                shard.first
            );
        }
        let slot = &mut slots[shard.index - 1];
        if let Some((other, _)) = slot {
            bail!(
                "{} and {} are both shard {}/{}",
                other.display(),
                path.display(),
                shard.index,
                shard.count
            );
        }
        *slot = Some(entry);
    }
    let missing: Vec<String> = slots
        .iter()
        .enumerate()
        .filter(|(_, slot)| slot.is_none())
        .map(|(at, _)| format!("{}/{}", at + 1, first_shard.count))
        .collect();
    if !missing.is_empty() {
        bail!("shard(s) {} missing", missing.join(", "));
    }
    let mut submissions = Vec::with_capacity(first_shard.class_size);
    let mut renderers: Vec<String> = Vec::new();
    for (_, batch) in slots.into_iter().flatten() {
        // A shard with nothing to grade (a class smaller than N) rendered nothing.
        let renderers_of = if batch.submissions.is_empty() { "" } else { batch.renderer.as_str() };
        for renderer in renderers_of.split("; ").filter(|renderer| !renderer.is_empty()) {
            if !renderers.iter().any(|known| known == renderer) {
                renderers.push(renderer.to_owned());
            }
        }
        submissions.extend(batch.submissions.iter().cloned());
    }
    Ok(BatchResult {
        tool: first.tool.clone(),
        version: first.version.clone(),
        rubric: first.rubric.clone(),
        max_score: first.max_score,
        renderer: renderers.join("; "),
        rubric_hash: first.rubric_hash.clone(),
        backend: first.backend.clone(),
        submissions,
        roster: None,
        shard: None,
    })
}

/// Copies each submission's folder (images, feedback) from the shard output `from` into `to`.
pub fn copy_student_folders(from: &Path, batch: &BatchResult, to: &Path) -> anyhow::Result<()> {
    for submission in &batch.submissions {
        let source = from.join(&submission.id);
        if source.is_dir() {
            copy_folder(&source, &to.join(&submission.id))
                .with_context(|| format!("cannot copy {}", source.display()))?;
        }
    }
    Ok(())
}

fn copy_folder(from: &Path, to: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let kind = entry.file_type()?;
        if kind.is_dir() {
            copy_folder(&entry.path(), &to.join(entry.file_name()))?;
        } else if kind.is_file() {
            std::fs::copy(entry.path(), to.join(entry.file_name()))?;
        }
    }
    Ok(())
}
