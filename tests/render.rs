//! The wgpu renderer and the GL contract it keeps: the lecture's shaders against the lecture's
//! formula computed here in f64, GL's clip-space z and depth test, unset and unused uniforms,
//! attribute binding by name, std140 packing, NaN in the float image, MSAA, determinism.
//! Shaders come from `tests/data/glsl/` (the lecture's) and `tests/data/render/`.
//!
//! The GPU tests need a wgpu adapter (lavapipe from `mesa-vulkan-drivers` is enough); without
//! one they fail and say so. The packing and naming tests run without one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use shadegrade::glsl::{self, Program};
use shadegrade::intake::{ShaderSource, Stage, Submission};
use shadegrade::render::{
    AttributeSource, Frame, MeshRef, PipelineOptions, RenderError, RenderInput, Renderer,
    attribute_source, pack_uniforms,
};
use shadegrade::source::SourceFile;

/// A submission made of shader files given directly, with the identity source map (as
/// `tests/glsl.rs` builds them).
fn submission_of(paths: &[&Path]) -> Submission {
    let mut submission = Submission::default();
    for (index, path) in paths.iter().enumerate() {
        let file = SourceFile::read(path).expect("test data is readable");
        let stage = if path.extension().is_some_and(|ext| ext == "vert") {
            Stage::Vertex
        } else {
            Stage::Fragment
        };
        submission.shaders.push(ShaderSource {
            stage,
            name: path.file_name().unwrap().to_string_lossy().into_owned(),
            text: file.text.clone(),
            file: index,
            map: (0..file.text.len() as u32).collect(),
            stage_reason: "test".into(),
        });
        submission.files.push(file);
    }
    submission
}

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(path)
}

/// Compiles a vertex and a fragment shader under `tests/data/`; they must link.
fn program(vertex: &str, fragment: &str) -> Program {
    let submission = submission_of(&[&data(vertex), &data(fragment)]);
    let program = glsl::compile_program(&submission, 0, 1);
    assert!(
        program.linked(),
        "{vertex} + {fragment} must compile and link:\n{}",
        shadegrade::diag::render(&program.diagnostics, &submission.files, false)
    );
    program
}

/// The one renderer of this test binary. Without an adapter every GPU test fails, saying why.
fn renderer() -> &'static Renderer {
    static RENDERER: OnceLock<Result<Renderer, String>> = OnceLock::new();
    match RENDERER.get_or_init(|| Renderer::new().map_err(|error| error.to_string())) {
        Ok(renderer) => renderer,
        Err(error) => panic!("this test renders with wgpu and needs an adapter: {error}"),
    }
}

/// How far the float image may be from an f64 value: f32 arithmetic, or half floats where the
/// adapter renders no 32-bit float target (wgpu's GL backend on llvmpipe).
fn float_tolerance() -> f64 {
    if renderer().float_bits() == 32 { 1e-4 } else { 2e-3 }
}

fn render(program: &Program, options: &PipelineOptions, input: &RenderInput<'_>) -> Frame {
    let renderer = renderer();
    let pipeline = renderer.pipeline(program, options).expect("pipeline");
    renderer.render(&pipeline, input).expect("render")
}

/// A simple mesh owned by a test.
struct TestMesh {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl TestMesh {
    fn as_ref(&self) -> MeshRef<'_> {
        MeshRef { positions: &self.positions, normals: &self.normals, triangles: &self.triangles }
    }
}

/// The square x, y in [-1, 1] at z = 0 facing the viewer and the lecture's light: GL's NDC
/// looks along +z, so the normal towards the viewer is (0, 0, -1). Two triangles, split along
/// the diagonal from (-1, -1) to (1, 1).
fn quad() -> TestMesh {
    TestMesh {
        positions: vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]],
        normals: vec![[0.0, 0.0, -1.0]; 4],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

const SCALE: f64 = 0.5;

fn diag4(x: f32, y: f32, z: f32, w: f32) -> Vec<f32> {
    vec![x, 0.0, 0.0, 0.0, 0.0, y, 0.0, 0.0, 0.0, 0.0, z, 0.0, 0.0, 0.0, 0.0, w]
}

/// The lecture's "Diffuse + Ambient (1)" values, with the quad scaled to half the view.
fn lecture_values() -> BTreeMap<String, Vec<f32>> {
    let s = SCALE as f32;
    BTreeMap::from([
        ("uscale".to_owned(), diag4(s, s, s, 1.0)),
        ("utranslate".to_owned(), diag4(1.0, 1.0, 1.0, 1.0)),
        ("light_position".to_owned(), vec![2.0, 2.0, -2.0, 1.0]),
        ("light_ambient".to_owned(), vec![0.3, 0.3, 0.3, 1.0]),
        ("light_diffuse".to_owned(), vec![1.0, 1.0, 1.0, 1.0]),
        ("light_att".to_owned(), vec![1.0, 0.0, 0.0, 1.0]),
        ("material_ambient".to_owned(), vec![1.0, 1.0, 1.0, 1.0]),
        ("material_diffuse".to_owned(), vec![1.0, 1.0, 1.0, 1.0]),
    ])
}

/// The lecture's per-vertex formula (seed_diffuse.vert) in f64 for a uniform scale and an
/// identity translation, where `transpose(inverse(uscale * utranslate))` is `diag(1/s)`:
/// `ambient + max(L.N, 0) * Ld * Md / (a + b d + c d^2)` with white light and material.
fn lecture_vertex_color(position: [f32; 3], normal: [f32; 3]) -> f64 {
    let p = position.map(|c| f64::from(c) * SCALE);
    let n = normal.map(|c| f64::from(c) / SCALE);
    let length = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let n_length = length(n);
    let n = n.map(|c| c / n_length);
    let to_light = [2.0 - p[0], 2.0 - p[1], -2.0 - p[2]];
    let d = length(to_light);
    let l = to_light.map(|c| c / d);
    let l_dot_n = (l[0] * n[0] + l[1] * n[1] + l[2] * n[2]).max(0.0);
    let denominator = 1.0 + 0.0 * d + 0.0 * d * d;
    0.3 + l_dot_n / denominator
}

/// The NDC of a pixel's center (y up, row 0 at the top).
fn pixel_ndc(frame: &Frame, x: u32, y: u32) -> (f64, f64) {
    let ndc_x = (f64::from(x) + 0.5) / f64::from(frame.width) * 2.0 - 1.0;
    let ndc_y = 1.0 - (f64::from(y) + 0.5) / f64::from(frame.height) * 2.0;
    (ndc_x, ndc_y)
}

/// The pixel whose center is nearest to an NDC point.
fn ndc_pixel(frame: &Frame, x: f64, y: f64) -> (u32, u32) {
    let px = ((x + 1.0) / 2.0 * f64::from(frame.width)) as u32;
    let py = ((1.0 - y) / 2.0 * f64::from(frame.height)) as u32;
    (px, py)
}

fn input<'a>(
    mesh: &'a TestMesh,
    uniforms: &'a BTreeMap<String, Vec<f32>>,
    size: u32,
) -> RenderInput<'a> {
    RenderInput {
        mesh: mesh.as_ref(),
        uniforms,
        resolution: [size, size],
        background: [1.0, 1.0, 1.0, 1.0],
    }
}

