//! The measured curves in the check list: the student's diffuse term against l·n and
//! attenuation against d (solid) over the lecture's (dashed), as report.html shows them
//! (`report::curves`), drawn with egui's painter.
//!
//! Tests: `tests/viewer.rs`.

use eframe::egui;
use egui::{Color32, Pos2, Rect, RichText, Stroke, Ui, Vec2};

use crate::result::CurveResult;

const LECTURE: Color32 = Color32::from_gray(120);
const STUDENT: Color32 = Color32::from_rgb(217, 72, 15);

/// The curves side by side, with a legend.
pub fn show(ui: &mut Ui, curves: &[CurveResult]) {
    if curves.is_empty() {
        return;
    }
    ui.separator();
    ui.horizontal(|ui| {
        ui.label(RichText::new("Measured curves").strong());
        ui.label(RichText::new("— yours").color(STUDENT));
        ui.label(RichText::new("- - the lecture's").color(LECTURE));
    });
    ui.horizontal_wrapped(|ui| {
        for curve in curves {
            plot(ui, curve);
        }
    });
}

fn plot(ui: &mut Ui, curve: &CurveResult) {
    let (rect, _) = ui.allocate_exact_size(Vec2::new(230.0, 150.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    let visuals = ui.visuals();
    painter.rect_filled(rect, 2.0, visuals.extreme_bg_color);
    let text = visuals.text_color();
    let weak = visuals.weak_text_color();
    let area =
        Rect::from_min_max(rect.min + Vec2::new(34.0, 18.0), rect.max - Vec2::new(8.0, 20.0));
    let [x_min, x_max, y_min, y_max] = crate::report::curves::bounds(curve);
    let at = |x: f64, y: f64| {
        Pos2::new(
            area.left() + ((x - x_min) / (x_max - x_min).max(1e-12)) as f32 * area.width(),
            area.bottom() - ((y - y_min) / (y_max - y_min).max(1e-12)) as f32 * area.height(),
        )
    };
    let font = egui::FontId::proportional(10.0);
    painter.text(
        rect.min + Vec2::new(6.0, 3.0),
        egui::Align2::LEFT_TOP,
        format!("{} against {}", curve.quantity, curve.input),
        egui::FontId::proportional(11.0),
        text,
    );
    for (y, anchor) in [(y_min, egui::Align2::RIGHT_BOTTOM), (y_max, egui::Align2::RIGHT_TOP)] {
        painter.text(
            at(x_min, y) - Vec2::new(3.0, 0.0),
            anchor,
            format!("{y:.2}"),
            font.clone(),
            weak,
        );
    }
    if y_min < 0.0 {
        painter.line_segment([at(x_min, 0.0), at(x_max, 0.0)], Stroke::new(1.0, weak));
    }
    for (x, anchor) in [(x_min, egui::Align2::LEFT_TOP), (x_max, egui::Align2::RIGHT_TOP)] {
        painter.text(
            at(x, y_min) + Vec2::new(0.0, 3.0),
            anchor,
            format!("{x}"),
            font.clone(),
            weak,
        );
    }
    painter.rect_stroke(area, 0.0, Stroke::new(1.0, weak), egui::StrokeKind::Inside);
    let lecture: Vec<Pos2> =
        curve.points.iter().filter(|p| p.1.is_finite()).map(|p| at(p.0, p.1)).collect();
    painter.extend(egui::Shape::dashed_line(&lecture, Stroke::new(1.5, LECTURE), 5.0, 3.0));
    let mut run: Vec<Pos2> = Vec::new();
    for point in &curve.points {
        match point.2 {
            Some(y) if y.is_finite() => run.push(at(point.0, y)),
            _ => {
                painter.add(egui::Shape::line(std::mem::take(&mut run), Stroke::new(2.0, STUDENT)));
            }
        }
    }
    painter.add(egui::Shape::line(run, Stroke::new(2.0, STUDENT)));
}
