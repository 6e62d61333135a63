//! The pixel probe panel: for the pixel under the cursor, the reference's and the student's
//! colour (8-bit and float), their difference, the FLIP error, and the reference's own
//! quantities there from the CPU reference (l.n, d, the attenuation factor, the ambient and
//! diffuse terms).
//!
//! Tests: `tests/viewer.rs` (a kittest snapshot with fixed data).

use eframe::egui;
use egui::{Color32, RichText, Ui};

use super::state::{PixelColor, ProbeReadout};

fn swatch(ui: &mut Ui, rgba8: [u8; 4]) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, Color32::from_rgb(rgba8[0], rgba8[1], rgba8[2]));
    ui.painter().rect_stroke(
        rect,
        2.0,
        egui::Stroke::new(1.0, ui.visuals().weak_text_color()),
        egui::StrokeKind::Inside,
    );
}

fn mono(text: String) -> RichText {
    RichText::new(text).monospace()
}

fn floats(values: &[f64]) -> String {
    values.iter().map(|value| format!("{value:6.3}")).collect::<Vec<_>>().join(" ")
}

fn colour_row(ui: &mut Ui, name: &str, colour: Option<&PixelColor>) {
    ui.label(name);
    match colour {
        Some(colour) => {
            ui.horizontal(|ui| {
                swatch(ui, colour.rgba8);
                let [r, g, b, a] = colour.rgba8;
                ui.label(mono(format!("{r:3} {g:3} {b:3} {a:3}")));
            });
            ui.label(mono(floats(&colour.color.map(f64::from))));
        }
        None => {
            ui.label("—");
            ui.label("—");
        }
    }
    ui.end_row();
}

fn place(colour: &PixelColor) -> &'static str {
    if colour.covered { "model" } else { "background" }
}

/// Shows a probe readout; `None` when the cursor is not over an image.
pub fn show(ui: &mut Ui, readout: Option<&ProbeReadout>) {
    ui.label(RichText::new("Pixel probe").strong());
    let Some(readout) = readout else {
        ui.weak("Point at an image to probe a pixel.");
        return;
    };
    ui.label(format!("pixel ({}, {}), row 0 at the top", readout.pixel[0], readout.pixel[1]));
    egui::Grid::new("probe colours").num_columns(3).spacing([10.0, 3.0]).show(ui, |ui| {
        ui.label("");
        ui.label(RichText::new("8-bit RGBA").weak());
        ui.label(RichText::new("float RGBA, unclamped").weak());
        ui.end_row();
        colour_row(ui, "reference", Some(&readout.reference));
        colour_row(ui, "student", readout.student.as_ref());
        ui.label("student − reference");
        match (readout.difference8, readout.difference) {
            (Some([r, g, b, a]), Some(difference)) => {
                ui.label(mono(format!("{r:+4}{g:+5}{b:+5}{a:+5}")));
                ui.label(mono(floats(&difference.map(f64::from))));
            }
            _ => {
                ui.label("—");
                ui.label("—");
            }
        }
        ui.end_row();
    });
    let mut summary = vec![format!("reference: {}", place(&readout.reference))];
    if let Some(student) = &readout.student {
        summary.push(format!("student: {}", place(student)));
    }
    if let Some(flip) = readout.flip {
        summary.push(format!("FLIP error {flip:.3}"));
    }
    ui.label(RichText::new(summary.join("  ·  ")).weak());
    ui.add_space(4.0);
    ui.label(RichText::new("The reference at this pixel (CPU, f64)").strong());
    match (&readout.terms, &readout.terms_error) {
        (Some(terms), _) => {
            egui::Grid::new("probe terms").num_columns(2).spacing([10.0, 3.0]).show(ui, |ui| {
                ui.label("l·n (before max(·, 0))");
                ui.label(mono(format!("{:7.4}", terms.n_dot_l)));
                ui.end_row();
                ui.label("d, distance to the light");
                ui.label(mono(format!("{:7.4}", terms.distance)));
                ui.end_row();
                ui.label("attenuation 1/(a + b d + c d²)");
                ui.label(mono(format!("{:7.4}", terms.attenuation)));
                ui.end_row();
                ui.label("ambient k_a L_a");
                ui.label(mono(floats(&terms.ambient.to_array())));
                ui.end_row();
                ui.label("diffuse, attenuated");
                ui.label(mono(floats(&terms.diffuse.to_array())));
                ui.end_row();
            });
        }
        (None, Some(error)) => {
            ui.colored_label(super::checks_panel::WARNING, error);
        }
        (None, None) => {
            ui.weak("background: the model is not drawn here");
        }
    }
}