#[test]
fn lecture_diffuse_matches_the_formula_at_every_pixel() {
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let mesh = quad();
    let values = lecture_values();
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 100));
    assert_eq!((frame.width, frame.height), (100, 100));
    assert_eq!(frame.rgba8.len(), 100 * 100 * 4);
    assert!(frame.unset_uniforms.is_empty(), "{:?}", frame.unset_uniforms);
    assert!(frame.unused_values.is_empty(), "{:?}", frame.unused_values);

    let vertex_colors: Vec<f64> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(&p, &n)| lecture_vertex_color(p, n))
        .collect();
    // The light is at the top right: the colour must change across the quad, or this test
    // would not see a flipped image.
    assert!(vertex_colors[2] - vertex_colors[0] > 0.1, "{vertex_colors:?}");
    let (mut n_inside, mut n_outside) = (0, 0);
    for y in 0..frame.height {
        for x in 0..frame.width {
            let (ndc_x, ndc_y) = pixel_ndc(&frame, x, y);
            // Model space of the pixel center.
            let (mx, my) = (ndc_x / SCALE, ndc_y / SCALE);
            let margin = 2.0 / f64::from(frame.width) / SCALE;
            if mx.abs() < 1.0 - margin && my.abs() < 1.0 - margin {
                // Barycentric interpolation in the triangle holding the point (GL interpolates
                // per triangle, not bilinearly over the quad). Corners: 0 (-1,-1), 1 (1,-1),
                // 2 (1,1), 3 (-1,1); triangle (0,1,2) is below the diagonal y = x.
                let (u, v) = ((mx + 1.0) / 2.0, (my + 1.0) / 2.0);
                let expected = if v <= u {
                    (1.0 - u) * vertex_colors[0] + (u - v) * vertex_colors[1] + v * vertex_colors[2]
                } else {
                    (1.0 - v) * vertex_colors[0] + u * vertex_colors[2] + (v - u) * vertex_colors[3]
                };
                let pixel = frame.rgba8_at(x, y);
                let color = frame.color_at(x, y);
                for channel in 0..3 {
                    let shown = f64::from(pixel[channel]) / 255.0;
                    assert!(
                        (shown - expected).abs() <= 1.0 / 255.0,
                        "pixel ({x}, {y}) channel {channel}: {shown} but the formula gives {expected}"
                    );
                    assert!(
                        (f64::from(color[channel]) - expected).abs() < float_tolerance(),
                        "float pixel ({x}, {y}) channel {channel}: {} but the formula gives {expected}",
                        color[channel]
                    );
                }
                assert!(frame.covered(x, y), "pixel ({x}, {y}) is on the quad");
                n_inside += 1;
            } else if mx.abs() > 1.0 + margin || my.abs() > 1.0 + margin {
                assert_eq!(frame.rgba8_at(x, y), [255; 4], "background pixel ({x}, {y})");
                assert_eq!(frame.color_at(x, y), [1.0; 4], "float background pixel ({x}, {y})");
                assert!(!frame.covered(x, y), "pixel ({x}, {y}) is background");
                n_outside += 1;
            }
        }
    }
    assert!(n_inside > 2000 && n_outside > 7000, "{n_inside} inside, {n_outside} outside");
    // The quad covers exactly a quarter of the view: its edges lie on pixel boundaries.
    assert_eq!(frame.n_covered(), 50 * 50);
}

/// Triangles at a GL clip-space depth, `[x0, y0, x1, y1, x2, y2]`.
fn triangles_at(triangles: &[([f32; 6], f32)]) -> TestMesh {
    let mut mesh = TestMesh { positions: Vec::new(), normals: Vec::new(), triangles: Vec::new() };
    for (corners, z) in triangles {
        let first = mesh.positions.len() as u32;
        for corner in corners.chunks(2) {
            mesh.positions.push([corner[0], corner[1], *z]);
            mesh.normals.push([0.0, 0.0, -1.0]);
        }
        mesh.triangles.push([first, first + 1, first + 2]);
    }
    mesh
}

#[test]
fn clip_space_z_is_gl_s_and_the_nearer_fragment_wins() {
    let program = program("render/depth.vert", "render/depth.frag");
    let mesh = triangles_at(&[
        // The near one is drawn first, so only the depth test keeps it in front.
        ([-0.5, -0.5, 0.5, -0.5, 0.0, 0.5], -0.9),
        ([-0.8, -0.8, 0.8, -0.8, 0.0, 0.8], 0.9),
        // Inside GL's clip volume but outside wgpu's [0, w] without the rewrite's remap.
        ([-0.95, 0.95, -0.6, 0.95, -0.95, 0.6], -0.95),
        ([0.95, 0.95, 0.6, 0.95, 0.95, 0.6], 0.95),
        // Outside GL's clip volume: clipped.
        ([-0.95, -0.95, -0.6, -0.95, -0.95, -0.6], -1.05),
        ([0.95, -0.95, 0.6, -0.95, 0.95, -0.6], 1.05),
    ]);
    let values = BTreeMap::new();
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 100));
    let at = |x: f64, y: f64| {
        let (px, py) = ndc_pixel(&frame, x, y);
        (frame.covered(px, py), frame.color_at(px, py)[0])
    };
    let (covered, shade) = at(0.0, 0.0);
    assert!(
        covered && (f64::from(shade) - 0.05).abs() < float_tolerance(),
        "center: the z = -0.9 triangle, got {shade}"
    );
    let (covered, shade) = at(0.6, -0.7);
    assert!(
        covered && (f64::from(shade) - 0.95).abs() < float_tolerance(),
        "the far triangle alone, got {shade}"
    );
    let (covered, shade) = at(-0.85, 0.85);
    assert!(
        covered && (f64::from(shade) - 0.025).abs() < float_tolerance(),
        "z = -0.95 must be drawn, got {covered} {shade}"
    );
    let (covered, shade) = at(0.85, 0.85);
    assert!(
        covered && (f64::from(shade) - 0.975).abs() < float_tolerance(),
        "z = 0.95 must be drawn, got {covered} {shade}"
    );
    assert!(!at(-0.85, -0.85).0, "z = -1.05 is outside GL's clip volume");
    assert!(!at(0.85, -0.85).0, "z = 1.05 is outside GL's clip volume");
}

#[test]
fn an_unset_uniform_is_zero_and_listed() {
    let program = program("glsl/seed_ambient.vert", "glsl/seed_ambient.frag");
    let mesh = quad();
    let mut values = lecture_values();
    values.remove("material_ambient");
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 64));
    assert_eq!(frame.unset_uniforms, ["material_ambient"]);
    assert!(frame.initialized_uniforms.is_empty());
    // The ambient shader declares none of the diffuse and light position values.
    assert_eq!(
        frame.unused_values,
        ["light_att", "light_diffuse", "light_position", "material_diffuse"]
    );
    let (x, y) = (32, 32);
    assert!(frame.covered(x, y));
    assert_eq!(frame.rgba8_at(x, y), [0, 0, 0, 0], "light_ambient * 0 is black, alpha 0 included");
    assert_eq!(frame.color_at(x, y), [0.0; 4]);
    // Coverage does not depend on colour: the black model covers exactly its quarter.
    assert_eq!(frame.n_covered(), 32 * 32);
}

