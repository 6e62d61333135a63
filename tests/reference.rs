//! The two forms of the reference agree: the lecture's shaders rendered by wgpu in f32 (the
//! same path a student's shaders take) and the same model computed on the CPU in f64 by
//! `phong`'s own rasterizer. Also, as property tests over random valid scenes.
//!
//! How far they may differ, and why: both rasterize with GL's rules (pixel centres, top-left
//! fill) and both snap vertices to 1/256 pixel, each with its own rounding, so a pixel exactly
//! on a silhouette may go either way; inside
//! the model the colours differ only by f32 rounding, which can move a value across one 8-bit
//! step. So: away from silhouettes (one pixel) at most one 8-bit step except where two surfaces
//! tie in depth (at most 0.2% of the pixels), FLIP mean under 0.005
//! (measured at most 0.0020, on diffuse_ambient_3: one-step differences spread over many
//! pixels where a value falls near an 8-bit rounding tie), and coverage differing on under 0.5%
//! of the model's pixels (measured 0). Set on lavapipe, Mesa 22.3.6. Each case also asserts how
//! many pixels the model covers (exactly, for the rubric's scenes), so that two renderers that
//! both draw nothing cannot agree.

use std::collections::BTreeMap;

use proptest::prelude::*;
use shadegrade::phong::{self, Interpolation, Lighting, Transform};
use shadegrade::render::{PipelineOptions, RenderInput, Renderer};
use shadegrade::scene::rubric::Rubric;
use shadegrade::{compare, glsl, intake, model};

const MAX_INTERIOR_STEP: u8 = 1;
const MAX_FLIP_MEAN: f64 = 0.005;
const MAX_COVERAGE_MISMATCH: f64 = 0.005;
/// Pixels where two surfaces are at nearly the same depth (the lid's rim over the body) may show
/// either surface: f32 and f64 break the depth tie differently. At most this fraction of the
/// covered pixels may differ by more than one step. Measured: 0 on every rubric scene; 3 pixels
/// of about 3000 (0.1%) in the random scene kept below as a regression case.
const MAX_DEPTH_TIE_FRACTION: f64 = 0.002;

struct Gpu {
    renderer: Renderer,
    pipeline: shadegrade::render::Pipeline,
}

fn gpu() -> &'static Gpu {
    static GPU: std::sync::OnceLock<Gpu> = std::sync::OnceLock::new();
    GPU.get_or_init(|| {
        let renderer = Renderer::new().unwrap_or_else(|error| panic!("no wgpu adapter: {error}"));
        let submission = shadegrade::reference::submission();
        let pair = intake::pick_pair(&submission, None, None).unwrap();
        let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
        let pipeline = renderer.pipeline(&program, &PipelineOptions::default()).unwrap();
        Gpu { renderer, pipeline }
    })
}

struct Agreement {
    difference: compare::Difference,
    coverage_mismatch: f64,
    /// Covered pixels away from silhouettes that differ by more than one step, as a fraction.
    over_one_step: f64,
    /// Pixels the model covers: on the GPU, and in the CPU reference.
    covered: usize,
    covered_cpu: usize,
}

/// The fraction of covered pixels, away from `edges`, where the two images differ by more than
/// one step in some channel.
fn over_one_step(frame: &shadegrade::render::Frame, cpu_rgba8: &[u8], edges: &[bool]) -> f64 {
    let covered = frame.coverage.iter().filter(|&&c| c).count().max(1);
    let over = (0..frame.coverage.len())
        .filter(|&i| frame.coverage[i] && !edges[i])
        .filter(|&i| {
            (0..3)
                .any(|c| frame.rgba8[i * 4 + c].abs_diff(cpu_rgba8[i * 4 + c]) > MAX_INTERIOR_STEP)
        })
        .count();
    over as f64 / covered as f64
}

