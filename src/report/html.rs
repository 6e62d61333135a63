//! `report.html`: the page an instructor opens (offline) to look at a whole class: a header
//! with the rubric, renderer, class size, mean score and provenance (version, backend, rubric
//! hash); the gradebook's panels when `grade` was given them (the changes since an earlier
//! run, the overrides with their reasons, what the roster did not match); the class summary (a
//! score histogram in inline SVG, the pass rate of each check, each mistake named with its
//! count, the scenes most students fail, the students flagged for review;
//! [`super::insights`] counts them); and a table with one row per student (the roster's name
//! and student id under the id): status, score (an override's, with its reason), a cell per
//! check (its message as a tooltip), the named mistakes, and thumbnails of reference |
//! student | difference for the scenes that differ most (all scenes one click away).
//!
//! The page has one script, [`SCRIPT`], the tool's own and inline (no network): it sorts the
//! table by a column and filters it by status, failed check, mistake and scene, from the
//! controls or from the URL's query (`report.html?mistake=flat_shading#students`, which is
//! where every count of the summary links). Without scripts the controls stay hidden, every
//! row shows, and the page reads top to bottom; each count is followed by links to the
//! students' rows (`#s1`, in batch order).
//!
//! The report is written at `OUT/report.html` and images are linked relative to it, as
//! `<id>/<file>`. Everything from a submission (ids, paths, file names, messages,
//! diagnostics) is escaped with [`escape_html`], in text and in attributes, and every URL is
//! built with [`relative_url`], which percent-encodes each path segment.
//!
//! Tests: `tests/report.rs` (including headless Chromium: a screenshot, the DOM, filtering
//! and sorting by the URL).

use std::fmt::Write as _;

use crate::diag::Severity;
use crate::result::{
    BatchResult, ChangesResult, CheckId, CheckResult, DifferenceMetric, SceneImages, Status,
    SubmissionResult,
};

use super::insights::{self, Insights};
use super::{changes, csv, labels};

/// Scenes shown as thumbnails in a row before "all scenes": the ones that differ most.
/// One keeps a row short enough to see a dozen students at once.
const SCENES_SHOWN: usize = 1;
/// Thumbnail width in CSS pixels.
const THUMBNAIL_WIDTH: u32 = 64;

/// `text` safe in HTML text and in a double- or single-quoted attribute value.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for character in text.chars() {
        match character {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            other => out.push(other),
        }
    }
    out
}

/// One URL path segment: every byte outside `A-Z a-z 0-9 - _ . ~` percent-encoded (UTF-8),
/// so `/`, `?`, `#`, `:`, spaces, quotes and `<` can neither end the segment nor the attribute.
pub fn encode_path_segment(segment: &str) -> String {
    let mut out = String::with_capacity(segment.len());
    for byte in segment.bytes() {
        if byte.is_ascii_alphanumeric() || matches!(byte, b'-' | b'_' | b'.' | b'~') {
            out.push(byte as char);
        } else {
            let _ = write!(out, "%{byte:02X}");
        }
    }
    out
}

/// The URL of `file` (relative to the submission's folder, `/`-separated) from the report,
/// which sits beside the submission folders: `<id>/<file>`, each segment percent-encoded.
/// The id is one segment whatever it contains, so it cannot start a scheme such as
/// `javascript:`; a `.` or `..` segment (never a real name inside the output folder, and
/// percent-encoding does not stop a browser from resolving it) becomes `_`, so a link never
/// leaves the output folder.
pub fn relative_url(id: &str, file: &str) -> String {
    let segment = |text: &str| match text {
        "." | ".." => "_".to_string(),
        other => encode_path_segment(other),
    };
    let mut url = segment(id);
    for part in file.split('/') {
        url.push('/');
        url.push_str(&segment(part));
    }
    url
}

/// The id of a student's row: `s1`, `s2`, ... in batch order, whatever the student's id holds.
pub fn row_anchor(index: usize) -> String {
    format!("s{}", index + 1)
}

/// The link that shows the table filtered to `key=value` (`mistake`, `check`, `scene`,
/// `status`): a query the script reads, and the table's anchor, where a page without scripts
/// goes too.
pub fn filter_url(key: &str, value: &str) -> String {
    format!("?{key}={}#students", encode_path_segment(value))
}

/// The whole page.
pub fn report_html(batch: &BatchResult) -> String {
    report_html_with_changes(batch, None)
}

/// The whole page, with a section on the changes since an earlier run (`grade --compare`).
pub fn report_html_with_changes(batch: &BatchResult, changes: Option<&ChangesResult>) -> String {
    let columns = csv::check_columns(batch);
    let insights = insights::insights(batch);
    let mut page = String::new();
    let title = format!(
        "shadegrade: {} ({} submission{})",
        batch.rubric,
        batch.submissions.len(),
        if batch.submissions.len() == 1 { "" } else { "s" }
    );
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        escape_html(&title)
    );
    header(&mut page, batch);
    gradebook(&mut page, batch, changes);
    summary(&mut page, batch, &insights);
    page.push_str("<main>\n");
    filters(&mut page, batch, &insights, &columns);
    legend(&mut page);
    page.push_str(
        "<table class=\"class\" id=\"students\">\n<thead>\n<tr>\
         <th data-key=\"student\">Student</th><th data-key=\"status\">Status</th>",
    );
    page.push_str("<th data-key=\"score\">Score</th>");
    for id in &columns {
        let max = batch
            .submissions
            .iter()
            .flat_map(|submission| &submission.checks)
            .find(|check| check.id == *id)
            .map(|check| check.max_score)
            .unwrap_or(0.0);
        let _ = write!(
            page,
            "<th class=\"check-head\" data-key=\"{0}\" title=\"{1}\">{0}<small>{2} pt</small></th>",
            escape_html(id.as_str()),
            escape_html(labels::check_title(*id)),
            labels::points(max),
        );
    }
    page.push_str(
        "<th data-key=\"mistakes\">Mistakes</th><th class=\"scenes-head\">Scenes: reference | \
         student | difference <small>(the most different; all on a click)</small></th></tr>\n\
         </thead>\n<tbody>\n",
    );
    for (index, submission) in batch.submissions.iter().enumerate() {
        row(&mut page, index, submission, &columns);
    }
    page.push_str("</tbody>\n");
    footer_row(&mut page, batch, &columns);
    page.push_str("</table>\n</main>\n");
    let _ = write!(
        page,
        "<footer>Written by {} {}. Images are linked relative to this file: keep it beside the \
         submission folders. Each student's folder also holds <code>feedback.txt</code> and \
         Gradescope's <code>results.json</code>.</footer>\n<script>{SCRIPT}</script>\n\
         </body>\n</html>\n",
        escape_html(&batch.tool),
        escape_html(&batch.version),
    );
    page
}