/// The frame on the GPU backend (the test binary's renderer) and on the CPU backend, named.
fn on_both_backends(program: &Program, input: &RenderInput<'_>) -> [(&'static str, Frame); 2] {
    let cpu = Renderer::with_backend(shadegrade::render::BackendChoice::Cpu)
        .expect("the CPU backend needs no driver");
    let cpu_pipeline = cpu.pipeline(program, &PipelineOptions::default()).expect("pipeline");
    [
        ("gpu", render(program, &PipelineOptions::default(), input)),
        ("cpu", cpu.render(&cpu_pipeline, input).expect("render")),
    ]
}

/// The 8-bit colour at `at` of the test program `name` (`glsl/NAME.vert` and `.frag`) drawn
/// on a quad at `size` x `size` with `values`, on each backend, named.
fn pixel_on_both_backends(
    name: &str,
    values: &BTreeMap<String, Vec<f32>>,
    size: u32,
    at: (u32, u32),
) -> [(&'static str, [u8; 4]); 2] {
    let program = program(&format!("glsl/{name}.vert"), &format!("glsl/{name}.frag"));
    let mesh = quad();
    on_both_backends(&program, &input(&mesh, values, size))
        .map(|(backend, frame)| (backend, frame.rgba8_at(at.0, at.1)))
}

/// naga keeps a global's initializer only when it is a constant expression; the rewrite runs
/// the others before the student's `main`, as GL does, on both backends.
#[test]
fn globals_initialized_from_uniforms_and_varyings_hold_their_values() {
    let program = program("glsl/global_init.vert", "glsl/global_init.frag");
    let mesh = quad();
    let values = lecture_values();
    for (backend, frame) in on_both_backends(&program, &input(&mesh, &values, 32)) {
        // ambient = 0.3 * 1 (alpha 1 * 1), boosted = ambient * 0.5: vColor = 1.5 * ambient.
        let color = frame.color_at(16, 16);
        for (channel, expected) in [0.45, 0.45, 0.45, 1.5].into_iter().enumerate() {
            let error = (f64::from(color[channel]) - expected).abs();
            assert!(error < float_tolerance(), "{backend}: {color:?}");
        }
        assert_eq!(frame.rgba8_at(16, 16), [115, 115, 115, 255], "{backend}");
    }
}

/// naga lowers a do-while's condition to the end of its body, where a `continue` jumps past
/// it; the rewrite makes `continue` reach the condition, as GLSL says, on both backends.
#[test]
fn continue_in_a_do_while_tests_the_condition() {
    for (backend, colour) in pixel_on_both_backends("do_while", &BTreeMap::new(), 16, (8, 8)) {
        // The first light (0.8), the second skipped, the loop over at i = 2: 0.4 (102), not
        // the third light's 0.9 (230) that a continue past the condition gives.
        assert_eq!(colour, [102, 102, 102, 255], "{backend}");
    }
}

/// naga evaluates both sides of `&&` and `||`; the rewrite makes one whose right side has an
/// effect (a call that counts, `++n`) evaluate it only when the left does not decide, on both
/// backends.
#[test]
fn the_right_side_of_and_and_or_runs_only_when_the_left_does_not_decide() {
    let values = BTreeMap::new();
    for (backend, colour) in pixel_on_both_backends("short_circuit", &values, 16, (8, 8)) {
        // One light tested (0.2: 51) and `n` stepped once (0.4: 102); both sides evaluated
        // give two lights (102) and two steps (204).
        assert_eq!(colour, [51, 102, 0, 255], "{backend}");
    }
}

/// An `inout` argument indexed into a local by a uniform (`addLight(c[channel], ...)`): the
/// GPU backend spills it for the call (naga's SPIR-V writer cannot pass a pointer into a
/// variable), the CPU backend runs it as naga built it, and both add into the one channel.
#[test]
fn an_inout_argument_indexed_by_a_uniform_is_written_back_into_its_element() {
    let values = BTreeMap::from([("channel".to_owned(), vec![1.0])]);
    for (backend, colour) in pixel_on_both_backends("inout_index", &values, 16, (8, 8)) {
        // (0.8 + 0 + 0.96) / 2 = 0.88 in green (224), alpha 1 / 2 (128).
        assert_eq!(colour, [0, 224, 0, 128], "{backend}");
    }
}

/// `gl_FragCoord` has GL's origin, the window's bottom left, on both backends (Vulkan's, the
/// top left, is turned into it): row 0 of the image is the top, at GL's y = height - 0.5.
#[test]
fn gl_frag_coord_counts_rows_from_the_bottom_of_the_window() {
    let program = program("glsl/fragcoord.vert", "glsl/fragcoord.frag");
    let mesh = quad();
    let values = BTreeMap::new();
    for (backend, frame) in on_both_backends(&program, &input(&mesh, &values, 16)) {
        // Row 2 from the top is y = 13.5: 0.8 (204), x 4.5 / 64 (18), 13.5 / 64 (54).
        assert_eq!(frame.rgba8_at(4, 2), [204, 18, 54, 255], "{backend}");
        // Row 13 is y = 2.5, among the dark rows: 0.2 (51), blue 2.5 / 64 (10).
        assert_eq!(frame.rgba8_at(4, 13), [51, 18, 10, 255], "{backend}");
    }
}

/// `dFdy` has GL's sign on the GPU backend (the CPU backend refuses derivatives): a height
/// that grows towards the top of the window has a positive `dFdy`, as has `gl_FragCoord.y`.
#[test]
fn dfdy_is_positive_for_a_value_growing_up_the_window() {
    let program = program("glsl/derivative_y.vert", "glsl/derivative_y.frag");
    let mesh = quad();
    let values = BTreeMap::new();
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 16));
    for (x, y) in [(3, 3), (8, 8), (12, 5)] {
        assert_eq!(frame.rgba8_at(x, y), [255, 255, 255, 255], "at {x}, {y}");
    }
}

#[test]
fn renders_are_byte_identical() {
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let mesh = quad();
    let values = lecture_values();
    let renderer = renderer();
    let pipeline = renderer.pipeline(&program, &PipelineOptions::default()).expect("pipeline");
    let first = renderer.render(&pipeline, &input(&mesh, &values, 128)).expect("render");
    // Another resolution in between, so the second render does not just reuse every target.
    renderer.render(&pipeline, &input(&mesh, &values, 64)).expect("render");
    let second = renderer.render(&pipeline, &input(&mesh, &values, 128)).expect("render");
    assert_eq!(first.rgba8, second.rgba8);
    let bits =
        |frame: &Frame| frame.color.iter().flatten().map(|c| c.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&first), bits(&second));
    assert_eq!(first.coverage, second.coverage);
}

#[test]
fn nan_and_inf_reach_the_float_image() {
    let program = program("render/depth.vert", "render/nan.frag");
    let mesh = quad();
    let values = BTreeMap::from([("zero".to_owned(), vec![0.0])]);
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 32));
    let color = frame.color_at(16, 16);
    assert!(color[0].is_nan(), "0/0 must be NaN, got {color:?}");
    assert_eq!(color[1], f32::INFINITY, "{color:?}");
    assert_eq!(color[2], f32::NEG_INFINITY, "{color:?}");
    assert_eq!(color[3], 1.0);
    assert!(frame.covered(16, 16), "a NaN colour still covers its pixel");
}

