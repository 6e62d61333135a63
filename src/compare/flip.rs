//! FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", 2020), the
//! LDR version, written for speed: the same arithmetic as NVIDIA's C++ implementation (the
//! `nv-flip` crate wraps it), operation for operation and in the same order, so the maps are
//! the same bit for bit on Linux, where both call the same C library's `powf` and `expf`
//! (`tests/compare.rs` checks it against `nv-flip` on rendered, random, flat and tiny images).
//!
//! What makes it faster than the C++ (about five times for a teapot's difference image, see
//! `cargo bench --bench hot -- images`): images are planes of one channel, so each pass of the
//! separable filters is one loop over a row that the compiler vectorizes (the C++ filters
//! three-channel pixels one at a time and clamps every tap's index); the sRGB decoding of an
//! 8-bit channel is a table of its 256 values; and a pixel whose filtered colours are the
//! same in both images (the background around a model) skips the colour conversions, whose
//! result there is 0 anyway.
//!
//! The steps, as in the paper: both images to YCxCz; each filtered by the contrast
//! sensitivity functions (a Gaussian per channel, the blue-yellow one a sum of two); the
//! filtered colours to CIELab with Hunt's adjustment; their HyAB distance, compressed and
//! mapped to [0, 1]; edges and points of the luminance (first and second derivatives of a
//! Gaussian) compared; the colour error raised to the power of one less the feature error.

/// Pixels per degree of visual angle: a 0.7 m wide 4K monitor seen from 0.7 m (FLIP's
/// default, `nv_flip::DEFAULT_PIXELS_PER_DEGREE`).
pub const DEFAULT_PIXELS_PER_DEGREE: f32 = 67.0;

/// FLIP's `PI` (the C++'s literal `3.14159265358979f` rounds to this same float).
const PI: f32 = std::f32::consts::PI;
const GQC: f32 = 0.7;
const GPC: f32 = 0.4;
const GPT: f32 = 0.95;
const GW: f32 = 0.082;
const GQF: f32 = 0.5;
/// The Gaussians' constants (`a1`, `b1`, `a2`, `b2` for Y, Cx, Cz).
const A1: [f32; 3] = [1.0, 1.0, 34.1];
const B1: [f32; 3] = [0.0047, 0.0053, 0.04];
const A2: [f32; 3] = [0.0, 0.0, 13.5];
const B2: [f32; 3] = [1.0e-5, 1.0e-5, 0.025];
/// D65, and its inverse, as the C++ writes them (every literal here is the C++'s, digit for
/// digit, so that it rounds to the same float).
#[allow(clippy::excessive_precision)]
const ILLUMINANT: [f32; 3] = [0.950428545, 1.000000000, 1.088900371];
#[allow(clippy::excessive_precision)]
const INV_ILLUMINANT: [f32; 3] = [1.052156925, 1.000000000, 0.918357670];

/// The FLIP error map of `test` against `reference` (8-bit RGBA, alpha ignored, row 0 at the
/// top): one value per pixel, 0 where they look the same, up to 1.
pub fn map(reference: &[u8], test: &[u8], width: u32, height: u32, ppd: f32) -> Vec<f32> {
    let (w, h) = (width as usize, height as usize);
    assert_eq!(reference.len(), w * h * 4, "the reference is not {width} x {height} RGBA");
    assert_eq!(test.len(), w * h * 4, "the test image is not {width} x {height} RGBA");
    if w == 0 || h == 0 {
        return Vec::new();
    }
    let images = [ycxcz(reference), ycxcz(test)];
    let color = color_difference(&images, w, h, ppd);
    feature_difference_and_error(&images, color, w, h, ppd)
}

/// An image in YCxCz, one plane per channel.
struct Planes {
    y: Vec<f32>,
    cx: Vec<f32>,
    cz: Vec<f32>,
}

fn ycxcz(rgba: &[u8]) -> Planes {
    let linear = linear_table();
    let n = rgba.len() / 4;
    let mut planes = Planes { y: vec![0.0; n], cx: vec![0.0; n], cz: vec![0.0; n] };
    let outputs = planes.y.iter_mut().zip(&mut planes.cx).zip(&mut planes.cz);
    for (pixel, ((y_out, cx_out), cz_out)) in rgba.chunks_exact(4).zip(outputs) {
        let rgb = [linear[pixel[0] as usize], linear[pixel[1] as usize], linear[pixel[2] as usize]];
        let [x, y, z] = mul(linear_rgb_to_xyz(rgb), INV_ILLUMINANT);
        *y_out = 116.0 * y - 16.0;
        *cx_out = 500.0 * (x - y);
        *cz_out = 200.0 * (y - z);
    }
    planes
}

