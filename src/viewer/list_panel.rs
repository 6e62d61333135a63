//! The submission list panel: one row per submission with its score and status; clicking a
//! row chooses it (the app grades it). Files dropped onto the window join the list.
//!
//! Tests: `tests/viewer.rs`.

use eframe::egui;
use egui::{RichText, Ui};

use super::checks_panel::{FAILED, PASSED, WARNING};
use super::entries::Entry;

/// Shows the list; `grading` is the entry being graded now. Returns the entry clicked.
pub fn show(
    ui: &mut Ui,
    entries: &[Entry],
    selected: Option<usize>,
    grading: Option<usize>,
) -> Option<usize> {
    let mut clicked = None;
    ui.label(RichText::new(format!("Submissions ({})", entries.len())).strong());
    if entries.is_empty() {
        ui.weak("Drop submission files or folders onto this window.");
        return None;
    }
    egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
        for (index, entry) in entries.iter().enumerate() {
            let score = entry.score_text();
            let colour = match entry.result() {
                None => ui.visuals().weak_text_color(),
                Some(result) if result.score >= result.max_score - 1e-9 => PASSED,
                Some(result) if result.score > 0.0 => WARNING,
                Some(_) => FAILED,
            };
            let response = ui
                .selectable_label(selected == Some(index), RichText::new(&entry.id))
                .on_hover_text(entry.path.display().to_string());
            if response.clicked() {
                clicked = Some(index);
            }
            ui.horizontal(|ui| {
                ui.add_space(12.0);
                ui.label(RichText::new(score).color(colour).strong());
                let mut status = entry.status_text().to_owned();
                if entry.graded.is_none() && entry.stored.is_some() {
                    status.push_str(" (stored)");
                }
                if grading == Some(index) {
                    ui.spinner();
                    status = "grading…".to_owned();
                }
                ui.label(RichText::new(status).small().weak());
            });
        }
    });
    clicked
}
