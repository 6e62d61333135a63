//! Words the grading reports share: check titles, status names and explanations, points as
//! people write them, which check a catalogue mistake belongs to, and a diagnostic as one
//! block of text. Display only: nothing here decides a grade.
//!
//! Tests: `tests/report.rs` (through the reports that use these).

use crate::diag::Severity;
use crate::result::{
    CheckId, CheckResult, DiagnosticResult, DifferenceMetric, MistakeResult, OverrideResult,
    Status, SubmissionResult,
};

/// A difference metric as a caption names it.
pub fn metric_name(metric: DifferenceMetric) -> &'static str {
    match metric {
        DifferenceMetric::Flip => "FLIP",
        DifferenceMetric::Absolute => "difference",
    }
}

/// What a difference metric's mean is, for a tooltip.
pub fn metric_title(metric: DifferenceMetric) -> &'static str {
    match metric {
        DifferenceMetric::Flip => {
            "mean FLIP error, the perceptual difference (0 identical, 1 most)"
        }
        DifferenceMetric::Absolute => {
            "mean of the largest channel difference per pixel (0 identical, 1 = 255 steps)"
        }
    }
}

/// A short title for a check of DESIGN.md's table.
pub fn check_title(id: CheckId) -> &'static str {
    match id {
        CheckId::Compile => "shaders found, compile and link",
        CheckId::Visibility => "whole model in view, placed as the reference",
        CheckId::Ambient => "ambient term k_a L_a, per channel",
        CheckId::Diffuse => "diffuse term k_d L_d max(l.n, 0)",
        CheckId::Attenuation => "attenuation 1/(a + b d + c d^2), diffuse only",
        CheckId::Naturalness => "natural: finite, smooth, well lit",
        CheckId::Grading => "grading",
    }
}

/// The status as the JSON contract spells it (`compile_error`).
pub fn status_id(status: Status) -> &'static str {
    match status {
        Status::Graded => "graded",
        Status::CompileError => "compile_error",
        Status::NoShaders => "no_shaders",
        Status::Timeout => "timeout",
        Status::Crashed => "crashed",
        Status::InvalidInput => "invalid_input",
    }
}

/// The status in words (`compile error`).
pub fn status_label(status: Status) -> &'static str {
    match status {
        Status::Graded => "graded",
        Status::CompileError => "compile error",
        Status::NoShaders => "no shaders",
        Status::Timeout => "timeout",
        Status::Crashed => "crashed",
        Status::InvalidInput => "invalid input",
    }
}

/// One sentence a student reads about a status that is not `graded`.
pub fn status_explanation(status: Status) -> &'static str {
    match status {
        Status::Graded => "Your shaders were compiled, rendered and compared with the reference.",
        Status::CompileError => {
            "Your shaders were found but do not compile or link, so nothing could be rendered; \
             fix the errors below and submit again."
        }
        Status::NoShaders => {
            "No vertex and fragment shader pair was found in your submission; the GLSL must be \
             in C/C++ string literals or in shader files (.vert, .frag, .glsl, ...)."
        }
        Status::Timeout => {
            "Grading your shaders took longer than the time limit (an endless loop in a shader?)."
        }
        Status::Crashed => {
            "The grader crashed while running your shaders (often a driver crash); tell your \
             instructor."
        }
        Status::InvalidInput => "Your submission could not be read (not a file or folder?).",
    }
}

/// Points as a person writes them: `2`, `17.5`, `0.25`.
pub fn points(value: f64) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    let rounded = (value * 100.0).round() / 100.0;
    let text = format!("{rounded:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_string() } else { text.to_string() }
}

/// The mistakes to show under `check`: none when it passed; else the mistakes that belong to
/// it, and the mistakes that belong to no failed check (so every mistake is shown somewhere).
pub fn mistakes_for_check<'a>(
    submission: &'a SubmissionResult,
    check: &CheckResult,
) -> Vec<&'a MistakeResult> {
    if check.passed {
        return Vec::new();
    }
    let failed =
        |id: CheckId| submission.checks.iter().any(|other| !other.passed && other.id == id);
    submission
        .mistakes
        .iter()
        .filter(|mistake| {
            let own = mistake.id.check();
            !failed(own) || own == check.id
        })
        .collect()
}

/// `error`, `warning` or `note`.
pub fn severity_label(severity: Severity) -> &'static str {
    match severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
        Severity::Note => "note",
    }
}

/// A diagnostic as a block of text: the rendered form with the student's source line when
/// there is one, else `error: file:line:column: message`. No trailing newline.
pub fn diagnostic_text(diagnostic: &DiagnosticResult) -> String {
    if !diagnostic.rendered.trim().is_empty() {
        return diagnostic.rendered.trim_end().to_string();
    }
    let severity = severity_label(diagnostic.severity);
    let place = match (diagnostic.file.is_empty(), diagnostic.line) {
        (true, _) => String::new(),
        (false, 0) => format!("{}: ", diagnostic.file),
        (false, line) => format!("{}:{}:{}: ", diagnostic.file, line, diagnostic.column),
    };
    format!("{severity}: {place}{}", diagnostic.message)
}

/// Whether the submission lost no points.
pub fn full_marks(submission: &SubmissionResult) -> bool {
    submission.status == Status::Graded && submission.score >= submission.max_score - 1e-9
}

/// `text` wrapped at `width` columns, every line starting with `indent`; line breaks already
/// in `text` are kept, and a word longer than a line stands on its own.
pub fn wrap(text: &str, width: usize, indent: &str) -> String {
    let mut out = String::new();
    for paragraph in text.trim_end().lines() {
        let mut line = String::from(indent);
        let mut empty = true;
        for word in paragraph.split_whitespace() {
            if !empty && line.chars().count() + 1 + word.chars().count() > width {
                out.push_str(line.trim_end());
                out.push('\n');
                line = String::from(indent);
                empty = true;
            }
            if !empty {
                line.push(' ');
            }
            line.push_str(word);
            empty = false;
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// An override in one sentence: `The score was set to 18 by TA Kim (computed: 16): reason.`
pub fn override_sentence(overridden: &OverrideResult) -> String {
    let how = match (overridden.add, overridden.set) {
        (Some(add), _) if add >= 0.0 => format!("raised by {} points", points(add)),
        (Some(add), _) => format!("lowered by {} points", points(-add)),
        _ => "set".to_owned(),
    };
    let by = overridden.by.as_deref().map(|by| format!(" by {by}")).unwrap_or_default();
    format!(
        "The score was {how}{by} to {} (computed: {}): {}",
        points(overridden.score),
        points(overridden.computed_score),
        overridden.reason
    )
}