fn agreement(
    mesh: &model::Mesh,
    uniforms: &BTreeMap<String, Vec<f64>>,
    resolution: [u32; 2],
) -> Agreement {
    let background = [1.0, 1.0, 1.0, 1.0];
    let values: BTreeMap<String, Vec<f32>> = uniforms
        .iter()
        .map(|(name, values)| (name.clone(), values.iter().map(|&v| v as f32).collect()))
        .collect();
    let gpu = gpu();
    let frame = gpu
        .renderer
        .render(
            &gpu.pipeline,
            &RenderInput {
                mesh: mesh.into(),
                uniforms: &values,
                resolution,
                background: background.map(|v| v as f32),
            },
        )
        .unwrap();
    let cpu = phong::render_reference(
        &mesh.positions,
        &mesh.normals,
        &mesh.triangles,
        &Lighting::from_uniforms(uniforms),
        &Transform::from_uniforms(uniforms),
        resolution,
        background,
        Interpolation::PerVertex,
    )
    .expect("a defined scene");
    let cpu_rgba8 = cpu.to_rgba8();
    let edges =
        compare::edge_mask(&[&frame.coverage, &cpu.coverage], resolution[0], resolution[1], 1);
    let difference =
        compare::difference(&cpu_rgba8, &frame.rgba8, resolution[0], resolution[1], &edges);
    let covered = frame.n_covered();
    let mismatched = frame.coverage.iter().zip(&cpu.coverage).filter(|(a, b)| a != b).count();
    Agreement {
        difference,
        coverage_mismatch: mismatched as f64 / covered.max(1) as f64,
        over_one_step: over_one_step(&frame, &cpu_rgba8, &edges),
        covered,
        covered_cpu: cpu.coverage.iter().filter(|&&c| c).count(),
    }
}

/// Asserts the agreement, and that the CPU reference covers `covered` pixels (at least that
/// many for random scenes, exactly for the rubric's): two renderers drawing nothing would
/// agree on everything else.
fn assert_agrees(name: &str, agreement: &Agreement, covered: std::ops::RangeInclusive<usize>) {
    assert!(
        covered.contains(&agreement.covered_cpu) && agreement.covered > 0,
        "{name}: the CPU reference covers {} pixels (expected {covered:?}), the GPU {}",
        agreement.covered_cpu,
        agreement.covered
    );
    let difference = &agreement.difference;
    assert!(
        agreement.over_one_step <= MAX_DEPTH_TIE_FRACTION
            && difference.flip_mean < MAX_FLIP_MEAN
            && agreement.coverage_mismatch < MAX_COVERAGE_MISMATCH,
        "{name}: GPU and CPU reference differ: {difference:?}, coverage mismatch {:.4}",
        agreement.coverage_mismatch
    );
}

#[test]
fn gpu_and_cpu_references_agree_on_every_rubric_scene() {
    let rubric = Rubric::builtin();
    let mut table = String::from(
        "scene | FLIP mean | max step away from edges | max step | coverage mismatch\n",
    );
    for scene in &rubric.scenes {
        let mesh = scene.load_model().unwrap();
        let result = agreement(&mesh, &scene.uniforms_for(&mesh), scene.resolution);
        table.push_str(&format!(
            "{} | {:.5} | {} | {} | {:.4}\n",
            scene.name,
            result.difference.flip_mean,
            result.difference.max_channel_interior,
            result.difference.max_channel,
            result.coverage_mismatch
        ));
        // Measured (both renderers): the fitted scenes 53232 pixels, off_center 19767 and
        // nonuniform_scale 19743.
        let covered = match scene.name.as_str() {
            "off_center" => 19767,
            "nonuniform_scale" => 19743,
            _ => 53232,
        };
        assert_agrees(&scene.name, &result, covered..=covered);
    }
    eprintln!("{table}");
}

#[test]
fn the_comparison_fails_when_one_side_is_wrong() {
    // After the tolerances: the CPU reference with the light moved must not pass as the GPU one.
    let rubric = Rubric::builtin();
    let scene = rubric.scene("diffuse_ambient_1").unwrap();
    let mesh = scene.load_model().unwrap();
    let uniforms = scene.uniforms_for(&mesh);
    let mut moved = uniforms.clone();
    moved.insert("light_position".into(), vec![2.1, 2.0, -2.0, 1.0]);
    let gpu = gpu();
    let values: BTreeMap<String, Vec<f32>> = uniforms
        .iter()
        .map(|(name, values)| (name.clone(), values.iter().map(|&v| v as f32).collect()))
        .collect();
    let frame = gpu
        .renderer
        .render(
            &gpu.pipeline,
            &RenderInput {
                mesh: (&mesh).into(),
                uniforms: &values,
                resolution: [500, 500],
                background: [1.0; 4],
            },
        )
        .unwrap();
    let cpu = phong::render_reference(
        &mesh.positions,
        &mesh.normals,
        &mesh.triangles,
        &Lighting::from_uniforms(&moved),
        &Transform::from_uniforms(&moved),
        [500, 500],
        [1.0; 4],
        Interpolation::PerVertex,
    )
    .unwrap();
    let edges = compare::edge_mask(&[&frame.coverage, &cpu.coverage], 500, 500, 1);
    let difference = compare::difference(&cpu.to_rgba8(), &frame.rgba8, 500, 500, &edges);
    assert!(difference.max_channel_interior > MAX_INTERIOR_STEP, "{difference:?}");
    // ...and over far more pixels than a depth tie could explain.
    let over = over_one_step(&frame, &cpu.to_rgba8(), &edges);
    assert!(over > MAX_DEPTH_TIE_FRACTION, "{over}");
}

