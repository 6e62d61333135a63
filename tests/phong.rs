//! Tests of `shadegrade::phong`, the f64 reference: the lecture's formula against numbers worked
//! out by hand, the attenuation law, the rasterizer's GL rules (fill rule, coverage, depth,
//! clipping, perspective), the extremes of scale, distance and attenuation, the undefined
//! scenes, and a deterministic pseudo-random sweep over valid scenes. No GPU is used.

use glam::{DMat4, DVec3, DVec4};
use shadegrade::model::Mesh;
use shadegrade::phong::raster::unorm8;
use shadegrade::phong::{
    Interpolation, Lighting, ProbeSample, RasterVertex, ReferenceImage, Site, Transform,
    UndefinedScene, VertexShade, check_defined, normal_matrix, rasterize, render_reference,
    shade_vertex,
};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// The lecture's "Diffuse + Ambient Example (1)".
fn lecture_lighting() -> Lighting {
    Lighting {
        light_position: [2.0, 2.0, -2.0, 1.0],
        light_ambient: [0.3, 0.3, 0.3, 1.0],
        light_diffuse: [1.0, 1.0, 1.0, 1.0],
        light_att: [1.0, 0.0, 0.0, 1.0],
        material_ambient: [1.0, 1.0, 1.0, 1.0],
        material_diffuse: [1.0, 1.0, 1.0, 1.0],
    }
}

fn scale(x: f64, y: f64, z: f64) -> Transform {
    Transform { uscale: DMat4::from_scale(DVec3::new(x, y, z)), utranslate: DMat4::IDENTITY }
}

fn assert_close(actual: f64, expected: f64, tolerance: f64, what: &str) {
    let error = (actual - expected).abs();
    assert!(
        error <= tolerance * expected.abs().max(1.0),
        "{what}: {actual} but expected {expected} (error {error:e})"
    );
}

fn assert_close4(actual: DVec4, expected: [f64; 4], tolerance: f64, what: &str) {
    for (channel, (&actual, &expected)) in actual.to_array().iter().zip(&expected).enumerate() {
        assert_close(actual, expected, tolerance, &format!("{what}[{channel}]"));
    }
}

fn shade(
    lighting: &Lighting,
    transform: &Transform,
    position: [f64; 3],
    normal: [f64; 3],
) -> VertexShade {
    shade_vertex(lighting, transform, DVec3::from_array(position), DVec3::from_array(normal))
}

/// Interpolated colors carry rounding: the weights sum to 1 only to within an ulp or two.
fn is_color(actual: DVec4, expected: [f64; 4]) -> bool {
    actual.abs_diff_eq(DVec4::from_array(expected), 1e-15)
}

/// A cosine of unit vectors, to within rounding (GLSL's dot does not clamp it either).
fn is_cosine(value: f64) -> bool {
    value.abs() <= 1.0 + 1e-15
}

/// A rasterizer vertex from NDC coordinates and `w` (clip = ndc * w) with a color.
fn ndc_vertex(x: f64, y: f64, z: f64, w: f64, color: [f64; 4]) -> RasterVertex {
    RasterVertex {
        clip: DVec4::new(x * w, y * w, z * w, w),
        color: DVec4::from_array(color),
        probe: ProbeSample::default(),
        position: DVec3::ZERO,
        normal: DVec3::ZERO,
    }
}

/// The two triangles of an axis-aligned rectangle in NDC, at depth `z`, in one color.
fn rectangle(min: [f64; 2], max: [f64; 2], z: f64, color: [f64; 4]) -> Vec<RasterVertex> {
    vec![
        ndc_vertex(min[0], min[1], z, 1.0, color),
        ndc_vertex(max[0], min[1], z, 1.0, color),
        ndc_vertex(max[0], max[1], z, 1.0, color),
        ndc_vertex(min[0], max[1], z, 1.0, color),
    ]
}

const QUAD: [[u32; 3]; 2] = [[0, 1, 2], [0, 2, 3]];
const BLACK: DVec4 = DVec4::new(0.0, 0.0, 0.0, 1.0);
const RED: [f64; 4] = [1.0, 0.0, 0.0, 1.0];
const GREEN: [f64; 4] = [0.0, 1.0, 0.0, 1.0];