#[test]
fn non_finite_rgb_is_flagged_with_or_without_the_float_image() {
    let program = program("render/depth.vert", "render/nonfinite.frag");
    let mesh = quad();
    let cases = [
        ("0/0 in red", [0.0, 0.0, 1.0], true),
        ("1/0 in red", [1.0, 0.0, 1.0], true),
        ("finite", [1.0, 1.0, 1.0], false),
        ("NaN in alpha only", [1.0, 1.0, 0.0], false),
    ];
    for float_image in [true, false] {
        let options = PipelineOptions { float_image, ..PipelineOptions::default() };
        for (what, [a, zero, w], flagged) in cases {
            let values = BTreeMap::from([
                ("a".to_owned(), vec![a]),
                ("zero".to_owned(), vec![zero]),
                ("w".to_owned(), vec![w]),
            ]);
            let frame = render(&program, &options, &input(&mesh, &values, 32));
            assert_eq!(frame.non_finite.len(), 32 * 32);
            let covered = frame.coverage.iter().filter(|&&covered| covered).count();
            assert!(covered > 0, "{what}: the quad is drawn");
            let n_flagged = frame.non_finite.iter().filter(|&&flag| flag).count();
            assert_eq!(
                n_flagged,
                if flagged { covered } else { 0 },
                "{what}, float image {float_image}"
            );
            assert_eq!(frame.color.is_empty(), !float_image, "{what}");
            if float_image {
                let red = frame.color_at(16, 16)[0];
                assert_eq!(!red.is_finite(), flagged, "{what}: the float image agrees ({red})");
            }
        }
    }
}

#[test]
fn bounds_hold_every_covered_pixel_and_no_more() {
    let program = program("render/depth.vert", "render/depth.frag");
    let triangle = triangles_at(&[([-0.5, -0.25, 0.25, -0.25, 0.0, 0.5], 0.0)]);
    let values = BTreeMap::new();
    let frame = render(&program, &PipelineOptions::default(), &input(&triangle, &values, 64));
    let bounds = frame.bounds.expect("the triangle is drawn");
    for y in 0..64 {
        for x in 0..64 {
            let inside = (bounds.x0..bounds.x1).contains(&x) && (bounds.y0..bounds.y1).contains(&y);
            assert!(inside || !frame.covered(x, y), "({x}, {y}) is covered outside {bounds:?}");
        }
    }
    let row_covered = |y: u32| (0..64).any(|x| frame.covered(x, y));
    let column_covered = |x: u32| (0..64).any(|y| frame.covered(x, y));
    assert!(row_covered(bounds.y0) && row_covered(bounds.y1 - 1), "{bounds:?} is tight in y");
    assert!(column_covered(bounds.x0) && column_covered(bounds.x1 - 1), "{bounds:?} is tight in x");
    // NDC -0.5..0.25 across 64 pixels is columns 16..40; -0.25..0.5 up is rows 16..40.
    assert!((15..=17).contains(&bounds.x0) && (39..=41).contains(&bounds.x1), "{bounds:?}");
    assert!((15..=17).contains(&bounds.y0) && (39..=41).contains(&bounds.y1), "{bounds:?}");

    let nothing = triangles_at(&[]);
    let empty = render(&program, &PipelineOptions::default(), &input(&nothing, &values, 16));
    assert_eq!(empty.bounds, None);
}

#[test]
fn bounds_union_intersection_and_growth() {
    use shadegrade::render::Bounds;
    let a = Bounds { x0: 2, y0: 3, x1: 6, y1: 5 };
    let b = Bounds { x0: 4, y0: 0, x1: 9, y1: 4 };
    assert_eq!(Bounds::union(Some(a), Some(b)), Some(Bounds { x0: 2, y0: 0, x1: 9, y1: 5 }));
    assert_eq!(Bounds::union(None, Some(b)), Some(b));
    assert_eq!(Bounds::intersection(Some(a), Some(b)), Some(Bounds { x0: 4, y0: 3, x1: 6, y1: 4 }));
    let apart = Bounds { x0: 6, y0: 3, x1: 8, y1: 5 };
    assert_eq!(Bounds::intersection(Some(a), Some(apart)), None, "touching is not overlapping");
    assert_eq!(Bounds::intersection(Some(a), None), None);
    assert_eq!(a.grown(3, 8, 7), Bounds { x0: 0, y0: 0, x1: 8, y1: 7 });
    let rows: Vec<_> = a.rows(10).collect();
    assert_eq!(rows, vec![32..36, 42..46]);
    let mask: Vec<bool> = (0..40).map(|index| [13, 26, 34].contains(&index)).collect();
    assert_eq!(Bounds::of(&mask, 10), Some(Bounds { x0: 3, y0: 1, x1: 7, y1: 4 }));
    assert_eq!(Bounds::of(&[false; 12], 4), None);
    // Rows wider than the 32 values Bounds::of tests at a time, with the set values at either
    // end, on a run's edges and inside one.
    for (width, set) in
        [(100, &[0][..]), (100, &[99]), (64, &[31, 32]), (97, &[5, 96 + 97]), (65, &[64 + 65 * 2])]
    {
        let mask: Vec<bool> = (0..width * 3).map(|index| set.contains(&index)).collect();
        let (columns, rows) = (set.iter().map(|i| i % width), set.iter().map(|i| i / width));
        let expected = Bounds {
            x0: columns.clone().min().unwrap() as u32,
            y0: rows.clone().min().unwrap() as u32,
            x1: columns.max().unwrap() as u32 + 1,
            y1: rows.max().unwrap() as u32 + 1,
        };
        assert_eq!(Bounds::of(&mask, width as u32), Some(expected), "width {width}, set {set:?}");
    }
    assert_eq!(Bounds::of(&[false; 300], 100), None);
}

#[test]
fn render_all_gives_the_frames_render_gives_one_by_one() {
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let mesh = quad();
    let lit = lecture_values();
    let mut dim = lecture_values();
    dim.insert("light_diffuse".to_owned(), vec![0.2, 0.1, 0.05, 1.0]);
    let renderer = renderer();
    for samples in [1, 4] {
        let options = PipelineOptions { samples, ..PipelineOptions::default() };
        let pipeline = renderer.pipeline(&program, &options).expect("pipeline");
        // Different uniforms per scene (each scene has its own), and a size change in the
        // middle (one submission per size).
        let inputs = [
            input(&mesh, &lit, 64),
            input(&mesh, &dim, 64),
            input(&mesh, &lit, 32),
            input(&mesh, &dim, 64),
        ];
        let batch = renderer.render_all(&pipeline, &inputs).expect("render_all");
        assert_eq!(batch.len(), inputs.len());
        for (index, (frame, input)) in batch.iter().zip(&inputs).enumerate() {
            let alone = renderer.render(&pipeline, input).expect("render");
            assert!(
                frame == &alone,
                "scene {index} with {samples} sample(s) differs from its own render"
            );
        }
        assert_ne!(batch[0].rgba8, batch[1].rgba8, "the second scene's uniforms reached it");
        assert!(renderer.render_all(&pipeline, &[]).expect("nothing to draw").is_empty());
    }
}