/// A column-major 4x4 with `diagonal` on the diagonal and `translation` in the last column.
fn matrix(diagonal: [f64; 3], translation: [f64; 3]) -> Vec<f64> {
    let mut m = vec![0.0; 16];
    m[0] = diagonal[0];
    m[5] = diagonal[1];
    m[10] = diagonal[2];
    m[15] = 1.0;
    m[12] = translation[0];
    m[13] = translation[1];
    m[14] = translation[2];
    m
}

proptest! {
    // Each case renders twice at 128x128; a few dozen cover the space without slowing CI. The
    // seed is fixed so that every run checks the same scenes (a test must not pass or fail by
    // chance). A fresh seed once found a depth tie between lid and body that broke the old
    // one-step bound; it is kept as a regression case below.
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_0022),
        ..ProptestConfig::default()
    })]

    /// Random valid scenes: scale (uniform or not), placement, light, colours and attenuation.
    #[test]
    fn gpu_and_cpu_references_agree_on_random_valid_scenes(
        scale in 0.003f64..0.01,
        stretch in prop::array::uniform3(0.6f64..1.4),
        offset in prop::array::uniform3(-20.0f64..20.0),
        light in prop::array::uniform3(-3.0f64..3.0),
        ambient in prop::array::uniform3(0.0f64..0.5),
        diffuse in prop::array::uniform3(0.0f64..1.5),
        material in prop::array::uniform3(0.2f64..1.0),
        att in (0.2f64..2.0, 0.0f64..1.0, 0.0f64..1.0),
    ) {
        let mesh = model::builtin_teapot();
        let mut uniforms = BTreeMap::new();
        uniforms.insert("uscale".to_owned(), matrix([scale * stretch[0], scale * stretch[1], scale * stretch[2]], [0.0; 3]));
        uniforms.insert("utranslate".to_owned(), matrix([1.0; 3], offset));
        uniforms.insert("light_position".to_owned(), vec![light[0], light[1], light[2].min(-1.0), 1.0]);
        uniforms.insert("light_ambient".to_owned(), vec![ambient[0], ambient[1], ambient[2], 1.0]);
        uniforms.insert("light_diffuse".to_owned(), vec![diffuse[0], diffuse[1], diffuse[2], 1.0]);
        uniforms.insert("light_att".to_owned(), vec![att.0, att.1, att.2, 1.0]);
        uniforms.insert("material_ambient".to_owned(), vec![material[0], material[1], material[2], 1.0]);
        uniforms.insert("material_diffuse".to_owned(), vec![material[2], material[0], material[1], 1.0]);
        let result = agreement(&mesh, &uniforms, [128, 128]);
        // The smallest of the 24 covers 296 pixels of 128 x 128.
        assert_agrees("random scene", &result, 200..=128 * 128);
    }
}

/// The random scene that once failed: a strong non-uniform stretch and the light close in
/// front. Three pixels where the lid meets the body tie in depth and differ by 40 steps; the
/// rest agrees within one step.
#[test]
fn a_depth_tie_found_by_the_property_test_stays_within_the_bound() {
    let mesh = model::builtin_teapot();
    let scale = 0.008570703762244001;
    let stretch = [0.6330718189003085, 1.3859243751275079, 0.6];
    let mut uniforms = BTreeMap::new();
    uniforms.insert(
        "uscale".to_owned(),
        matrix([scale * stretch[0], scale * stretch[1], scale * stretch[2]], [0.0; 3]),
    );
    uniforms.insert(
        "utranslate".to_owned(),
        matrix([1.0; 3], [-10.423791431049699, 7.93992850529117, 0.0]),
    );
    uniforms.insert("light_position".to_owned(), vec![0.0, 0.0, -1.0, 1.0]);
    uniforms.insert("light_ambient".to_owned(), vec![0.0, 0.0, 0.0, 1.0]);
    uniforms.insert("light_diffuse".to_owned(), vec![0.0, 0.0, 1.4440038225866267, 1.0]);
    uniforms.insert("light_att".to_owned(), vec![0.2, 0.0, 0.0, 1.0]);
    uniforms.insert("material_ambient".to_owned(), vec![0.2, 0.2, 0.2, 1.0]);
    uniforms.insert("material_diffuse".to_owned(), vec![0.2, 0.2, 0.2, 1.0]);
    let result = agreement(&mesh, &uniforms, [128, 128]);
    assert!(
        result.over_one_step > 0.0,
        "the tie is still there, so this case still tests the bound"
    );
    assert_agrees("depth tie", &result, 2321..=2321);
}
