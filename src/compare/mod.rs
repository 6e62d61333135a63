//! Comparing two images of the same scene: FLIP (NVIDIA's perceptual difference, as wgpu's own
//! image tests use it; our port in [`flip`], NVIDIA's maps bit for bit), plain per-channel
//! statistics, and masks that keep a measure away from silhouette edges, where two correct
//! rasterizers may legitimately differ by a pixel.
//!
//! Tests: `tests/fidelity.rs` and `tests/render.rs` use it; `tests/compare.rs` checks it.

pub mod flip;
mod magma;

use crate::render::Bounds;

/// Statistics of the difference between two 8-bit RGBA images of one size.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Difference {
    /// Mean FLIP error over all pixels, 0 (identical) to 1.
    pub flip_mean: f64,
    /// Mean absolute difference per RGB channel, in 8-bit steps (1.0 = one step of 1/255).
    pub mean_channel: f64,
    /// The largest RGB channel difference anywhere, in 8-bit steps.
    pub max_channel: u8,
    /// The largest RGB channel difference away from edges (see [`edge_mask`]).
    pub max_channel_interior: u8,
    /// How many pixels differ at all.
    pub n_differing: usize,
}

/// The FLIP error map of `test` against `reference` (RGBA, row 0 at the top), one value per
/// pixel from 0 to 1.
pub fn flip_map(reference: &[u8], test: &[u8], width: u32, height: u32) -> Vec<f32> {
    flip::map(reference, test, width, height, flip::DEFAULT_PIXELS_PER_DEGREE)
}

/// Pixels within `radius` pixels of a change in coverage (a silhouette), in either image.
pub fn edge_mask(coverage: &[&[bool]], width: u32, height: u32, radius: u32) -> Vec<bool> {
    edge_mask_within(
        coverage,
        width,
        height,
        radius,
        Bounds { x0: 0, y0: 0, x1: width, y1: height },
    )
}

/// [`edge_mask`] for the pixels of `region` only: `region.width() * region.height()` values,
/// row by row. Only the coverage changes near the region are looked at, so a comparison inside
/// the model's bounds costs what the bounds cost, not the whole image.
pub fn edge_mask_within(
    coverage: &[&[bool]],
    width: u32,
    height: u32,
    radius: u32,
    region: Bounds,
) -> Vec<bool> {
    let (w, h, r) = (width as usize, height as usize, radius as usize);
    let (rw, rh) = (region.width() as usize, region.height() as usize);
    let (rx0, ry0) = (region.x0 as usize, region.y0 as usize);
    let mut edge = vec![false; rw * rh];
    // A change between (x, y) and its right or lower neighbour marks x - r ..= x + 1 + r by
    // y - r ..= y + 1 + r; the changes that reach the region lie within r + 1 of it.
    let anchors = region.grown(radius + 1, width, height);
    for mask in coverage {
        for y in anchors.y0 as usize..anchors.y1 as usize {
            for x in anchors.x0 as usize..anchors.x1 as usize {
                let here = mask[y * w + x];
                let differs = (x + 1 < w && mask[y * w + x + 1] != here)
                    || (y + 1 < h && mask[(y + 1) * w + x] != here);
                if !differs {
                    continue;
                }
                let (ex0, ex1) = (x.saturating_sub(r).max(rx0), (x + 1 + r).min(rx0 + rw - 1));
                let (ey0, ey1) = (y.saturating_sub(r).max(ry0), (y + 1 + r).min(ry0 + rh - 1));
                for ey in ey0..=ey1 {
                    if ex0 <= ex1 {
                        let row = (ey - ry0) * rw;
                        edge[row + ex0 - rx0..=row + ex1 - rx0].fill(true);
                    }
                }
            }
        }
    }
    edge
}

