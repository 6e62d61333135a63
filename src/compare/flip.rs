//! FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", 2020), the
//! LDR version, written for speed: the same arithmetic as NVIDIA's C++ implementation (the
//! `nv-flip` crate wraps it), operation for operation and in the same order, so the maps are
//! the same bit for bit on Linux, where both call the same C library's `powf` and `expf`
//! (`tests/compare.rs` checks it against `nv-flip` on rendered, random, flat and tiny images).
//!
//! What makes it faster than the C++ (a 512 x 512 teapot's map in 32.8 ms against 142.9 in one
//! run of `cargo bench --bench hot -- images`): images are planes of one channel, so each pass
//! of the separable filters is a loop that the compiler vectorizes, its sums kept in registers
//! over the taps (the C++ filters three-channel pixels one at a time and clamps every tap's
//! index); the sRGB decoding of an 8-bit channel is a table of its 256 values; a pixel whose
//! filtered colours are the same in both images (the background around a model) skips the
//! colour conversions, whose result there is 0 anyway; each image's half of the work is its
//! own ([`Side`]), so a reference compared with a whole class is filtered once; and the
//! planes of one map are the next one's (`PLANES`), not fresh pages from the kernel.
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
    let reference = Side::new(reference, width, height, ppd, false);
    let test = Side::new(test, width, height, ppd, false);
    against(&reference, [0, 0], &test)
}

/// What one image filters to on its own, FLIP's half of the work for that image: its colours
/// after the contrast sensitivity filters, and the edges and points of its luminance. A
/// reference compared with many images (a class's students) is filtered once.
#[derive(Debug, Clone)]
pub struct Side {
    width: usize,
    height: usize,
    ppd: f32,
    /// The filtered colours in YCxCz.
    filtered: [Vec<f32>; 3],
    /// The filtered colours in CIELab with Hunt's adjustment, when computed for every pixel
    /// (otherwise each pixel's where a comparison needs it).
    lab: Option<[Vec<f32>; 3]>,
    edge: Vec<f32>,
    point: Vec<f32>,
}

impl Drop for Side {
    fn drop(&mut self) {
        let [y, cx, cz] = std::mem::take(&mut self.filtered);
        recycle([y, cx, cz, std::mem::take(&mut self.edge), std::mem::take(&mut self.point)]);
        if let Some(lab) = self.lab.take() {
            recycle(lab);
        }
    }
}

/// Planes of earlier maps, for the next ones (a map takes 16 of them): up to 32, two maps at
/// a time, of at most a megapixel each.
static PLANES: crate::pool::Pool<f32> = crate::pool::Pool::new(32, 4 << 20);

/// A plane of `n` values, each whatever an earlier map left there: every user writes all of
/// them before it reads any.
fn plane(n: usize) -> Vec<f32> {
    PLANES.take(n, 0.0)
}

/// Keeps `planes` for later maps.
fn recycle(planes: impl IntoIterator<Item = Vec<f32>>) {
    planes.into_iter().for_each(|plane| PLANES.give(plane));
}

impl Side {
    /// Filters `rgba` (8-bit, `width` x `height`); `lab`: convert every pixel to CIELab now
    /// (worth it for an image compared many times).
    pub fn new(rgba: &[u8], width: u32, height: u32, ppd: f32, lab: bool) -> Side {
        let (w, h) = (width as usize, height as usize);
        assert_eq!(rgba.len(), w * h * 4, "the image is not {width} x {height} RGBA");
        if w == 0 || h == 0 {
            let lab = lab.then(Default::default);
            let (filtered, edge, point) = (Default::default(), Vec::new(), Vec::new());
            return Side { width: w, height: h, ppd, filtered, lab, edge, point };
        }
        let planes = ycxcz(rgba);
        let filtered = filter_colors(&planes, w, h, ppd);
        let (edge, point) = features(&planes.y, w, h, ppd);
        recycle([planes.y, planes.cx, planes.cz]);
        let lab = lab.then(|| {
            let mut lab: [Vec<f32>; 3] = std::array::from_fn(|_| vec![0.0; w * h]);
            for index in 0..w * h {
                let value = to_lab(std::array::from_fn(|channel| filtered[channel][index]));
                for (plane, value) in lab.iter_mut().zip(value) {
                    plane[index] = value;
                }
            }
            lab
        });
        Side { width: w, height: h, ppd, filtered, lab, edge, point }
    }

    /// Pixel `index`'s colour in CIELab, `filtered` its filtered YCxCz: from the planes where
    /// they were computed for every pixel, converted now where not.
    fn lab_at(&self, index: usize, filtered: [f32; 3]) -> [f32; 3] {
        match &self.lab {
            Some(lab) => std::array::from_fn(|channel| lab[channel][index]),
            None => to_lab(filtered),
        }
    }
}