#[test]
fn the_cpu_backend_draws_the_same_frames_on_any_number_of_threads() {
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let mesh = quad();
    let lit = lecture_values();
    let mut dim = lecture_values();
    dim.insert("light_diffuse".to_owned(), vec![0.2, 0.1, 0.05, 1.0]);
    let inputs = [
        input(&mesh, &lit, 64),
        input(&mesh, &dim, 64),
        input(&mesh, &lit, 32),
        input(&mesh, &dim, 48),
        input(&mesh, &lit, 16),
    ];
    let mut renderer = Renderer::with_backend(shadegrade::render::BackendChoice::Cpu)
        .expect("the CPU backend needs no driver");
    let pipeline = renderer.pipeline(&program, &PipelineOptions::default()).expect("pipeline");
    renderer.set_threads(1);
    let alone = renderer.render_all(&pipeline, &inputs).expect("one thread draws");
    for threads in [2, 3, 8] {
        renderer.set_threads(threads);
        let together = renderer.render_all(&pipeline, &inputs).expect("threads draw");
        assert!(together == alone, "{threads} threads drew other frames than one");
    }
    assert_ne!(alone[0].rgba8, alone[1].rgba8, "each scene's uniforms reached its thread");
    // The first scene that cannot be drawn is the error, however many threads draw.
    let too_big = input(&mesh, &lit, shadegrade::scene::MAX_RESOLUTION + 1);
    let with_error = [input(&mesh, &lit, 8), too_big, input(&mesh, &dim, 8)];
    let error = renderer.render_all(&pipeline, &with_error).expect_err("a scene too big");
    renderer.set_threads(1);
    let alone_error = renderer.render_all(&pipeline, &with_error).expect_err("a scene too big");
    assert_eq!(error.to_string(), alone_error.to_string());
}

/// One scene is drawn in bands of rows on several threads: the same frame as on one, and
/// where only some rows' fragments run out of budget, the same error (the band that fails
/// gives way to drawing the scene on one thread, whose first error is the one in drawing
/// order).
#[test]
fn one_scene_in_bands_is_the_scene_drawn_on_one_thread() {
    let mesh = quad();
    let lit = lecture_values();
    let mut renderer = Renderer::with_backend(shadegrade::render::BackendChoice::Cpu)
        .expect("the CPU backend needs no driver");
    let seed = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let pipeline = renderer.pipeline(&seed, &PipelineOptions::default()).expect("pipeline");
    renderer.set_threads(1);
    let alone = renderer.render(&pipeline, &input(&mesh, &lit, 61)).expect("one thread draws");
    assert!(alone.bounds.is_some(), "the quad is drawn");
    for threads in [2, 3, 8, 61, 100] {
        renderer.set_threads(threads);
        let banded = renderer.render(&pipeline, &input(&mesh, &lit, 61)).expect("bands draw");
        assert!(banded == alone, "{threads} threads drew another frame than one");
    }

    let stuck = program("glsl/seed_diffuse.vert", "glsl/stuck_low.frag");
    let pipeline = renderer.pipeline(&stuck, &PipelineOptions::default()).expect("pipeline");
    renderer.set_threads(1);
    let alone = renderer.render(&pipeline, &input(&mesh, &lit, 64)).expect_err("a loop stops");
    assert!(
        matches!(alone, shadegrade::render::RenderError::Budget { .. }),
        "the loop is stopped by the budget: {alone}"
    );
    renderer.set_threads(2);
    let banded = renderer.render(&pipeline, &input(&mesh, &lit, 64)).expect_err("a loop stops");
    assert_eq!(banded.to_string(), alone.to_string());
}

/// The lecture's values with the quad moved out of the window: a draw without one fragment,
/// as a program whose transforms are multiplied in the wrong order draws the teapot.
fn moved_out_values() -> BTreeMap<String, Vec<f32>> {
    let mut values = lecture_values();
    let mut translate = diag4(1.0, 1.0, 1.0, 1.0);
    translate[12] = 10.0;
    values.insert("utranslate".to_owned(), translate);
    values
}

/// A scene that draws nothing after one that draws: the same pipeline, the same cached targets
/// and readback buffers, on Vulkan and on wgpu's GL backend, with and without the float image.
/// wgpu's GL backend clears a colour attachment by its position among those present but binds
/// it at its slot: with the float image left out (`[colour, none, coverage]`, as grading
/// renders) the coverage was never cleared and kept every earlier silhouette, so a program
/// that draws nothing was graded as drawing the teapot where the reference does (issue 10).
#[test]
fn a_frame_never_keeps_an_earlier_render_s_pixels_on_vulkan_or_gl() {
    let gl = Renderer::with_gpu_backends(&[wgpu::Backends::GL]).unwrap_or_else(|error| {
        panic!("this test also renders with wgpu's GL backend (llvmpipe through EGL): {error}")
    });
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let mesh = quad();
    let (shown, moved_out) = (lecture_values(), moved_out_values());
    for renderer in [renderer(), &gl] {
        for float_image in [false, true] {
            let what = format!("{}, float image {float_image}", renderer.description());
            let options = PipelineOptions { float_image, ..PipelineOptions::default() };
            let pipeline = renderer.pipeline(&program, &options).expect("pipeline");
            let drawn = renderer.render(&pipeline, &input(&mesh, &shown, 32)).expect("render");
            assert!(drawn.n_covered() > 0, "{what}: the quad is drawn");
            let inputs = [
                input(&mesh, &moved_out, 32),
                input(&mesh, &shown, 32),
                input(&mesh, &moved_out, 32),
            ];
            let frames = renderer.render_all(&pipeline, &inputs).expect("render_all");
            for index in [0, 2] {
                let frame = &frames[index];
                assert_eq!(frame.n_covered(), 0, "{what}: scene {index} draws nothing");
                assert_eq!(frame.bounds, None, "{what}: scene {index}");
                assert!(frame.rgba8.iter().all(|&byte| byte == 255), "{what}: scene {index}");
            }
            assert_eq!(frames[1].coverage, drawn.coverage, "{what}");
            assert_eq!(frames[1].rgba8, drawn.rgba8, "{what}");
        }
    }
}

/// Images the driver did not copy back are an error, never a frame: every pixel of a scene's
/// coverage image carries a nonce of that scene's render, so a readback buffer that still
/// holds an earlier render's image (or a fresh buffer's zeros) fails the render, and the next
/// render starts from fresh targets.
#[test]
fn images_that_were_not_copied_back_are_an_error_not_an_earlier_frame() {
    // A renderer of its own: the hook would reach the other tests' renders.
    let renderer = Renderer::new().unwrap_or_else(|error| {
        panic!("this test renders with wgpu and needs an adapter: {error}")
    });
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let options = PipelineOptions { float_image: false, ..PipelineOptions::default() };
    let pipeline = renderer.pipeline(&program, &options).expect("pipeline");
    let mesh = quad();
    let (shown, moved_out) = (lecture_values(), moved_out_values());
    let drawn = renderer.render(&pipeline, &input(&mesh, &shown, 32)).expect("render");
    assert!(drawn.n_covered() > 0);

    // The buffers hold the quad's images from the render before.
    renderer.lose_next_copies();
    let error = renderer.render(&pipeline, &input(&mesh, &moved_out, 32)).unwrap_err();
    assert!(matches!(error, RenderError::Gpu { .. }), "{error:?}");
    assert!(error.to_string().contains("not this render's"), "{error}");
    // Fresh targets after the failure: their buffers hold zeros, no nonce either.
    renderer.lose_next_copies();
    let inputs = [input(&mesh, &shown, 32), input(&mesh, &moved_out, 32)];
    let error = renderer.render_all(&pipeline, &inputs).unwrap_err();
    assert!(error.to_string().contains("not this render's"), "{error}");

    let frames = renderer.render_all(&pipeline, &inputs).expect("the next render is whole");
    assert!(frames[0] == drawn, "the quad's frame is as before");
    assert_eq!(frames[1].n_covered(), 0);
}

