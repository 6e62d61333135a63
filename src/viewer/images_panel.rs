//! The image panes of the chosen scene: reference, student and difference (the FLIP heat map,
//! with its colour legend from 0 to 1) side by side, or one pane that Space flips between the
//! student's image and the reference's. Scrolling zooms about the cursor and dragging pans;
//! all panes share one [`ViewTransform`](super::state::ViewTransform), so they stay linked.
//! The pixel under the cursor is probed and marked in every pane.
//!
//! Tests: `tests/viewer.rs` covers the transform and the probe this panel calls.

use eframe::egui;
use egui::{Color32, ColorImage, Pos2, Rect, Sense, TextureHandle, TextureOptions, Ui};

use super::state::{Flip, SceneFrames, Shown, ViewState, probe};

/// Gap between panes, in points.
const GAP: f32 = 8.0;
/// Height of a pane's title.
const TITLE: f32 = 18.0;
/// Height of the legend under the panes.
const LEGEND: f32 = 34.0;

/// The scene's images uploaded to egui.
pub struct SceneTextures {
    pub size: [u32; 2],
    pub reference: TextureHandle,
    pub student: Option<TextureHandle>,
    pub difference: Option<TextureHandle>,
}

/// An image as the screen shows it: opaque (a student's alpha below 1 would otherwise blend
/// with the panel; the probe shows the real alpha).
fn opaque(size: [u32; 2], rgba: &[u8]) -> ColorImage {
    let rgb: Vec<u8> =
        rgba.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2]]).collect();
    ColorImage::from_rgb([size[0] as usize, size[1] as usize], &rgb)
}

impl SceneTextures {
    /// Uploads a scene's frames (nearest filtering: zoomed in, a pixel is a square).
    pub fn new(ctx: &egui::Context, frames: &SceneFrames) -> SceneTextures {
        let size = frames.size();
        let load = |name: &str, rgba: &[u8]| {
            ctx.load_texture(name, opaque(size, rgba), TextureOptions::NEAREST)
        };
        SceneTextures {
            size,
            reference: load("reference", &frames.reference.rgba8),
            student: frames.student.as_ref().ok().map(|frame| load("student", &frame.rgba8)),
            difference: (!frames.heat_map.is_empty()).then(|| load("difference", &frames.heat_map)),
        }
    }
}

/// The legend's gradient, uploaded once.
pub fn legend_texture(ctx: &egui::Context) -> TextureHandle {
    let colours = super::workbench::legend_colours(256);
    let rgb: Vec<u8> = colours.into_iter().flatten().collect();
    ctx.load_texture("flip legend", ColorImage::from_rgb([256, 1], &rgb), TextureOptions::LINEAR)
}

#[derive(Clone, Copy, PartialEq)]
enum Pane {
    Reference,
    Student,
    Difference,
}

fn pane_count(flip: Flip) -> usize {
    if flip == Flip::SideBySide { 3 } else { 1 }
}

/// The height the panes, their titles and the legend take at `width` for an image of `image`.
pub fn height_for(width: f32, image: [u32; 2], flip: Flip) -> f32 {
    let count = pane_count(flip) as f32;
    let pane_width = (width - GAP * (count - 1.0)) / count;
    pane_width * image[1].max(1) as f32 / image[0].max(1) as f32 + TITLE + LEGEND
}

fn pane_rects(area: Rect, count: usize, image: [u32; 2]) -> Vec<Rect> {
    // Each pane has the image's shape, as wide as the row allows and as tall as the area does.
    let width = ((area.width() - GAP * (count as f32 - 1.0)) / count as f32).max(16.0);
    let aspect = image[1].max(1) as f32 / image[0].max(1) as f32;
    let height = (width * aspect).min(area.height() - TITLE - LEGEND).max(16.0);
    let width = height / aspect;
    (0..count)
        .map(|index| {
            let min = Pos2::new(area.left() + index as f32 * (width + GAP), area.top() + TITLE);
            Rect::from_min_size(min, egui::vec2(width, height))
        })
        .collect()
}

/// The colour of the debugger's pixel mark.
pub const DEBUG_MARK: Color32 = Color32::from_rgb(255, 140, 0);

