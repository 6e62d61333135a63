//! A small CPU rasterizer in f64 that follows the GPU's rules closely enough to match the wgpu
//! renderer within a few edge pixels: it draws the reference image.
//!
//! The rules, in the order a triangle meets them:
//! - **Clipping** in homogeneous clip space (Sutherland–Hodgman) against the near and far planes
//!   `-w <= z <= w`, against `w > 0`, and against a guard band `|x|, |y| <= GUARD_BAND * w`, far
//!   outside the viewport, so that window coordinates stay bounded while the pixels inside the
//!   viewport are the ones an unclipped triangle would cover. Attributes are interpolated
//!   linearly in clip space at the new vertices, which is what keeps them perspective-correct.
//!   A new vertex is always computed from the vertex inside the plane, so two triangles that
//!   share a clipped edge get bit-identical new vertices and stay watertight. The clipped
//!   polygon is drawn as a fan.
//! - **Viewport** as `glViewport(0, 0, w, h)`: `x_win = (x_ndc + 1) w / 2`,
//!   `y_win = (y_ndc + 1) h / 2`, stored with image row 0 at the top (`row = h - 1 - y_pix`),
//!   and depth `z_ndc / 2 + 1/2` (`glDepthRange(0, 1)`), clamped to [0, 1].
//! - **Snapping**: window positions are rounded to 1/256 pixel ([`SUBPIXEL_BITS`] = 8, what
//!   desktop Vulkan drivers report), and coverage is decided with exact integer edge functions,
//!   so a sample on a shared edge is decided the same way from both sides.
//! - **Coverage** at pixel centers (`+0.5`), with the top-left fill rule in image coordinates
//!   (y down), which is Vulkan's and so wgpu's: a sample exactly on an edge belongs to the
//!   triangle whose left edge, or horizontal top edge, it is on. Shared edges are drawn once,
//!   there are no holes. Both windings are drawn (no face culling); zero-area triangles are not.
//! - **Depth** is interpolated linearly in window space; the test is LESS against a buffer
//!   cleared to 1.0, done before shading (the shader writes no depth, so this is what GL sees).
//! - **Attributes** are interpolated perspective-correctly: screen barycentrics divided by each
//!   vertex's `w`, renormalized. A barycentric is an edge value over the triangle's doubled
//!   area, so each corner's depth and `1/w` are divided by that area once per triangle and
//!   multiplied by the edge values at each fragment; the weights (after the depth test, for
//!   the fragments that pass) divide each corner's share of `1/w` by their sum.
//!
//! Colors are kept unclamped and linear; [`ReferenceImage::to_rgba8`] quantizes as an 8-bit
//! UNORM target does.
//!
//! Tests: `tests/phong.rs` (fill rule, coverage counts, depth, clipping, perspective).

use std::convert::Infallible;

use glam::{DVec3, DVec4};

/// Bits of subpixel precision that window coordinates are snapped to before coverage is decided.
pub const SUBPIXEL_BITS: u32 = 8;

/// Where, in NDC units, the guard band is: geometry with `|x_ndc|` or `|y_ndc|` beyond this is
/// clipped in homogeneous space, geometry within it is limited by the raster bounding box only.
pub const GUARD_BAND: f64 = 1024.0;

const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;

/// The smallest `w` a clipped vertex may have, so that the division by `w` is always defined.
const MIN_W: f64 = f64::MIN_POSITIVE;

/// The quantities a viewer's pixel probe shows at a covered pixel, interpolated from the vertices
/// (per-vertex shading) or computed at the fragment (per-fragment shading); see
/// [`super::VertexShade`] for each one's meaning.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProbeSample {
    /// `dot(L, N)`, before it is clamped at zero.
    pub n_dot_l: f64,
    /// `d`, the distance to the light.
    pub distance: f64,
    /// `1/(a + b d + c d^2)`.
    pub attenuation: f64,
    /// The ambient term.
    pub ambient: DVec4,
    /// The diffuse term, attenuated.
    pub diffuse: DVec4,
}

/// One vertex as the rasterizer takes it: its clip-space position and what is interpolated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterVertex {
    /// `gl_Position`.
    pub clip: DVec4,
    /// The vertex color (`vColor`), unclamped.
    pub color: DVec4,
    /// The probe quantities at the vertex.
    pub probe: ProbeSample,
    /// The lit position (`vPosition.xyz`), for per-fragment shading.
    pub position: DVec3,
    /// The unit normal `N`, for per-fragment shading (interpolated, it is no longer unit).
    pub normal: DVec3,
}