/// Compares two RGBA images; `edges` marks the pixels the interior maximum ignores.
pub fn difference(
    reference: &[u8],
    test: &[u8],
    width: u32,
    height: u32,
    edges: &[bool],
) -> Difference {
    assert_eq!(reference.len(), test.len(), "images of different sizes");
    let mut sum = 0u64;
    let mut max_channel = 0u8;
    let mut max_channel_interior = 0u8;
    let mut n_differing = 0;
    for (index, (a, b)) in reference.chunks_exact(4).zip(test.chunks_exact(4)).enumerate() {
        let pixel_max = (0..3).map(|channel| a[channel].abs_diff(b[channel])).max().unwrap_or(0);
        sum += (0..3).map(|channel| u64::from(a[channel].abs_diff(b[channel]))).sum::<u64>();
        max_channel = max_channel.max(pixel_max);
        if !edges.get(index).copied().unwrap_or(false) {
            max_channel_interior = max_channel_interior.max(pixel_max);
        }
        if pixel_max > 0 {
            n_differing += 1;
        }
    }
    let n_pixels = (width as usize * height as usize).max(1);
    let map = flip_map(reference, test, width, height);
    let flip_mean = map.iter().map(|&value| f64::from(value)).sum::<f64>() / n_pixels as f64;
    Difference {
        flip_mean,
        mean_channel: sum as f64 / (3 * n_pixels) as f64,
        max_channel,
        max_channel_interior,
        n_differing,
    }
}

/// The FLIP error map as an 8-bit RGBA heat map (magma: black is no difference, yellow-white
/// is the largest), and its mean.
pub fn flip_heat_map(reference: &[u8], test: &[u8], width: u32, height: u32) -> (Vec<u8>, f64) {
    let map = flip_map(reference, test, width, height);
    let mean = map.iter().map(|&value| f64::from(value)).sum::<f64>() / map.len().max(1) as f64;
    (heat_map(&map, width, height), mean)
}

/// How far FLIP's differences reach, in pixels, at its default 67 pixels per degree, with a
/// margin: the colour filters reach 10 pixels and the feature filters 9 ([`flip`]), and FLIP
/// is 0 wherever the colour difference is, so it is 0 beyond 10 pixels from every difference.
/// Cropped, the images' edge pixels repeat beyond the crop, which outside the models' bounds
/// is the background the whole image has there.
pub const FLIP_REACH: u32 = 16;

/// [`flip_heat_map`] computed only where it can be non-zero: inside `region` (where the two
/// images may differ, such as the union of both models' bounds) grown by [`FLIP_REACH`];
/// elsewhere the map is 0 (black). The same map and mean as over the whole image (a test
/// checks it), at the cost of the model's bounds. `None`: the images do not differ, all 0.
/// `filtered`: the reference's half of FLIP computed before ([`FlipReference`]), used when
/// it covers the region.
pub fn flip_heat_map_within(
    reference: &[u8],
    test: &[u8],
    width: u32,
    height: u32,
    region: Option<Bounds>,
    filtered: Option<&FlipReference>,
) -> (Vec<u8>, f64) {
    let mut map = vec![0.0f32; width as usize * height as usize];
    if let Some(region) = region {
        let crop = region.grown(FLIP_REACH, width, height);
        let test_side = side_within(test, width, crop, false);
        let inside = match filtered.filter(|filtered| filtered.crop.contains(crop)) {
            Some(filtered) => flip::against(
                &filtered.side,
                [crop.x0 - filtered.crop.x0, crop.y0 - filtered.crop.y0],
                &test_side,
            ),
            None => flip::against(&side_within(reference, width, crop, false), [0, 0], &test_side),
        };
        for (row, values) in crop.rows(width).zip(inside.chunks_exact(crop.width() as usize)) {
            map[row].copy_from_slice(values);
        }
    }
    let mean = map.iter().map(|&value| f64::from(value)).sum::<f64>() / map.len().max(1) as f64;
    (heat_map(&map, width, height), mean)
}

/// A reference image's half of FLIP (its filtered colours, in CIELab for every pixel, and its
/// features) over its models' bounds grown by [`FLIP_REACH`], computed once for all the
/// images compared with it: a class's students each see the same reference scene.
#[derive(Debug, Clone)]
pub struct FlipReference {
    crop: Bounds,
    side: flip::Side,
}