/// sRGB to linear RGB for each 8-bit value, as FLIP decodes `value / 255`.
fn linear_table() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|value| {
            let s = value as f32 / 255.0;
            if s <= 0.04045 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) }
        })
    })
}

fn mul(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] * b[0], a[1] * b[1], a[2] * b[2]]
}

fn linear_rgb_to_xyz([r, g, b]: [f32; 3]) -> [f32; 3] {
    const A: [[f32; 3]; 3] = [
        [10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0],
        [2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0],
        [1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0],
    ];
    A.map(|row| row[0] * r + row[1] * g + row[2] * b)
}

fn xyz_to_linear_rgb([x, y, z]: [f32; 3]) -> [f32; 3] {
    #[allow(clippy::excessive_precision)]
    const A: [[f32; 3]; 3] = [
        [3.241003275, -1.537398934, -0.498615861],
        [-0.969224334, 1.875930071, 0.041554224],
        [0.055639423, -0.204011202, 1.057148933],
    ];
    A.map(|row| row[0] * x + row[1] * y + row[2] * z)
}

fn ycxcz_to_xyz([y, cx, cz]: [f32; 3]) -> [f32; 3] {
    let y = (y + 16.0) / 116.0;
    let (cx, cz) = (cx / 500.0, cz / 200.0);
    mul([y + cx, y, y - cz], ILLUMINANT)
}