/// The FLIP map of `test` against the part of `reference` whose upper-left corner is `at`
/// (`test`'s size). The whole image's map where `test` is all of its image, or a crop of it
/// beyond which both images are the same single colour (a scene's background): FLIP's
/// filters repeat an image's edge pixels beyond it, which is then what lies there.
pub fn against(reference: &Side, at: [u32; 2], test: &Side) -> Vec<f32> {
    let (w, h) = (test.width, test.height);
    let [x0, y0] = at.map(|v| v as usize);
    assert!(
        x0 + w <= reference.width && y0 + h <= reference.height,
        "a {w} x {h} image at ({x0}, {y0}) lies outside the {} x {} reference",
        reference.width,
        reference.height
    );
    assert_eq!(reference.ppd.to_bits(), test.ppd.to_bits(), "filtered for other viewing");
    let cmax = {
        let lab = |rgb| hunt(xyz_to_cielab(linear_rgb_to_xyz(rgb)));
        hyab(lab([0.0, 1.0, 0.0]), lab([0.0, 0.0, 1.0])).powf(GQC)
    };
    let pccmax = GPC * cmax;
    let normalization = 1.0 / 2.0f32.sqrt();
    // LLVM would turn `powf(v, 0.5)` into `sqrt(v)` (which rounds correctly, where glibc's
    // `powf` is up to 0.8 units in the last place off, as the C++ computes it), so the
    // exponent is hidden from it.
    let gqf = std::hint::black_box(GQF);
    let mut map = vec![0.0f32; w * h];
    for (y, map) in map.chunks_exact_mut(w).enumerate() {
        let start = (y0 + y) * reference.width + x0;
        for (x, value) in map.iter_mut().enumerate() {
            let (r, t) = (start + x, y * w + x);
            let a = std::array::from_fn(|channel| reference.filtered[channel][r]);
            let b = std::array::from_fn(|channel| test.filtered[channel][t]);
            // Equal colours convert to the same Lab: their distance is 0, and so its power.
            let color = if a == b {
                0.0
            } else {
                let distance = hyab(reference.lab_at(r, a), test.lab_at(t, b)).powf(GQC);
                if distance < pccmax {
                    distance * (GPT / pccmax)
                } else {
                    GPT + ((distance - pccmax) / (cmax - pccmax)) * (1.0 - GPT)
                }
            };
            let edge_difference = (reference.edge[r] - test.edge[t]).abs();
            let point_difference = (reference.point[r] - test.point[t]).abs();
            let larger =
                if edge_difference > point_difference { edge_difference } else { point_difference };
            let larger = normalization * larger;
            // 0 to a positive power is 0: the feature error, the square root of `larger`, is
            // then below a half, so its power is above a half (as in the background around a
            // model, where both are 0).
            if color == 0.0 && larger < 0.25 {
                continue;
            }
            let feature = larger.powf(gqf);
            *value = color.powf(1.0 - feature);
        }
    }
    map
}