fn header(page: &mut String, batch: &BatchResult) {
    let count = batch.submissions.len();
    let mean = if count == 0 {
        "no submissions".to_string()
    } else {
        let mean =
            batch.submissions.iter().map(|submission| submission.score).sum::<f64>() / count as f64;
        let percent = if batch.max_score > 0.0 {
            format!(" ({:.0}%)", 100.0 * mean / batch.max_score)
        } else {
            String::new()
        };
        format!("{} / {}{percent}", labels::points(mean), labels::points(batch.max_score))
    };
    let full = batch.submissions.iter().filter(|submission| labels::full_marks(submission)).count();
    let mut not_graded = Vec::new();
    for status in [
        Status::CompileError,
        Status::NoShaders,
        Status::Timeout,
        Status::Crashed,
        Status::InvalidInput,
    ] {
        let n = batch.submissions.iter().filter(|submission| submission.status == status).count();
        if n > 0 {
            not_graded.push(format!("{n} {}", labels::status_label(status)));
        }
    }
    let not_graded = if not_graded.is_empty() { "none".to_string() } else { not_graded.join(", ") };
    let _ = write!(
        page,
        "<header>\n<h1>shadegrade report <span class=\"rubric\">{rubric}</span></h1>\n\
         <dl class=\"facts\">\n\
         <div><dt>Rubric</dt><dd>{rubric}</dd></div>\n\
         <div><dt>Renderer</dt><dd>{renderer}</dd></div>\n\
         <div><dt>Class size</dt><dd>{count}</dd></div>\n\
         <div><dt>Mean score</dt><dd>{mean}</dd></div>\n\
         <div><dt>Full marks</dt><dd>{full}</dd></div>\n\
         <div><dt>Not graded</dt><dd>{not_graded}</dd></div>\n\
         <div><dt>Graded with</dt><dd class=\"provenance\">shadegrade {version}, backend \
         {backend}, rubric hash <code>{hash}</code></dd></div>\n\
         </dl>\n</header>\n",
        rubric = escape_html(&batch.rubric),
        renderer = escape_html(&batch.renderer),
        version = escape_html(&batch.version),
        backend =
            escape_html(if batch.backend.is_empty() { "not recorded" } else { &batch.backend }),
        hash = escape_html(if batch.rubric_hash.is_empty() {
            "not recorded"
        } else {
            &batch.rubric_hash
        }),
    );
}

/// What the gradebook added: the changes since an earlier run, the overrides with their
/// reasons, and what the roster did not match; nothing when none was asked for.
fn gradebook(page: &mut String, batch: &BatchResult, changes: Option<&ChangesResult>) {
    let anchor = |id: &str| {
        batch
            .submissions
            .iter()
            .position(|submission| submission.id == id)
            .map(|index| format!("<a href=\"#{}\">{}</a>", row_anchor(index), escape_html(id)))
            .unwrap_or_else(|| escape_html(id))
    };
    let overridden: Vec<(usize, &SubmissionResult)> = batch
        .submissions
        .iter()
        .enumerate()
        .filter(|(_, submission)| submission.overridden.is_some())
        .collect();
    if changes.is_none() && overridden.is_empty() && batch.roster.is_none() {
        return;
    }
    page.push_str("<section class=\"summary gradebook\" aria-label=\"gradebook\">\n");
    if let Some(changes) = changes {
        let _ = write!(
            page,
            "<div class=\"panel wide\" id=\"changes\"><h2>Changes since {}</h2>",
            escape_html(&changes.old)
        );
        for change in &changes.provenance {
            let _ = write!(
                page,
                "<p class=\"provenance-change\">{}</p>",
                escape_html(&changes::provenance_line(changes, change))
            );
        }
        page.push_str("<ul class=\"tallies\">");
        for student in &changes.students {
            let _ = write!(
                page,
                "<li>{}: {}",
                anchor(&student.id),
                escape_html(&changes::student_summary(student))
            );
            let checks = changes::check_lines(student);
            if !checks.is_empty() {
                page.push_str("<ul class=\"checks-changed\">");
                for check in checks {
                    let _ = write!(page, "<li><code>{}</code></li>", escape_html(&check));
                }
                page.push_str("</ul>");
            }
            page.push_str("</li>");
        }
        let _ = writeln!(
            page,
            "</ul><p class=\"muted\">{}</p></div>",
            escape_html(&changes::count_line(changes))
        );
    }
    if !overridden.is_empty() {
        page.push_str(
            "<div class=\"panel wide\" id=\"overrides\"><h2>Overrides</h2><ul class=\"tallies\">",
        );
        for (_, submission) in &overridden {
            if let Some(overridden) = &submission.overridden {
                let _ = write!(
                    page,
                    "<li>{}: {}</li>",
                    anchor(&submission.id),
                    escape_html(&labels::override_sentence(overridden))
                );
            }
        }
        page.push_str("</ul></div>\n");
    }
    if let Some(roster) = &batch.roster {
        let _ = write!(
            page,
            "<div class=\"panel wide\" id=\"roster\"><h2>Roster ({})</h2>",
            escape_html(&roster.file)
        );
        if roster.unmatched_submissions.is_empty() && roster.unmatched_rows.is_empty() {
            page.push_str(
                "<p>Every submission matched a roster row and every row a submission.</p>",
            );
        }
        if !roster.unmatched_submissions.is_empty() {
            let ids: Vec<String> =
                roster.unmatched_submissions.iter().map(|id| anchor(id)).collect();
            let _ = write!(page, "<p>Submissions no roster row matches: {}</p>", ids.join(", "));
        }
        if !roster.unmatched_rows.is_empty() {
            let rows: Vec<String> = roster
                .unmatched_rows
                .iter()
                .map(|row| {
                    escape_html(&format!("{} ({} {})", row.submission, row.student_id, row.name))
                })
                .collect();
            let _ = write!(
                page,
                "<p>Roster rows no submission matches (nothing handed in?): {}</p>",
                rows.join(", ")
            );
        }
        page.push_str("</div>\n");
    }
    page.push_str("</section>\n");
}

