//! The slider panel: the scene's light, material and attenuation values (`light_position`
//! xyz, `light_ambient`/`light_diffuse` and `material_ambient`/`material_diffuse` rgb,
//! `light_att` a b c), which re-render both the student's image and the reference's when they
//! change. The mapping from sliders to uniforms is [`SliderValues::apply`].
//!
//! Tests: `tests/viewer.rs` (a kittest snapshot with fixed data).

use eframe::egui;
use egui::{RichText, Ui};

use super::state::{SLIDER_UNIFORMS, SliderValues};

/// Shows the sliders; `scene` is the scene's own values (for Reset and to mark a changed
/// value). Returns whether a value changed this frame.
pub fn show(ui: &mut Ui, sliders: &mut SliderValues, scene: &SliderValues) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(RichText::new("Light and material").strong());
        let modified = sliders != scene;
        if ui.add_enabled(modified, egui::Button::new("Reset to the scene")).clicked() {
            *sliders = *scene;
            changed = true;
        }
    });
    ui.spacing_mut().slider_width = 110.0;
    egui::Grid::new("sliders").num_columns(4).spacing([6.0, 3.0]).show(ui, |ui| {
        for (name, components) in SLIDER_UNIFORMS {
            let scene_values = *scene.get(name).expect("every slider uniform has a field");
            let values = sliders.get_mut(name).expect("every slider uniform has a field");
            let text = RichText::new(name).monospace();
            ui.label(if *values == scene_values { text } else { text.strong().italics() });
            for (index, component) in components.iter().enumerate() {
                let range = SliderValues::range(name, scene_values[index]);
                let slider = egui::Slider::new(&mut values[index], range)
                    .text(*component)
                    .max_decimals(3)
                    .step_by(0.0);
                if ui.add(slider).changed() {
                    changed = true;
                }
            }
            ui.end_row();
        }
    });
    changed
}
