//! The class at a glance, as numbers: how scores are spread, how many pass each check, how
//! often each mistake is named and by whom, which scenes most students fail, and who is
//! flagged for review. `report.html` draws its summary from these; students are their index
//! in the batch, so every count can link to the students behind it.
//!
//! Tests: `tests/report.rs`.

use crate::result::{BatchResult, CheckId, MistakeId, Status};

use super::csv;

/// The histogram's bins: `BINS` equal ranges below full marks, and full marks on their own.
pub const BINS: usize = 10;

/// One bar of the score histogram: scores in `[low, high)`, or exactly full marks.
#[derive(Debug, Clone, PartialEq)]
pub struct Bin {
    pub low: f64,
    pub high: f64,
    /// Whether this is the full-marks bar (`low == high == max_score`).
    pub full_marks: bool,
    /// Graded submissions in the bin.
    pub graded: usize,
    /// Submissions not graded to the end (score 0), in the first bin only.
    pub not_graded: usize,
}

/// How a check went over the class.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckTally {
    pub id: CheckId,
    /// The submissions that have a result for it.
    pub run: usize,
    pub passed: usize,
    /// The students for whom it did not pass, in batch order.
    pub failed: Vec<usize>,
}

/// A named mistake and the students it was named for, in batch order.
#[derive(Debug, Clone, PartialEq)]
pub struct MistakeTally {
    pub id: MistakeId,
    pub students: Vec<usize>,
}

/// A rubric scene and the students who fail some check in it, in batch order.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneTally {
    pub scene: String,
    pub students: Vec<usize>,
}

/// The whole class summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Insights {
    pub histogram: Vec<Bin>,
    /// In the table's column order.
    pub checks: Vec<CheckTally>,
    /// Most often named first; ties in catalogue order.
    pub mistakes: Vec<MistakeTally>,
    /// Most often failed first; ties in the order the results name them.
    pub scenes: Vec<SceneTally>,
    /// The students flagged for review, in batch order.
    pub review: Vec<usize>,
}

/// The summary of `batch`.
pub fn insights(batch: &BatchResult) -> Insights {
    let max = batch.max_score;
    let width = if max > 0.0 { max / BINS as f64 } else { 1.0 };
    let mut histogram: Vec<Bin> = (0..BINS)
        .map(|index| Bin {
            low: index as f64 * width,
            high: (index + 1) as f64 * width,
            full_marks: false,
            graded: 0,
            not_graded: 0,
        })
        .collect();
    histogram.push(Bin { low: max, high: max, full_marks: true, graded: 0, not_graded: 0 });
    for submission in &batch.submissions {
        if submission.status != Status::Graded {
            histogram[0].not_graded += 1;
            continue;
        }
        let score = if submission.score.is_finite() { submission.score } else { 0.0 };
        // Full marks as `labels::full_marks` decides them; else the range it falls in.
        let index = if score >= max - 1e-9 {
            BINS
        } else {
            ((score / width).floor().max(0.0) as usize).min(BINS - 1)
        };
        histogram[index].graded += 1;
    }

    let checks = csv::check_columns(batch)
        .into_iter()
        .map(|id| {
            let mut tally = CheckTally { id, run: 0, passed: 0, failed: Vec::new() };
            for (index, submission) in batch.submissions.iter().enumerate() {
                if let Some(check) = submission.checks.iter().find(|check| check.id == id) {
                    tally.run += 1;
                    if check.passed {
                        tally.passed += 1;
                    } else {
                        tally.failed.push(index);
                    }
                }
            }
            tally
        })
        .collect();

    let mut mistakes: Vec<MistakeTally> = MistakeId::ALL
        .into_iter()
        .map(|id| MistakeTally {
            id,
            students: (0..batch.submissions.len())
                .filter(|&index| {
                    batch.submissions[index].mistakes.iter().any(|mistake| mistake.id == id)
                })
                .collect(),
        })
        .filter(|tally| !tally.students.is_empty())
        .collect();
    mistakes.sort_by_key(|tally| std::cmp::Reverse(tally.students.len()));

    let mut scenes: Vec<SceneTally> = Vec::new();
    for (index, submission) in batch.submissions.iter().enumerate() {
        for scene in submission.checks.iter().flat_map(|check| &check.failed_scenes) {
            let tally = match scenes.iter().position(|tally| tally.scene == *scene) {
                Some(position) => &mut scenes[position],
                None => {
                    scenes.push(SceneTally { scene: scene.clone(), students: Vec::new() });
                    scenes.last_mut().expect("just pushed")
                }
            };
            if tally.students.last() != Some(&index) {
                tally.students.push(index);
            }
        }
    }
    scenes.sort_by_key(|tally| std::cmp::Reverse(tally.students.len()));

    let review = (0..batch.submissions.len())
        .filter(|&index| !batch.submissions[index].review.is_empty())
        .collect();
    Insights { histogram, checks, mistakes, scenes, review }
}
