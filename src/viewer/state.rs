//! The viewer's state and the pure functions it runs on, with no window and no GPU: which
//! submission and scene are chosen ([`ViewState`]), the one view transform all three image
//! panes share ([`ViewTransform`]: zoom and pan, screen points to image pixels and back), the
//! flip mode ([`Flip`]), the light and material sliders and the uniforms they give
//! ([`SliderValues`]), and the pixel probe ([`probe`] -> [`ProbeReadout`]).
//!
//! Conventions: image pixel `(x, y)` has row 0 at the top, as [`Frame`] has it; a pixel covers
//! the image coordinates `[x, x + 1) x [y, y + 1)`, so its centre is `(x + 0.5, y + 0.5)`.
//! Screen positions are egui points.
//!
//! Tests: `tests/viewer.rs`.

use std::collections::BTreeMap;
use std::ops::RangeInclusive;

use eframe::egui;
use egui::{Pos2, Rect, Vec2};

use crate::phong::{ProbeSample, ReferenceImage};
use crate::render::Frame;

/// The smallest and largest zoom, relative to the image fitted into its pane.
pub const ZOOM_RANGE: RangeInclusive<f32> = 0.25..=64.0;

/// How the panes map image pixels to the screen: one transform for all three panes, so a
/// zoom or a pan in one shows the same pixels in the others ("linked panes").
///
/// At `zoom = 1` the image is fitted into its pane (aspect kept) and centred; `offset` is the
/// image point at the pane's centre, measured from the image's centre, in image pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewTransform {
    pub zoom: f32,
    pub offset: Vec2,
}

impl Default for ViewTransform {
    fn default() -> Self {
        ViewTransform { zoom: 1.0, offset: Vec2::ZERO }
    }
}

impl ViewTransform {
    /// Screen points per image pixel in `pane` for an image of `image = [width, height]`.
    pub fn scale(&self, pane: Rect, image: [u32; 2]) -> f32 {
        let fit =
            (pane.width() / image[0].max(1) as f32).min(pane.height() / image[1].max(1) as f32);
        fit * self.zoom
    }

    /// The image point shown at the pane's centre.
    fn centre(&self, image: [u32; 2]) -> Vec2 {
        Vec2::new(image[0] as f32, image[1] as f32) / 2.0 + self.offset
    }

    /// Where image point `point` (in pixels, `(0, 0)` the top left corner) is on the screen.
    pub fn image_to_screen(&self, pane: Rect, image: [u32; 2], point: Pos2) -> Pos2 {
        pane.center() + (point.to_vec2() - self.centre(image)) * self.scale(pane, image)
    }

    /// The image point (in pixels, fractional) under screen position `screen`.
    pub fn screen_to_image(&self, pane: Rect, image: [u32; 2], screen: Pos2) -> Pos2 {
        ((screen - pane.center()) / self.scale(pane, image) + self.centre(image)).to_pos2()
    }

    /// The pixel under screen position `screen`, or `None` off the image.
    pub fn pixel_at(&self, pane: Rect, image: [u32; 2], screen: Pos2) -> Option<[u32; 2]> {
        let point = self.screen_to_image(pane, image, screen);
        let inside = point.x >= 0.0
            && point.y >= 0.0
            && point.x < image[0] as f32
            && point.y < image[1] as f32;
        inside.then(|| [point.x.floor() as u32, point.y.floor() as u32])
    }

    /// The screen rectangle the whole image covers (it may reach past the pane; paint it
    /// clipped to the pane).
    pub fn image_rect(&self, pane: Rect, image: [u32; 2]) -> Rect {
        Rect::from_min_max(
            self.image_to_screen(pane, image, Pos2::ZERO),
            self.image_to_screen(pane, image, Pos2::new(image[0] as f32, image[1] as f32)),
        )
    }

    /// Zooms by `factor` about screen position `anchor`: the image point under the anchor stays
    /// under it. The zoom stays within [`ZOOM_RANGE`].
    pub fn zoom_about(&mut self, pane: Rect, image: [u32; 2], anchor: Pos2, factor: f32) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let point = self.screen_to_image(pane, image, anchor);
        self.zoom = (self.zoom * factor).clamp(*ZOOM_RANGE.start(), *ZOOM_RANGE.end());
        let scale = self.scale(pane, image);
        let image_centre = Vec2::new(image[0] as f32, image[1] as f32) / 2.0;
        self.offset = point.to_vec2() - image_centre - (anchor - pane.center()) / scale;
    }

    /// Moves the image by `delta` screen points (a drag).
    pub fn pan(&mut self, pane: Rect, image: [u32; 2], delta: Vec2) {
        self.offset -= delta / self.scale(pane, image);
    }
}

/// Which image the one pane shows in flip mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shown {
    #[default]
    Student,
    Reference,
}