impl FlipReference {
    /// `bounds`: where the reference draws (beyond them it is one background colour).
    pub fn new(reference: &[u8], width: u32, height: u32, bounds: Bounds) -> FlipReference {
        let crop = bounds.grown(FLIP_REACH, width, height);
        FlipReference { crop, side: side_within(reference, width, crop, true) }
    }
}

/// FLIP's half of the work for the pixels of `crop` in an RGBA image `width` wide, at FLIP's
/// default viewing; `lab` as [`flip::Side::new`] takes it.
fn side_within(image: &[u8], width: u32, crop: Bounds, lab: bool) -> flip::Side {
    let mut pixels = Vec::with_capacity(crop.width() as usize * crop.height() as usize * 4);
    for row in crop.rows(width) {
        pixels.extend_from_slice(&image[row.start * 4..row.end * 4]);
    }
    let ppd = flip::DEFAULT_PIXELS_PER_DEGREE;
    flip::Side::new(&pixels, crop.width(), crop.height(), ppd, lab)
}

/// A FLIP error map coloured with FLIP's magma map (black: no difference, yellow: 1), RGBA.
pub fn heat_map(flip: &[f32], width: u32, height: u32) -> Vec<u8> {
    assert_eq!(flip.len(), width as usize * height as usize, "a map of {width} x {height}");
    let mut rgba = vec![255u8; flip.len() * 4];
    for (pixel, &value) in rgba.chunks_exact_mut(4).zip(flip) {
        // FLIP's own rounding to the table's 256 entries (its values lie from 0 to 1).
        let colour = magma::MAGMA[((value * 255.0 + 0.5) as i32).rem_euclid(256) as usize];
        pixel[..3].copy_from_slice(&colour);
    }
    rgba
}

/// A cheap difference image: the largest RGB channel difference per pixel as grey (white is
/// 255 steps), and the mean of that difference from 0 to 1 (the `fast` preset's stand-in for
/// FLIP).
pub fn difference_heat_map(reference: &[u8], test: &[u8]) -> (Vec<u8>, f64) {
    assert_eq!(reference.len(), test.len(), "images of different sizes");
    let whole = Bounds { x0: 0, y0: 0, x1: (reference.len() / 4) as u32, y1: 1 };
    difference_heat_map_within(reference, test, whole.x1, Some(whole))
}

/// [`difference_heat_map`] computed inside `region` only (`width` the images' width): outside,
/// where both images are the background, it is black, and adds 0 to the mean, which is
/// therefore the whole image's, bit for bit. `None`: the images do not differ.
pub fn difference_heat_map_within(
    reference: &[u8],
    test: &[u8],
    width: u32,
    region: Option<Bounds>,
) -> (Vec<u8>, f64) {
    assert_eq!(reference.len(), test.len(), "images of different sizes");
    // Each step's share of 255 from a table: the same values as dividing, pixel by pixel.
    let shares: [f64; 256] = std::array::from_fn(|step| step as f64 / 255.0);
    let mut sum = 0.0;
    let mut image = [0u8, 0, 0, 255].repeat(reference.len() / 4);
    for row in region.into_iter().flat_map(|region| region.rows(width)) {
        let pixels = row.start * 4..row.end * 4;
        let (a, b) = (&reference[pixels.clone()], &test[pixels.clone()]);
        for ((a, b), out) in
            a.chunks_exact(4).zip(b.chunks_exact(4)).zip(image[pixels].chunks_exact_mut(4))
        {
            let step = a[0].abs_diff(b[0]).max(a[1].abs_diff(b[1])).max(a[2].abs_diff(b[2]));
            sum += shares[step as usize];
            out[..3].fill(step);
        }
    }
    (image, sum / (reference.len() / 4).max(1) as f64)
}

/// The image as a GL window shows it: the colour with alpha 255. A shader's alpha output is
/// written to the 8-bit target but a window without blending never shows it, so the PNGs a
/// person looks at are opaque.
pub fn opaque(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2], 255]).collect()
}
