//! The bench report as aligned terminal tables.

use std::fmt::Write;

use super::{BenchReport, preset_name, stage_total};
use crate::grade::FlipImages;

/// A table: a header and rows of cells; the first column is left-aligned, the others right.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn new(header: &[&str]) -> Table {
        Table { header: header.iter().map(|cell| (*cell).to_owned()).collect(), rows: Vec::new() }
    }

    fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    fn render(&self, out: &mut String) {
        let n_columns = self.header.len();
        let mut widths: Vec<usize> = self.header.iter().map(|cell| cell.chars().count()).collect();
        for row in &self.rows {
            for (column, cell) in row.iter().enumerate().take(n_columns) {
                widths[column] = widths[column].max(cell.chars().count());
            }
        }
        let line = |out: &mut String, cells: &[String]| {
            let mut text = String::new();
            for (column, width) in widths.iter().enumerate() {
                let cell = cells.get(column).map_or("", String::as_str);
                if column > 0 {
                    text.push_str("  ");
                }
                if column == 0 {
                    let _ = write!(text, "{cell:<width$}");
                } else {
                    let _ = write!(text, "{cell:>width$}");
                }
            }
            out.push_str(text.trim_end());
            out.push('\n');
        };
        line(out, &self.header);
        let rule: Vec<String> = widths.iter().map(|&width| "-".repeat(width)).collect();
        line(out, &rule);
        for row in &self.rows {
            line(out, row);
        }
    }
}

/// Milliseconds with a precision that suits the size.
fn ms(seconds: f64) -> String {
    let milliseconds = seconds * 1000.0;
    if milliseconds >= 100.0 {
        format!("{milliseconds:.0}")
    } else if milliseconds >= 10.0 {
        format!("{milliseconds:.1}")
    } else {
        format!("{milliseconds:.2}")
    }
}

fn secs(seconds: f64) -> String {
    if seconds >= 10.0 { format!("{seconds:.1}") } else { format!("{seconds:.2}") }
}

fn percent(fraction: f64) -> String {
    format!("{:.1}%", fraction * 100.0)
}

