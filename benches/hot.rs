//! Micro-benchmarks of grading's hot functions (criterion): FLIP and the plain difference at
//! 512 x 512, the f64 CPU reference rasterizer on the built-in teapot, naga compiling the
//! reference pair, one wgpu render of the teapot at 512 x 512 (skipped, saying why, when
//! there is no adapter), and the naga IR interpreter (`exec`): translating the lecture's
//! vertex shader and one invocation of it and of a pass-through fragment shader, in f32 and
//! f64. Measurements, not tests: CI only compiles them.
//!
//! `cargo bench --bench hot -- --quick`; the whole pipeline is measured by `shadegrade bench`
//! (`src/bench/`). With `SHADEGRADE_BENCH_REPORT=DIR` set, this binary instead runs that whole
//! bench (`bench::run` over `submissions/`, in the release build `cargo bench` makes) and
//! writes `DIR/bench.txt`, `DIR/bench.json` and `DIR/bench.svg`; `SHADEGRADE_BENCH_SMALL=1`
//! picks the small setting.

use std::collections::BTreeMap;
use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use shadegrade::phong::{self, Interpolation, Lighting, Transform};
use shadegrade::render::{PipelineOptions, RenderInput, Renderer};
use shadegrade::scene::rubric::Rubric;
use shadegrade::{compare, glsl, intake, reference};

const SIDE: u32 = 512;

/// The rubric's first scene on the built-in teapot: its uniforms with fit applied.
fn scene() -> (shadegrade::scene::Scene, shadegrade::model::Mesh, BTreeMap<String, Vec<f64>>) {
    let scene = Rubric::builtin().scenes.into_iter().next().expect("a rubric has scenes");
    let mesh = scene.load_model().expect("the built-in teapot loads");
    let uniforms = scene.uniforms_for(&mesh);
    (scene, mesh, uniforms)
}

/// A scene's uniform values as the renderers take them.
fn f32_uniforms(uniforms: BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Vec<f32>> {
    uniforms
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|v| v as f32).collect()))
        .collect()
}

fn reference_image(interpolation: Interpolation) -> phong::ReferenceImage {
    let (scene, mesh, uniforms) = scene();
    phong::render_reference(
        &mesh.positions,
        &mesh.normals,
        &mesh.triangles,
        &Lighting::from_uniforms(&uniforms),
        &Transform::from_uniforms(&uniforms),
        [SIDE, SIDE],
        scene.background,
        interpolation,
    )
    .expect("the rubric's scene is defined")
}

fn images(c: &mut Criterion) {
    // Two different images of one scene, as a student's and the reference's are.
    let per_vertex = reference_image(Interpolation::PerVertex);
    let per_fragment = reference_image(Interpolation::PerFragment);
    let (a, b) = (per_vertex.to_rgba8(), per_fragment.to_rgba8());
    let edges = compare::edge_mask(&[&per_vertex.coverage, &per_fragment.coverage], SIDE, SIDE, 1);
    let mut group = c.benchmark_group("images 512x512");
    group.sample_size(10);
    group.bench_function("flip_map", |bench| {
        bench.iter(|| compare::flip_map(black_box(&a), black_box(&b), SIDE, SIDE))
    });
    // The same map from NVIDIA's C++ FLIP (nv-flip), which compare::flip replaced: the ratio
    // of the two is what the port bought (tests/compare.rs checks the maps are the same).
    group.bench_function("flip_map (nv-flip, C++)", |bench| {
        let rgb = |image: &[u8]| -> Vec<u8> {
            image.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2]]).collect()
        };
        let (a, b) = (rgb(&a), rgb(&b));
        bench.iter(|| {
            let reference = nv_flip::FlipImageRgb8::with_data(SIDE, SIDE, black_box(&a));
            let test = nv_flip::FlipImageRgb8::with_data(SIDE, SIDE, black_box(&b));
            nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
        })
    });
    group.bench_function("difference (FLIP included)", |bench| {
        bench.iter(|| compare::difference(black_box(&a), black_box(&b), SIDE, SIDE, &edges))
    });
    group.bench_function("difference_heat_map (fast)", |bench| {
        bench.iter(|| compare::difference_heat_map(black_box(&a), black_box(&b)))
    });
    group.bench_function("flip_heat_map (standard's difference image)", |bench| {
        bench.iter(|| compare::flip_heat_map(black_box(&a), black_box(&b), SIDE, SIDE))
    });
    // What --out computes for a student's scene that does not match: FLIP over the models'
    // bounds, the reference's half filtered once for the class (not timed here).
    let bounds = shadegrade::render::Bounds::of(&per_vertex.coverage, SIDE);
    let filtered = bounds.map(|bounds| compare::FlipReference::new(&a, SIDE, SIDE, bounds));
    group.bench_function("flip_heat_map_within, reference filtered once (--out)", |bench| {
        bench.iter(|| {
            compare::flip_heat_map_within(
                black_box(&a),
                black_box(&b),
                SIDE,
                SIDE,
                bounds,
                filtered.as_ref(),
            )
        })
    });
    // One PNG of a scene image as the grader writes it (image's default PNG settings), and
    // with the fastest compression.
    group.bench_function("png encode (default)", |bench| {
        bench.iter(|| encode_png(black_box(&a), image::codecs::png::CompressionType::Default))
    });
    group.bench_function("png encode (fast)", |bench| {
        bench.iter(|| encode_png(black_box(&a), image::codecs::png::CompressionType::Fast))
    });
    group.bench_function("edge_mask", |bench| {
        bench.iter(|| {
            compare::edge_mask(&[&per_vertex.coverage, &per_fragment.coverage], SIDE, SIDE, 1)
        })
    });
    group.bench_function("render_reference (f64 CPU, per vertex)", |bench| {
        bench.iter(|| reference_image(black_box(Interpolation::PerVertex)))
    });
    group.finish();
}

