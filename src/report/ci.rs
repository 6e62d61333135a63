//! The formats CI servers read, for `check --format github` and `check --junit FILE`: GitHub
//! Actions workflow commands (one annotation per diagnostic and per failed check) with a
//! Markdown job summary, and JUnit XML (one test case per check) for GitLab and Jenkins.
//! Every message is the result's own (made in `report::words`); this module only escapes
//! and arranges them.
//!
//! Tests: `tests/cli.rs` (the annotation and JUnit shapes, through the binary) and the unit
//! tests below (the escapes).

use crate::diag::Severity;
use crate::result::SubmissionResult;

use super::labels;
use super::markdown::cell;

/// A workflow command's message as GitHub's runner reads it (`@actions/core`'s
/// `escapeData`): `%`, CR and LF percent-encoded, so a message never ends the command early.
pub fn escape_data(text: &str) -> String {
    text.replace('%', "%25").replace('\r', "%0D").replace('\n', "%0A")
}

/// A workflow command's property value (`escapeProperty`): the data escapes, and `:` and `,`,
/// which delimit properties.
pub fn escape_property(text: &str) -> String {
    escape_data(text).replace(':', "%3A").replace(',', "%2C")
}

/// One workflow command line: `::NAME key=value,...::message`, ending in a newline.
fn command(name: &str, properties: &[(&str, String)], message: &str) -> String {
    let properties: Vec<String> =
        properties.iter().map(|(key, value)| format!("{key}={}", escape_property(value))).collect();
    let separator = if properties.is_empty() { "" } else { " " };
    format!("::{name}{separator}{}::{}\n", properties.join(","), escape_data(message))
}

/// The annotations of one submission: `::error`, `::warning` or `::notice` per diagnostic, at
/// its file, line and column where it has them, then `::error title=shadegrade CHECK` per
/// failed check, at its evidence's file and line where the probes found one. A submission
/// that lost no points and has no diagnostics gets none.
pub fn github_annotations(submission: &SubmissionResult) -> String {
    let mut out = String::new();
    for diagnostic in &submission.diagnostics {
        let name = match diagnostic.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "notice",
        };
        let mut properties = Vec::new();
        if !diagnostic.file.is_empty() {
            properties.push(("file", diagnostic.file.clone()));
            if diagnostic.line > 0 {
                properties.push(("line", diagnostic.line.to_string()));
                if diagnostic.column > 0 {
                    properties.push(("col", diagnostic.column.to_string()));
                }
            }
        }
        out.push_str(&command(name, &properties, &diagnostic.message));
    }
    for check in submission.checks.iter().filter(|check| !check.passed) {
        let mut properties = Vec::new();
        if let Some(evidence) = &check.evidence
            && let (Some(file), Some(line)) = (&evidence.file, evidence.line)
        {
            properties.push(("file", file.clone()));
            properties.push(("line", line.to_string()));
        }
        properties.push(("title", format!("shadegrade {}", check.id)));
        out.push_str(&command("error", &properties, &check.message));
    }
    out
}

/// The Markdown job summary GitHub shows on the run's page (`$GITHUB_STEP_SUMMARY`): the
/// score, a table of the checks with their points and messages, and the named mistakes.
pub fn github_summary(submission: &SubmissionResult) -> String {
    let mut out = format!("## shadegrade: {}\n\n", cell(&submission.id));
    out.push_str(&format!(
        "**Score: {} / {}** ({})\n\n",
        labels::points(submission.score),
        labels::points(submission.max_score),
        labels::status_label(submission.status),
    ));
    if submission.status != crate::result::Status::Graded {
        out.push_str(&format!("{}\n\n", cell(labels::status_explanation(submission.status))));
    }
    if !submission.checks.is_empty() {
        out.push_str("| check | result | points | message |\n| --- | --- | --- | --- |\n");
        for check in &submission.checks {
            out.push_str(&format!(
                "| {} | {} | {} / {} | {} |\n",
                check.id,
                if check.passed { "PASS" } else { "FAIL" },
                labels::points(check.score),
                labels::points(check.max_score),
                cell(&check.message),
            ));
        }
        out.push('\n');
    }
    if !submission.mistakes.is_empty() {
        out.push_str("### Likely mistakes\n\n");
        for mistake in &submission.mistakes {
            out.push_str(&format!("- `{}`: {}\n", mistake.id, cell(&mistake.message)));
        }
        out.push('\n');
    }
    out
}

/// Text as XML character data or an attribute value in double quotes. Characters XML 1.0
/// cannot hold at all (control characters other than tab, CR and LF) become U+FFFD.
pub fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for character in text.chars() {
        match character {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(character),
            control if control.is_control() && (control as u32) < 0x20 => out.push('\u{FFFD}'),
            other => out.push(other),
        }
    }
    out
}

/// JUnit XML for one submission graded under the rubric named `rubric`: one
/// `<testsuite name="shadegrade">`, one `<testcase classname="shadegrade.RUBRIC" name="CHECK">`
/// per check, a `<failure message="...">` in each failed one, and the score in `<system-out>`.
pub fn junit_xml(rubric: &str, submission: &SubmissionResult) -> String {
    let failures = submission.checks.iter().filter(|check| !check.passed).count();
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str(&format!(
        "<testsuite name=\"shadegrade\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" \
         time=\"{:.3}\">\n",
        submission.checks.len(),
        submission.seconds.max(0.0),
    ));
    let classname = escape_xml(&format!("shadegrade.{rubric}"));
    for check in &submission.checks {
        out.push_str(&format!("  <testcase classname=\"{classname}\" name=\"{}\"", check.id));
        if check.passed {
            out.push_str("/>\n");
        } else {
            let points =
                format!("{} / {}", labels::points(check.score), labels::points(check.max_score));
            out.push_str(&format!(
                ">\n    <failure message=\"{}\" type=\"{}\">{}</failure>\n  </testcase>\n",
                escape_xml(&check.message),
                escape_xml(&points),
                escape_xml(&check.message),
            ));
        }
    }
    out.push_str(&format!(
        "  <system-out>{}</system-out>\n</testsuite>\n",
        escape_xml(&format!(
            "{}: {} / {} ({})",
            submission.id,
            labels::points(submission.score),
            labels::points(submission.max_score),
            labels::status_label(submission.status),
        )),
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_and_properties_are_escaped_as_actions_core_does() {
        assert_eq!(escape_data("50%\r\nnext: a, b"), "50%25%0D%0Anext: a, b");
        assert_eq!(escape_property("C:\\a,b.c\n"), "C%3A\\a%2Cb.c%0A");
    }

    #[test]
    fn xml_text_is_escaped() {
        assert_eq!(
            escape_xml("a<b & \"c\" 'd'>\u{1}"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;\u{FFFD}"
        );
    }
}