/// Side by side (reference, student, difference) or one pane that flips between the student's
/// image and the reference's, so that a shift or a change of shade shows as movement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Flip {
    #[default]
    SideBySide,
    OnePane(Shown),
}

impl Flip {
    /// What Space does: side by side goes to one pane showing the student's image; in one pane
    /// it alternates between the student's image and the reference's.
    pub fn toggled(self) -> Flip {
        match self {
            Flip::SideBySide | Flip::OnePane(Shown::Reference) => Flip::OnePane(Shown::Student),
            Flip::OnePane(Shown::Student) => Flip::OnePane(Shown::Reference),
        }
    }
}

/// The light, material and attenuation values the sliders set: the `xyz` (or `rgb`) of each
/// of the lecture's `vec4` uniforms. The fourth component is kept from the scene.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SliderValues {
    pub light_position: [f32; 3],
    pub light_ambient: [f32; 3],
    pub light_diffuse: [f32; 3],
    pub material_ambient: [f32; 3],
    pub material_diffuse: [f32; 3],
    /// `a, b, c` of `1/(a + b d + c d^2)`.
    pub light_att: [f32; 3],
}

/// The uniforms the sliders set, in the order the panel shows them, with their component
/// names.
pub const SLIDER_UNIFORMS: [(&str, [&str; 3]); 6] = [
    ("light_position", ["x", "y", "z"]),
    ("light_ambient", ["r", "g", "b"]),
    ("light_diffuse", ["r", "g", "b"]),
    ("material_ambient", ["r", "g", "b"]),
    ("material_diffuse", ["r", "g", "b"]),
    ("light_att", ["a", "b", "c"]),
];

impl SliderValues {
    /// The slider values of a scene's uniforms; a uniform the scene leaves out is zero, as in GL.
    pub fn from_uniforms(uniforms: &BTreeMap<String, Vec<f32>>) -> SliderValues {
        let mut values = SliderValues::default();
        for (name, _) in SLIDER_UNIFORMS {
            let slot = values.get_mut(name).expect("every slider uniform has a field");
            for (value, number) in slot.iter_mut().zip(uniforms.get(name).into_iter().flatten()) {
                *value = *number;
            }
        }
        values
    }

    /// The three values of one uniform by its GLSL name.
    pub fn get(&self, name: &str) -> Option<&[f32; 3]> {
        Some(match name {
            "light_position" => &self.light_position,
            "light_ambient" => &self.light_ambient,
            "light_diffuse" => &self.light_diffuse,
            "material_ambient" => &self.material_ambient,
            "material_diffuse" => &self.material_diffuse,
            "light_att" => &self.light_att,
            _ => return None,
        })
    }

    pub fn get_mut(&mut self, name: &str) -> Option<&mut [f32; 3]> {
        Some(match name {
            "light_position" => &mut self.light_position,
            "light_ambient" => &mut self.light_ambient,
            "light_diffuse" => &mut self.light_diffuse,
            "material_ambient" => &mut self.material_ambient,
            "material_diffuse" => &mut self.material_diffuse,
            "light_att" => &mut self.light_att,
            _ => return None,
        })
    }

    /// The scene's uniforms with the sliders' values put in: each slider uniform's first three
    /// numbers replaced, its fourth kept. A uniform the scene does not set stays unset while its
    /// sliders are all zero (so the renderer still reports it unset, as for the scene itself);
    /// once a slider moves it is set, with a fourth component of 1.
    pub fn apply(&self, scene: &BTreeMap<String, Vec<f32>>) -> BTreeMap<String, Vec<f32>> {
        let mut uniforms = scene.clone();
        for (name, _) in SLIDER_UNIFORMS {
            let values = self.get(name).expect("every slider uniform has a field");
            match uniforms.get_mut(name) {
                Some(numbers) => {
                    for (slot, value) in numbers.iter_mut().zip(values) {
                        *slot = *value;
                    }
                }
                None if values.iter().all(|&value| value == 0.0) => {}
                None => {
                    uniforms.insert(name.to_owned(), vec![values[0], values[1], values[2], 1.0]);
                }
            }
        }
        uniforms
    }

    /// The range a slider of `name` spans: wide enough for the lecture's scenes, and always
    /// including `value` (a scene's value outside the usual range is not clamped away).
    pub fn range(name: &str, value: f32) -> RangeInclusive<f32> {
        let (low, high): (f32, f32) = match name {
            "light_position" => (-5.0, 5.0),
            "light_att" => (0.0, 2.0),
            _ => (0.0, 1.0),
        };
        low.min(value)..=high.max(value)
    }
}

/// One pixel of one image: the 8-bit colour GL's window shows and the colour before clamping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelColor {
    pub rgba8: [u8; 4],
    pub color: [f32; 4],
    /// Whether the model is drawn there (else it is the clear colour).
    pub covered: bool,
}