/// What the rasterizer draws: a vertex with a clip-space position and values that are
/// interpolated (blended) between vertices, linearly in clip space when clipping and
/// perspective-correctly for a fragment. The reference's [`RasterVertex`] is one; the CPU
/// backend's vertex of a student's varyings is another.
pub trait Interpolated: Clone {
    /// `gl_Position`.
    fn clip(&self) -> DVec4;
    /// The weighted sum of vertices, every value alike.
    fn blend(parts: &[(f64, &Self)]) -> Self;
}

impl Interpolated for RasterVertex {
    fn clip(&self) -> DVec4 {
        self.clip
    }

    fn blend(parts: &[(f64, &Self)]) -> Self {
        let mut sum = RasterVertex::ZERO;
        for &(weight, vertex) in parts {
            sum.clip += vertex.clip * weight;
            sum.color += vertex.color * weight;
            sum.probe.n_dot_l += vertex.probe.n_dot_l * weight;
            sum.probe.distance += vertex.probe.distance * weight;
            sum.probe.attenuation += vertex.probe.attenuation * weight;
            sum.probe.ambient += vertex.probe.ambient * weight;
            sum.probe.diffuse += vertex.probe.diffuse * weight;
            sum.position += vertex.position * weight;
            sum.normal += vertex.normal * weight;
        }
        sum
    }
}

/// A fragment as the rasterizer finds it: the corners of its (clipped) triangle and their
/// perspective-correct weights at the pixel. [`Corners::blend`] gives the interpolated vertex;
/// a caller that needs only some of its values can weigh those alone.
pub struct Corners<'a, V> {
    pub vertices: [&'a V; 3],
    /// Sum to 1.
    pub weights: [f64; 3],
}

impl<V: Interpolated> Corners<'_, V> {
    pub fn blend(&self) -> V {
        let [a, b, c] = self.vertices;
        let [wa, wb, wc] = self.weights;
        V::blend(&[(wa, a), (wb, b), (wc, c)])
    }
}

/// Where a fragment is, as a fragment shader sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FragmentSite {
    /// `[column, row from the top]`.
    pub pixel: [u32; 2],
    /// The pixel centre's y in GL's window coordinates, from the bottom (`gl_FragCoord.y`:
    /// `height - row - 0.5`).
    pub window_y: f64,
    /// The window depth in [0, 1] (`gl_FragCoord.z`).
    pub depth: f64,
    /// `1/w` interpolated in window space (`gl_FragCoord.w`).
    pub inverse_w: f64,
    /// Counter-clockwise in GL's window coordinates (y up), GL's default front face.
    pub front_facing: bool,
    /// The index into the triangles drawn (for a `flat` value's provoking vertex).
    pub triangle: usize,
}

impl RasterVertex {
    const ZERO: RasterVertex = RasterVertex {
        clip: DVec4::ZERO,
        color: DVec4::ZERO,
        probe: ProbeSample {
            n_dot_l: 0.0,
            distance: 0.0,
            attenuation: 0.0,
            ambient: DVec4::ZERO,
            diffuse: DVec4::ZERO,
        },
        position: DVec3::ZERO,
        normal: DVec3::ZERO,
    };
}

/// The reference's picture: one entry per pixel, row 0 at the top, `width * height` entries in
/// each vector.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceImage {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The color of the fragment that won the depth test, unclamped and linear; the clear color
    /// where nothing was drawn.
    pub color: Vec<DVec4>,
    /// Whether any fragment was written to the pixel.
    pub coverage: Vec<bool>,
    /// The probe quantities of the winning fragment, at covered pixels.
    pub probe: Vec<Option<ProbeSample>>,
    /// The window depth of the winning fragment, 1.0 (the clear value) where none was.
    pub depth: Vec<f64>,
    /// How many fragments each pixel received before the depth test: 1 where one triangle
    /// covers it, more where triangles overlap (tells overdraw from double coverage on edges).
    pub fragment_count: Vec<u32>,
}

impl ReferenceImage {
    fn cleared(width: u32, height: u32, background: DVec4) -> ReferenceImage {
        let n_pixels = width as usize * height as usize;
        ReferenceImage {
            width,
            height,
            color: vec![background; n_pixels],
            coverage: vec![false; n_pixels],
            probe: vec![None; n_pixels],
            depth: vec![1.0; n_pixels],
            fragment_count: vec![0; n_pixels],
        }
    }

    /// The index into the per-pixel vectors of column `x`, row `y` (from the top).
    pub fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// How many pixels are covered.
    pub fn covered_count(&self) -> usize {
        self.coverage.iter().filter(|&&covered| covered).count()
    }