/// Aligned tables: presets by cost and disagreement with `exact`, where each preset's time
/// goes, the growth tables, the peer, and the machine.
pub fn to_text(report: &BenchReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "shadegrade bench {} ({} build{}): {} submission(s), {} pass(es) per preset",
        report.version,
        report.build,
        if report.small { ", small setting" } else { "" },
        report.submissions.len(),
        report.repetitions,
    );
    let _ = writeln!(
        out,
        "machine: {}, {} core(s); adapter: {}",
        report.machine.cpu, report.machine.cores, report.machine.adapter
    );

    out.push_str(
        "\npresets: cost per submission (median over passes) and disagreement with exact\n",
    );
    let mut table = Table::new(&[
        "preset",
        "resolution",
        "samples",
        "diff images",
        "start-up s",
        "median s",
        "verdict only s",
        "mean s",
        "class s",
        "1st pass s",
        "verdicts differ",
        "scores differ",
        "mistakes differ",
        "borderline: verdicts / scores differ",
    ]);
    for preset in &report.presets {
        table.row(vec![
            preset_name(preset.preset).to_owned(),
            format!("{}x{}", preset.resolution[0], preset.resolution[1]),
            preset.samples.to_string(),
            match preset.flip_images {
                FlipImages::None => "plain",
                FlipImages::Mismatched => "FLIP where mismatched",
                FlipImages::All => "FLIP",
            }
            .to_owned(),
            secs(preset.startup_seconds),
            secs(preset.median_seconds),
            secs(preset.median_verdict_seconds),
            secs(preset.mean_seconds),
            secs(preset.class_seconds),
            secs(preset.first_pass_seconds),
            percent(preset.verdicts_differ),
            percent(preset.scores_differ),
            percent(preset.mistakes_differ),
            format!(
                "{} / {}",
                percent(preset.borderline_verdicts_differ),
                percent(preset.borderline_scores_differ)
            ),
        ]);
    }
    table.render(&mut out);
    let disagreements: Vec<String> = report
        .presets
        .iter()
        .flat_map(|preset| {
            let class = preset.disagreements.iter().map(|d| ("", d));
            let near = preset.borderline_disagreements.iter().map(|d| ("borderline ", d));
            class.chain(near).map(move |(set, d)| {
                format!(
                    "  {}: {set}{} {}: {} (exact: {})",
                    preset_name(preset.preset),
                    d.submission,
                    d.what,
                    d.preset,
                    d.exact
                )
            })
        })
        .collect();
    if !disagreements.is_empty() {
        out.push_str("differences from exact:\n");
        for line in disagreements {
            out.push_str(&line);
            out.push('\n');
        }
    }
    if let Some(first) = report.presets.first()
        && !first.borderline_scores.is_empty()
    {
        out.push_str(
            "\nborderline set: the reference with small graded errors (bench::borderline), score per preset\n",
        );
        let mut header = vec!["submission"];
        header.extend(report.presets.iter().map(|preset| preset_name(preset.preset)));
        let mut table = Table::new(&header);
        for (index, (id, _)) in first.borderline_scores.iter().enumerate() {
            let mut row = vec![id.clone()];
            for preset in &report.presets {
                row.push(
                    preset
                        .borderline_scores
                        .get(index)
                        .map_or_else(String::new, |(_, score)| format!("{score}")),
                );
            }
            table.row(row);
        }
        table.render(&mut out);
    }
    for preset in &report.presets {
        if !preset.unstable.is_empty() {
            let _ = writeln!(
                out,
                "  {}: verdicts changed between passes for {}",
                preset_name(preset.preset),
                preset.unstable.join(", ")
            );
        }
    }

    out.push_str("\nstages: mean ms per submission (the share of the total in parentheses)\n");
    let mut table = Table::new(&[
        "preset",
        "intake",
        "compile",
        "pipeline",
        "render",
        "probes",
        "checks",
        "images",
        "outside stages",
        "total",
    ]);
    for preset in &report.presets {
        let n = preset.submissions.len().max(1) as f64;
        let total = stage_total(&preset.stages) + preset.outside_stages_seconds;
        let cell = |seconds: f64| {
            format!("{} ({:.0}%)", ms(seconds / n), 100.0 * seconds / total.max(f64::MIN_POSITIVE))
        };
        let stages = &preset.stages;
        table.row(vec![
            preset_name(preset.preset).to_owned(),
            cell(stages.intake),
            cell(stages.compile),
            cell(stages.pipeline),
            cell(stages.render),
            cell(stages.probes),
            cell(stages.checks),
            cell(stages.images),
            cell(preset.outside_stages_seconds),
            ms(total / n),
        ]);
    }
    table.render(&mut out);
    out.push_str(
        "(checks include rendering the mistake catalogue's variants, once per grader, the first \
         time diagnosis needs them; outside stages: time in Grader::grade that no stage reports)\n",
    );

    out.push_str("\nper submission: seconds per preset (median over passes), and the stages of ");
    let detail = report
        .presets
        .iter()
        .find(|preset| preset.preset == crate::grade::Quality::Standard)
        .or(report.presets.first());
    let detail_name = detail.map_or("", |preset| preset_name(preset.preset));
    let _ = writeln!(out, "{detail_name} in ms");
    let mut header: Vec<String> = vec!["submission".to_owned(), "status".to_owned()];
    header.extend(report.presets.iter().map(|preset| format!("{} s", preset_name(preset.preset))));
    header.extend(["score", "render", "checks", "outside stages"].map(str::to_owned));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = Table::new(&header);
    for (index, id) in report.submissions.iter().enumerate() {
        let Some(timing) = detail.and_then(|preset| preset.submissions.get(index)) else {
            continue;
        };
        let mut row = vec![
            id.clone(),
            serde_json::to_string(&timing.status).unwrap_or_default().trim_matches('"').to_owned(),
        ];
        for preset in &report.presets {
            row.push(preset.submissions.get(index).map_or(String::new(), |t| secs(t.seconds)));
        }
        row.push(format!("{}", timing.score));
        row.push(ms(timing.stages.render));
        row.push(ms(timing.stages.checks));
        row.push(ms((timing.seconds - stage_total(&timing.stages)).max(0.0)));
        table.row(row);
    }
    table.render(&mut out);

    out.push_str("\none scene against resolution (ms; median)\n");
    let mut table =
        Table::new(&["side", "render 1x", "render 4x MSAA", "FLIP map", "checks' agreement"]);
    for point in &report.resolution_growth {
        table.row(vec![
            format!("{0}x{0}", point.side),
            ms(point.render_seconds),
            ms(point.render_msaa_seconds),
            ms(point.flip_seconds),
            ms(point.agreement_seconds),
        ]);
    }
    table.render(&mut out);

    out.push_str("\none scene against mesh size (500x500, 1 sample; ms; median)\n");
    let mut table = Table::new(&["triangles", "segments", "build teapot", "render 1x"]);
    for point in &report.mesh_growth {
        table.row(vec![
            point.triangles.to_string(),
            point.segments.to_string(),
            ms(point.build_seconds),
            ms(point.render_seconds),
        ]);
    }
    table.render(&mut out);

    out.push_str("\nthe class in worker processes (grade --out, standard; start-up included)\n");
    if let Some(reason) = &report.class_growth.skipped {
        let _ = writeln!(out, "  not measured: {reason}");
    }
    if !report.class_growth.points.is_empty() {
        let mut table = Table::new(&["jobs", "submissions", "wall s", "per submission s"]);
        for point in &report.class_growth.points {
            table.row(vec![
                point.jobs.to_string(),
                point.submissions.to_string(),
                secs(point.seconds),
                secs(point.per_submission_seconds),
            ]);
        }
        table.render(&mut out);
    }

    out.push_str("\nthe peer: one real-OpenGL process per scene image (tests/gl/glrender.c)\n");
    let peer = &report.peer;
    if peer.available {
        let mut table = Table::new(&["", "seconds", "note"]);
        table.row(vec![
            format!("peer, {} images", peer.images),
            secs(peer.peer_seconds),
            format!("{} ms per image, draw only", ms(peer.peer_per_image_seconds)),
        ]);
        table.row(vec![
            format!("shadegrade standard, {}", peer.submission),
            secs(peer.shadegrade_seconds),
            "warm worker: render, compare, diagnose, write images".to_owned(),
        ]);
        table.row(vec![
            "  the same, verdict only".to_owned(),
            secs(peer.shadegrade_verdict_seconds),
            "no images written (check without --out)".to_owned(),
        ]);
        table.row(vec![
            "shadegrade standard, class median".to_owned(),
            secs(peer.class_median_seconds),
            "a submission with mistakes gets FLIP images".to_owned(),
        ]);
        table.row(vec![
            "  the same, verdict only".to_owned(),
            secs(peer.class_median_verdict_seconds),
            "no images written".to_owned(),
        ]);
        table.row(vec![
            "shadegrade start-up".to_owned(),
            secs(peer.shadegrade_startup_seconds),
            "once per worker (device, reference images)".to_owned(),
        ]);
        table.render(&mut out);
        let verdict = |ratio: f64| if ratio < 0.1 { "met" } else { "not met" };
        let _ = writeln!(
            out,
            "ratio shadegrade / peer (goal < 0.1): {} {:.3} ({}), verdict only {:.3} ({}); \
             class median {:.3} ({}), verdict only {:.3} ({}); one `check` with start-up {:.3}",
            peer.submission,
            peer.ratio,
            verdict(peer.ratio),
            peer.ratio_verdict,
            verdict(peer.ratio_verdict),
            peer.ratio_class_median,
            verdict(peer.ratio_class_median),
            peer.ratio_class_median_verdict,
            verdict(peer.ratio_class_median_verdict),
            peer.ratio_with_startup
        );
        let _ = writeln!(
            out,
            "the peer's images against shadegrade's: mean channel difference at most {:.3} steps",
            peer.max_mean_channel_difference
        );
        let glx = &peer.glx;
        if glx.available {
            let _ = writeln!(
                out,
                "the peer over GLX on Xvfb: {} ({} ms per image, mean channel difference at \
                 most {:.3} steps)",
                secs(glx.seconds),
                ms(glx.per_image_seconds),
                glx.max_mean_channel_difference
            );
            if let (Some(class), Some(ratio)) =
                (glx.class_per_submission_seconds, glx.ratio_class_per_submission)
            {
                let _ = writeln!(
                    out,
                    "grade --out of the class, one worker, start-up included: {} per submission, \
                     {ratio:.3} of the GLX peer (goal < 0.1: {})",
                    secs(class),
                    verdict(ratio)
                );
            }
        } else {
            let _ = writeln!(
                out,
                "the peer over GLX: not available: {}",
                glx.reason.as_deref().unwrap_or("unknown reason")
            );
        }
    } else {
        let _ = writeln!(
            out,
            "  not available: {}",
            peer.reason.as_deref().unwrap_or("unknown reason")
        );
    }
    out
}
