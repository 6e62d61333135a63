//! `grade --compare OLD_OUT`: what changed for each student against an earlier run's
//! `results.json`: the status, the computed score (the checks' sum, so a change shows even
//! where an override pins the final score), the final score, the named mistakes and each
//! check's verdict and points; students in one run only; and, once, what graded differently
//! (the rubric's name or hash, the version, the backend, the renderer).
//!
//! Tests: `tests/gradebook.rs`.

use std::path::{Path, PathBuf};

use crate::result::{
    BatchResult, ChangeKind, ChangesResult, CheckChange, CheckId, CheckStanding, MistakeId,
    ProvenanceChange, ProvenanceField, Standing, StudentChange, SubmissionResult,
};

/// Scores closer than this are the same (the reports write two decimals).
const SAME_SCORE: f64 = 1e-6;

/// Why an earlier run cannot be compared with.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// OLD_OUT has no results.json.
    #[error("cannot compare with {folder}: there is no {path} (is it a `grade --out` folder?)")]
    Missing { folder: PathBuf, path: PathBuf },
    /// results.json cannot be read or is not shadegrade's document.
    #[error("cannot compare with {path}: {message}")]
    Unreadable { path: PathBuf, message: String },
}

/// Reads OLD_OUT/results.json.
pub fn load_old(folder: &Path) -> Result<BatchResult, CompareError> {
    let path = folder.join("results.json");
    if !path.is_file() {
        return Err(CompareError::Missing { folder: folder.to_owned(), path });
    }
    let text = std::fs::read_to_string(&path).map_err(|error| CompareError::Unreadable {
        path: path.clone(),
        message: error.to_string(),
    })?;
    crate::report::json::from_json(&text).map_err(|error| CompareError::Unreadable {
        path,
        message: format!("not a shadegrade results.json ({error})"),
    })
}

/// The changes of `new` against `old`, the earlier run read from the folder `old_label`.
pub fn compare(old: &BatchResult, new: &BatchResult, old_label: &str) -> ChangesResult {
    let rubric = |batch: &BatchResult| format!("{} {}", batch.rubric, batch.rubric_hash);
    // An older results.json records no rubric hash and no backend: an unrecorded hash is said
    // (with an empty `old`: the rubric may have changed), an unrecorded backend is not.
    let fields = [
        (ProvenanceField::Rubric, (!old.rubric_hash.is_empty()).then(|| rubric(old)), rubric(new)),
        (ProvenanceField::Version, Some(old.version.clone()), new.version.clone()),
        (
            ProvenanceField::Backend,
            Some(old.backend.clone()).filter(|backend| !backend.is_empty()),
            new.backend.clone(),
        ),
        (ProvenanceField::Renderer, Some(old.renderer.clone()), new.renderer.clone()),
    ];
    let mut provenance = Vec::new();
    for (what, was, is) in fields {
        match was {
            Some(was) if was != is => provenance.push(ProvenanceChange { what, old: was, new: is }),
            None if what == ProvenanceField::Rubric => {
                provenance.push(ProvenanceChange { what, old: String::new(), new: is });
            }
            _ => {}
        }
    }

    let mut students = Vec::new();
    let mut unchanged = 0;
    for submission in &new.submissions {
        match old.submissions.iter().find(|earlier| earlier.id == submission.id) {
            None => students.push(StudentChange {
                id: submission.id.clone(),
                change: ChangeKind::New,
                old: None,
                new: Some(standing(submission)),
                checks: Vec::new(),
                mistakes_added: Vec::new(),
                mistakes_removed: Vec::new(),
            }),
            Some(earlier) => match changed(earlier, submission) {
                Some(change) => students.push(change),
                None => unchanged += 1,
            },
        }
    }
    for earlier in &old.submissions {
        if !new.submissions.iter().any(|submission| submission.id == earlier.id) {
            students.push(StudentChange {
                id: earlier.id.clone(),
                change: ChangeKind::Missing,
                old: Some(standing(earlier)),
                new: None,
                checks: Vec::new(),
                mistakes_added: Vec::new(),
                mistakes_removed: Vec::new(),
            });
        }
    }
    ChangesResult {
        tool: "shadegrade".to_owned(),
        version: env!("CARGO_PKG_VERSION").to_owned(),
        old: old_label.to_owned(),
        provenance,
        students,
        unchanged,
    }
}

fn standing(submission: &SubmissionResult) -> Standing {
    Standing {
        status: submission.status,
        score: submission.score,
        computed_score: submission.computed_score(),
        max_score: submission.max_score,
        overridden: submission.overridden.is_some(),
        mistakes: mistakes(submission),
    }
}

fn mistakes(submission: &SubmissionResult) -> Vec<MistakeId> {
    let mut ids: Vec<MistakeId> = submission.mistakes.iter().map(|mistake| mistake.id).collect();
    ids.sort();
    ids.dedup();
    ids
}

fn check_standing(submission: &SubmissionResult, id: CheckId) -> Option<CheckStanding> {
    submission.checks.iter().find(|check| check.id == id).map(|check| CheckStanding {
        passed: check.passed,
        score: check.score,
        max_score: check.max_score,
    })
}

/// The change of one student in both runs, or `None` when nothing a grade depends on changed.
fn changed(old: &SubmissionResult, new: &SubmissionResult) -> Option<StudentChange> {
    let mut ids: Vec<CheckId> = new.checks.iter().map(|check| check.id).collect();
    for check in &old.checks {
        if !ids.contains(&check.id) {
            ids.push(check.id);
        }
    }
    let checks: Vec<CheckChange> = ids
        .into_iter()
        .filter_map(|id| {
            let (was, is) = (check_standing(old, id), check_standing(new, id));
            let same = match (was, is) {
                (Some(was), Some(is)) => {
                    was.passed == is.passed && (was.score - is.score).abs() < SAME_SCORE
                }
                (None, None) => true,
                _ => false,
            };
            (!same).then_some(CheckChange { id, old: was, new: is })
        })
        .collect();
    let (was, is) = (mistakes(old), mistakes(new));
    let mistakes_added: Vec<MistakeId> =
        is.iter().copied().filter(|id| !was.contains(id)).collect();
    let mistakes_removed: Vec<MistakeId> =
        was.iter().copied().filter(|id| !is.contains(id)).collect();
    let scores_same = (old.computed_score() - new.computed_score()).abs() < SAME_SCORE
        && (old.score - new.score).abs() < SAME_SCORE;
    if old.status == new.status
        && scores_same
        && checks.is_empty()
        && mistakes_added.is_empty()
        && mistakes_removed.is_empty()
    {
        return None;
    }
    Some(StudentChange {
        id: new.id.clone(),
        change: ChangeKind::Changed,
        old: Some(standing(old)),
        new: Some(standing(new)),
        checks,
        mistakes_added,
        mistakes_removed,
    })
}