fn xyz_to_cielab(xyz: [f32; 3]) -> [f32; 3] {
    let delta = 6.0f32 / 29.0;
    let delta_square = delta * delta;
    let delta_cube = delta * delta_square;
    let factor = 1.0 / (3.0 * delta_square);
    let term = 4.0f32 / 29.0;
    let [x, y, z] = mul(xyz, INV_ILLUMINANT)
        .map(|v| if v > delta_cube { v.powf(1.0 / 3.0) } else { factor * v + term });
    [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
}

/// CIELab with Hunt's adjustment of the chroma by the lightness.
fn hunt([l, a, b]: [f32; 3]) -> [f32; 3] {
    [l, 0.01 * l * a, 0.01 * l * b]
}

fn hyab(a: [f32; 3], b: [f32; 3]) -> f32 {
    let (da, db) = (a[1] - b[1], a[2] - b[2]);
    (a[0] - b[0]).abs() + (da * da + db * db).sqrt()
}

/// `Min(Max(v, 0), 1)` as FLIP's macros compare.
fn clamp01(v: f32) -> f32 {
    let v = if v > 0.0 { v } else { 0.0 };
    if v < 1.0 { v } else { 1.0 }
}

fn gaussian(x2: f32, a: f32, b: f32) -> f32 {
    let pi_sq = PI * PI;
    a * (PI / b).sqrt() * (-pi_sq * x2 / b).exp()
}

fn gaussian_sqrt(x2: f32, a: f32, b: f32) -> f32 {
    let pi_sq = PI * PI;
    (a * (PI / b).sqrt()).sqrt() * (-pi_sq * x2 / b).exp()
}

/// The colour filters, one row of weights each: Y, Cx, and the two Gaussians whose sum is
/// Cz's (separable only apart).
fn spatial_filters(ppd: f32) -> [Vec<f32>; 4] {
    let pi_sq = PI * PI;
    let max_scale = B1.into_iter().chain(B2).fold(f32::MIN, |a, b| if b > a { b } else { a });
    let radius = (3.0 * (max_scale / (2.0 * pi_sq)).sqrt() * ppd).ceil() as i32;
    let delta_x = 1.0 / ppd;
    let mut filters: [Vec<f32>; 4] = Default::default();
    let mut sums = [0.0f32; 4];
    for x in -radius..=radius {
        let ix = x as f32 * delta_x;
        let ix2 = ix * ix;
        let values = [
            gaussian(ix2, A1[0], B1[0]),
            gaussian(ix2, A1[1], B1[1]),
            gaussian_sqrt(ix2, A1[2], B1[2]),
            gaussian_sqrt(ix2, A2[2], B2[2]),
        ];
        for ((filter, sum), value) in filters.iter_mut().zip(&mut sums).zip(values) {
            filter.push(value);
            *sum += value;
        }
    }
    let norm_cz = 1.0 / (sums[2] * sums[2] + sums[3] * sums[3]).sqrt();
    let norms = [1.0 / sums[0], 1.0 / sums[1], norm_cz, norm_cz];
    for (filter, norm) in filters.iter_mut().zip(norms) {
        filter.iter_mut().for_each(|weight| *weight *= norm);
    }
    filters
}

/// The feature filters: a Gaussian, its first and its second derivative.
fn feature_filters(ppd: f32) -> [Vec<f32>; 3] {
    let std_dev = 0.5 * GW * ppd;
    let radius = (3.0 * std_dev).ceil() as i32;
    let mut filters: [Vec<f32>; 3] = Default::default();
    let (mut g_sum, mut dg_negative, mut dg_positive, mut ddg_negative, mut ddg_positive) =
        (0.0f32, 0.0f32, 0.0f32, 0.0f32, 0.0f32);
    for x in -radius..=radius {
        let xx = x as f32;
        let g = (-(xx * xx) / (2.0 * std_dev * std_dev)).exp();
        g_sum += g;
        let dg = -xx * g;
        if dg > 0.0 {
            dg_positive += dg;
        } else {
            dg_negative -= dg;
        }
        let ddg = (xx * xx / (std_dev * std_dev) - 1.0) * g;
        if ddg > 0.0 {
            ddg_positive += ddg;
        } else {
            ddg_negative -= ddg;
        }
        filters[0].push(g);
        filters[1].push(dg);
        filters[2].push(ddg);
    }
    filters[0].iter_mut().for_each(|g| *g /= g_sum);
    filters[1].iter_mut().for_each(|dg| *dg /= if *dg > 0.0 { dg_positive } else { dg_negative });
    filters[2]
        .iter_mut()
        .for_each(|ddg| *ddg /= if *ddg > 0.0 { ddg_positive } else { ddg_negative });
    filters
}

/// Outputs filtered side by side: each chunk's sums stay in registers over all the taps (four
/// SSE registers), instead of being loaded and stored once a tap.
const CHUNK: usize = 16;

/// Filters every row of `plane` (`w` wide) with `weights`, centred, the image's edge pixels
/// repeated beyond it, into `out`. Each output is the sum over the taps from left to right,
/// as FLIP adds them.
fn filter_rows(plane: &[f32], w: usize, weights: &[f32], out: &mut [f32]) {
    let radius = weights.len() / 2;
    let mut padded = Vec::with_capacity(w + 2 * radius);
    for (row, out) in plane.chunks_exact(w).zip(out.chunks_exact_mut(w)) {
        padded.clear();
        padded.extend(std::iter::repeat_n(row[0], radius));
        padded.extend_from_slice(row);
        padded.extend(std::iter::repeat_n(row[w - 1], radius));
        filter(out, weights, |tap, x| &padded[x + tap..]);
    }
}

/// Row `y` of `plane` filtered down its columns with `weights` (edge rows repeated), the taps
/// added from the top, into `out`.
fn filter_column(plane: &[f32], w: usize, h: usize, y: usize, weights: &[f32], out: &mut [f32]) {
    let radius = weights.len() / 2;
    filter(out, weights, |tap, x| {
        let row = (y + tap).saturating_sub(radius).min(h - 1);
        &plane[row * w + x..(row + 1) * w]
    });
}

/// `out[x]` = the sum over the taps, in order, of `weights[tap] * source(tap, x)[0]`, where
/// `source(tap, x)` holds tap `tap`'s inputs from output `x` on.
fn filter<'a>(out: &mut [f32], weights: &[f32], source: impl Fn(usize, usize) -> &'a [f32]) {
    let mut chunks = out.chunks_exact_mut(CHUNK);
    let mut x = 0;
    for out in &mut chunks {
        let mut sums = [0.0f32; CHUNK];
        for (tap, &weight) in weights.iter().enumerate() {
            let inputs: &[f32; CHUNK] =
                source(tap, x)[..CHUNK].try_into().expect("a chunk of inputs");
            for (sum, &input) in sums.iter_mut().zip(inputs) {
                *sum += weight * input;
            }
        }
        out.copy_from_slice(&sums);
        x += CHUNK;
    }
    for (offset, out) in chunks.into_remainder().iter_mut().enumerate() {
        let mut sum = 0.0f32;
        for (tap, &weight) in weights.iter().enumerate() {
            sum += weight * source(tap, x + offset)[0];
        }
        *out = sum;
    }
}