/// `values` as one attribute value the script splits at `|`.
fn joined<'a>(values: impl IntoIterator<Item = &'a str>) -> String {
    escape_html(&values.into_iter().collect::<Vec<_>>().join("|"))
}

fn row(page: &mut String, index: usize, submission: &SubmissionResult, columns: &[CheckId]) {
    let status = labels::status_id(submission.status);
    let failed = submission.checks.iter().filter(|check| !check.passed);
    let mut scenes: Vec<&str> = Vec::new();
    for scene in submission.checks.iter().flat_map(|check| &check.failed_scenes) {
        if !scenes.contains(&scene.as_str()) {
            scenes.push(scene);
        }
    }
    let _ = write!(
        page,
        "<tr class=\"student status-{status}\" id=\"{}\" data-id=\"{}\" data-status=\"{status}\" \
         data-score=\"{}\" data-check=\"{}\" data-mistake=\"{}\" data-scene=\"{}\">",
        row_anchor(index),
        escape_html(&submission.id),
        if submission.score.is_finite() { submission.score } else { 0.0 },
        joined(failed.map(|check| check.id.as_str())),
        joined(submission.mistakes.iter().map(|mistake| mistake.id.as_str())),
        joined(scenes),
    );

    // Student: the id links to the feedback the student gets.
    let _ = write!(
        page,
        "<td class=\"id\"><a href=\"{}\">{}</a>",
        escape_html(&relative_url(&submission.id, "feedback.txt")),
        escape_html(&submission.id),
    );
    if let Some(student) = &submission.student {
        let _ = write!(
            page,
            "<div class=\"student-name\">{} <span class=\"student-id\">{}</span></div>",
            escape_html(&student.name),
            escape_html(&student.student_id),
        );
    }
    let path = submission.path.to_string_lossy();
    if !path.is_empty() {
        let _ = write!(page, "<div class=\"path\">{}</div>", escape_html(&path));
    }
    page.push_str("</td>");

    // Status, with the diagnostics one click away.
    let _ = write!(
        page,
        "<td class=\"status\"><span class=\"badge {status}\">{}</span>",
        labels::status_label(submission.status)
    );
    if !submission.diagnostics.is_empty() {
        let mut counts = Vec::new();
        for (severity, word) in
            [(Severity::Error, "error"), (Severity::Warning, "warning"), (Severity::Note, "note")]
        {
            let n = submission.diagnostics.iter().filter(|d| d.severity == severity).count();
            if n > 0 {
                counts.push(format!("{n} {word}{}", if n == 1 { "" } else { "s" }));
            }
        }
        let _ = write!(page, "<details><summary>{}</summary><pre>", counts.join(", "));
        for (index, diagnostic) in submission.diagnostics.iter().enumerate() {
            if index > 0 {
                page.push_str("\n\n");
            }
            page.push_str(&escape_html(&labels::diagnostic_text(diagnostic)));
        }
        page.push_str("</pre></details>");
    }
    if !submission.review.is_empty() {
        let _ = write!(
            page,
            "<details class=\"review\"><summary>&#9873; review</summary><ul>{}</ul></details>",
            submission
                .review
                .iter()
                .map(|reason| format!("<li>{}</li>", escape_html(reason)))
                .collect::<String>()
        );
    }
    page.push_str("</td>");

    // Score, with a bar.
    let fraction = if submission.max_score > 0.0 {
        (submission.score / submission.max_score).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let fraction = if fraction.is_finite() { fraction } else { 0.0 };
    let _ = write!(
        page,
        "<td class=\"score\"><b>{}</b> / {}<div class=\"bar\"><span style=\"width:{:.1}%\">\
         </span></div>",
        labels::points(submission.score),
        labels::points(submission.max_score),
        100.0 * fraction,
    );
    if let Some(overridden) = &submission.overridden {
        let _ = write!(
            page,
            "<div class=\"override\" title=\"{}\">override (computed {})<div class=\"reason\">{}</div></div>",
            escape_html(&labels::override_sentence(overridden)),
            labels::points(overridden.computed_score),
            escape_html(&overridden.reason),
        );
    }
    page.push_str("</td>");

    for id in columns {
        match submission.checks.iter().find(|check| check.id == *id) {
            Some(check) => check_cell(page, submission, check),
            None => page.push_str("<td class=\"check none\" title=\"not run\">&#8212;</td>"),
        }
    }

    page.push_str("<td class=\"mistakes\">");
    if submission.mistakes.is_empty() {
        page.push_str("<span class=\"muted\">&#8212;</span>");
    }
    for mistake in &submission.mistakes {
        let _ = write!(
            page,
            "<details><summary><code>{}</code></summary><p>{}</p></details>",
            escape_html(mistake.id.as_str()),
            escape_html(&mistake.message),
        );
    }
    curves(page, submission);
    page.push_str("</td>");

    page.push_str("<td class=\"scenes\">");
    scenes_cell(page, submission);
    page.push_str("</td></tr>\n");
}

/// The measured curves (written beside feedback.txt by `files::write_curves`), folded; the
/// summary says when the student's curve leaves the lecture's.
fn curves(page: &mut String, submission: &SubmissionResult) {
    if submission.curves.is_empty() {
        return;
    }
    // The curves' values are the term per unit of light, or a ratio: 0.02 of either is about
    // what the probes' four 8-bit steps are at their colours.
    const CURVE_TOLERANCE: f64 = 0.02;
    let differs = submission.curves.iter().any(|curve| {
        curve.points.iter().any(|&(_, lecture, student)| {
            student.is_none_or(|student| (student - lecture).abs() > CURVE_TOLERANCE)
        })
    });
    let _ = write!(
        page,
        "<details class=\"curves\"><summary>{}</summary>",
        if differs { "curves: yours leave the lecture's" } else { "curves: as the lecture's" }
    );
    for curve in &submission.curves {
        let file = format!("curve-{}.svg", curve.quantity);
        let _ = write!(
            page,
            "<img loading=\"lazy\" src=\"{}\" width=\"300\" height=\"190\" alt=\"{} against {}\">",
            escape_html(&relative_url(&submission.id, &file)),
            escape_html(&curve.quantity),
            escape_html(&curve.input),
        );
    }
    page.push_str("</details>");
}

fn check_cell(page: &mut String, submission: &SubmissionResult, check: &CheckResult) {
    let (class, mark) = if check.passed {
        ("pass", "&#10003;")
    } else if check.score > 0.0 {
        ("partial", "&#189;")
    } else {
        ("fail", "&#10007;")
    };
    let mut tooltip = check.message.clone();
    for mistake in labels::mistakes_for_check(submission, check) {
        tooltip.push_str(&format!("\nLikely mistake: {}", mistake.id));
    }
    let _ = write!(
        page,
        "<td class=\"check {class}\" title=\"{}\">{mark} {}/{}</td>",
        escape_html(&tooltip),
        labels::points(check.score),
        labels::points(check.max_score),
    );
}

fn scenes_cell(page: &mut String, submission: &SubmissionResult) {
    if submission.images.is_empty() {
        page.push_str("<span class=\"muted\">no images</span>");
        return;
    }
    // Most different first: the scenes with a FLIP image (under `standard`, those that do not
    // match), then by mean; a NaN mean (a broken image) counts as the most different.
    let mut order: Vec<&SceneImages> = submission.images.iter().collect();
    order.sort_by(|a, b| {
        let key = |scene: &SceneImages| {
            let mean =
                if scene.difference_mean.is_nan() { f64::INFINITY } else { scene.difference_mean };
            (scene.difference_metric == DifferenceMetric::Flip, mean)
        };
        let (a, b) = (key(a), key(b));
        b.0.cmp(&a.0).then(b.1.total_cmp(&a.1))
    });
    page.push_str("<div class=\"strip top\">");
    for scene in order.iter().take(SCENES_SHOWN) {
        scene_figure(page, &submission.id, scene);
    }
    page.push_str("</div>");
    if order.len() > SCENES_SHOWN {
        let _ = write!(
            page,
            "<details class=\"all-scenes\"><summary>all {} scenes</summary><div class=\"strip\">",
            order.len()
        );
        for scene in &submission.images {
            scene_figure(page, &submission.id, scene);
        }
        page.push_str("</div></details>");
    }
}

fn scene_figure(page: &mut String, id: &str, scene: &SceneImages) {
    let mean = scene.difference_mean;
    let flip_class = if mean.is_nan() || mean > 0.1 {
        "flip high"
    } else if mean > 0.02 {
        "flip mid"
    } else {
        "flip low"
    };
    page.push_str("<figure class=\"scene\"><div class=\"trio\">");
    for (file, what) in [
        (&scene.reference, "reference"),
        (&scene.student, "student"),
        (&scene.difference, "difference"),
    ] {
        let url = escape_html(&relative_url(id, file));
        let _ = write!(
            page,
            "<a href=\"{url}\"><img src=\"{url}\" loading=\"lazy\" width=\"{THUMBNAIL_WIDTH}\" \
             alt=\"{}\" title=\"{}\"></a>",
            escape_html(&format!("{} {what}", scene.scene)),
            escape_html(&format!("{}: {what} ({file})", scene.scene)),
        );
    }
    let _ = write!(
        page,
        "</div><figcaption>{} <span class=\"{flip_class}\" title=\"{}\">{} {mean:.3}</span></figcaption></figure>",
        escape_html(&scene.scene),
        labels::metric_title(scene.difference_metric),
        labels::metric_name(scene.difference_metric),
    );
}

/// The class summary, between the header and the table.
fn summary(page: &mut String, batch: &BatchResult, insights: &Insights) {
    if batch.submissions.is_empty() {
        return;
    }
    let students = |page: &mut String, indices: &[usize]| {
        page.push_str("<span class=\"who\">");
        for (n, &index) in indices.iter().enumerate() {
            if n > 0 {
                page.push_str(", ");
            }
            let _ = write!(
                page,
                "<a href=\"#{}\">{}</a>",
                row_anchor(index),
                escape_html(&batch.submissions[index].id)
            );
        }
        page.push_str("</span>");
    };
    let count_link = |page: &mut String, key: &str, value: &str, n: usize, what: &str| {
        let _ = write!(
            page,
            "<a class=\"count\" href=\"{}\" data-filter=\"{key}\" data-value=\"{}\" \
             title=\"show only these students in the table\">{n} {what}</a>",
            escape_html(&filter_url(key, value)),
            escape_html(value),
        );
    };
    page.push_str("<section class=\"summary\" aria-label=\"class summary\">\n");

    // Scores.
    page.push_str("<div class=\"panel\"><h2>Scores</h2>");
    histogram(page, batch, insights);
    page.push_str("</div>\n");

    // Checks.
    page.push_str("<div class=\"panel\"><h2>Checks passed</h2><table class=\"tallies\">");
    for tally in &insights.checks {
        let percent =
            if tally.run > 0 { 100.0 * tally.passed as f64 / tally.run as f64 } else { 0.0 };
        let _ = write!(
            page,
            "<tr><th title=\"{}\">{}</th><td><div class=\"meter\"><span style=\"width:{percent:.1}%\">\
             </span></div></td><td class=\"rate\">{} / {} <small>({percent:.0}%)</small></td><td>",
            escape_html(labels::check_title(tally.id)),
            escape_html(tally.id.as_str()),
            tally.passed,
            tally.run,
        );
        if !tally.failed.is_empty() {
            count_link(page, "check", tally.id.as_str(), tally.failed.len(), "failed");
        }
        page.push_str("</td></tr>");
    }
    page.push_str("</table></div>\n");

    // Scenes, hardest first.
    page.push_str("<div class=\"panel\"><h2>Scenes failed</h2>");
    if insights.scenes.is_empty() {
        page.push_str("<p class=\"muted\">none</p>");
    } else {
        let most = insights.scenes[0].students.len().max(1) as f64;
        page.push_str("<table class=\"tallies\">");
        for tally in &insights.scenes {
            let n = tally.students.len();
            let _ = write!(
                page,
                "<tr><th>{}</th><td><div class=\"meter fail\"><span style=\"width:{:.1}%\"></span></div></td><td>",
                escape_html(&tally.scene),
                100.0 * n as f64 / most,
            );
            count_link(page, "scene", &tally.scene, n, if n == 1 { "student" } else { "students" });
            page.push_str("</td></tr>");
        }
        page.push_str("</table>");
    }
    page.push_str("</div>\n");

    // Review flags.
    page.push_str("<div class=\"panel\"><h2>For review</h2>");
    if insights.review.is_empty() {
        page.push_str("<p class=\"muted\">none flagged</p>");
    } else {
        page.push_str("<ul class=\"tallies\">");
        for &index in &insights.review {
            let submission = &batch.submissions[index];
            let _ = write!(
                page,
                "<li><a href=\"#{}\">{}</a>: {}</li>",
                row_anchor(index),
                escape_html(&submission.id),
                escape_html(&submission.review.join("; ")),
            );
        }
        page.push_str("</ul>");
    }
    page.push_str("</div>\n");

    // Mistakes.
    page.push_str("<div class=\"panel wide\"><h2>Mistakes named</h2>");
    if insights.mistakes.is_empty() {
        page.push_str("<p class=\"muted\">none</p>");
    } else {
        page.push_str("<ul class=\"tallies columns\">");
        for tally in &insights.mistakes {
            let _ = write!(page, "<li><code>{}</code> ", escape_html(tally.id.as_str()));
            let what = if tally.students.len() == 1 { "student" } else { "students" };
            count_link(page, "mistake", tally.id.as_str(), tally.students.len(), what);
            page.push(' ');
            students(page, &tally.students);
            page.push_str("</li>");
        }
        page.push_str("</ul>");
    }
    page.push_str("</div>\n</section>\n");
}

/// The score histogram as inline SVG: one bar per range of scores and one for full marks,
/// the submissions not graded to the end stacked in grey on the first.
fn histogram(page: &mut String, batch: &BatchResult, insights: &Insights) {
    const WIDTH: f64 = 330.0;
    const HEIGHT: f64 = 150.0;
    const TOP: f64 = 14.0;
    const BOTTOM: f64 = 20.0;
    let bins = &insights.histogram;
    let most = bins.iter().map(|bin| bin.graded + bin.not_graded).max().unwrap_or(0).max(1);
    let slot = WIDTH / bins.len() as f64;
    let scale = (HEIGHT - TOP - BOTTOM) / most as f64;
    let graded = batch.submissions.iter().filter(|s| s.status == Status::Graded).count();
    let _ = write!(
        page,
        "<svg class=\"histogram\" viewBox=\"0 0 {WIDTH} {HEIGHT}\" width=\"{WIDTH}\" \
         height=\"{HEIGHT}\" role=\"img\" aria-label=\"score histogram: {graded} graded, {} \
         not graded\">",
        batch.submissions.len() - graded,
    );
    let base = HEIGHT - BOTTOM;
    let _ =
        write!(page, "<line x1=\"0\" y1=\"{base}\" x2=\"{WIDTH}\" y2=\"{base}\" class=\"axis\"/>");
    for (index, bin) in bins.iter().enumerate() {
        let x = index as f64 * slot + 2.0;
        let range = if bin.full_marks {
            format!("{} (full marks)", labels::points(bin.low))
        } else {
            format!("{} to {}", labels::points(bin.low), labels::points(bin.high))
        };
        let total = bin.graded + bin.not_graded;
        let mut y = base;
        for (n, class) in [
            (bin.not_graded, "not-graded"),
            (bin.graded, if bin.full_marks { "full" } else { "graded" }),
        ] {
            if n == 0 {
                continue;
            }
            let height = n as f64 * scale;
            y -= height;
            let what = if class == "not-graded" { " not graded" } else { "" };
            let _ = write!(
                page,
                "<rect class=\"{class}\" x=\"{x:.1}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{height:.1}\">\
                 <title>{range}: {n}{what}</title></rect>",
                slot - 4.0,
            );
        }
        if total > 0 {
            let _ = write!(
                page,
                "<text class=\"n\" x=\"{:.1}\" y=\"{:.1}\">{total}</text>",
                x + (slot - 4.0) / 2.0,
                y - 3.0,
            );
        }
        let _ = write!(
            page,
            "<text class=\"tick\" x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            x + (slot - 4.0) / 2.0,
            HEIGHT - 6.0,
            labels::points(bin.low),
        );
    }
    page.push_str("</svg>");
    let not_graded = batch.submissions.len() - graded;
    let _ = write!(
        page,
        "<p class=\"caption\"><span class=\"key graded\"></span>graded \
         <span class=\"key full\"></span>full marks"
    );
    if not_graded > 0 {
        let _ = write!(
            page,
            " <span class=\"key not-graded\"></span>not graded ({not_graded}, scored 0)"
        );
    }
    page.push_str("</p>");
}

/// The controls of the table, shown by the script (hidden without it, where they do nothing).
fn filters(page: &mut String, batch: &BatchResult, insights: &Insights, columns: &[CheckId]) {
    let select = |page: &mut String, key: &str, label: &str, options: Vec<(String, String)>| {
        let _ =
            write!(page, "<label>{label} <select name=\"{key}\"><option value=\"\">any</option>");
        for (value, text) in options {
            let _ = write!(
                page,
                "<option value=\"{}\">{}</option>",
                escape_html(&value),
                escape_html(&text)
            );
        }
        page.push_str("</select></label>");
    };
    page.push_str("<form class=\"filters\" id=\"filters\" hidden>");
    let mut statuses: Vec<Status> = Vec::new();
    for submission in &batch.submissions {
        if !statuses.contains(&submission.status) {
            statuses.push(submission.status);
        }
    }
    select(
        page,
        "status",
        "Status",
        statuses
            .into_iter()
            .map(|status| {
                (labels::status_id(status).to_owned(), labels::status_label(status).to_owned())
            })
            .collect(),
    );
    select(
        page,
        "check",
        "Failed check",
        columns.iter().map(|id| (id.as_str().to_owned(), id.as_str().to_owned())).collect(),
    );
    select(
        page,
        "mistake",
        "Mistake",
        insights
            .mistakes
            .iter()
            .map(|tally| (tally.id.as_str().to_owned(), tally.id.as_str().to_owned()))
            .collect(),
    );
    select(
        page,
        "scene",
        "Failed scene",
        insights.scenes.iter().map(|tally| (tally.scene.clone(), tally.scene.clone())).collect(),
    );
    let _ = writeln!(
        page,
        "<button type=\"reset\">show all</button><span class=\"shown\">showing \
         <b id=\"shown\">{0}</b> of {0}</span><span class=\"hint\">Click a column's head to \
         sort by it.</span></form>",
        batch.submissions.len()
    );
}

/// What the table's colours mean.
fn legend(page: &mut String) {
    page.push_str(
        "<div class=\"legend\">\
         <span class=\"chip pass\">&#10003; passed</span>\
         <span class=\"chip partial\">&#189; partial</span>\
         <span class=\"chip fail\">&#10007; failed</span>\
         <span class=\"chip none\">&#8212; not run</span>\
         <span class=\"hint\">Hover a check for its message.</span>\
         <span class=\"heat\" title=\"a scene that matches the reference gets a plain grey \
         difference image instead (black: identical)\"><span class=\"heat-label\">difference \
         (FLIP)</span>\
         <span class=\"heat-end\">0</span><span class=\"heat-bar\"></span>\
         <span class=\"heat-end\">1</span></span>\
         </div>\n",
    );
}

fn footer_row(page: &mut String, batch: &BatchResult, columns: &[CheckId]) {
    if batch.submissions.is_empty() {
        return;
    }
    page.push_str("<tfoot><tr><th colspan=\"3\">Passed by</th>");
    for id in columns {
        let run = batch
            .submissions
            .iter()
            .filter_map(|submission| submission.checks.iter().find(|check| check.id == *id));
        let (passed, total) = run
            .fold((0, 0), |(passed, total), check| (passed + usize::from(check.passed), total + 1));
        let _ = write!(page, "<td class=\"tally\">{passed} / {total}</td>");
    }
    page.push_str("<td></td><td></td></tr></tfoot>\n");
}

/// The page's one script: sorting and filtering the student table, offline. It reads the
/// filters and the sort from the URL's query (`?mistake=ID`, `?check=ID`, `?scene=NAME`,
/// `?status=ID`, `?sort=KEY` or `?sort=-KEY` for descending) and keeps the query in step with
/// the controls where the browser allows it. Without it the page is whole and in batch order.
pub const SCRIPT: &str = r#"
(function () {
  "use strict";
  var table = document.getElementById("students");
  var form = document.getElementById("filters");
  if (!table || !form) { return; }
  var body = table.tBodies[0];
  var rows = Array.prototype.slice.call(body.rows);
  var heads = Array.prototype.slice.call(table.tHead.rows[0].cells);
  var keys = ["status", "check", "mistake", "scene"];
  var sort = { column: -1, descending: false };
  form.hidden = false;

  function listed(row, key, value) {
    var list = row.getAttribute("data-" + key) || "";
    return list.split("|").indexOf(value) >= 0;
  }
  function apply() {
    var shown = 0;
    rows.forEach(function (row) {
      var keep = keys.every(function (key) {
        var value = form.elements[key].value;
        return value === "" || listed(row, key, value);
      });
      row.hidden = !keep;
      if (keep) { shown += 1; }
    });
    document.getElementById("shown").textContent = String(shown);
  }
  function value(row, column) {
    var key = heads[column].getAttribute("data-key");
    if (key === "student") { return (row.getAttribute("data-id") || "").toLowerCase(); }
    if (key === "status") { return row.getAttribute("data-status") || ""; }
    if (key === "mistakes") { return row.getAttribute("data-mistake") || "~"; }
    if (key === "score") { return parseFloat(row.getAttribute("data-score")) || 0; }
    // A check's column: its points, and a check not run below every score.
    var number = /-?\d+(\.\d+)?/.exec(row.cells[column].textContent);
    return number ? parseFloat(number[0]) : -1;
  }
  function order() {
    var sorted = rows.slice();
    if (sort.column >= 0) {
      sorted.sort(function (a, b) {
        var x = value(a, sort.column), y = value(b, sort.column);
        var by = typeof x === "number" ? x - y : String(x).localeCompare(String(y));
        if (sort.descending) { by = -by; }
        return by || rows.indexOf(a) - rows.indexOf(b);
      });
    }
    sorted.forEach(function (row) { body.appendChild(row); });
    heads.forEach(function (head, column) {
      if (!head.getAttribute("data-key")) { return; }
      head.setAttribute("aria-sort", column !== sort.column ? "none"
        : sort.descending ? "descending" : "ascending");
    });
  }
  function sortKey() {
    return (sort.descending ? "-" : "") + heads[sort.column].getAttribute("data-key");
  }
  function remember() {
    var query = [];
    keys.forEach(function (key) {
      var value = form.elements[key].value;
      if (value !== "") { query.push(key + "=" + encodeURIComponent(value)); }
    });
    if (sort.column >= 0) { query.push("sort=" + encodeURIComponent(sortKey())); }
    try {
      history.replaceState(null, "", (query.length ? "?" + query.join("&") : "?") + location.hash);
    } catch (error) { /* some browsers refuse it on file: pages; the view still changes */ }
  }
  function sortBy(key) {
    var descending = key.charAt(0) === "-";
    if (descending) { key = key.slice(1); }
    heads.forEach(function (head, column) {
      if (head.getAttribute("data-key") === key) {
        sort = { column: column, descending: descending };
      }
    });
  }

  heads.forEach(function (head, column) {
    if (!head.getAttribute("data-key")) { return; }
    var button = document.createElement("button");
    button.type = "button";
    button.className = "sort";
    button.title = "sort by this column";
    while (head.firstChild) { button.appendChild(head.firstChild); }
    head.appendChild(button);
    button.addEventListener("click", function () {
      sort = { column: column, descending: sort.column === column && !sort.descending };
      order();
      remember();
    });
  });
  form.addEventListener("change", function () { apply(); remember(); });
  form.addEventListener("reset", function () {
    setTimeout(function () { apply(); remember(); }, 0);
  });
  document.addEventListener("click", function (event) {
    var link = event.target.closest ? event.target.closest("a[data-filter]") : null;
    if (!link) { return; }
    event.preventDefault();
    keys.forEach(function (key) { form.elements[key].value = ""; });
    form.elements[link.getAttribute("data-filter")].value = link.getAttribute("data-value");
    apply();
    remember();
    table.scrollIntoView();
  });

  var query = new URLSearchParams(location.search);
  keys.forEach(function (key) {
    var wanted = query.get(key);
    if (wanted === null) { return; }
    var select = form.elements[key];
    select.value = wanted;
    if (select.value !== wanted) { select.value = ""; }
  });
  if (query.get("sort")) { sortBy(query.get("sort")); }
  apply();
  order();
})();
"#;

/// The page's style sheet: system fonts, sticky table header, pass/fail colors, and the
/// magma color scale of FLIP's heat maps for the legend.
const STYLE: &str = r#"
:root {
  color-scheme: light; --line: #d9dce1; --muted: #6b7280;
  --pass: #e3f3e6; --pass-ink: #1b6e2d; --fail: #fbe4e2; --fail-ink: #a3201a;
  --partial: #fff1d6; --partial-ink: #7a4c00;
}
* { box-sizing: border-box; }
body {
  margin: 0; color: #1f2328; background: #f6f7f9;
  font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, "Noto Sans", sans-serif;
}
header { padding: 16px 24px 12px; background: #fff; border-bottom: 1px solid var(--line); }
h1 { margin: 0 0 10px; font-size: 20px; font-weight: 650; }
h1 .rubric { font-weight: 500; color: var(--muted); }
.facts { display: flex; flex-wrap: wrap; gap: 8px 28px; margin: 0 0 12px; }
.facts div { min-width: 90px; }
.facts dt { font-size: 11px; letter-spacing: .04em; text-transform: uppercase; color: #6b7280; }
.facts dd { margin: 0; font-size: 15px; font-weight: 600; }
.legend { display: flex; flex-wrap: wrap; align-items: center; gap: 8px; font-size: 12px; }
.chip { padding: 2px 8px; border-radius: 10px; font-weight: 600; }
.chip.pass { background: var(--pass); color: var(--pass-ink); }
.chip.partial { background: var(--partial); color: var(--partial-ink); }
.chip.fail { background: var(--fail); color: var(--fail-ink); }
.chip.none { background: #eceef1; color: var(--muted); }
.hint { color: var(--muted); margin-right: 16px; }
.heat { display: inline-flex; align-items: center; gap: 6px; }
.heat-label { color: var(--muted); }
.heat-end { font-variant-numeric: tabular-nums; }
.heat-bar {
  display: inline-block; width: 180px; height: 12px; border: 1px solid #0002; border-radius: 2px;
  background: linear-gradient(to right, #000004, #1c1044, #4f127b, #812581, #b5367a, #e55964,
    #fb8761, #fec287, #fcfdbf);
}
main { padding: 16px 24px; overflow-x: auto; }
table.class {
  border-collapse: separate; border-spacing: 0; background: #fff;
  border: 1px solid var(--line); border-radius: 6px;
}
th, td { padding: 6px 10px; border-bottom: 1px solid var(--line); text-align: left; }
td { vertical-align: top; }
thead th {
  position: sticky; top: 0; z-index: 1; background: #f0f2f5; font-size: 12px;
  white-space: nowrap; vertical-align: bottom;
}
th small { display: block; font-weight: 400; color: var(--muted); }
thead th.scenes-head { white-space: normal; }
.check-head { text-align: center; }
tfoot th, tfoot td { background: #f0f2f5; font-size: 12px; border-bottom: 0; }
td.id { font-weight: 600; min-width: 150px; max-width: 220px; overflow-wrap: break-word; }
td.id a { color: inherit; }
.path { font-weight: 400; font-size: 11px; color: var(--muted); overflow-wrap: anywhere; }
.badge {
  display: inline-block; padding: 1px 8px; border-radius: 10px; font-size: 12px;
  font-weight: 600; white-space: nowrap; background: #eceef1; color: #374151;
}
.badge.graded { background: #e7eefb; color: #1d4ed8; }
.badge.compile_error { background: var(--fail); color: var(--fail-ink); }
.badge.timeout, .badge.crashed { background: var(--partial); color: var(--partial-ink); }
td.status details { margin-top: 4px; font-size: 12px; }
pre {
  margin: 4px 0 0; padding: 6px 8px; max-width: 460px; overflow-x: auto; white-space: pre;
  background: #1f2328; color: #e6edf3; border-radius: 4px;
  font: 11px/1.35 ui-monospace, SFMono-Regular, Menlo, Consolas, monospace;
}
td.score { white-space: nowrap; font-variant-numeric: tabular-nums; }
td.score b { font-size: 15px; }
.bar { width: 80px; height: 5px; margin-top: 4px; background: #e5e7eb; border-radius: 3px; }
.bar span { display: block; height: 100%; background: #2563eb; border-radius: 3px; }
td.check {
  text-align: center; white-space: nowrap; font-weight: 600;
  font-variant-numeric: tabular-nums; cursor: help;
}
td.check.pass { background: var(--pass); color: var(--pass-ink); }
td.check.partial { background: var(--partial); color: var(--partial-ink); }
td.check.fail { background: var(--fail); color: var(--fail-ink); }
td.check.none { color: var(--muted); cursor: default; }
td.tally { text-align: center; font-variant-numeric: tabular-nums; }
details.review summary { color: #b35900; font-weight: 600; }
details.review ul { margin: 4px 0 0; padding-left: 16px; font-size: 12px; max-width: 320px; }
td.mistakes { min-width: 220px; max-width: 260px; font-size: 12px; }
td.mistakes summary code { white-space: nowrap; }
td.mistakes details + details { margin-top: 4px; }
td.mistakes p { margin: 4px 0 0; }
td.mistakes details.curves img { display: block; margin-top: 4px; border: 1px solid #ddd; width: 100%; height: auto; }
code {
  padding: 0 3px; background: #f0f2f5; border-radius: 3px;
  font: 12px ui-monospace, SFMono-Regular, Menlo, Consolas, monospace;
}
summary { cursor: pointer; }
td.scenes { min-width: 230px; }
.strip { display: flex; flex-wrap: wrap; gap: 10px; }
.strip.top { flex-wrap: nowrap; }
figure.scene { margin: 0; }
.trio { display: flex; gap: 2px; }
.trio img { display: block; background: #fff; border: 1px solid var(--line); }
figcaption { font-size: 11px; color: var(--muted); margin-top: 2px; }
.flip { font-variant-numeric: tabular-nums; margin-left: 4px; }
.flip.high { color: var(--fail-ink); font-weight: 600; }
.flip.mid { color: var(--partial-ink); }
.all-scenes { margin-top: 6px; font-size: 12px; }
.all-scenes .strip { margin-top: 6px; }
.muted { color: var(--muted); font-size: 12px; }
footer { padding: 0 24px 24px; color: var(--muted); font-size: 12px; }
.summary {
  display: flex; flex-wrap: wrap; align-items: flex-start; gap: 12px; padding: 14px 24px 0;
}
.panel {
  flex: 1 1 auto; background: #fff; border: 1px solid var(--line); border-radius: 6px;
  padding: 10px 12px;
}
.panel.wide { flex-basis: 100%; }
ul.tallies.columns { columns: 340px; column-gap: 28px; }
ul.tallies.columns li { break-inside: avoid; margin: 0 0 4px; }
.panel h2 {
  margin: 0 0 6px; font-size: 11px; letter-spacing: .04em; text-transform: uppercase;
  color: var(--muted); font-weight: 600;
}
.panel p { margin: 0; }
.histogram { display: block; max-width: 100%; height: auto; }
.histogram .axis { stroke: #9ca3af; stroke-width: 1; }
.histogram rect.graded { fill: #2563eb; }
.histogram rect.full { fill: var(--pass-ink); }
.histogram rect.not-graded { fill: #b6bcc6; }
.histogram text { font-size: 10px; text-anchor: middle; fill: #374151; }
.histogram text.n { font-weight: 600; }
.histogram text.tick { fill: var(--muted); }
.caption { font-size: 11px; color: var(--muted); margin-top: 2px; }
.key { display: inline-block; width: 9px; height: 9px; margin: 0 3px 0 8px; border-radius: 2px; }
.key:first-child { margin-left: 0; }
.key.graded { background: #2563eb; }
.key.full { background: var(--pass-ink); }
.key.not-graded { background: #b6bcc6; }
table.tallies { border-collapse: collapse; font-size: 12px; }
table.tallies th, table.tallies td { padding: 2px 4px; border: 0; }
table.tallies th { font-weight: 600; white-space: nowrap; overflow-wrap: anywhere; }
.meter { width: 70px; height: 7px; border-radius: 3px; background: #e5e7eb; }
.meter span { display: block; height: 100%; border-radius: 3px; background: var(--pass-ink); }
.meter.fail span { background: var(--fail-ink); }
td.rate { white-space: nowrap; font-variant-numeric: tabular-nums; }
td.rate small { color: var(--muted); }
ul.tallies { margin: 0; padding: 0; list-style: none; font-size: 12px; }
ul.tallies li + li { margin-top: 4px; }
a.count { font-weight: 600; white-space: nowrap; }
.who { color: var(--muted); }
.who a { color: inherit; }
.filters {
  display: flex; flex-wrap: wrap; align-items: center; gap: 6px 14px; margin: 0 0 10px;
  font-size: 12px;
}
.filters[hidden] { display: none; }
.filters select { font: inherit; }
.filters .shown { color: var(--muted); }
main > .legend { margin: 0 0 10px; }
th button.sort {
  all: unset; cursor: pointer; display: block;
}
th[aria-sort="ascending"] button.sort::after { content: " \25B2"; font-size: 9px; }
th[aria-sort="descending"] button.sort::after { content: " \25BC"; font-size: 9px; }
.student-name { font-weight: 500; font-size: 12px; }
.student-id { color: var(--muted); font-variant-numeric: tabular-nums; }
td.score .override {
  margin-top: 4px; font-size: 11px; font-weight: 600; color: #7a4c00; white-space: normal;
  max-width: 160px;
}
td.score .override .reason { font-weight: 400; color: #374151; }
.gradebook { padding-top: 0; }
.gradebook .panel p + p, .gradebook .panel p + ul { margin-top: 4px; }
ul.checks-changed { margin: 2px 0 0; padding-left: 18px; list-style: none; }
.provenance-change { color: #7a4c00; font-weight: 600; }
.provenance code { font-size: 11px; }
tr.student:target td { box-shadow: inset 0 2px 0 #2563eb, inset 0 -2px 0 #2563eb; }
"#;