/// A full-screen quad drawn twice (vertex lists concatenated) as four triangles.
fn two_layers(
    first: Vec<RasterVertex>,
    second: Vec<RasterVertex>,
) -> (Vec<RasterVertex>, Vec<[u32; 3]>) {
    let mut vertices = first;
    vertices.extend(second);
    (vertices, vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
}

/// Marsaglia's xorshift64: a small deterministic generator, since proptest is not available.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in [low, high).
    fn range(&mut self, low: f64, high: f64) -> f64 {
        let unit = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        low + (high - low) * unit
    }

    fn vec3(&mut self, low: f64, high: f64) -> DVec3 {
        DVec3::new(self.range(low, high), self.range(low, high), self.range(low, high))
    }

    fn color(&mut self) -> [f64; 4] {
        [self.range(0.0, 1.0), self.range(0.0, 1.0), self.range(0.0, 1.0), self.range(0.0, 1.0)]
    }

    fn unit(&mut self) -> DVec3 {
        loop {
            let v = self.vec3(-1.0, 1.0);
            if (0.01..=1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}

fn mesh(positions: Vec<[f32; 3]>, normals: Vec<[f32; 3]>, triangles: Vec<[u32; 3]>) -> Mesh {
    Mesh { positions, normals, triangles }
}

fn render(
    mesh: &Mesh,
    lighting: &Lighting,
    transform: &Transform,
    size: u32,
    mode: Interpolation,
) -> ReferenceImage {
    render_reference(
        &mesh.positions,
        &mesh.normals,
        &mesh.triangles,
        lighting,
        transform,
        [size, size],
        [0.0, 0.0, 0.0, 1.0],
        mode,
    )
    .unwrap_or_else(|error| panic!("the scene should be defined: {error}"))
}

// ---------------------------------------------------------------------------------------------
// (a) The lecture's formula against hand-computed values
// ---------------------------------------------------------------------------------------------

/// "Diffuse + Ambient (1)": light (2, 2, -2), L_a = 0.3, L_d = 1, att (1, 0, 0), k_a = k_d = 1,
/// uscale = 0.01 (DESIGN.md's example scene), utranslate = identity.
#[test]
fn lecture_diffuse_ambient_1_by_hand() {
    let lighting = lecture_lighting();
    let transform = scale(0.01, 0.01, 0.01);

    // p = (0, 0, 0), n = (0, 1, 0): L = (1, 1, -1)/sqrt(3), d = 2 sqrt(3) = 3.4641016151377544,
    // l.n = 1/sqrt(3) = 0.5773502691896258, color = 0.3 + 0.5773502691896258 = 0.8773502691896258,
    // alpha = 1 + 0.5773502691896258 = 1.5773502691896257 (the lecture adds vec4s; the target
    // clamps it later).
    let at_origin = shade(&lighting, &transform, [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    assert_close(at_origin.n_dot_l, 0.5773502691896258, 1e-15, "n.l");
    assert_close(at_origin.distance, 3.4641016151377544, 1e-15, "d");
    assert_close(at_origin.attenuation, 1.0, 1e-15, "attenuation");
    assert_close4(at_origin.ambient, [0.3, 0.3, 0.3, 1.0], 1e-15, "ambient");
    assert_close4(
        at_origin.color,
        [0.8773502691896258, 0.8773502691896258, 0.8773502691896258, 1.5773502691896257],
        1e-15,
        "color",
    );
    assert_close4(at_origin.clip, [0.0, 0.0, 0.0, 1.0], 0.0, "clip");

    // Model (100, 0, 0), n = (1, 0, 0): vPosition = (1, 0, 0), light - p = (1, 2, -2), d = 3,
    // l.n = 1/3, color = 0.3 + 1/3 = 0.6333333333333333.
    let side = shade(&lighting, &transform, [100.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_close4(side.clip, [1.0, 0.0, 0.0, 1.0], 1e-15, "clip");
    assert_close(side.distance, 3.0, 1e-15, "d");
    assert_close(side.n_dot_l, 1.0 / 3.0, 1e-15, "n.l");
    assert_close4(
        side.color,
        [0.6333333333333333, 0.6333333333333333, 0.6333333333333333, 1.3333333333333333],
        1e-15,
        "color",
    );

    // Model (0, 0, 100), n = (0, 0, 1), facing away: p = (0, 0, 1), light - p = (2, 2, -3),
    // d = sqrt(17) = 4.123105625617661, l.n = -3/sqrt(17) = -0.7276068751089989, so the diffuse
    // term is clamped to 0 and the color is the ambient 0.3 alone.
    let back = shade(&lighting, &transform, [0.0, 0.0, 100.0], [0.0, 0.0, 1.0]);
    assert_close(back.n_dot_l, -0.7276068751089989, 1e-15, "n.l");
    assert_close(back.distance, 4.123105625617661, 1e-15, "d");
    assert_close4(back.diffuse, [0.0; 4], 0.0, "diffuse");
    assert_close4(back.color, [0.3, 0.3, 0.3, 1.0], 1e-15, "color");

    // "Diffuse + Ambient (2)" has att (1, 1, 0): at p = (1, 0, 0), denom = 1 + 3 = 4, diffuse
    // = (1/3)/4 = 0.08333333333333333, color = 0.3833333333333333.
    let example_2 = Lighting { light_att: [1.0, 1.0, 0.0, 1.0], ..lighting };
    let side = shade(&example_2, &transform, [100.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_close(side.attenuation, 0.25, 1e-15, "attenuation");
    assert_close4(
        side.diffuse,
        [0.08333333333333333, 0.08333333333333333, 0.08333333333333333, 0.08333333333333333],
        1e-15,
        "diffuse",
    );
    assert_close(side.color.x, 0.3833333333333333, 1e-15, "color");
}

/// The normal matrix is the inverse transpose: with uscale = diag(3, 1, 1), n = (2, 1, 0)/sqrt(5)
/// at the origin becomes N = normalize(2/3, 1, 0) = (2, 3, 0)/sqrt(13), so with the lecture's
/// light l.n = (2 + 3)/(sqrt(13) sqrt(3)) = 5/sqrt(39) = 0.8006407690254357 and the color is
/// 0.3 + that = 1.1006407690254356. (Transforming by uscale itself would give (6, 1, 0)/sqrt(37)
/// and l.n = 7/sqrt(111) = 0.6643638388299198.)
#[test]
fn non_uniform_scale_uses_the_inverse_transpose() {
    let n = DVec3::new(2.0, 1.0, 0.0).normalize().to_array();
    let shaded = shade(&lecture_lighting(), &scale(3.0, 1.0, 1.0), [0.0; 3], n);
    let expected_normal = [2.0 / 13f64.sqrt(), 3.0 / 13f64.sqrt(), 0.0];
    for (actual, expected) in shaded.normal.to_array().into_iter().zip(expected_normal) {
        assert_close(actual, expected, 1e-15, "N");
    }
    assert_close(shaded.n_dot_l, 0.8006407690254357, 1e-15, "n.l");
    assert_close(shaded.color.x, 1.1006407690254356, 1e-15, "color");
}

/// vPosition = uscale * utranslate * aPosition, in that order: with uscale = 0.5 and utranslate
/// moving by (1, 0, 0), model (1, 0, 0) lands at 0.5 * (2, 0, 0) = (1, 0, 0), not at
/// 0.5 * (1, 0, 0) + (1, 0, 0) = (1.5, 0, 0).
#[test]
fn transform_order_is_scale_times_translate() {
    let transform = Transform {
        uscale: DMat4::from_scale(DVec3::splat(0.5)),
        utranslate: DMat4::from_translation(DVec3::X),
    };
    let shaded = shade(&lecture_lighting(), &transform, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_close4(shaded.clip, [1.0, 0.0, 0.0, 1.0], 1e-15, "clip");
    // light - p = (1, 2, -2): d = 3, as at the lecture's side point.
    assert_close(shaded.distance, 3.0, 1e-15, "d");
}

/// A mirroring transform keeps GL's orientation: transpose(inverse(diag(-1, 1, 1))) sends
/// n = (1, 0, 0) to (-1, 0, 0), the outward normal of the mirrored surface.
#[test]
fn mirror_keeps_the_normal_outward() {
    let shaded =
        shade(&lecture_lighting(), &scale(-1.0, 1.0, 1.0), [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_eq!(shaded.normal, DVec3::new(-1.0, 0.0, 0.0));
    let matrix = normal_matrix(DMat4::from_scale(DVec3::new(-1.0, 2.0, 4.0))).unwrap();
    // GL's inverse transpose is diag(-1, 1/2, 1/4); the cofactors times sign(det) = -1 are
    // diag(-8, 4, 2), the same up to the positive factor |det| = 8.
    assert_eq!(matrix.to_cols_array(), [-8.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 2.0]);
}

// ---------------------------------------------------------------------------------------------
// (b) The attenuation law
// ---------------------------------------------------------------------------------------------

/// Doubling b or c scales the diffuse term by exactly (a + b d + c d^2)/(a + 2 b d + c d^2) (or
/// with 2 c), and leaves ambient and d alone. At the origin with the lecture's light,
/// d = 2 sqrt(3), and with (a, b, c) = (1, 0.5, 0.25) the denominator is 5.732050807568877.
#[test]
fn attenuation_law() {
    let base = Lighting {
        light_att: [1.0, 0.5, 0.25, 1.0],
        light_ambient: [0.2, 0.4, 0.6, 1.0],
        ..lecture_lighting()
    };
    let d = 2.0 * 3f64.sqrt();
    let (a, b, c) = (1.0, 0.5, 0.25);
    let at = |lighting: &Lighting| shade(lighting, &Transform::IDENTITY, [0.0; 3], [0.0, 1.0, 0.0]);
    let original = at(&base);
    assert_close(original.attenuation, 1.0 / 5.732050807568877, 1e-15, "attenuation");
    assert_close(original.diffuse.x, (1.0 / 3f64.sqrt()) / 5.732050807568877, 1e-15, "diffuse");

    let cases = [
        (
            "b doubled",
            [a, 2.0 * b, c, 1.0],
            (a + b * d + c * d * d) / (a + 2.0 * b * d + c * d * d),
        ),
        (
            "c doubled",
            [a, b, 2.0 * c, 1.0],
            (a + b * d + c * d * d) / (a + b * d + 2.0 * c * d * d),
        ),
        (
            "a doubled",
            [2.0 * a, b, c, 1.0],
            (a + b * d + c * d * d) / (2.0 * a + b * d + c * d * d),
        ),
    ];
    for (what, light_att, ratio) in cases {
        let changed = at(&Lighting { light_att, ..base });
        assert_eq!(changed.ambient, original.ambient, "{what}: ambient must not be attenuated");
        assert_eq!(changed.distance, original.distance, "{what}: d");
        for channel in 0..4 {
            assert_close(changed.diffuse[channel], original.diffuse[channel] * ratio, 1e-14, what);
        }
        assert_close4(changed.color, (changed.ambient + changed.diffuse).to_array(), 0.0, what);
    }
}

// ---------------------------------------------------------------------------------------------
// (c) The rasterizer's rules
// ---------------------------------------------------------------------------------------------

/// Two triangles filling the viewport cover every pixel exactly once: the diagonal they share
/// runs through pixel centers at 8 x 8 and is drawn by one of them only; nothing is left out.
#[test]
fn full_screen_pair_covers_each_pixel_once() {
    for [width, height] in [[8, 8], [7, 5], [1, 1], [16, 9], [3, 40]] {
        for triangles in [QUAD, [[0, 2, 1], [0, 3, 2]]] {
            let vertices = rectangle([-1.0, -1.0], [1.0, 1.0], 0.0, RED);
            let image = rasterize(&vertices, &triangles, [width, height], BLACK);
            assert!(
                image.fragment_count.iter().all(|&count| count == 1),
                "{width}x{height}: {:?}",
                image.fragment_count
            );
            assert_eq!(image.covered_count(), (width * height) as usize);
        }
    }
}

/// A jittered grid of triangles tiling the viewport: every shared edge, at whatever slope and
/// subpixel position, is drawn exactly once.
#[test]
fn jittered_mesh_is_watertight() {
    let mut random = XorShift(0x9e37_79b9_7f4a_7c15);
    let cells = 7;
    for size in [[32, 32], [29, 17]] {
        let mut vertices = Vec::new();
        for j in 0..=cells {
            for i in 0..=cells {
                let jitter = |k: usize, random: &mut XorShift| {
                    let base = -1.0 + 2.0 * k as f64 / cells as f64;
                    if k == 0 || k == cells { base } else { base + random.range(-0.1, 0.1) }
                };
                let (x, y) = (jitter(i, &mut random), jitter(j, &mut random));
                vertices.push(ndc_vertex(x, y, 0.0, random.range(0.5, 2.0), RED));
            }
        }
        let mut triangles = Vec::new();
        let at = |i: usize, j: usize| (j * (cells + 1) + i) as u32;
        for j in 0..cells {
            for i in 0..cells {
                triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                // Mixed windings: the rasterizer culls neither.
                triangles.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
            }
        }
        let image = rasterize(&vertices, &triangles, size, BLACK);
        let wrong: Vec<usize> =
            (0..image.fragment_count.len()).filter(|&i| image.fragment_count[i] != 1).collect();
        assert!(wrong.is_empty(), "pixels not covered exactly once: {wrong:?}");
    }
}

/// A triangle covers about its area in pixels: the difference is at most its perimeter, since
/// only pixels whose centers lie within half a diagonal of the boundary can go either way.
#[test]
fn covered_count_matches_area() {
    let mut random = XorShift(12345);
    let size = 64.0;
    for _ in 0..200 {
        let corners: Vec<DVec3> = (0..3).map(|_| random.vec3(-1.0, 1.0)).collect();
        let vertices: Vec<RasterVertex> =
            corners.iter().map(|c| ndc_vertex(c.x, c.y, 0.0, 1.0, RED)).collect();
        let image = rasterize(&vertices, &[[0, 1, 2]], [64, 64], BLACK);
        let window: Vec<DVec3> = corners
            .iter()
            .map(|c| DVec3::new((c.x + 1.0) * size / 2.0, (c.y + 1.0) * size / 2.0, 0.0))
            .collect();
        let area = 0.5 * (window[1] - window[0]).cross(window[2] - window[0]).length();
        let perimeter = (0..3).map(|i| window[i].distance(window[(i + 1) % 3])).sum::<f64>();
        let count = image.covered_count() as f64;
        assert!(
            (count - area).abs() <= perimeter,
            "{count} pixels for area {area}, perimeter {perimeter}"
        );
        assert!(image.fragment_count.iter().all(|&n| n <= 1));
    }
}

/// Depth LESS: the nearer quad wins whichever is drawn first; at equal depth the first stays.
#[test]
fn nearer_triangle_wins_regardless_of_order() {
    let near = || rectangle([-1.0, -1.0], [1.0, 1.0], -0.3, GREEN);
    let far = || rectangle([-1.0, -1.0], [1.0, 1.0], 0.2, RED);
    for (vertices, triangles) in [two_layers(near(), far()), two_layers(far(), near())] {
        let image = rasterize(&vertices, &triangles, [9, 9], BLACK);
        assert!(image.color.iter().all(|&c| is_color(c, GREEN)), "{:?}", image.color);
        // Window depth = z/2 + 1/2 = 0.35.
        assert!(image.depth.iter().all(|&depth| (depth - 0.35).abs() < 1e-15));
        assert!(image.fragment_count.iter().all(|&n| n == 2));
    }
    let (vertices, triangles) = two_layers(
        rectangle([-1.0, -1.0], [1.0, 1.0], 0.0, RED),
        rectangle([-1.0, -1.0], [1.0, 1.0], 0.0, GREEN),
    );
    let image = rasterize(&vertices, &triangles, [9, 9], BLACK);
    assert!(image.color.iter().all(|&c| is_color(c, RED)), "LESS keeps the first of equal depths");
}

/// A quad whose z runs from behind the near plane to inside: the front part is drawn, clipped
/// where z_ndc = -1, not dropped. With z = 1.5 x - 0.6 over 30 columns, z = -1 at x = -4/15,
/// x_window = 11: columns 0..=10 are clipped away, 11..=29 drawn. The far plane the same way
/// with z = 1.5 x + 0.6 (z = 1 at x_window = 19).
#[test]
fn near_and_far_planes_clip_not_drop() {
    let ramp = |offset: f64| -> Vec<RasterVertex> {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(x, y)| ndc_vertex(x, y, 1.5 * x + offset, 1.0, RED))
            .collect()
    };
    let near = rasterize(&ramp(-0.6), &QUAD, [30, 10], BLACK);
    let far = rasterize(&ramp(0.6), &QUAD, [30, 10], BLACK);
    for y in 0..10 {
        for x in 0..30 {
            let index = near.index(x, y);
            assert_eq!(near.coverage[index], x >= 11, "near plane, pixel ({x}, {y})");
            assert_eq!(far.coverage[index], x <= 18, "far plane, pixel ({x}, {y})");
            assert_eq!(near.fragment_count[index], u32::from(x >= 11));
        }
    }
    assert!(near.depth.iter().all(|&depth| (0.0..=1.0).contains(&depth)));
    // At column 11 (x_ndc = -0.2333) z = -0.95, depth 0.025.
    assert_close(near.depth[near.index(11, 0)], 0.025, 1e-12, "depth next to the near plane");
}

/// Geometry behind the eye (w < 0) or entirely beside the viewport draws nothing; a huge
/// triangle around the viewport, far beyond the guard band, covers every pixel once.
#[test]
fn outside_geometry_and_guard_band() {
    let beside = [
        ndc_vertex(2.0, -0.5, 0.0, 1.0, RED),
        ndc_vertex(3.0, -0.5, 0.0, 1.0, RED),
        ndc_vertex(2.5, 0.5, 0.0, 1.0, RED),
    ];
    let image = rasterize(&beside, &[[0, 1, 2]], [16, 16], BLACK);
    assert_eq!(image.covered_count(), 0);
    assert!(image.fragment_count.iter().all(|&n| n == 0));

    let behind = [
        ndc_vertex(-1.0, -1.0, 0.0, -1.0, RED),
        ndc_vertex(1.0, -1.0, 0.0, -1.0, RED),
        ndc_vertex(0.0, 1.0, 0.0, -1.0, RED),
    ];
    assert_eq!(rasterize(&behind, &[[0, 1, 2]], [16, 16], BLACK).covered_count(), 0);

    let huge = [
        ndc_vertex(-3e4, -3e4, 0.0, 1.0, RED),
        ndc_vertex(3e4, -3e4, 0.0, 1.0, RED),
        ndc_vertex(0.0, 3e4, 0.0, 1.0, RED),
    ];
    let image = rasterize(&huge, &[[0, 1, 2]], [16, 16], BLACK);
    assert!(image.fragment_count.iter().all(|&n| n == 1));
}

/// The top-left rule on edges through pixel centers: an 8 x 8 image, a rectangle from
/// x_image = 3.5 to 6.5 and y_image = 1.5 to 5.5 (y down). Its left edge passes through the
/// centers of column 3 and its top edge through those of row 1, which it owns; its right edge
/// (column 6) and bottom edge (row 5) belong to the neighbours. So columns 3..=5, rows 1..=4.
#[test]
fn top_left_rule_on_pixel_center_edges() {
    let to_ndc = |x_image: f64, y_image: f64| (x_image / 4.0 - 1.0, 1.0 - y_image / 4.0);
    let (x0, y0) = to_ndc(3.5, 5.5);
    let (x1, y1) = to_ndc(6.5, 1.5);
    for triangles in [QUAD, [[0, 2, 1], [0, 3, 2]]] {
        let image = rasterize(&rectangle([x0, y0], [x1, y1], 0.0, RED), &triangles, [8, 8], BLACK);
        for y in 0..8 {
            for x in 0..8 {
                let expected = (3..=5).contains(&x) && (1..=4).contains(&y);
                assert_eq!(image.coverage[image.index(x, y)], expected, "pixel ({x}, {y})");
            }
        }
    }
    // The right-hand neighbour (x_image 6.5 to 8) picks up column 6: no gap, no overlap.
    let (x2, _) = to_ndc(8.0, 0.0);
    let (vertices, triangles) = two_layers(
        rectangle([x0, y0], [x1, y1], 0.0, RED),
        rectangle([x1, y0], [x2, y1], 0.0, GREEN),
    );
    let image = rasterize(&vertices, &triangles, [8, 8], BLACK);
    for x in 3..8 {
        assert_eq!(image.fragment_count[image.index(x, 2)], 1, "column {x}");
    }
    assert!(is_color(image.color[image.index(6, 2)], GREEN));
}

/// Image row 0 is the top: a triangle in the upper half of NDC (y > 0) lands in rows 0..h/2.
#[test]
fn row_zero_is_the_top() {
    let upper = rectangle([-1.0, 0.0], [1.0, 1.0], 0.0, RED);
    let image = rasterize(&upper, &QUAD, [4, 6], BLACK);
    for y in 0..6 {
        for x in 0..4 {
            assert_eq!(image.coverage[image.index(x, y)], y < 3, "pixel ({x}, {y})");
        }
    }
}

/// Perspective-correct interpolation: NDC corners (-1, -1), (1, -1), (-1, 1) with w = 1, 2, 4
/// and red = 0, 1, 0. At pixel (2, 5) of 8 x 8 the center is NDC (-0.375, -0.375), screen
/// barycentrics (0.375, 0.3125, 0.3125), so red = (0.3125/2) / (0.375/1 + 0.3125/2 + 0.3125/4)
/// = 0.15625 / 0.609375 = 0.2564102564102564 (screen-linear would give 0.3125).
#[test]
fn interpolation_is_perspective_correct() {
    let vertices = [
        ndc_vertex(-1.0, -1.0, 0.0, 1.0, [0.0, 0.0, 0.0, 1.0]),
        ndc_vertex(1.0, -1.0, 0.0, 2.0, [1.0, 0.0, 0.0, 1.0]),
        ndc_vertex(-1.0, 1.0, 0.0, 4.0, [0.0, 0.0, 0.0, 1.0]),
    ];
    let image = rasterize(&vertices, &[[0, 1, 2]], [8, 8], BLACK);
    let index = image.index(2, 5);
    assert!(image.coverage[index]);
    assert_close(image.color[index].x, 0.2564102564102564, 1e-14, "red");
    assert_close(image.color[index].w, 1.0, 1e-15, "alpha");
}

/// 8-bit UNORM: clamp to [0, 1], then round(x * 255); the clear color goes the same way.
#[test]
fn quantizes_like_an_unorm8_target() {
    assert_eq!([-0.5, 0.0, 0.2, 0.5, 1.0, 1.5, f64::NAN].map(unorm8), [0, 0, 51, 128, 255, 255, 0]);
    let image = rasterize(&[], &[], [2, 1], DVec4::new(0.25, 1.0 / 255.0, 2.0, -1.0));
    assert_eq!(image.to_rgba8(), [64, 1, 255, 0, 64, 1, 255, 0]);
    let color = [1.5, 0.5, -0.25, 0.999];
    let image = rasterize(&rectangle([-1.0, -1.0], [1.0, 1.0], 0.0, color), &QUAD, [1, 1], BLACK);
    assert_eq!(image.color[0], DVec4::from_array(color), "the reference keeps colors unclamped");
    assert_eq!(image.to_rgba8(), [255, 128, 0, 255]);
}

/// Per-fragment shading evaluates the formula at each pixel; per-vertex interpolates. A square
/// z = 0 filling the view (identity transform), normal (0, 0, -1), light (0, 0, -1), no ambient:
/// at NDC (x, y) the per-fragment diffuse is l.n = 1/d with d = sqrt(x^2 + y^2 + 1); per vertex
/// every corner has d = sqrt(3), so the whole square is 1/sqrt(3) = 0.5773502691896258.
#[test]
fn per_fragment_versus_per_vertex() {
    let square = mesh(
        vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]],
        vec![[0.0, 0.0, -1.0]; 4],
        QUAD.to_vec(),
    );
    let lighting = Lighting {
        light_position: [0.0, 0.0, -1.0, 1.0],
        light_ambient: [0.0; 4],
        ..lecture_lighting()
    };
    let per_fragment =
        render(&square, &lighting, &Transform::IDENTITY, 10, Interpolation::PerFragment);
    let per_vertex = render(&square, &lighting, &Transform::IDENTITY, 10, Interpolation::PerVertex);
    for y in 0..10u32 {
        for x in 0..10u32 {
            let (ndc_x, ndc_y) =
                ((f64::from(x) + 0.5) / 5.0 - 1.0, 1.0 - (f64::from(y) + 0.5) / 5.0);
            let d = (ndc_x * ndc_x + ndc_y * ndc_y + 1.0).sqrt();
            let index = per_fragment.index(x, y);
            let probe = per_fragment.probe[index].unwrap();
            assert_close(probe.distance, d, 1e-14, "d");
            assert_close(per_fragment.color[index].x, 1.0 / d, 1e-14, "per-fragment diffuse");
            assert_close(
                per_vertex.color[index].x,
                0.5773502691896258,
                1e-14,
                "per-vertex diffuse",
            );
            assert_close(
                per_vertex.probe[index].unwrap().distance,
                3f64.sqrt(),
                1e-14,
                "interpolated d",
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (d) Extremes and undefined scenes
// ---------------------------------------------------------------------------------------------

/// A UV sphere of unit radius (f32, as a model is), normals = positions.
fn sphere() -> Mesh {
    let (rings, segments) = (8u32, 12u32);
    let mut positions = Vec::new();
    for ring in 0..=rings {
        let theta = std::f64::consts::PI * f64::from(ring) / f64::from(rings);
        for segment in 0..segments {
            let phi = std::f64::consts::TAU * f64::from(segment) / f64::from(segments);
            positions.push([
                (theta.sin() * phi.cos()) as f32,
                theta.cos() as f32,
                (theta.sin() * phi.sin()) as f32,
            ]);
        }
    }
    let mut triangles = Vec::new();
    for ring in 0..rings {
        for segment in 0..segments {
            let at = |r: u32, s: u32| r * segments + s % segments;
            triangles.push([at(ring, segment), at(ring + 1, segment), at(ring + 1, segment + 1)]);
            triangles.push([at(ring, segment), at(ring + 1, segment + 1), at(ring, segment + 1)]);
        }
    }
    let normals = positions.clone();
    mesh(positions, normals, triangles)
}

const SCALES: [f64; 7] = [1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6];

/// Normals stay unit and equal the analytic ellipsoid normal normalize(n / s) for every uniform
/// and non-uniform scale from 1e-6 to 1e6, and the colors stay finite.
#[test]
fn sphere_normals_at_extreme_scales() {
    let sphere = sphere();
    for &sx in &SCALES {
        for &sy in &SCALES {
            for sz in [sx, sy, 1.0 / sx] {
                let transform = scale(sx, sy, sz);
                let s = DVec3::new(sx, sy, sz);
                // A light outside the ellipsoid in every axis, whatever the scale.
                let lighting = Lighting {
                    light_position: [3.0 * sx, 3.0 * sy, -3.0 * sz, 1.0],
                    ..lecture_lighting()
                };
                check_defined(&lighting, &transform, &sphere, Interpolation::PerFragment)
                    .unwrap_or_else(|error| panic!("scale {s}: {error}"));
                for (position, normal) in sphere.positions.iter().zip(&sphere.normals) {
                    let n = DVec3::from_array(normal.map(f64::from));
                    let shaded = shade_vertex(
                        &lighting,
                        &transform,
                        DVec3::from_array(position.map(f64::from)),
                        n,
                    );
                    let expected = (n / s).normalize();
                    assert!(
                        (shaded.normal.length() - 1.0).abs() < 1e-15,
                        "scale {s}: |N| = {}",
                        shaded.normal.length()
                    );
                    assert!(
                        shaded.normal.distance(expected) < 1e-13,
                        "scale {s}: N = {} but {expected}",
                        shaded.normal
                    );
                    assert!(shaded.color.is_finite() && shaded.clip.is_finite());
                    assert!(is_cosine(shaded.n_dot_l), "scale {s}: {}", shaded.n_dot_l);
                }
                let image = render(&sphere, &lighting, &transform, 8, Interpolation::PerFragment);
                assert!(image.color.iter().all(|c| c.is_finite()));
            }
        }
    }
}

/// The faces of a box keep exactly axis-aligned unit normals under any axis scale.
#[test]
fn box_normals_at_extreme_scales() {
    let axes = [DVec3::X, DVec3::Y, DVec3::Z, -DVec3::X, -DVec3::Y, -DVec3::Z];
    for &sx in &SCALES {
        for &sz in &SCALES {
            let transform = scale(sx, 1.0 / sx, sz);
            for axis in axes {
                let shaded = shade_vertex(&lecture_lighting(), &transform, axis, axis);
                assert_eq!(shaded.normal, axis, "scale ({sx}, {}, {sz})", 1.0 / sx);
            }
        }
    }
}

/// Light distances from 1e-6 to 1e6 and attenuation coefficients 0, 1e-12 and 1e12 in every
/// combination but all zero: the reference is finite and the attenuation is 1/(a + b d + c d^2)
/// to within rounding. All zero is an error, not infinity.
#[test]
fn extreme_distances_and_coefficients() {
    let coefficients = [0.0, 1e-12, 1.0, 1e12];
    for distance in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
        for &a in &coefficients {
            for &b in &coefficients {
                for &c in &coefficients {
                    let vertex = [1.0f32, 1.0, 1.0];
                    let lighting = Lighting {
                        light_position: [1.0, 1.0, 1.0 - distance, 1.0],
                        light_att: [a, b, c, 0.0],
                        ..lecture_lighting()
                    };
                    let one = mesh(vec![vertex; 3], vec![[0.0, 0.0, -1.0]; 3], vec![[0, 1, 2]]);
                    let checked = check_defined(
                        &lighting,
                        &Transform::IDENTITY,
                        &one,
                        Interpolation::PerVertex,
                    );
                    if a == 0.0 && b == 0.0 && c == 0.0 {
                        assert!(
                            matches!(
                                checked,
                                Err(UndefinedScene::AttenuationNotPositive {
                                    at: Site::Vertex(0),
                                    ..
                                })
                            ),
                            "{checked:?}"
                        );
                        continue;
                    }
                    checked.unwrap_or_else(|error| {
                        panic!("d {distance}, att ({a}, {b}, {c}): {error}")
                    });
                    let shaded = shade(&lighting, &Transform::IDENTITY, [1.0; 3], [0.0, 0.0, -1.0]);
                    let denominator = a + b * distance + c * distance * distance;
                    assert!(shaded.color.is_finite());
                    assert_close(shaded.distance, distance, 1e-9, "d");
                    assert_close(shaded.n_dot_l, 1.0, 1e-15, "n.l");
                    // d is measured from f32 1.0, so it carries the light position's rounding.
                    let tolerance = 1e-9;
                    let relative = (shaded.attenuation * denominator - 1.0).abs();
                    assert!(
                        relative < tolerance,
                        "d {distance}, att ({a}, {b}, {c}): {} vs 1/{denominator}",
                        shaded.attenuation
                    );
                }
            }
        }
    }
}

fn triangle_mesh() -> Mesh {
    mesh(
        vec![[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0]],
        vec![[0.0, 0.0, -1.0]; 3],
        vec![[0, 1, 2]],
    )
}

/// Each undefined case is its own error, and rendering says so rather than drawing NaN.
#[test]
fn undefined_scenes_are_errors() {
    let lighting = lecture_lighting();
    let triangle = triangle_mesh();
    let check = |lighting: &Lighting, transform: &Transform, mesh: &Mesh| {
        let checked = check_defined(lighting, transform, mesh, Interpolation::PerVertex);
        let rendered = render_reference(
            &mesh.positions,
            &mesh.normals,
            &mesh.triangles,
            lighting,
            transform,
            [8, 8],
            [0.0; 4],
            Interpolation::PerVertex,
        );
        // Debug text, not ==, since some errors carry a NaN.
        assert_eq!(
            format!("{:?}", rendered.as_ref().err()),
            format!("{:?}", checked.as_ref().err()),
            "render and check must agree"
        );
        let error = checked.expect_err("the scene should be undefined");
        assert!(!error.to_string().is_empty());
        error
    };
    let identity = Transform::IDENTITY;

    let no_attenuation = Lighting { light_att: [0.0, 0.0, 0.0, 1.0], ..lighting };
    assert!(
        matches!(check(&no_attenuation, &identity, &triangle), UndefinedScene::AttenuationNotPositive { at: Site::Vertex(0), denominator, .. } if denominator == 0.0)
    );

    let negative = Lighting { light_att: [-1.0, 0.0, 0.0, 1.0], ..lighting };
    assert!(matches!(
        check(&negative, &identity, &triangle),
        UndefinedScene::AttenuationNotPositive { .. }
    ));

    let on_vertex = Lighting { light_position: [0.5, 0.0, 0.0, 1.0], ..lighting };
    assert_eq!(
        check(&on_vertex, &identity, &triangle),
        UndefinedScene::LightAtPoint { at: Site::Vertex(1), distance: 0.0 }
    );

    let mut nan_normal = triangle_mesh();
    nan_normal.normals[2] = [f32::NAN, 0.0, 1.0];
    assert_eq!(
        check(&lighting, &identity, &nan_normal),
        UndefinedScene::NonFiniteVertex { at: Site::Vertex(2), attribute: "normal" }
    );

    let mut nan_position = triangle_mesh();
    nan_position.positions[0] = [0.0, f32::INFINITY, 0.0];
    assert_eq!(
        check(&lighting, &identity, &nan_position),
        UndefinedScene::NonFiniteVertex { at: Site::Vertex(0), attribute: "position" }
    );

    let mut zero_normal = triangle_mesh();
    zero_normal.normals[1] = [0.0; 3];
    assert_eq!(
        check(&lighting, &identity, &zero_normal),
        UndefinedScene::ZeroNormal { at: Site::Vertex(1) }
    );

    let flat = scale(1.0, 0.0, 1.0);
    assert_eq!(
        check(&lighting, &flat, &triangle),
        UndefinedScene::SingularTransform { determinant: 0.0 }
    );

    let nan_att = Lighting { light_att: [1.0, f64::NAN, 0.0, 1.0], ..lighting };
    assert!(
        matches!(check(&nan_att, &identity, &triangle), UndefinedScene::NonFiniteValue { ref name, .. } if name == "light_att.y")
    );

    let mut nan_matrix = identity;
    nan_matrix.utranslate.w_axis.x = f64::NAN;
    assert!(
        matches!(check(&lighting, &nan_matrix, &triangle), UndefinedScene::NonFiniteValue { ref name, .. } if name == "utranslate[3][0]")
    );

    let mut bad_index = triangle_mesh();
    bad_index.triangles[0][2] = 3;
    assert_eq!(
        check(&lighting, &identity, &bad_index),
        UndefinedScene::IndexOutOfRange { triangle: 0, index: 3, vertex_count: 3 }
    );

    let mut few_normals = triangle_mesh();
    few_normals.normals.pop();
    assert_eq!(
        check(&lighting, &identity, &few_normals),
        UndefinedScene::NormalCount { positions: 3, normals: 2 }
    );

    // An unused vertex is never shaded, so its NaN does not matter.
    let mut unused = triangle_mesh();
    unused.positions.push([f32::NAN; 3]);
    unused.normals.push([0.0; 3]);
    check_defined(&lighting, &identity, &unused, Interpolation::PerVertex).unwrap();
}

/// Per-fragment shading also needs the denominator positive inside each triangle. With
/// (a, b, c) = (1, -1, 0.2) it is 0.2 at d = 1 and at d = 4 but 1 - 2.5 + 1.25 = -0.25 at
/// d = 2.5; with a = 0 it is zero where the light touches the triangle, though positive at the
/// vertices. Per-vertex shading evaluates it at the vertices only, so both are defined there.
#[test]
fn per_fragment_checks_triangle_interiors() {
    let along_x = mesh(
        vec![[1.0, 0.0, 0.0], [4.0, 0.0, 0.0], [4.0, 0.001, 0.0]],
        vec![[0.0, 0.0, -1.0]; 3],
        vec![[0, 1, 2]],
    );
    let dipping = Lighting {
        light_position: [0.0, 0.0, 0.0, 1.0],
        light_att: [1.0, -1.0, 0.2, 1.0],
        ..lecture_lighting()
    };
    check_defined(&dipping, &Transform::IDENTITY, &along_x, Interpolation::PerVertex).unwrap();
    let error = check_defined(&dipping, &Transform::IDENTITY, &along_x, Interpolation::PerFragment)
        .unwrap_err();
    match error {
        UndefinedScene::AttenuationNotPositiveInside { triangle: 0, distance, denominator } => {
            assert_close(distance, 2.5, 1e-15, "apex");
            assert_close(denominator, -0.25, 1e-14, "denominator");
        }
        other => panic!("{other:?}"),
    }

    let touching = Lighting {
        light_position: [0.1, 0.1, 0.0, 1.0],
        light_att: [0.0, 0.0, 1.0, 1.0],
        ..lecture_lighting()
    };
    check_defined(&touching, &Transform::IDENTITY, &triangle_mesh(), Interpolation::PerVertex)
        .unwrap();
    let error = check_defined(
        &touching,
        &Transform::IDENTITY,
        &triangle_mesh(),
        Interpolation::PerFragment,
    )
    .unwrap_err();
    assert!(
        matches!(error, UndefinedScene::AttenuationNotPositiveInside { triangle: 0, denominator, .. } if denominator == 0.0),
        "{error:?}"
    );
}

/// Opposite normals at the two ends of a triangle's edge cancel halfway; per-fragment shading
/// reports the pixel where the interpolated normal is zero rather than drawing NaN.
#[test]
fn per_fragment_zero_normal_is_an_error() {
    // A screen-filling quad whose left corners face -z and right corners +z: at x = 0 the
    // interpolated normal is zero, and with 2 columns no pixel center is there, but with 3 the
    // middle column's centers are.
    let quad = mesh(
        vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]],
        vec![[0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]],
        QUAD.to_vec(),
    );
    let lighting = Lighting { light_position: [0.0, 0.0, -2.0, 1.0], ..lecture_lighting() };
    let render_at = |size: u32| {
        render_reference(
            &quad.positions,
            &quad.normals,
            &quad.triangles,
            &lighting,
            &Transform::IDENTITY,
            [size, size],
            [0.0; 4],
            Interpolation::PerFragment,
        )
    };
    let image = render_at(2).unwrap();
    assert!(image.color.iter().all(|c| c.is_finite()));
    match render_at(3) {
        Err(UndefinedScene::ZeroNormal { at: Site::Fragment { x: 1, .. } }) => {}
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// (e) Pseudo-random sweep over valid scenes
// ---------------------------------------------------------------------------------------------

/// The formula computed independently of the code under test, with glam's own 4x4 inverse as
/// the lecture writes it: `transpose(inverse(uscale*utranslate)) * vec4(n, 0)`.
fn lecture_formula(
    lighting: &Lighting,
    transform: &Transform,
    position: DVec3,
    normal: DVec3,
) -> (DVec3, DVec4) {
    let model = transform.uscale * transform.utranslate;
    let v_position = model * position.extend(1.0);
    let v_normal = model.inverse().transpose() * normal.extend(0.0);
    let n = v_normal.truncate().normalize();
    let to_light = DVec3::new(
        lighting.light_position[0],
        lighting.light_position[1],
        lighting.light_position[2],
    ) - v_position.truncate();
    let l = to_light.normalize();
    let d = to_light.length();
    let [a, b, c, _] = lighting.light_att;
    let denominator = a + b * d + c * d * d;
    let ambient =
        DVec4::from_array(lighting.light_ambient) * DVec4::from_array(lighting.material_ambient);
    let diffuse = l.dot(n).max(0.0)
        * DVec4::from_array(lighting.light_diffuse)
        * DVec4::from_array(lighting.material_diffuse)
        / denominator;
    (n, ambient + diffuse)
}

/// Random valid scenes (random colors, attenuation, light, mirrored or not scales, translations
/// and meshes): the check passes, every vertex matches the lecture's formula, N is unit, n.l
/// is in [-1, 1], and every drawn pixel is finite, within the vertex colors' range (per vertex,
/// since perspective-correct weights are a convex combination) and probed where covered.
#[test]
fn random_valid_scenes_keep_the_invariants() {
    let mut random = XorShift(0x2545_f491_4f6c_dd1d);
    for scene in 0..150 {
        let lighting = Lighting {
            light_position: [
                random.range(-5.0, 5.0),
                random.range(-5.0, 5.0),
                random.range(-5.0, 5.0),
                1.0,
            ],
            light_ambient: random.color(),
            light_diffuse: random.color(),
            light_att: [
                random.range(0.1, 2.0),
                random.range(0.0, 1.0),
                random.range(0.0, 1.0),
                random.range(0.0, 1.0),
            ],
            material_ambient: random.color(),
            material_diffuse: random.color(),
        };
        let sign = |random: &mut XorShift| if random.range(0.0, 1.0) < 0.2 { -1.0 } else { 1.0 };
        let scales = DVec3::new(
            sign(&mut random) * random.range(0.2, 2.0),
            sign(&mut random) * random.range(0.2, 2.0),
            sign(&mut random) * random.range(0.2, 2.0),
        );
        let transform = Transform {
            uscale: DMat4::from_scale(scales),
            utranslate: DMat4::from_translation(random.vec3(-0.5, 0.5)),
        };
        let n_vertices = 12;
        let positions: Vec<[f32; 3]> =
            (0..n_vertices).map(|_| random.vec3(-1.0, 1.0).as_vec3().to_array()).collect();
        let normals: Vec<[f32; 3]> =
            (0..n_vertices).map(|_| random.unit().as_vec3().to_array()).collect();
        let triangles: Vec<[u32; 3]> = (0..10)
            .map(|_| [0, 1, 2].map(|_| (random.next() % n_vertices as u64) as u32))
            .collect();
        let scene_mesh = mesh(positions, normals, triangles);
        check_defined(&lighting, &transform, &scene_mesh, Interpolation::PerVertex)
            .unwrap_or_else(|error| panic!("scene {scene}: {error}"));

        let mut low = DVec4::splat(f64::INFINITY);
        let mut high = DVec4::splat(f64::NEG_INFINITY);
        for (position, normal) in scene_mesh.positions.iter().zip(&scene_mesh.normals) {
            let position = DVec3::from_array(position.map(f64::from));
            let normal = DVec3::from_array(normal.map(f64::from));
            let shaded = shade_vertex(&lighting, &transform, position, normal);
            let (expected_normal, expected_color) =
                lecture_formula(&lighting, &transform, position, normal);
            assert!(
                shaded.normal.distance(expected_normal) < 1e-12,
                "scene {scene}: N {} vs {expected_normal}",
                shaded.normal
            );
            assert!((shaded.normal.length() - 1.0).abs() < 1e-15);
            assert!(is_cosine(shaded.n_dot_l));
            assert!(shaded.attenuation > 0.0 && shaded.attenuation <= 1.0 / lighting.light_att[0]);
            assert!(shaded.diffuse.cmpge(DVec4::ZERO).all());
            assert_eq!(
                shaded.ambient,
                DVec4::from_array(lighting.light_ambient)
                    * DVec4::from_array(lighting.material_ambient)
            );
            assert_close4(shaded.color, expected_color.to_array(), 1e-12, "color");
            low = low.min(shaded.color);
            high = high.max(shaded.color);
        }

        for mode in [Interpolation::PerVertex, Interpolation::PerFragment] {
            let image = render(&scene_mesh, &lighting, &transform, 24, mode);
            for (index, color) in image.color.iter().enumerate() {
                assert!(color.is_finite(), "scene {scene}: pixel {index} is {color}");
                assert_eq!(image.coverage[index], image.probe[index].is_some());
                assert!((0.0..=1.0).contains(&image.depth[index]));
                if !image.coverage[index] {
                    assert_eq!(*color, BLACK);
                } else if mode == Interpolation::PerVertex {
                    let slack = DVec4::splat(1e-12);
                    assert!(
                        color.cmpge(low - slack).all() && color.cmple(high + slack).all(),
                        "scene {scene}: {color} outside {low}..{high}"
                    );
                } else {
                    let probe = image.probe[index].unwrap();
                    assert!(probe.diffuse.cmpge(DVec4::ZERO).all() && is_cosine(probe.n_dot_l));
                }
            }
        }
    }
}

/// Random clip-space triangles, some behind the eye, across the near and far planes or far
/// outside: the rasterizer never panics, depth stays in [0, 1], colors stay within the vertex
/// colors, and no pixel of a single triangle is drawn twice.
#[test]
fn random_clip_space_triangles() {
    let mut random = XorShift(0xdead_beef_cafe_f00d);
    for _ in 0..500 {
        let vertices: Vec<RasterVertex> = (0..3)
            .map(|_| RasterVertex {
                clip: DVec4::new(
                    random.range(-4.0, 4.0),
                    random.range(-4.0, 4.0),
                    random.range(-4.0, 4.0),
                    random.range(-1.0, 3.0),
                ),
                color: DVec4::new(random.range(0.0, 1.0), 0.0, 0.0, 1.0),
                probe: ProbeSample::default(),
                position: DVec3::ZERO,
                normal: DVec3::ZERO,
            })
            .collect();
        let image = rasterize(&vertices, &[[0, 1, 2]], [20, 20], BLACK);
        let low = vertices.iter().map(|v| v.color.x).fold(f64::INFINITY, f64::min);
        let high = vertices.iter().map(|v| v.color.x).fold(f64::NEG_INFINITY, f64::max);
        for (index, color) in image.color.iter().enumerate() {
            assert!(image.fragment_count[index] <= 1);
            assert!((0.0..=1.0).contains(&image.depth[index]));
            if image.coverage[index] {
                assert!(
                    color.x >= low - 1e-9 && color.x <= high + 1e-9,
                    "{} outside {low}..{high}",
                    color.x
                );
            }
        }
    }
}

/// The lecture's scene on the built-in teapot (uscale 0.01, as DESIGN.md's example): the whole
/// model is inside the view (no border pixel covered), every pixel is finite, colors lie between
/// the ambient floor 0.3 and 0.3 + 1, both lit and unlit sides show, and per-fragment shading
/// stays close to per-vertex shading on a mesh this fine.
#[test]
fn builtin_teapot_lecture_scene() {
    let teapot = shadegrade::model::builtin_teapot();
    let lighting = lecture_lighting();
    let transform = scale(0.01, 0.01, 0.01);
    let size = 100;
    let per_vertex = render(&teapot, &lighting, &transform, size, Interpolation::PerVertex);
    let per_fragment = render(&teapot, &lighting, &transform, size, Interpolation::PerFragment);
    let mut difference = 0.0;
    for image in [&per_vertex, &per_fragment] {
        assert!(image.covered_count() > 1000, "{} pixels", image.covered_count());
        for y in 0..size {
            for x in 0..size {
                let index = image.index(x, y);
                let on_border = x == 0 || y == 0 || x == size - 1 || y == size - 1;
                assert!(
                    !(on_border && image.coverage[index]),
                    "pixel ({x}, {y}) on the border is covered"
                );
                let color = image.color[index];
                assert!(color.is_finite());
                if image.coverage[index] {
                    assert!(
                        (0.3 - 1e-12..=1.3 + 1e-12).contains(&color.x),
                        "pixel ({x}, {y}): {color}"
                    );
                }
            }
        }
        let lit = image.probe.iter().flatten().filter(|probe| probe.n_dot_l > 0.5).count();
        let unlit = image.probe.iter().flatten().filter(|probe| probe.n_dot_l < 0.0).count();
        assert!(lit > 100 && unlit > 100, "{lit} lit and {unlit} unlit pixels");
    }
    let both =
        (0..per_vertex.color.len()).filter(|&i| per_vertex.coverage[i] && per_fragment.coverage[i]);
    let mut n_both = 0;
    for index in both {
        difference += (per_vertex.color[index].x - per_fragment.color[index].x).abs();
        n_both += 1;
    }
    let mean = difference / f64::from(n_both);
    // 0.0093 when written; 0.03 leaves room for a finer or coarser built-in teapot.
    assert!(mean < 0.03, "per-vertex and per-fragment differ by {mean} on average");
}