/// The colour difference of each pixel, from 0 to 1, after the contrast sensitivity filters.
fn color_difference(images: &[Planes; 2], w: usize, h: usize, ppd: f32) -> Vec<f32> {
    let filters = spatial_filters(ppd);
    let cmax = {
        let lab = |rgb| hunt(xyz_to_cielab(linear_rgb_to_xyz(rgb)));
        hyab(lab([0.0, 1.0, 0.0]), lab([0.0, 0.0, 1.0])).powf(GQC)
    };
    let pccmax = GPC * cmax;
    // Each image's channels filtered along the rows: Y, Cx, and Cz by each of its two filters.
    let across = images.each_ref().map(|image| {
        let inputs = [&image.y, &image.cx, &image.cz, &image.cz];
        std::array::from_fn::<Vec<f32>, 4, _>(|channel| {
            let mut out = vec![0.0; w * h];
            filter_rows(inputs[channel], w, &filters[channel], &mut out);
            out
        })
    });
    let mut difference = vec![0.0f32; w * h];
    let mut rows =
        [[vec![0.0f32; w], vec![0.0; w], vec![0.0; w], vec![0.0; w]], Default::default()];
    rows[1] = rows[0].clone();
    for (y, difference) in difference.chunks_exact_mut(w).enumerate() {
        for (image, rows) in across.iter().zip(&mut rows) {
            for ((plane, filter), row) in image.iter().zip(&filters).zip(rows.iter_mut()) {
                filter_column(plane, w, h, y, filter, row);
            }
        }
        let [reference, test] = &rows;
        for (x, difference) in difference.iter_mut().enumerate() {
            let filtered = |rows: &[Vec<f32>; 4]| [rows[0][x], rows[1][x], rows[2][x] + rows[3][x]];
            let (a, b) = (filtered(reference), filtered(test));
            if a == b {
                // Both convert to the same Lab: the distance is 0, and so is its power.
                *difference = 0.0;
                continue;
            }
            let lab = |ycxcz| {
                let rgb = xyz_to_linear_rgb(ycxcz_to_xyz(ycxcz)).map(clamp01);
                hunt(xyz_to_cielab(linear_rgb_to_xyz(rgb)))
            };
            let distance = hyab(lab(a), lab(b)).powf(GQC);
            *difference = if distance < pccmax {
                distance * (GPT / pccmax)
            } else {
                GPT + ((distance - pccmax) / (cmax - pccmax)) * (1.0 - GPT)
            };
        }
    }
    difference
}

/// Compares the edges and points of both images' luminance and combines that feature
/// difference with the colour difference into FLIP's error, in place.
fn feature_difference_and_error(
    images: &[Planes; 2],
    mut color: Vec<f32>,
    w: usize,
    h: usize,
    ppd: f32,
) -> Vec<f32> {
    let [gauss, first, second] = feature_filters(ppd);
    let normalization = 1.0 / 2.0f32.sqrt();
    // LLVM would turn `powf(v, 0.5)` into `sqrt(v)` (which rounds correctly, where glibc's
    // `powf` is up to 0.8 units in the last place off, as the C++ computes it), so the
    // exponent is hidden from it.
    let gqf = std::hint::black_box(GQF);
    let (one_over_116, sixteen_over_116) = (1.0f32 / 116.0, 16.0f32 / 116.0);
    // Each image's luminance from 0 to 1, filtered along the rows by the first and second
    // derivative and the Gaussian.
    let across = images.each_ref().map(|image| {
        let luminance: Vec<f32> =
            image.y.iter().map(|&y| y * one_over_116 + sixteen_over_116).collect();
        [&first, &second, &gauss].map(|filter| {
            let mut out = vec![0.0; w * h];
            filter_rows(&luminance, w, filter, &mut out);
            out
        })
    });
    // Down the columns: the row derivatives by the Gaussian, the row Gaussian by the
    // derivatives (dx, ddx, dy, ddy).
    let mut rows: [[Vec<f32>; 4]; 2] = Default::default();
    for rows in &mut rows {
        rows.iter_mut().for_each(|row| *row = vec![0.0; w]);
    }
    for (y, color) in color.chunks_exact_mut(w).enumerate() {
        for ([dx, ddx, g], rows) in across.iter().zip(&mut rows) {
            filter_column(dx, w, h, y, &gauss, &mut rows[0]);
            filter_column(ddx, w, h, y, &gauss, &mut rows[1]);
            filter_column(g, w, h, y, &first, &mut rows[2]);
            filter_column(g, w, h, y, &second, &mut rows[3]);
        }
        let [reference, test] = &rows;
        for (x, color) in color.iter_mut().enumerate() {
            let edge =
                |rows: &[Vec<f32>; 4]| (rows[0][x] * rows[0][x] + rows[2][x] * rows[2][x]).sqrt();
            let point =
                |rows: &[Vec<f32>; 4]| (rows[1][x] * rows[1][x] + rows[3][x] * rows[3][x]).sqrt();
            let edge_difference = (edge(reference) - edge(test)).abs();
            let point_difference = (point(reference) - point(test)).abs();
            let larger =
                if edge_difference > point_difference { edge_difference } else { point_difference };
            let larger = normalization * larger;
            // 0 to a positive power is 0: the feature error, the square root of `larger`, is
            // then below a half, so its power is above a half (as in the background around a
            // model, where both are 0).
            if *color == 0.0 && larger < 0.25 {
                continue;
            }
            let feature = larger.powf(gqf);
            *color = color.powf(1.0 - feature);
        }
    }
    color
}
