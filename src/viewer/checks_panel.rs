//! The check list panel, beside the images: the score, each check's verdict and message, the
//! mistake named with its hint, the measured curves, and the diagnostics with the student's source lines
//! (monospace, as a terminal shows them).
//!
//! Tests: `tests/viewer.rs` (a kittest snapshot with fixed data).

use eframe::egui;
use egui::{Color32, RichText, Ui};

use super::entries::{status_text, trim as points};
use crate::diag::Severity;
use crate::grade::SubmissionResult;

/// Green for a passed check, red for a failed one, amber for warnings.
pub const PASSED: Color32 = Color32::from_rgb(60, 170, 90);
pub const FAILED: Color32 = Color32::from_rgb(215, 70, 60);
pub const WARNING: Color32 = Color32::from_rgb(220, 160, 40);

/// Shows one submission's result; `None` before it is graded. Returns the probe id of the
/// evidence whose "trace" link was clicked (the debugger opens there).
pub fn show(ui: &mut Ui, result: Option<&SubmissionResult>) -> Option<String> {
    let Some(result) = result else {
        ui.weak("Choose a submission to grade it.");
        return None;
    };
    let mut clicked = None;
    ui.horizontal(|ui| {
        ui.heading(&result.id);
    });
    ui.label(
        RichText::new(format!(
            "{} / {} points · {}",
            points(result.score),
            points(result.max_score),
            status_text(Some(result.status))
        ))
        .strong(),
    );
    if !result.pair.is_empty() {
        ui.label(RichText::new(&result.pair).small().weak());
    }
    ui.separator();
    ui.label(RichText::new("Checks").strong());
    egui::Grid::new("checks").num_columns(3).spacing([8.0, 4.0]).striped(true).show(ui, |ui| {
        for check in &result.checks {
            let (mark, colour) = if check.passed { ("pass", PASSED) } else { ("fail", FAILED) };
            ui.label(RichText::new(mark).color(colour).strong());
            ui.label(RichText::new(check.id.as_str()).monospace());
            ui.label(format!("{} / {}", points(check.score), points(check.max_score)));
            ui.end_row();
        }
    });
    for check in result.checks.iter().filter(|check| !check.passed) {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(check.id.as_str()).monospace().color(FAILED));
            ui.label(&check.message);
            if let Some(evidence) = &check.evidence
                && ui
                    .small_button("trace it line by line")
                    .on_hover_text(format!("the debugger at probe {}", evidence.probe))
                    .clicked()
            {
                clicked = Some(evidence.probe.clone());
            }
        });
    }
    if !result.mistakes.is_empty() {
        ui.separator();
        ui.label(RichText::new("Likely mistake").strong());
        for mistake in &result.mistakes {
            ui.label(RichText::new(mistake.id.as_str()).monospace().color(WARNING).strong());
            ui.label(&mistake.message);
        }
    }
    super::curves_panel::show(ui, &result.curves);
    if !result.diagnostics.is_empty() {
        ui.separator();
        ui.label(RichText::new("Diagnostics").strong());
        for diagnostic in &result.diagnostics {
            let colour = match diagnostic.severity {
                Severity::Error => FAILED,
                Severity::Warning => WARNING,
                Severity::Note => ui.visuals().weak_text_color(),
            };
            if diagnostic.rendered.is_empty() {
                let place = if diagnostic.file.is_empty() {
                    String::new()
                } else {
                    format!("{}:{}:{}: ", diagnostic.file, diagnostic.line, diagnostic.column)
                };
                ui.label(RichText::new(format!("{place}{}", diagnostic.message)).color(colour));
            } else {
                ui.label(RichText::new(diagnostic.rendered.trim_end()).monospace().color(colour));
            }
        }
    }
    clicked
}
