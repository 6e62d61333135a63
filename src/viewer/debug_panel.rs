//! The debugger panel: for the pixel last clicked (marked in orange in every pane), or the
//! probe of a check's evidence clicked in the check list (`debug --probe`), the
//! student's shader lines with the values computed on each, at the triangle's three vertices
//! and at the pixel, the first NaN or Inf, and the lecture's formula at the same pixel: what
//! `shadegrade debug --reference` prints, traced again whenever the scene, the sliders or the
//! submission change. Lines that computed a NaN or an infinity are red.
//!
//! Tests: `tests/viewer.rs` (kittest snapshots with a correct and a wrong program's traces).

use eframe::egui;
use egui::{RichText, Ui};

use super::workbench::Traced;

/// What the panel shows.
pub enum Shown<'a> {
    /// No pixel clicked yet.
    Nothing,
    /// A trace is on its way (what, in words: `pixel (250, 180)`, `probe diffuse.0.5`).
    Tracing(String),
    /// The trace of `path` (as the header names it), or why there is none.
    Traced { path: &'a str, debug: &'a Result<Traced, String> },
}

pub fn show(ui: &mut Ui, shown: Shown<'_>) {
    ui.horizontal(|ui| {
        ui.label(RichText::new("Debugger").strong().color(super::images_panel::DEBUG_MARK));
        match &shown {
            Shown::Nothing => {
                ui.label(
                    RichText::new("click a pixel of any pane to trace both programs there").weak(),
                );
            }
            Shown::Tracing(what) => {
                ui.spinner();
                ui.label(format!("tracing {what}…"));
            }
            Shown::Traced { .. } => {}
        }
    });
    let Shown::Traced { path, debug } = shown else { return };
    egui::ScrollArea::both().auto_shrink([false, false]).show(ui, |ui| match debug {
        Err(why) => {
            ui.label(RichText::new(why).color(super::checks_panel::FAILED));
        }
        Ok(traced) => {
            let text = match traced {
                Traced::Pixel(debug) => crate::report::debug::to_text(debug, path),
                Traced::Probe(debug) => crate::report::debug::probe_text(debug, path),
            };
            for line in text.lines() {
                let text = RichText::new(line).monospace();
                let non_finite = line.contains("NaN/Inf") || line.contains("the first NaN or Inf");
                let text = if non_finite { text.color(super::checks_panel::FAILED) } else { text };
                // One line per line, scrolled sideways: a wrapped matrix is unreadable.
                ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
            }
        }
    });
}