#[test]
fn the_adapter_is_named_with_its_backend() {
    let description = renderer().description();
    assert!(!description.trim().is_empty());
    assert!(
        description.contains(" via Vulkan") || description.contains(" via GL"),
        "{description}"
    );
}

#[test]
fn msaa_smooths_the_8_bit_image_only() {
    let program = program("render/depth.vert", "render/depth.frag");
    // One slanted triangle at z = -0.9 (shade 0.05) on white.
    let mesh = triangles_at(&[([-0.7, -0.6, 0.8, -0.3, -0.1, 0.75], -0.9)]);
    let values = BTreeMap::new();
    let single = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 80));
    let options = PipelineOptions { samples: 4, ..PipelineOptions::default() };
    let multi = render(&program, &options, &input(&mesh, &values, 80));
    let is_between = |frame: &Frame| {
        frame.rgba8.chunks(4).filter(|pixel| pixel[0] > 20 && pixel[0] < 240).count()
    };
    assert_eq!(
        is_between(&single),
        0,
        "without MSAA every pixel is the triangle or the background"
    );
    assert!(is_between(&multi) > 20, "the MSAA edges blend, got {}", is_between(&multi));
    // The float image and the coverage are single-sample in both.
    assert_eq!(single.coverage, multi.coverage);
    assert_eq!(single.color, multi.color);
    let (x, y) = ndc_pixel(&multi, 0.0, 0.0);
    assert_eq!(single.rgba8_at(x, y), multi.rgba8_at(x, y));
}

#[test]
fn attributes_are_bound_by_name_and_vec3_gets_xyz() {
    let program = program("render/attributes.vert", "render/depth.frag");
    let mesh = quad();
    let values = BTreeMap::new();
    let renderer = renderer();
    let pipeline = renderer.pipeline(&program, &PipelineOptions::default()).expect("pipeline");
    assert_eq!(pipeline.unbound_attributes(), ["aTexCoord"]);
    let sources: Vec<_> =
        pipeline.attributes().iter().map(|a| (a.name.as_str(), a.source)).collect();
    assert!(sources.contains(&("aNormal", AttributeSource::Normal)), "{sources:?}");
    assert!(sources.contains(&("aPosition", AttributeSource::Position)), "{sources:?}");
    let frame = renderer.render(&pipeline, &input(&mesh, &values, 40)).expect("render");
    // vec4(aNormal, 1) + vec4(aTexCoord = 0, 0, 0)
    assert_eq!(frame.color_at(20, 20), [0.0, 0.0, -1.0, 1.0]);

    // A rubric's mapping feeds the third attribute from the positions.
    let options = PipelineOptions {
        attributes: BTreeMap::from([("aTexCoord".to_owned(), AttributeSource::Position)]),
        ..PipelineOptions::default()
    };
    let pipeline = renderer.pipeline(&program, &options).expect("pipeline");
    assert!(pipeline.unbound_attributes().is_empty());
    let frame = renderer.render(&pipeline, &input(&mesh, &values, 40)).expect("render");
    let (x, y) = ndc_pixel(&frame, 0.5, 0.5);
    let (ndc_x, ndc_y) = pixel_ndc(&frame, x, y);
    let color = frame.color_at(x, y);
    let tolerance = float_tolerance();
    assert!(
        (f64::from(color[0]) - ndc_x).abs() < tolerance
            && (f64::from(color[1]) - ndc_y).abs() < tolerance,
        "{color:?}"
    );
}

#[test]
fn a_wrong_length_value_names_the_uniform() {
    let program = program("glsl/seed_diffuse.vert", "glsl/seed_diffuse.frag");
    let mut values = lecture_values();
    values.insert("light_position".to_owned(), vec![2.0, 2.0, -2.0]);
    let error = pack_uniforms(&program, &values).unwrap_err();
    assert!(
        matches!(&error, RenderError::UniformLength { name, expected: 4, given: 3, .. } if name == "light_position"),
        "{error:?}"
    );
    assert!(
        error.to_string().contains("`light_position` is `vec4`, which takes 4 numbers"),
        "{error}"
    );
}

fn f32_at(bytes: &[u8], offset: usize) -> f32 {
    f32::from_le_bytes(bytes[offset..offset + 4].try_into().unwrap())
}

fn u32_at(bytes: &[u8], offset: usize) -> u32 {
    u32::from_le_bytes(bytes[offset..offset + 4].try_into().unwrap())
}

#[test]
fn std140_packing_of_every_kind_of_uniform() {
    // Offsets as reflected (tests/snapshots/tests__glsl__layouts@layouts.vert.snap).
    let program = program("glsl/layouts.vert", "glsl/layouts.frag");
    let numbers =
        |from: usize, count: usize| (from..from + count).map(|n| n as f32).collect::<Vec<_>>();
    let values = BTreeMap::from([
        ("f".to_owned(), numbers(1, 1)),
        ("v3".to_owned(), numbers(2, 3)),
        ("g".to_owned(), numbers(5, 1)),
        ("v2".to_owned(), numbers(6, 2)),
        ("arr".to_owned(), numbers(8, 3)),
        ("v4s".to_owned(), numbers(20, 8)),
        ("m3".to_owned(), numbers(11, 9)),
        ("light".to_owned(), numbers(30, 8)),
        ("transform.mvp".to_owned(), numbers(40, 16)),
    ]);
    let packed = pack_uniforms(&program, &values).expect("packs");
    assert!(packed.unset.is_empty() && packed.unused.is_empty(), "{packed:?}");
    let bindings: Vec<u32> = packed.buffers.iter().map(|(binding, _)| *binding).collect();
    assert_eq!(bindings, [0, 2]);
    let block = &packed.buffers[0].1;
    assert_eq!(block.len() % 16, 0);
    let expect =
        |offset: usize, value: f32| assert_eq!(f32_at(block, offset), value, "at byte {offset}");
    expect(0, 1.0);
    // vec3 is 12 bytes at a 16-byte boundary, and a float fits after it.
    expect(16, 2.0);
    expect(20, 3.0);
    expect(24, 4.0);
    expect(28, 5.0);
    expect(32, 6.0);
    expect(36, 7.0);
    // float[3]: a 16-byte stride.
    expect(48, 8.0);
    expect(52, 0.0);
    expect(64, 9.0);
    expect(80, 10.0);
    expect(96, 20.0);
    expect(124, 27.0);
    // mat3: three columns of three, each at a 16-byte stride.
    for column in 0..3 {
        for row in 0..3 {
            expect(128 + 16 * column + 4 * row, (11 + 3 * column + row) as f32);
        }
        expect(128 + 16 * column + 12, 0.0);
    }
    // struct Light { vec4 position; vec3 color; float intensity; }
    expect(176, 30.0);
    expect(192, 34.0);
    expect(204, 37.0);
    let named = &packed.buffers[1].1;
    assert_eq!(f32_at(named, 0), 40.0);
    assert_eq!(f32_at(named, 60), 55.0);
}

