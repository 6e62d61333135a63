//! Comparing two images of the same scene: FLIP (NVIDIA's perceptual difference, as wgpu's own
//! image tests use it), plain per-channel statistics, and masks that keep a measure away from
//! silhouette edges, where two correct rasterizers may legitimately differ by a pixel.
//!
//! Tests: `tests/fidelity.rs` and `tests/render.rs` use it; `tests/compare.rs` checks it.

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
    let rgb = |image: &[u8]| -> Vec<u8> {
        image.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2]]).collect()
    };
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let test = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

/// Pixels within `radius` pixels of a change in coverage (a silhouette), in either image.
pub fn edge_mask(coverage: &[&[bool]], width: u32, height: u32, radius: u32) -> Vec<bool> {
    let (width, height, radius) = (width as i64, height as i64, radius as i64);
    let mut edge = vec![false; (width * height) as usize];
    for mask in coverage {
        for y in 0..height {
            for x in 0..width {
                let here = mask[(y * width + x) as usize];
                let neighbour_differs = [(1, 0), (0, 1)].iter().any(|(dx, dy)| {
                    let (nx, ny) = (x + dx, y + dy);
                    nx < width && ny < height && mask[(ny * width + nx) as usize] != here
                });
                if neighbour_differs {
                    for ey in (y - radius).max(0)..=(y + 1 + radius).min(height - 1) {
                        for ex in (x - radius).max(0)..=(x + 1 + radius).min(width - 1) {
                            edge[(ey * width + ex) as usize] = true;
                        }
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
    let colours = nv_flip::FlipImageFloat::with_data(width, height, &map)
        .apply_color_lut(&nv_flip::magma_lut())
        .to_vec();
    let rgba =
        colours.chunks_exact(3).flat_map(|pixel| [pixel[0], pixel[1], pixel[2], 255]).collect();
    (rgba, mean)
}

/// A cheap difference image: the largest RGB channel difference per pixel as grey (white is
/// 255 steps), and the mean of that difference from 0 to 1 (the `fast` preset's stand-in for
/// FLIP).
pub fn difference_heat_map(reference: &[u8], test: &[u8]) -> (Vec<u8>, f64) {
    let mut sum = 0.0;
    let mut image = Vec::with_capacity(reference.len());
    for (a, b) in reference.chunks_exact(4).zip(test.chunks_exact(4)) {
        let step = (0..3).map(|channel| a[channel].abs_diff(b[channel])).max().unwrap_or(0);
        sum += f64::from(step) / 255.0;
        image.extend_from_slice(&[step, step, step, 255]);
    }
    (image, sum / (reference.len() / 4).max(1) as f64)
}

/// The image as a GL window shows it: the colour with alpha 255. A shader's alpha output is
/// written to the 8-bit target but a window without blending never shows it, so the PNGs a
/// person looks at are opaque.
pub fn opaque(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2], 255]).collect()
}