/// Shows the panes and handles zoom, pan, the probe, a click (the debugger's pixel) and Space.
pub fn show(
    ui: &mut Ui,
    state: &mut ViewState,
    frames: &SceneFrames,
    textures: &SceneTextures,
    legend: &TextureHandle,
) {
    if ui.input(|input| input.key_pressed(egui::Key::Space))
        && !ui.ctx().egui_wants_keyboard_input()
    {
        state.toggle_flip();
    }
    let panes: Vec<(Pane, String)> = match state.flip {
        Flip::SideBySide => vec![
            (Pane::Reference, "reference".to_owned()),
            (Pane::Student, "student".to_owned()),
            (Pane::Difference, format!("difference (FLIP, mean {:.4})", frames.flip_mean)),
        ],
        Flip::OnePane(Shown::Student) => {
            vec![(Pane::Student, "student  ·  Space: show the reference".to_owned())]
        }
        Flip::OnePane(Shown::Reference) => {
            vec![(Pane::Reference, "reference  ·  Space: show the student".to_owned())]
        }
    };
    let area = ui.available_rect_before_wrap();
    let rects = pane_rects(area, panes.len(), textures.size);
    let size = textures.size;
    let mut hovered_pixel = None;
    let mut clicked_pixel = None;
    for (index, ((pane, title), rect)) in panes.iter().zip(&rects).enumerate() {
        let id = egui::Id::unique(("shadegrade image pane", index));
        let response = ui.interact(*rect, id, Sense::click_and_drag());
        let painter = ui.painter();
        painter.text(
            rect.left_top() - egui::vec2(0.0, 2.0),
            egui::Align2::LEFT_BOTTOM,
            title,
            egui::FontId::proportional(13.0),
            ui.visuals().text_color(),
        );
        painter.rect_filled(*rect, 0.0, Color32::from_gray(40));
        let texture = match pane {
            Pane::Reference => Some(&textures.reference),
            Pane::Student => textures.student.as_ref(),
            Pane::Difference => textures.difference.as_ref(),
        };
        let clipped = painter.with_clip_rect(*rect);
        match texture {
            Some(texture) => {
                let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
                clipped.image(texture.id(), state.view.image_rect(*rect, size), uv, Color32::WHITE);
            }
            None => {
                let why = match &frames.student {
                    Err(error) => format!("no image:\n{error}"),
                    Ok(_) => "no image".to_owned(),
                };
                clipped.text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    why,
                    egui::FontId::proportional(13.0),
                    super::checks_panel::FAILED,
                );
            }
        }
        if response.double_clicked() {
            state.view = Default::default();
        } else if response.clicked()
            && let Some(pointer) = response.interact_pointer_pos()
        {
            clicked_pixel = state.view.pixel_at(*rect, size, pointer);
        }
        if response.dragged() {
            state.view.pan(*rect, size, response.drag_delta());
        }
        if let Some(pointer) = response.hover_pos() {
            let (scroll, zoom) =
                ui.input(|input| (input.smooth_scroll_delta.y, input.zoom_delta()));
            let factor = (scroll / 200.0).exp() * zoom;
            if factor != 1.0 {
                state.view.zoom_about(*rect, size, pointer, factor);
            }
            hovered_pixel = state.view.pixel_at(*rect, size, pointer);
        }
    }
    if let Some(pixel) = hovered_pixel {
        state.probe = probe(frames, pixel);
    }
    if clicked_pixel.is_some() {
        state.debug_pixel = clicked_pixel;
        state.debug_probe = None;
    }
    // The debugger's pixel, outlined in orange in every pane.
    if let Some([x, y]) = state.debug_pixel {
        for rect in &rects {
            let min = state.view.image_to_screen(*rect, size, Pos2::new(x as f32, y as f32));
            let max =
                state.view.image_to_screen(*rect, size, Pos2::new(x as f32 + 1.0, y as f32 + 1.0));
            ui.painter().with_clip_rect(*rect).rect_stroke(
                Rect::from_min_max(min, max).expand(3.0),
                0.0,
                egui::Stroke::new(2.0, DEBUG_MARK),
                egui::StrokeKind::Outside,
            );
        }
    }
    // The probed pixel, outlined in every pane: the same pixel, since the panes are linked.
    if let Some(readout) = &state.probe {
        let [x, y] = readout.pixel;
        for rect in &rects {
            let min = state.view.image_to_screen(*rect, size, Pos2::new(x as f32, y as f32));
            let max =
                state.view.image_to_screen(*rect, size, Pos2::new(x as f32 + 1.0, y as f32 + 1.0));
            let marker = Rect::from_min_max(min, max).expand(1.5);
            ui.painter().with_clip_rect(*rect).rect_stroke(
                marker,
                0.0,
                egui::Stroke::new(1.5, Color32::from_rgb(0, 200, 255)),
                egui::StrokeKind::Outside,
            );
        }
    }
    let bottom = rects.iter().map(|rect| rect.bottom()).fold(area.top(), f32::max);
    let legend_rect = Rect::from_min_size(
        Pos2::new(area.left(), bottom + 8.0),
        egui::vec2(rects.first().map_or(200.0, |rect| rect.width()).min(320.0), 12.0),
    );
    let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
    ui.painter().image(legend.id(), legend_rect, uv, Color32::WHITE);
    for (value, align) in [
        (0.0, egui::Align2::LEFT_TOP),
        (0.5, egui::Align2::CENTER_TOP),
        (1.0, egui::Align2::RIGHT_TOP),
    ] {
        ui.painter().text(
            Pos2::new(legend_rect.left() + value * legend_rect.width(), legend_rect.bottom() + 1.0),
            align,
            format!("{value:.1}"),
            egui::FontId::proportional(11.0),
            ui.visuals().text_color(),
        );
    }
    ui.painter().text(
        legend_rect.right_center() + egui::vec2(10.0, 0.0),
        egui::Align2::LEFT_CENTER,
        format!(
            "FLIP error per pixel  ·  zoom {:.1}×  ·  scroll: zoom, drag: pan, click: debug, double-click: fit, Space: flip",
            state.view.zoom
        ),
        egui::FontId::proportional(11.0),
        ui.visuals().weak_text_color(),
    );
    let used = Rect::from_min_max(area.min, Pos2::new(area.right(), legend_rect.bottom() + 16.0));
    ui.advance_cursor_after_rect(used);
}