#[test]
fn bool_int_and_initializers_are_packed_as_gl_has_them() {
    let program = program("render/uniforms.vert", "render/depth.frag");
    let offset = |name: &str| {
        program
            .vertex
            .uniforms
            .iter()
            .find(|uniform| uniform.name == name)
            .map(|uniform| uniform.offset)
            .unwrap() as usize
    };
    let values = BTreeMap::from([
        ("lit".to_owned(), vec![1.0]),
        ("count".to_owned(), vec![3.0]),
        ("weights".to_owned(), vec![0.5, 0.25, 2.0]),
        ("not_declared".to_owned(), vec![1.0]),
    ]);
    let packed = pack_uniforms(&program, &values).expect("packs");
    assert_eq!(packed.unset, ["strength", "tint", "basis"]);
    assert_eq!(packed.initialized, ["strength", "tint", "basis"]);
    assert_eq!(packed.unused, ["not_declared"]);
    let block = &packed.buffers[0].1;
    assert_eq!(u32_at(block, offset("lit")), 1);
    assert_eq!(
        i32::from_le_bytes(block[offset("count")..offset("count") + 4].try_into().unwrap()),
        3
    );
    assert_eq!(f32_at(block, offset("strength")), 0.5);
    for component in 0..4 {
        assert_eq!(f32_at(block, offset("tint") + 4 * component), 0.25);
    }
    // mat3(2.0): 2 on the diagonal, columns 16 bytes apart.
    let basis = offset("basis");
    for column in 0..3 {
        for row in 0..3 {
            let expected = if column == row { 2.0 } else { 0.0 };
            assert_eq!(
                f32_at(block, basis + 16 * column + 4 * row),
                expected,
                "basis[{column}][{row}]"
            );
        }
    }
    assert_eq!(f32_at(block, offset("weights") + 32), 2.0);

    // And the GPU reads them: tint * strength * count * weights[2] + (basis * 1, 1).
    let mesh = quad();
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &values, 16));
    assert_eq!(frame.color_at(8, 8), [2.75, 2.75, 2.75, 1.75]);
    assert_eq!(frame.initialized_uniforms, ["strength", "tint", "basis"]);
}

#[test]
fn struct_array_and_macro_initializers_are_packed_as_gl_has_them() {
    // piglit's uniform-initializer tests: a struct, arrays and a `#define` in an initializer
    // were zero (initializer text beyond one literal or one constructor of literals), and so
    // was a uniform in the stage that declares it without the other stage's initializer.
    let program = program("render/uniforms.vert", "render/initializers.frag");
    let offset = |name: &str| {
        program
            .fragment
            .uniforms
            .iter()
            .find(|uniform| uniform.name == name)
            .map(|uniform| uniform.offset)
            .unwrap() as usize
    };
    let packed = pack_uniforms(&program, &BTreeMap::new()).expect("packs");
    assert_eq!(packed.initialized, ["strength", "tint", "basis", "s", "pair", "data"]);
    let block = &packed.buffers.iter().find(|(binding, _)| *binding == 1).unwrap().1;
    // S under std140: i at 0, f at 4, v[0] at 16, v[1] at 32.
    let s = offset("s");
    assert_eq!(i32::from_le_bytes(block[s..s + 4].try_into().unwrap()), 9);
    assert_eq!(f32_at(block, s + 4), 33.3);
    for (component, expected) in [1.0, 2.0, 3.0, 4.0, 9.0, 8.0, 7.0, 6.0].into_iter().enumerate() {
        assert_eq!(f32_at(block, s + 16 + 4 * component), expected, "s.v component {component}");
    }
    let tint = offset("tint");
    for component in 0..4 {
        assert_eq!(f32_at(block, tint + 4 * component), 0.25, "tint, from the vertex stage");
    }
    // Arrays of vec2 and float: 16 bytes apart.
    let pair = offset("pair");
    assert_eq!([f32_at(block, pair + 16), f32_at(block, pair + 20)], [-2.0, 0.5]);
    let data = offset("data");
    let big = 3.402_823_5e38_f32;
    assert_eq!(
        [f32_at(block, data), f32_at(block, data + 16), f32_at(block, data + 32)],
        [1.0, -big, big]
    );
}

#[test]
fn attribute_names_the_course_programs_use() {
    for name in [
        "aPosition",
        "vPosition",
        "position",
        "aPos",
        "gl_Vertex",
        "inPosition",
        "a_pos",
        "aVertex",
    ] {
        assert_eq!(attribute_source(name), AttributeSource::Position, "{name}");
    }
    for name in ["aNormal", "gl_Normal", "vertexNormal", "in_Normal", "norm"] {
        assert_eq!(attribute_source(name), AttributeSource::Normal, "{name}");
    }
    for name in ["aTexCoord", "aColor", "uv"] {
        assert_eq!(attribute_source(name), AttributeSource::Unfed, "{name}");
    }
}

#[test]
fn a_pipeline_wgpu_refuses_is_an_error_not_a_panic() {
    let mut program = program("render/depth.vert", "render/depth.frag");
    // A fragment input no vertex output feeds: naga validates each stage alone and takes it;
    // wgpu's pipeline validation refuses it.
    let (module, _) = program.fragment.module.as_mut().unwrap();
    for argument in &mut module.entry_points[0].function.arguments {
        if let Some(naga::Binding::Location { location, .. }) = &mut argument.binding {
            *location = 7;
        }
    }
    let error = renderer().pipeline(&program, &PipelineOptions::default()).unwrap_err();
    assert!(matches!(error, RenderError::Shader { .. }), "{error:?}");
    assert!(error.to_string().contains("not provided by the earlier stage"), "{error}");
    // The renderer still works afterwards.
    let program = self::program("render/depth.vert", "render/depth.frag");
    let mesh = quad();
    let frame = render(&program, &PipelineOptions::default(), &input(&mesh, &BTreeMap::new(), 8));
    assert!(frame.covered(4, 4));
}

#[test]
fn bad_input_is_an_error() {
    let program = program("render/depth.vert", "render/depth.frag");
    let renderer = renderer();
    let error = renderer
        .pipeline(&program, &PipelineOptions { samples: 2, ..PipelineOptions::default() })
        .unwrap_err();
    assert!(matches!(error, RenderError::Samples(2)), "{error:?}");
    let pipeline = renderer.pipeline(&program, &PipelineOptions::default()).expect("pipeline");
    let mut mesh = quad();
    mesh.triangles.push([0, 1, 4]);
    let values = BTreeMap::new();
    let error = renderer.render(&pipeline, &input(&mesh, &values, 8)).unwrap_err();
    assert!(error.to_string().contains("vertex 4, but there are only 4"), "{error}");
    let mesh = quad();
    let error = renderer.render(&pipeline, &input(&mesh, &values, 0)).unwrap_err();
    assert!(matches!(error, RenderError::Resolution { width: 0, .. }), "{error:?}");
    // An empty mesh is the background alone.
    let empty = TestMesh { positions: Vec::new(), normals: Vec::new(), triangles: Vec::new() };
    let frame = renderer.render(&pipeline, &input(&empty, &values, 8)).expect("render");
    assert_eq!(frame.n_covered(), 0);
    assert!(frame.rgba8.iter().all(|&byte| byte == 255));
}