impl PixelColor {
    fn of(frame: &Frame, [x, y]: [u32; 2]) -> PixelColor {
        PixelColor {
            rgba8: frame.rgba8_at(x, y),
            color: frame.color_at(x, y),
            covered: frame.covered(x, y),
        }
    }
}

/// What the probe shows for one pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeReadout {
    pub pixel: [u32; 2],
    pub reference: PixelColor,
    /// `None` when the student's shaders gave no image.
    pub student: Option<PixelColor>,
    /// Student minus reference, per channel, in 8-bit steps.
    pub difference8: Option<[i16; 4]>,
    /// Student minus reference, per channel, before clamping.
    pub difference: Option<[f32; 4]>,
    /// The FLIP error at the pixel, 0 to 1.
    pub flip: Option<f32>,
    /// The reference's own quantities at the pixel from the CPU reference (l.n, d, the
    /// attenuation factor, the ambient and diffuse terms); `None` off the model.
    pub terms: Option<ProbeSample>,
    /// Why the CPU reference has no quantities for this scene, when it is undefined.
    pub terms_error: Option<String>,
}

/// Everything the panes show for one scene, rendered with one set of slider values.
#[derive(Debug, Clone)]
pub struct SceneFrames {
    /// Index of the scene in the rubric.
    pub scene: usize,
    /// The slider values these images were rendered with.
    pub sliders: SliderValues,
    pub reference: Frame,
    /// The student's image, or why there is none (the shaders do not compile, ...).
    pub student: Result<Frame, String>,
    /// The FLIP error per pixel (empty without a student's image).
    pub flip: Vec<f32>,
    /// The FLIP error as a magma heat map, RGBA (empty without a student's image).
    pub heat_map: Vec<u8>,
    pub flip_mean: f64,
    /// The CPU reference (f64) of the same scene, for the probe's quantities, or why the
    /// lecture's formula is undefined for these values.
    pub cpu_reference: Result<ReferenceImage, String>,
}

impl SceneFrames {
    /// `[width, height]` of the images.
    pub fn size(&self) -> [u32; 2] {
        [self.reference.width, self.reference.height]
    }
}

/// The probe at `pixel`: both colours, their difference, the FLIP error and the reference's
/// own quantities. `None` outside the image.
pub fn probe(frames: &SceneFrames, pixel: [u32; 2]) -> Option<ProbeReadout> {
    let [width, height] = frames.size();
    let [x, y] = pixel;
    if x >= width || y >= height {
        return None;
    }
    let index = (y * width + x) as usize;
    let reference = PixelColor::of(&frames.reference, pixel);
    let student = frames
        .student
        .as_ref()
        .ok()
        .filter(|frame| frame.width == width && frame.height == height)
        .map(|frame| PixelColor::of(frame, pixel));
    let difference8 = student.map(|student| {
        std::array::from_fn(|channel| {
            i16::from(student.rgba8[channel]) - i16::from(reference.rgba8[channel])
        })
    });
    let difference = student.map(|student| {
        std::array::from_fn(|channel| student.color[channel] - reference.color[channel])
    });
    let (terms, terms_error) = match &frames.cpu_reference {
        Ok(image) if image.width == width && image.height == height => {
            (image.probe.get(index).copied().flatten(), None)
        }
        Ok(image) => (
            None,
            Some(format!(
                "the CPU reference is {}x{}, the images {width}x{height}",
                image.width, image.height
            )),
        ),
        Err(error) => (None, Some(error.clone())),
    };
    Some(ProbeReadout {
        pixel,
        reference,
        student,
        difference8,
        difference,
        flip: frames.flip.get(index).copied(),
        terms,
        terms_error,
    })
}

/// What the user has chosen and where they look: pure data, changed by the panels and read
/// by the app.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ViewState {
    /// Index into the submission list.
    pub selected: Option<usize>,
    /// Index of the scene in the rubric.
    pub scene: usize,
    pub view: ViewTransform,
    pub flip: Flip,
    pub sliders: SliderValues,
    /// The probe under the cursor, when it is over an image.
    pub probe: Option<ProbeReadout>,
    /// The pixel last clicked, which the debugger traces (kept across scenes, sliders and
    /// submissions, so that the trace follows them).
    pub debug_pixel: Option<[u32; 2]>,
    /// The probe of a check's evidence last clicked, which the debugger traces instead until
    /// a pixel is clicked.
    pub debug_probe: Option<String>,
}

impl ViewState {
    /// Chooses scene `scene` and sets the sliders to its values; the view is kept, since every
    /// scene of a rubric usually has the same resolution.
    pub fn select_scene(&mut self, scene: usize, uniforms: &BTreeMap<String, Vec<f32>>) {
        self.scene = scene;
        self.sliders = SliderValues::from_uniforms(uniforms);
        self.probe = None;
    }

    /// Space: see [`Flip::toggled`].
    pub fn toggle_flip(&mut self) {
        self.flip = self.flip.toggled();
    }
}