fn encode_png(rgba: &[u8], compression: image::codecs::png::CompressionType) -> Vec<u8> {
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new_with_quality(
        &mut bytes,
        compression,
        image::codecs::png::FilterType::Adaptive,
    )
    .write_image(rgba, SIDE, SIDE, image::ExtendedColorType::Rgba8)
    .expect("a PNG encodes");
    bytes
}

fn compile(c: &mut Criterion) {
    let submission = reference::submission();
    let pair = intake::pick_pair(&submission, None, None).expect("the reference pair");
    c.bench_function("naga compile_program (reference pair)", |bench| {
        bench.iter(|| glsl::compile_program(black_box(&submission), pair.vertex, pair.fragment))
    });
}

fn render(c: &mut Criterion) {
    let renderer = match Renderer::new() {
        Ok(renderer) => renderer,
        Err(error) => {
            println!("wgpu render 512x512: skipped, no adapter: {error}");
            return;
        }
    };
    println!("wgpu adapter: {}", renderer.description());
    let submission = reference::submission();
    let pair = intake::pick_pair(&submission, None, None).expect("the reference pair");
    let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
    let (scene, mesh, uniforms) = scene();
    let uniforms = f32_uniforms(uniforms);
    let input = RenderInput {
        mesh: (&mesh).into(),
        uniforms: &uniforms,
        resolution: [SIDE, SIDE],
        background: scene.background.map(|value| value as f32),
    };
    let mut group = c.benchmark_group("wgpu render 512x512");
    group.sample_size(20);
    for samples in [1, 4] {
        let pipeline = renderer
            .pipeline(&program, &PipelineOptions { samples, ..PipelineOptions::default() })
            .expect("the reference's pipeline");
        // llvmpipe compiles the shaders at the first draw.
        renderer.render(&pipeline, &input).expect("the reference renders");
        group.bench_function(format!("teapot, {samples} sample(s)"), |bench| {
            bench.iter(|| renderer.render(&pipeline, black_box(&input)).expect("renders"))
        });
    }
    group.finish();
}