#[test]
fn one_renderer_serves_every_thread() {
    fn shared<T: Send + Sync>() {}
    shared::<Renderer>();
    shared::<shadegrade::render::Pipeline>();
}

/// `fragment` drawn on the CPU backend with a float image twice: with its line `// DISCARD`
/// left a comment, through the paths for a stage that cannot discard (lanes, or a
/// pass-through); then with `discard` there (a `discard` that never happens), through the
/// one-fragment path.
fn cpu_frames_with_and_without_discard(
    vertex: &str,
    fragment: &str,
    discard: &str,
    input: &RenderInput<'_>,
) -> [Frame; 2] {
    let cpu = Renderer::with_backend(shadegrade::render::BackendChoice::Cpu).expect("no driver");
    let options = PipelineOptions { float_image: true, ..PipelineOptions::default() };
    ["", discard].map(|discard| {
        let fragment = fragment.replace("// DISCARD", discard);
        let submission = shadegrade::reference::from_shaders("paths", vertex, &fragment);
        let program = glsl::compile_program(&submission, 0, 1);
        assert!(
            program.linked(),
            "{}",
            shadegrade::diag::render(&program.diagnostics, &submission.files, false)
        );
        let pipeline = cpu.pipeline(&program, &options).expect("the CPU backend takes it");
        cpu.render(&pipeline, input).expect("renders")
    })
}

/// A frame's float colours as bits, so that NaNs compare.
fn float_bits(frame: &Frame) -> Vec<[u32; 4]> {
    frame.color.iter().map(|colour| colour.map(f32::to_bits)).collect()
}

/// Varyings of every interpolation, `gl_FragCoord`, `gl_FrontFacing` and a flat `int`, in a
/// fragment shader with a perspective `w`: the CPU backend's lanes (a stage that cannot
/// discard, whose inputs are set a run of fragments at a time) give the bits its one-fragment
/// path (the same shader with a `discard` that never happens) gives, in the 8-bit and the
/// float image.
#[test]
fn the_cpu_backends_lanes_get_the_inputs_one_fragment_at_a_time_gets() {
    const VERTEX: &str = "#version 330
in vec4 aPosition;
in vec4 aNormal;
uniform mat4 uscale;
uniform mat4 utranslate;
out vec3 vNormal;
flat out vec4 vFlat;
noperspective out vec2 vScreen;
out float vDepth;
flat out int vIndex;
void main() {
    vec4 p = uscale * utranslate * aPosition;
    // A perspective w, so that smooth and noperspective varyings differ.
    gl_Position = vec4(p.xyz, 1.0 + 0.4 * p.z);
    vNormal = aNormal.xyz;
    vFlat = vec4(aNormal.xyz * 0.5 + 0.5, 1.0);
    vScreen = p.xy;
    vDepth = p.z;
    vIndex = int(floor(aPosition.x * 10.0));
}
";
    const FRAGMENT: &str = "#version 330
in vec3 vNormal;
flat in vec4 vFlat;
noperspective in vec2 vScreen;
in float vDepth;
flat in int vIndex;
out vec4 fragColor;
void main() {
    // DISCARD
    float facing = gl_FrontFacing ? 1.0 : 0.25;
    vec3 c = abs(normalize(vNormal)) * facing + 0.25 * vFlat.rgb + vec3(vScreen, vDepth) * 0.1;
    c.g += fract(gl_FragCoord.x / 7.0) * 0.1 + fract(gl_FragCoord.y / 5.0) * 0.1;
    c.b += gl_FragCoord.z * 0.1 + gl_FragCoord.w * 0.05 + float(vIndex % 7) * 0.02;
    fragColor = vec4(c, 1.0);
}
";
    let scene = shadegrade::scene::rubric::Rubric::builtin().scenes.into_iter().next().unwrap();
    let mesh = scene.load_model().expect("the built-in teapot");
    let uniforms: BTreeMap<String, Vec<f32>> = scene
        .uniforms_for(&mesh)
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|v| v as f32).collect()))
        .collect();
    let input = RenderInput {
        mesh: (&mesh).into(),
        uniforms: &uniforms,
        resolution: [200, 200],
        background: [0.0, 0.0, 0.0, 1.0],
    };
    let [lanes, one] = &cpu_frames_with_and_without_discard(
        VERTEX,
        FRAGMENT,
        "if (vDepth > 1e30) discard;",
        &input,
    );
    let covered = one.coverage.iter().filter(|&&covered| covered).count();
    assert!(covered > 5000, "the teapot covers {covered} pixels");
    assert_eq!(lanes.coverage, one.coverage);
    let differing = (0..lanes.rgba8.len() / 4)
        .filter(|&i| lanes.rgba8[i * 4..i * 4 + 4] != one.rgba8[i * 4..i * 4 + 4])
        .count();
    assert_eq!(differing, 0, "pixels whose 8-bit colour differs");
    assert!(float_bits(lanes) == float_bits(one), "the float images differ");
}

/// A colour computed from uniforms alone is computed once, when the invocation is set up, and
/// then drawn as a constant (the pass-through path): the same 8-bit colour, non-finite flags
/// and float colour as the interpreter gives every fragment (the same shader with a `discard`
/// that never happens), an infinity and a NaN among the channels.
#[test]
fn a_colour_from_uniforms_alone_is_drawn_as_the_interpreter_draws_it() {
    const VERTEX: &str = "#version 330
in vec4 aPosition;
void main() { gl_Position = vec4(aPosition.xy * 0.8, 0.0, 1.0); }
";
    const FRAGMENT: &str = "#version 330
uniform vec4 tint;
out vec4 fragColor;
void main() {
    // DISCARD
    fragColor = vec4(tint.x / tint.y, tint.y * (tint.x / tint.y), tint.z * 0.5, tint.w);
}
";
    let mesh = quad();
    let uniforms: BTreeMap<String, Vec<f32>> =
        [("tint".to_string(), vec![1.0, 0.0, 0.7, 0.25])].into_iter().collect();
    let discard = "if (gl_FragCoord.x < -1.0) discard;";
    let [constant, interpreted] = &cpu_frames_with_and_without_discard(
        VERTEX,
        FRAGMENT,
        discard,
        &input(&mesh, &uniforms, 16),
    );
    assert!(interpreted.non_finite.iter().any(|&flag| flag), "1 / 0 is infinite");
    assert_eq!(constant.coverage, interpreted.coverage);
    assert_eq!(constant.rgba8, interpreted.rgba8);
    assert_eq!(constant.non_finite, interpreted.non_finite);
    assert!(float_bits(constant) == float_bits(interpreted), "the float images differ");
}
