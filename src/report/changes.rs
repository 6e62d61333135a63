//! The changes since an earlier run (`grade --compare OLD_OUT`) in words: what graded
//! differently, said once, then one paragraph per student that changed (status, score, named
//! mistakes, and one line per check that changed: `diffuse  passed 4/4 -> failed 0/4`), the
//! students in one run only, and a count. `grade` prints it after the summary table;
//! `changes.json` is the [`ChangesResult`] itself, and `report.html` shows the same lines.
//!
//! Tests: `tests/gradebook.rs`.

use crate::result::{
    ChangeKind, ChangesResult, CheckStanding, ProvenanceChange, ProvenanceField, Standing,
    StudentChange,
};

use super::labels;

/// `changes.json`: the document, pretty-printed, ending in a newline.
pub fn to_json(changes: &ChangesResult) -> String {
    let mut text = serde_json::to_string_pretty(changes).expect("changes serialize");
    text.push('\n');
    text
}

/// One sentence per part of the provenance that changed.
pub fn provenance_line(changes: &ChangesResult, change: &ProvenanceChange) -> String {
    let old = &changes.old;
    match change.what {
        ProvenanceField::Rubric if change.old.is_empty() => format!(
            "the rubric may have changed since {old}: its results.json records no rubric hash \
             (an older shadegrade wrote it); now {}",
            change.new
        ),
        ProvenanceField::Rubric => {
            format!("the rubric changed since {old}: {} -> {}", change.old, change.new)
        }
        ProvenanceField::Version => {
            format!("shadegrade's version changed since {old}: {} -> {}", change.old, change.new)
        }
        ProvenanceField::Backend => {
            format!("the backend changed since {old}: {} -> {}", change.old, change.new)
        }
        ProvenanceField::Renderer => {
            format!("the renderer changed since {old}: {} -> {}", change.old, change.new)
        }
    }
}

fn score(standing: &Standing) -> String {
    format!("{}/{}", labels::points(standing.score), labels::points(standing.max_score))
}

fn standing_words(standing: &Standing) -> String {
    let mut text = format!("{}, {}", labels::status_label(standing.status), score(standing));
    if standing.overridden {
        text.push_str(&format!(
            " (override; computed {})",
            labels::points(standing.computed_score)
        ));
    }
    text
}

/// What changed for one student, in one line: `bora.c: status graded -> compile error, ...`
/// (the checks come in [`check_lines`]).
pub fn student_line(change: &StudentChange) -> String {
    format!("{}: {}", change.id, student_summary(change))
}

/// [`student_line`] without the id: `status graded -> compile error, ...`.
pub fn student_summary(change: &StudentChange) -> String {
    let (old, new) = match (&change.old, &change.new, change.change) {
        (_, Some(new), ChangeKind::New) => {
            return format!("new in this run ({})", standing_words(new));
        }
        (Some(old), _, ChangeKind::Missing) => {
            return format!("missing from this run (was {})", standing_words(old));
        }
        (Some(old), Some(new), _) => (old, new),
        _ => return "changed".to_owned(),
    };
    let mut parts = Vec::new();
    if old.status != new.status {
        parts.push(format!(
            "status {} -> {}",
            labels::status_label(old.status),
            labels::status_label(new.status)
        ));
    }
    let computed_changed = (old.computed_score - new.computed_score).abs() >= 1e-6;
    // Without an override the computed score is the score, said once.
    let any_override = old.overridden || new.overridden;
    if computed_changed {
        parts.push(format!(
            "{} {} -> {}",
            if any_override { "computed score" } else { "score" },
            labels::points(old.computed_score),
            labels::points(new.computed_score)
        ));
    }
    let final_changed = (old.score - new.score).abs() >= 1e-6 || old.overridden != new.overridden;
    if any_override && final_changed {
        let mark = |standing: &Standing| if standing.overridden { " (override)" } else { "" };
        parts.push(format!(
            "final score {}{} -> {}{}",
            labels::points(old.score),
            mark(old),
            labels::points(new.score),
            mark(new)
        ));
    } else if any_override && computed_changed {
        parts.push(format!("final score {} kept by its override", labels::points(new.score)));
    }
    for (sign, ids) in [("+", &change.mistakes_added), ("-", &change.mistakes_removed)] {
        if !ids.is_empty() {
            let ids: Vec<String> = ids.iter().map(|id| format!("{sign}{id}")).collect();
            parts.push(format!("mistakes {}", ids.join(" ")));
        }
    }
    if parts.is_empty() {
        parts.push("checks changed".to_owned());
    }
    parts.join(", ")
}

fn check_words(standing: Option<&CheckStanding>) -> String {
    match standing {
        None => "not run".to_owned(),
        Some(check) => format!(
            "{} {}/{}",
            if check.passed { "passed" } else { "failed" },
            labels::points(check.score),
            labels::points(check.max_score)
        ),
    }
}

/// One line per check that changed: `diffuse: passed 4/4 -> failed 0/4`.
pub fn check_lines(change: &StudentChange) -> Vec<String> {
    change
        .checks
        .iter()
        .map(|check| {
            format!(
                "{}: {} -> {}",
                check.id,
                check_words(check.old.as_ref()),
                check_words(check.new.as_ref())
            )
        })
        .collect()
}

/// The count at the end: `2 of 5 students changed since OLD (3 unchanged)`.
pub fn count_line(changes: &ChangesResult) -> String {
    let changed = changes.students.len();
    if changed == 0 {
        return format!(
            "no student changed since {} ({} unchanged)",
            changes.old, changes.unchanged
        );
    }
    format!("{changed} student(s) changed since {} ({} unchanged)", changes.old, changes.unchanged)
}

/// The whole text `grade --compare` prints after the summary table.
pub fn changes_text(changes: &ChangesResult) -> String {
    let mut text = format!("\nChanges since {}\n", changes.old);
    for change in &changes.provenance {
        text.push_str(&labels::wrap(&provenance_line(changes, change), 88, "  "));
    }
    for student in &changes.students {
        text.push_str(&format!("  {}\n", student_line(student)));
        for line in check_lines(student) {
            text.push_str(&format!("      {line}\n"));
        }
    }
    text.push_str(&format!("{}\n", count_line(changes)));
    text
}