/// The interpreter per invocation: the lecture's vertex shader (about 15 000 runs per grade,
/// one per teapot vertex and scene) and the lecture's pass-through fragment shader (about 1.2
/// million, one per covered pixel).
fn interpreter(c: &mut Criterion) {
    use shadegrade::exec::{EntryPoint, Resources, RunOptions, Value};
    let submission = reference::submission();
    let program = glsl::compile_program(&submission, 0, 1);
    let (_, mesh, uniforms) = scene();
    let uniforms = f32_uniforms(uniforms);
    let packed = shadegrade::render::pack_uniforms(&program, &uniforms).expect("the scene packs");
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let vertex = EntryPoint::for_stage(&program.vertex).expect("the interpreter takes it");
    let fragment = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
    let options = RunOptions::default();
    let vertices: Vec<[Value; 2]> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(p, n)| {
            let (p, n) = (p.map(f64::from), n.map(f64::from));
            [Value::vec(&[p[0], p[1], p[2], 1.0]), Value::vec(&[n[0], n[1], n[2], 0.0])]
        })
        .collect();
    let mut group = c.benchmark_group("exec interpreter");
    group.bench_function("translate the lecture's vertex shader", |bench| {
        bench.iter(|| EntryPoint::for_stage(black_box(&program.vertex)).expect("translates"))
    });
    let mut single = vertex.invocation::<f32>(&resources, &options).expect("binds");
    let mut next = 0;
    group.bench_function("lecture vertex shader, one vertex, f32", |bench| {
        bench.iter(|| {
            next = (next + 1) % vertices.len();
            single.run(black_box(&vertices[next])).expect("runs").values.len()
        })
    });
    let mut double = vertex.invocation::<f64>(&resources, &options).expect("binds");
    group.bench_function("lecture vertex shader, one vertex, f64", |bench| {
        bench.iter(|| {
            next = (next + 1) % vertices.len();
            double.run(black_box(&vertices[next])).expect("runs").values.len()
        })
    });
    let mut pass_through = fragment.invocation::<f32>(&resources, &options).expect("binds");
    let color = [Value::vec(&[0.25, 0.5, 0.75, 1.0])];
    group.bench_function("pass-through fragment shader, one fragment, f32", |bench| {
        bench.iter(|| pass_through.run(black_box(&color)).expect("runs").values.len())
    });
    group.finish();
}

/// One scene at 512 x 512 on each backend as grading draws it, the lecture's per-vertex program
/// and the per-fragment reference: the CPU backend against wgpu (lavapipe here, a GPU elsewhere), the
/// first of the speed milestone's targets (per vertex no slower, per fragment within 3x).
fn backends(c: &mut Criterion) {
    use shadegrade::render::BackendChoice;
    let (scene, mesh, uniforms) = scene();
    let uniforms = f32_uniforms(uniforms);
    let input = RenderInput {
        mesh: (&mesh).into(),
        uniforms: &uniforms,
        resolution: [SIDE, SIDE],
        background: scene.background.map(|value| value as f32),
    };
    let mut group = c.benchmark_group("backends 512x512");
    group.sample_size(10);
    for choice in [BackendChoice::Cpu, BackendChoice::Gpu] {
        let renderer = match Renderer::with_backend(choice) {
            Ok(renderer) => renderer,
            Err(error) => {
                println!("backends: {choice:?} skipped: {error}");
                continue;
            }
        };
        for (name, submission) in [
            ("per vertex", reference::submission()),
            ("per fragment", reference::per_fragment_submission()),
        ] {
            let pair = intake::pick_pair(&submission, None, None).expect("the reference pair");
            let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
            // As grading draws a scene: no float image.
            let options = PipelineOptions { float_image: false, ..PipelineOptions::default() };
            let pipeline = renderer.pipeline(&program, &options).expect("the reference's pipeline");
            renderer.render(&pipeline, &input).expect("the reference renders");
            group.bench_function(format!("{choice:?}, {name}"), |bench| {
                bench.iter(|| renderer.render(&pipeline, black_box(&input)).expect("renders"))
            });
        }
    }
    group.finish();
}

criterion_group!(hot, images, compile, render, interpreter, backends);

/// The whole bench in this (release) build, written to `dir`.
fn full_report(dir: &std::path::Path) {
    let options = shadegrade::bench::BenchOptions {
        submissions: std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions"),
        small: std::env::var_os("SHADEGRADE_BENCH_SMALL").is_some(),
        worker_program: Some(env!("CARGO_BIN_EXE_shadegrade").into()),
        ..shadegrade::bench::BenchOptions::default()
    };
    let report = shadegrade::bench::run(&options).unwrap_or_else(|error| panic!("{error}"));
    let text = shadegrade::bench::to_text(&report);
    std::fs::create_dir_all(dir).expect("the report folder");
    std::fs::write(dir.join("bench.txt"), &text).expect("bench.txt");
    let json = serde_json::to_string_pretty(&report).expect("the report serializes");
    std::fs::write(dir.join("bench.json"), json).expect("bench.json");
    std::fs::write(dir.join("bench.svg"), shadegrade::bench::plot_svg(&report)).expect("bench.svg");
    print!("{text}");
}

fn main() {
    if let Some(dir) = std::env::var_os("SHADEGRADE_BENCH_REPORT") {
        full_report(std::path::Path::new(&dir));
        return;
    }
    hot();
    Criterion::default().configure_from_args().final_summary();
}