/// Filtered YCxCz to CIELab with Hunt's adjustment, through linear RGB clamped to [0, 1].
fn to_lab(ycxcz: [f32; 3]) -> [f32; 3] {
    let rgb = xyz_to_linear_rgb(ycxcz_to_xyz(ycxcz)).map(clamp01);
    hunt(xyz_to_cielab(linear_rgb_to_xyz(rgb)))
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
    let mut planes = Planes { y: plane(n), cx: plane(n), cz: plane(n) };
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

/// Outputs filtered side by side along a row: each chunk's sums stay in registers over all
/// the taps (eight SSE registers: independent chains of additions, so that their latency
/// overlaps), instead of being loaded and stored once a tap.
const CHUNK: usize = 32;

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

/// Output rows filtered down the columns side by side: each input row is then loaded once
/// for all of them, not once a tap.
const ROWS: usize = 4;
/// Columns filtered side by side down the rows (two SSE registers a row).
const COLUMNS: usize = 8;

/// Rows `y0..` of `plane` filtered down its columns with `weights` (edge rows repeated), the
/// taps added from the top, into `out` (as many rows as it holds, at most [`ROWS`]).
fn filter_columns(plane: &[f32], w: usize, h: usize, y0: usize, weights: &[f32], out: &mut [f32]) {
    let (taps, radius) = (weights.len(), weights.len() / 2);
    // Input row `j` is where output row `b`'s tap `j - b` reads.
    let input = |j: usize| (y0 + j).saturating_sub(radius).min(h - 1) * w;
    if out.len() != ROWS * w {
        for (b, out) in out.chunks_exact_mut(w).enumerate() {
            filter(out, weights, |tap, x| &plane[input(b + tap) + x..]);
        }
        return;
    }
    // The weights with ROWS - 1 zeros on each side, so that every output row takes a product
    // of every input row, without a branch: adding 0 * (a finite input) to a sum that began
    // at +0 changes nothing (such a sum is never -0).
    let mut padded = vec![0.0f32; taps + 2 * (ROWS - 1)];
    padded[ROWS - 1..ROWS - 1 + taps].copy_from_slice(weights);
    let mut x = 0;
    while x + COLUMNS <= w {
        let mut sums = [[0.0f32; COLUMNS]; ROWS];
        for j in 0..taps + ROWS - 1 {
            let inputs: &[f32; COLUMNS] =
                plane[input(j) + x..][..COLUMNS].try_into().expect("a chunk of inputs");
            let weights: &[f32; ROWS] = padded[j..j + ROWS].try_into().expect("ROWS weights");
            for (sums, &weight) in sums.iter_mut().zip(weights.iter().rev()) {
                for (sum, &input) in sums.iter_mut().zip(inputs) {
                    *sum += weight * input;
                }
            }
        }
        for (b, sums) in sums.iter().enumerate() {
            out[b * w + x..][..COLUMNS].copy_from_slice(sums);
        }
        x += COLUMNS;
    }
    for (b, out) in out.chunks_exact_mut(w).enumerate() {
        for (x, out) in out.iter_mut().enumerate().skip(x) {
            let mut sum = 0.0f32;
            for (tap, &weight) in weights.iter().enumerate() {
                sum += weight * plane[input(b + tap) + x];
            }
            *out = sum;
        }
    }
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

/// An image's colours after the contrast sensitivity filters (YCxCz, one plane each).
fn filter_colors(image: &Planes, w: usize, h: usize, ppd: f32) -> [Vec<f32>; 3] {
    let filters = spatial_filters(ppd);
    // Along the rows: Y, Cx, and Cz by each of its two filters.
    let inputs = [&image.y, &image.cx, &image.cz, &image.cz];
    let across: [Vec<f32>; 4] = std::array::from_fn(|channel| {
        let mut out = plane(w * h);
        filter_rows(inputs[channel], w, &filters[channel], &mut out);
        out
    });
    // Down the columns, Cz the sum of its two.
    let mut filtered: [Vec<f32>; 3] = std::array::from_fn(|_| plane(w * h));
    let mut second = vec![0.0f32; ROWS * w];
    for y0 in (0..h).step_by(ROWS) {
        let rows = y0 * w..(y0 + ROWS).min(h) * w;
        let n = rows.len();
        for channel in 0..3 {
            let out = &mut filtered[channel][rows.clone()];
            filter_columns(&across[channel], w, h, y0, &filters[channel], out);
        }
        filter_columns(&across[3], w, h, y0, &filters[3], &mut second[..n]);
        for (cz, second) in filtered[2][rows].iter_mut().zip(&second) {
            *cz += second;
        }
    }
    recycle(across);
    filtered
}

/// The edges (first derivatives of a Gaussian) and points (second derivatives) of an image's
/// luminance, `y` its YCxCz Y: the length of each's gradient at every pixel.
fn features(y: &[f32], w: usize, h: usize, ppd: f32) -> (Vec<f32>, Vec<f32>) {
    let [gauss, first, second] = feature_filters(ppd);
    let (one_over_116, sixteen_over_116) = (1.0f32 / 116.0, 16.0f32 / 116.0);
    // The luminance from 0 to 1, along the rows by the first and second derivative and the
    // Gaussian.
    let mut luminance = plane(w * h);
    for (luminance, &y) in luminance.iter_mut().zip(y) {
        *luminance = y * one_over_116 + sixteen_over_116;
    }
    let [dx, ddx, g] = [&first, &second, &gauss].map(|filter| {
        let mut out = plane(w * h);
        filter_rows(&luminance, w, filter, &mut out);
        out
    });
    // Down the columns: the row derivatives by the Gaussian, the row Gaussian by the
    // derivatives.
    let (mut edge, mut point) = (plane(w * h), plane(w * h));
    let mut rows: [Vec<f32>; 4] = std::array::from_fn(|_| vec![0.0; ROWS * w]);
    for y0 in (0..h).step_by(ROWS) {
        let range = y0 * w..(y0 + ROWS).min(h) * w;
        let n = range.len();
        filter_columns(&dx, w, h, y0, &gauss, &mut rows[0][..n]);
        filter_columns(&ddx, w, h, y0, &gauss, &mut rows[1][..n]);
        filter_columns(&g, w, h, y0, &first, &mut rows[2][..n]);
        filter_columns(&g, w, h, y0, &second, &mut rows[3][..n]);
        let [dx, ddx, dy, ddy] = &rows;
        for (i, (edge, point)) in edge[range.clone()].iter_mut().zip(&mut point[range]).enumerate()
        {
            *edge = (dx[i] * dx[i] + dy[i] * dy[i]).sqrt();
            *point = (ddx[i] * ddx[i] + ddy[i] * ddy[i]).sqrt();
        }
    }
    recycle([luminance, dx, ddx, g]);
    (edge, point)
}