    /// The image as an 8-bit UNORM target stores it, RGBA, row 0 first: each channel clamped to
    /// [0, 1], then `round(x * 255)` (the GL and Vulkan float-to-normalized conversion; NaN,
    /// which the reference never produces, would become 0). Uncovered pixels hold the clear
    /// color, quantized the same way.
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.color.iter().flat_map(|color| color.to_array().map(unorm8)).collect()
    }
}

/// One channel as an 8-bit UNORM target stores it.
pub fn unorm8(value: f64) -> u8 {
    // `as` saturates and sends NaN to 0; the clamp has already bounded the value to 0..=255.
    (value.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Draws `triangles` with the vertex colors and probe quantities interpolated (per-vertex
/// shading), into a `resolution = [width, height]` image cleared to `background`.
///
/// Panics if a triangle names a vertex past the end of `vertices`.
pub fn rasterize(
    vertices: &[RasterVertex],
    triangles: &[[u32; 3]],
    resolution: [u32; 2],
    background: DVec4,
) -> ReferenceImage {
    let Ok(image) =
        rasterize_with::<Infallible>(vertices, triangles, resolution, background, |fragment, _| {
            Ok((fragment.color, fragment.probe))
        });
    image
}

/// Draws `triangles` and shades each fragment that passes the depth test with `shade`, which
/// gets the interpolated vertex and the pixel `[column, row from the top]` and returns the
/// fragment's color and probe quantities, or an error that stops the drawing.
///
/// Panics if a triangle names a vertex past the end of `vertices`.
pub fn rasterize_with<E>(
    vertices: &[RasterVertex],
    triangles: &[[u32; 3]],
    resolution: [u32; 2],
    background: DVec4,
    mut shade: impl FnMut(&RasterVertex, [u32; 2]) -> Result<(DVec4, ProbeSample), E>,
) -> Result<ReferenceImage, E> {
    let [width, height] = resolution;
    let ReferenceImage {
        mut color, mut coverage, mut probe, mut depth, mut fragment_count, ..
    } = ReferenceImage::cleared(width, height, background);
    raster(
        vertices,
        triangles,
        resolution,
        &mut depth,
        Some(&mut fragment_count),
        |fragment, site| {
            let index = site.pixel[1] as usize * width as usize + site.pixel[0] as usize;
            let (shaded, sample) = shade(&fragment.blend(), site.pixel)?;
            color[index] = shaded;
            coverage[index] = true;
            probe[index] = Some(sample);
            Ok(true)
        },
    )?;
    Ok(ReferenceImage { width, height, color, coverage, probe, depth, fragment_count })
}

/// The rasterizer itself, for any [`Interpolated`] vertex: clips, snaps, covers by the
/// top-left rule, tests depth (LESS, against `depth`, `width * height` values, row 0 at the
/// top), and calls `shade` for each fragment that passes, with its triangle's corners and their
/// weights there, and where it is. `shade` returns whether the fragment was written (`false`: discarded, so the
/// depth stays), or an error that stops the drawing. `counts`, when given, counts every
/// fragment of each pixel before the depth test.
///
/// Panics if a triangle names a vertex past the end of `vertices`, or `depth` is too short.
pub fn raster<V: Interpolated, E>(
    vertices: &[V],
    triangles: &[[u32; 3]],
    resolution: [u32; 2],
    depth: &mut [f64],
    counts: Option<&mut [u32]>,
    shade: impl FnMut(&Corners<'_, V>, &FragmentSite) -> Result<bool, E>,
) -> Result<(), E> {
    raster_rows(vertices, triangles, resolution, 0..resolution[1], depth, counts, shade)
}

/// [`raster`] for the fragments in image rows `rows` only (a band of the image, which another
/// thread may draw beside the others: every pixel's fragments come in the same order as in
/// the whole image, so the band's pixels are the same). `depth` and `counts` hold the band's
/// rows only, from `rows.start`; a fragment's `pixel` is still its place in the whole image.
pub fn raster_rows<V: Interpolated, E>(
    vertices: &[V],
    triangles: &[[u32; 3]],
    resolution: [u32; 2],
    rows: std::ops::Range<u32>,
    depth: &mut [f64],
    counts: Option<&mut [u32]>,
    mut shade: impl FnMut(&Corners<'_, V>, &FragmentSite) -> Result<bool, E>,
) -> Result<(), E> {
    draw_rows(vertices, triangles, resolution, rows, depth, counts, |fragments, depth| {
        for k in 0..fragments.len() {
            if shade(&fragments.corners(k), &fragments.site(k))? {
                depth[fragments.indices[k]] = fragments.depth[k];
            }
        }
        Ok(())
    })
}

/// [`raster_rows`] for a fragment stage that never discards, a batch of fragments at a time:
/// `shade` gets up to [`BATCH`] fragments of one triangle at once that pass the depth test, in
/// the order `raster_rows` would give them one at a time, and colours them all.
pub fn raster_batches<V: Interpolated, E>(
    vertices: &[V],
    triangles: &[[u32; 3]],
    resolution: [u32; 2],
    rows: std::ops::Range<u32>,
    depth: &mut [f64],
    mut shade: impl FnMut(&Fragments<'_, V>) -> Result<(), E>,
) -> Result<(), E> {
    draw_rows(vertices, triangles, resolution, rows, depth, None, |fragments, depth| {
        shade(fragments)?;
        for (&index, &value) in fragments.indices.iter().zip(fragments.depth) {
            depth[index] = value;
        }
        Ok(())
    })
}

/// The rasterizer's loop over triangles: each batch of fragments goes to `each_batch` with the
/// band's depth buffer (which it writes for the fragments it keeps).
fn draw_rows<V: Interpolated, E>(
    vertices: &[V],
    triangles: &[[u32; 3]],
    resolution: [u32; 2],
    rows: std::ops::Range<u32>,
    depth: &mut [f64],
    mut counts: Option<&mut [u32]>,
    mut each_batch: impl FnMut(&Fragments<'_, V>, &mut [f64]) -> Result<(), E>,
) -> Result<(), E> {
    let [width, height] = resolution;
    let rows = rows.start..rows.end.min(height);
    if width == 0 || rows.is_empty() {
        return Ok(());
    }
    assert!(depth.len() >= width as usize * rows.len(), "a depth value per pixel");
    let mut polygon: Vec<V> = Vec::with_capacity(16);
    let mut scratch: Vec<V> = Vec::with_capacity(16);
    let mut batch = Box::<Batch>::default();
    let inside = |vertex: &V| CLIP_PLANES.iter().all(|plane| plane(vertex.clip()) >= 0.0);
    // Each vertex inside every clip plane in window space, once (a vertex is shared by about
    // six triangles); `None` for one outside.
    let on_screen: Vec<Option<ScreenVertex>> = vertices
        .iter()
        .map(|vertex| inside(vertex).then(|| ScreenVertex::new(vertex.clip(), width, height)))
        .collect();
    for (triangle, &indices) in triangles.iter().enumerate() {
        let corners = indices.map(|index| &vertices[index as usize]);
        if let [Some(s0), Some(s1), Some(s2)] = indices.map(|index| &on_screen[index as usize]) {
            // Nothing to clip (the common case): drawn from the vertices themselves, as the
            // clipped polygon would be (every plane leaves it as it is).
            let screen = [s0, s1, s2];
            let target = Target {
                width,
                height,
                rows: rows.clone(),
                depth: &mut *depth,
                counts: counts.as_deref_mut(),
            };
            draw_triangle(target, &mut batch, triangle, screen, corners, &mut each_batch)?;
            continue;
        }
        polygon.clear();
        polygon.extend(corners.map(|vertex| vertex.clone()));
        clip_polygon(&mut polygon, &mut scratch);
        if polygon.len() < 3 {
            continue;
        }
        let screen: Vec<ScreenVertex> =
            polygon.iter().map(|vertex| ScreenVertex::new(vertex.clip(), width, height)).collect();
        for i in 1..polygon.len() - 1 {
            let target = Target {
                width,
                height,
                rows: rows.clone(),
                depth: &mut *depth,
                counts: counts.as_deref_mut(),
            };
            draw_triangle(
                target,
                &mut batch,
                triangle,
                [&screen[0], &screen[i], &screen[i + 1]],
                [&polygon[0], &polygon[i], &polygon[i + 1]],
                &mut each_batch,
            )?;
        }
    }
    Ok(())
}

/// The buffers one triangle is drawn into: image rows `rows` of them.
struct Target<'a> {
    width: u32,
    height: u32,
    rows: std::ops::Range<u32>,
    depth: &'a mut [f64],
    counts: Option<&'a mut [u32]>,
}

/// The signed distances to the clip planes; a point is inside where all are `>= 0`. Each is
/// linear in the clip-space position, which is what makes Sutherland–Hodgman exact here.
const CLIP_PLANES: [fn(DVec4) -> f64; 7] = [
    |clip| clip.z + clip.w,
    |clip| clip.w - clip.z,
    |clip| clip.w - MIN_W,
    |clip| GUARD_BAND * clip.w + clip.x,
    |clip| GUARD_BAND * clip.w - clip.x,
    |clip| GUARD_BAND * clip.w + clip.y,
    |clip| GUARD_BAND * clip.w - clip.y,
];

/// Clips the convex polygon in place against every plane of [`CLIP_PLANES`].
fn clip_polygon<V: Interpolated>(polygon: &mut Vec<V>, scratch: &mut Vec<V>) {
    for plane in CLIP_PLANES {
        if polygon.iter().all(|vertex| plane(vertex.clip()) >= 0.0) {
            continue;
        }
        scratch.clear();
        for (i, current) in polygon.iter().enumerate() {
            let next = &polygon[(i + 1) % polygon.len()];
            let (current_distance, next_distance) = (plane(current.clip()), plane(next.clip()));
            let current_inside = current_distance >= 0.0;
            if current_inside {
                scratch.push(current.clone());
            }
            if current_inside != (next_distance >= 0.0) {
                // From the inside vertex towards the outside one, whichever way the edge runs,
                // so both triangles of a shared edge compute the same point.
                let (inside, outside, inside_distance, outside_distance) = if current_inside {
                    (current, next, current_distance, next_distance)
                } else {
                    (next, current, next_distance, current_distance)
                };
                let t = inside_distance / (inside_distance - outside_distance);
                scratch.push(V::blend(&[(1.0 - t, inside), (t, outside)]));
            }
        }
        std::mem::swap(polygon, scratch);
        if polygon.len() < 3 {
            return;
        }
    }
}

/// A clipped vertex in window space: snapped image coordinates (y down) in 1/256 pixel, depth,
/// and `1/w` for perspective correction.
struct ScreenVertex {
    x: i64,
    y: i64,
    depth: f64,
    inverse_w: f64,
}

impl ScreenVertex {
    fn new(clip: DVec4, width: u32, height: u32) -> ScreenVertex {
        let ndc = clip.truncate() / clip.w;
        let x_window = (ndc.x + 1.0) * f64::from(width) / 2.0;
        let y_window = (ndc.y + 1.0) * f64::from(height) / 2.0;
        // Image y runs down from the top edge: row r's center is at r + 0.5, which is pixel row
        // h - 1 - r of GL's window, whose center is at y_window = h - r - 0.5.
        let y_image = f64::from(height) - y_window;
        let snap = |value: f64| (value * SUBPIXEL as f64).round() as i64;
        ScreenVertex {
            x: snap(x_window),
            y: snap(y_image),
            depth: (ndc.z * 0.5 + 0.5).clamp(0.0, 1.0),
            inverse_w: 1.0 / clip.w,
        }
    }
}

/// An edge function, oriented so that the triangle's interior is positive.
struct Edge {
    start: (i64, i64),
    delta: (i64, i64),
    sign: i64,
    /// Whether samples exactly on the edge belong to this triangle (top-left rule).
    owns_samples_on_edge: bool,
}

impl Edge {
    fn new(start: &ScreenVertex, end: &ScreenVertex, sign: i64) -> Edge {
        let delta = (end.x - start.x, end.y - start.y);
        // The gradient of the oriented edge function is sign * (-dy, dx) and points inwards.
        // A left edge has the interior towards +x; a top edge is horizontal with the interior
        // towards +y (down in the image).
        let is_left = sign * -delta.1 > 0;
        let is_top = delta.1 == 0 && sign * delta.0 > 0;
        Edge { start: (start.x, start.y), delta, sign, owns_samples_on_edge: is_left || is_top }
    }

    /// The edge function at a sample. It fits in an i64 (checked) for every sample in a
    /// clipped triangle's bounds: the guard band keeps window coordinates within
    /// (1 + GUARD_BAND) * MAX_RESOLUTION / 2 pixels, under 2^30 in 1/256 pixel, so both
    /// products are under 2^62 and their difference under 2^63.
    fn value(&self, x: i64, y: i64) -> i64 {
        let to_sample = (x - self.start.0, y - self.start.1);
        let value = self.delta.0.checked_mul(to_sample.1).and_then(|along| {
            along.checked_sub(self.delta.1.checked_mul(to_sample.0)?)?.checked_mul(self.sign)
        });
        value.expect("edge values fit in an i64 inside the guard band")
    }

    /// How much the value grows from one pixel's sample to the next one's to the right.
    fn column_step(&self) -> i64 {
        -self.sign * self.delta.1 * SUBPIXEL
    }

    fn covers(&self, value: i64) -> bool {
        value > 0 || (value == 0 && self.owns_samples_on_edge)
    }

    /// The part of `offsets` (columns counted from a row's first, within the image) whose
    /// samples this edge covers, where its value is `first` at offset 0 and grows by `step` a
    /// column: the offsets `k` with `first + k * step >= least`, solved exactly. Empty comes
    /// back as a range whose start is past its end.
    fn covered_offsets(
        &self,
        first: i64,
        step: i64,
        offsets: std::ops::RangeInclusive<i64>,
    ) -> std::ops::RangeInclusive<i64> {
        let least = i64::from(!self.owns_samples_on_edge);
        // An edge value is over -2^63 (see `value`), so this does not overflow, nor does
        // either quotient below, whose divisor is at least 1.
        let above = first - least;
        let (mut start, mut end) = offsets.into_inner();
        if start > end {
            return offsets_none();
        }
        match step.signum() {
            // k >= -above / step, rounded up: -floor(above / step), bounded before the
            // negation (which the quotient -2^63 would overflow).
            1 => start = start.max(-above.div_euclid(step).clamp(-(end + 1), -start)),
            // k <= above / -step, rounded down.
            -1 => end = end.min(above.div_euclid(-step).clamp(start - 1, end)),
            _ if above < 0 => return offsets_none(),
            _ => {}
        }
        start..=end
    }
}

/// An empty range of column offsets (what a row none of whose columns is covered gets).
#[allow(clippy::reversed_empty_ranges)] // Empty is the point.
fn offsets_none() -> std::ops::RangeInclusive<i64> {
    1..=0
}

/// The first pixel index whose sample (`index * 256 + 128`) is at or after `fixed`.
fn first_sample_at_or_after(fixed: i64) -> i64 {
    -(-(fixed - SUBPIXEL / 2)).div_euclid(SUBPIXEL)
}

/// The last pixel index whose sample is at or before `fixed`.
fn last_sample_at_or_before(fixed: i64) -> i64 {
    (fixed - SUBPIXEL / 2).div_euclid(SUBPIXEL)
}

fn draw_triangle<V: Interpolated, E>(
    target: Target<'_>,
    batch: &mut Batch,
    triangle: usize,
    screen: [&ScreenVertex; 3],
    vertices: [&V; 3],
    each_batch: &mut impl FnMut(&Fragments<'_, V>, &mut [f64]) -> Result<(), E>,
) -> Result<(), E> {
    let Target { width, height, rows: band, depth: depth_buffer, mut counts } = target;
    let [s0, s1, s2] = screen;
    // The rows first: a band skips the triangles outside it before setting them up.
    let min_y = s0.y.min(s1.y).min(s2.y);
    let max_y = s0.y.max(s1.y).max(s2.y);
    let rows = first_sample_at_or_after(min_y).max(i64::from(band.start))
        ..=last_sample_at_or_before(max_y).min(i64::from(band.end) - 1);
    if rows.is_empty() {
        return Ok(());
    }
    let doubled_area = Edge::new(s0, s1, 1).value(s2.x, s2.y);
    if doubled_area == 0 {
        return Ok(());
    }
    let sign = doubled_area.signum();
    // Image y runs down: a triangle counter-clockwise in GL's window (y up) has a negative
    // doubled area here.
    let front_facing = doubled_area < 0;
    let doubled_area = doubled_area.abs() as f64;
    // Edge i is opposite vertex i, so its value over the doubled area is vertex i's barycentric.
    let edges = [Edge::new(s1, s2, sign), Edge::new(s2, s0, sign), Edge::new(s0, s1, sign)];

    let min_x = s0.x.min(s1.x).min(s2.x);
    let max_x = s0.x.max(s1.x).max(s2.x);
    let columns = first_sample_at_or_after(min_x).max(0)
        ..=last_sample_at_or_before(max_x).min(i64::from(width) - 1);
    if columns.is_empty() {
        return Ok(());
    }

    // Each edge function steps by a constant per column: evaluated once per row, the columns
    // it covers solved for from there, then added to (exact integers, so the same values and
    // the same coverage as evaluating each sample).
    let steps = edges.each_ref().map(|edge| edge.column_step());
    let first_column = *columns.start();
    let last_offset = *columns.end() - first_column;
    let depth_per_area = screen.map(|vertex| vertex.depth / doubled_area);
    // Normal f64 for any w under 1e280 (the area is under 2^62), so the weights keep their
    // precision: an f32 vertex stage's w is under 3.5e38.
    let inverse_w_per_area = screen.map(|vertex| vertex.inverse_w / doubled_area);
    let mut flush = |batch: &mut Batch, depth_buffer: &mut [f64]| -> Result<(), E> {
        let n = batch.fill(depth_per_area, inverse_w_per_area, depth_buffer);
        batch.len = 0;
        if n == 0 {
            return Ok(());
        }
        let fragments = Fragments {
            vertices,
            height,
            front_facing,
            triangle,
            columns: &batch.columns[..n],
            rows: &batch.rows[..n],
            indices: &batch.indices[..n],
            weights: batch.weights.each_ref().map(|weights| &weights[..n]),
            depth: &batch.depth[..n],
            inverse_w: &batch.inverse_w[..n],
        };
        each_batch(&fragments, depth_buffer)
    };
    for row in rows {
        let sample_y = row * SUBPIXEL + SUBPIXEL / 2;
        let first = edges
            .each_ref()
            .map(|edge| edge.value(first_column * SUBPIXEL + SUBPIXEL / 2, sample_y));
        let mut covered = 0..=last_offset;
        for ((edge, value), step) in edges.iter().zip(first).zip(steps) {
            covered = edge.covered_offsets(value, step, covered);
        }
        if covered.is_empty() {
            continue;
        }
        // The bounds above keep row and columns within the image, so they fit in u32.
        let row_start = (row as u32 - band.start) as usize * width as usize;
        let mut values = [0, 1, 2].map(|i| first[i] + steps[i] * *covered.start());
        for column in covered.map(|offset| (first_column + offset) as u32) {
            debug_assert!(edges.iter().zip(values).all(|(edge, value)| edge.covers(value)));
            let index = row_start + column as usize;
            if let Some(counts) = counts.as_deref_mut() {
                counts[index] += 1;
            }
            batch.push(column, row as u32, index, values);
            for (value, step) in values.iter_mut().zip(steps) {
                *value += step;
            }
            if batch.len == BATCH {
                flush(batch, depth_buffer)?;
            }
        }
    }
    if batch.len > 0 {
        flush(batch, depth_buffer)?;
    }
    Ok(())
}

/// How many fragments of a triangle [`Batch`] computes side by side, at most (and
/// [`raster_batches`] shades).
pub const BATCH: usize = 64;

/// Up to [`BATCH`] fragments of one triangle, in the order drawn, each quantity in an array of
/// its own so that every step is one loop over the fragments (which LLVM turns into vector
/// instructions); the values are those one fragment at a time would get.
struct Batch {
    len: usize,
    columns: [u32; BATCH],
    rows: [u32; BATCH],
    /// Into the band's buffers.
    indices: [usize; BATCH],
    /// The edge functions at the sample, exact integers.
    edges: [[i64; BATCH]; 3],
    depth: [f64; BATCH],
    /// The corners' perspective-correct weights.
    weights: [[f64; BATCH]; 3],
    /// `1/w` interpolated in window space.
    inverse_w: [f64; BATCH],
}

impl Default for Batch {
    fn default() -> Batch {
        Batch {
            len: 0,
            columns: [0; BATCH],
            rows: [0; BATCH],
            indices: [0; BATCH],
            edges: [[0; BATCH]; 3],
            depth: [0.0; BATCH],
            weights: [[0.0; BATCH]; 3],
            inverse_w: [0.0; BATCH],
        }
    }
}

impl Batch {
    #[inline(always)]
    fn push(&mut self, column: u32, row: u32, index: usize, edges: [i64; 3]) {
        let k = self.len;
        (self.columns[k], self.rows[k], self.indices[k]) = (column, row, index);
        for (lane, value) in self.edges.iter_mut().zip(edges) {
            lane[k] = value;
        }
        self.len += 1;
    }

    /// The depth, `1/w` and weights of the fragments from their edge values, and their depth
    /// test (LESS against `depth_buffer`: equal depths keep the earlier fragment, and a NaN
    /// depth never passes). Those that pass are moved to the front, in order; how many they
    /// are comes back. `depth_per_area` and `inverse_w_per_area` are the corners' depth and
    /// `1/w` over the triangle's doubled area, which an edge value times gives that corner's
    /// share at the sample (its barycentric times the corner's value).
    #[inline(always)]
    fn fill(
        &mut self,
        depth_per_area: [f64; 3],
        inverse_w_per_area: [f64; 3],
        depth_buffer: &[f64],
    ) -> usize {
        let n = self.len;
        for k in 0..n {
            let share = |i: usize| self.edges[i][k] as f64 * depth_per_area[i];
            self.depth[k] = (share(0) + share(1) + share(2)).clamp(0.0, 1.0);
        }
        // The depth test, and those that pass moved to the front, in order: up to the first
        // that fails, they are there already (most batches: 93% of a teapot's fragments pass);
        // after it, every fragment is written at the next place, which only moves on past one
        // that passes.
        let passes = |k: usize| self.depth[k] < depth_buffer[self.indices[k]];
        let mut kept = (0..n).position(|k| !passes(k)).unwrap_or(n);
        for k in (kept + 1).min(n)..n {
            let index = self.indices[k];
            let passes = self.depth[k] < depth_buffer[index];
            self.columns[kept] = self.columns[k];
            self.rows[kept] = self.rows[k];
            self.indices[kept] = index;
            self.depth[kept] = self.depth[k];
            for edges in &mut self.edges {
                edges[kept] = edges[k];
            }
            kept += usize::from(passes);
        }
        // Only those that pass are shaded, so only they need weights.
        let [e0, e1, e2] = self.edges.each_ref().map(|lane| &lane[..kept]);
        for k in 0..kept {
            let perspective = [e0[k] as f64, e1[k] as f64, e2[k] as f64];
            let perspective = [0, 1, 2].map(|i| perspective[i] * inverse_w_per_area[i]);
            let total = perspective[0] + perspective[1] + perspective[2];
            self.inverse_w[k] = total;
            for (weights, perspective) in self.weights.iter_mut().zip(perspective) {
                weights[k] = perspective / total;
            }
        }
        kept
    }
}

/// Fragments of one triangle that pass the depth test, up to [`BATCH`] of them in the order
/// drawn (row by row, columns left to right), what [`raster_batches`] shades at once: fragment
/// `k` is at column `columns[k]` of row `rows[k]`.
pub struct Fragments<'a, V> {
    /// The triangle's (clipped) corners.
    pub vertices: [&'a V; 3],
    /// The image's height, for [`FragmentSite::window_y`].
    height: u32,
    /// As [`FragmentSite::front_facing`].
    pub front_facing: bool,
    /// As [`FragmentSite::triangle`].
    pub triangle: usize,
    pub columns: &'a [u32],
    /// From the top.
    pub rows: &'a [u32],
    /// Each fragment's place in the band's buffers (`(row - first row) * width + column`).
    pub indices: &'a [usize],
    /// Each corner's perspective-correct weight at each fragment.
    pub weights: [&'a [f64]; 3],
    /// As [`FragmentSite::depth`], each fragment's.
    pub depth: &'a [f64],
    /// As [`FragmentSite::inverse_w`], each fragment's.
    pub inverse_w: &'a [f64],
}

impl<'a, V> Fragments<'a, V> {
    /// How many fragments there are.
    pub fn len(&self) -> usize {
        self.depth.len()
    }

    /// Whether there are none (never, as the rasterizer gives them).
    pub fn is_empty(&self) -> bool {
        self.depth.is_empty()
    }

    /// Fragment `k`'s corners and weights.
    pub fn corners(&self, k: usize) -> Corners<'a, V> {
        Corners { vertices: self.vertices, weights: self.weights.map(|weights| weights[k]) }
    }

    /// Where fragment `k` is.
    pub fn site(&self, k: usize) -> FragmentSite {
        FragmentSite {
            pixel: [self.columns[k], self.rows[k]],
            window_y: f64::from(self.height - self.rows[k]) - 0.5,
            depth: self.depth[k],
            inverse_w: self.inverse_w[k],
            front_facing: self.front_facing,
            triangle: self.triangle,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Edge;

    /// `covered_offsets` gives exactly the offsets whose values `covers` accepts, for both fill
    /// rules, steps of every sign, values far apart and near zero, and empty or inverted ranges
    /// (a triangle left of the image has a row of no columns).
    #[test]
    fn covered_offsets_are_the_offsets_covered() {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move |modulus: i64| -> i64 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 33) as i64).rem_euclid(modulus)
        };
        for case in 0..20_000 {
            let owns = case % 2 == 0;
            let edge = Edge { start: (0, 0), delta: (0, 0), sign: 1, owns_samples_on_edge: owns };
            let scale = [1, 256, 1 << 20, 1 << 40][case % 4];
            let step = (next(9) - 4) * scale / 4;
            let first = (next(2001) - 1000) * scale.max(1) / 8 + next(3) - 1;
            let start = next(40) - 5;
            let end = start + next(60) - 20;
            let covered = edge.covered_offsets(first, step, start..=end);
            let expected: Vec<i64> =
                (start..=end).filter(|&k| edge.covers(first + k * step)).collect();
            let got: Vec<i64> = covered.clone().collect();
            assert_eq!(
                got, expected,
                "first {first}, step {step}, offsets {start}..={end}, owns {owns}"
            );
        }
        // Values at the ends of what an edge can hold.
        let edge = Edge { start: (0, 0), delta: (0, 0), sign: 1, owns_samples_on_edge: false };
        assert!(edge.covered_offsets(i64::MIN + 1, 1, 0..=10).is_empty());
        assert_eq!(edge.covered_offsets(i64::MAX - 20, -1, 0..=10), 0..=10);
        assert_eq!(edge.covered_offsets(-3, 2, 0..=10), 2..=10);
        assert_eq!(edge.covered_offsets(3, -2, 0..=10), 0..=1);
    }
}
