//! The CPU interpreter of naga IR (`src/exec/`): every operation against values computed by
//! hand or in f64, with the extremes as table rows (huge and tiny magnitudes, zero vectors, NaN
//! and Inf in), the same tables on lavapipe (the GPU backend's software driver), whole programs
//! (the lecture's vertex shader against the f64 model, out parameters, loops, switch, structs,
//! discard), f32 against f64, the operation budget, the trace, the refused constructs, every
//! compiling shader of `submissions/` and of the corpus, and a property test of random
//! expression shaders against the GPU backend.
//!
//! The GPU tests need a wgpu adapter (lavapipe from `mesa-vulkan-drivers` is enough); without
//! one they fail and say why. The corpus test needs `../shared/corpus/submissions`: without it
//! the test says it skipped, and fails when `SHADEGRADE_REQUIRE_CORPUS=1`.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

use proptest::prelude::*;
use shadegrade::exec::{
    self, Binding, BuiltIn, EntryPoint, ExecError, Float, Interface, Outputs, Resources,
    RunOptions, Value, ValueKind,
};
use shadegrade::glsl::adapt::{COLOR_LOCATION, FLOAT_COLOR_LOCATION};
use shadegrade::glsl::{self, Program};
use shadegrade::intake::{self, Submission};
use shadegrade::phong::{self, Lighting, Transform};
use shadegrade::render::{MeshRef, PipelineOptions, RenderInput, Renderer, pack_uniforms};
use shadegrade::scene::rubric::Rubric;

const NAN: f64 = f64::NAN;
const INF: f64 = f64::INFINITY;

// ---- helpers ----

/// The vertex shader of every expression program: a triangle covering the view.
const PASS_THROUGH_VERTEX: &str =
    "#version 330\nin vec4 aPosition;\nvoid main() { gl_Position = aPosition; }\n";

/// A fragment shader writing `vec4(EXPRESSION)` from the float uniforms `a`, `b`, `c`, `d`.
fn expression_fragment(expression: &str) -> String {
    format!(
        "#version 330\nuniform float a;\nuniform float b;\nuniform float c;\nuniform float d;\n\
         out vec4 color;\nvoid main() {{ color = vec4({expression}); }}\n"
    )
}

/// Compiles a vertex and a fragment shader given as text; they must link.
fn compile(vertex: &str, fragment: &str) -> (Submission, Program) {
    let submission = shadegrade::reference::from_shaders("test", vertex, fragment);
    let program = glsl::compile_program(&submission, 0, 1);
    assert!(
        program.linked(),
        "the test shaders must compile and link:\n{}\n{fragment}",
        shadegrade::diag::render(&program.diagnostics, &submission.files, false)
    );
    (submission, program)
}

fn uniforms_abcd(values: [f32; 4]) -> BTreeMap<String, Vec<f32>> {
    ["a", "b", "c", "d"]
        .iter()
        .zip(values)
        .map(|(name, value)| (name.to_string(), vec![value]))
        .collect()
}

/// The fragment stage's unclamped colour (`FLOAT_COLOR_LOCATION`, `sg_FloatColor`) on the CPU.
fn cpu_color<F: Float>(
    entry: &EntryPoint,
    program: &Program,
    uniforms: &BTreeMap<String, Vec<f32>>,
) -> [f64; 4] {
    let packed = pack_uniforms(program, uniforms).expect("uniforms pack");
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let inputs: Vec<Value> = entry.inputs().iter().map(Value::zero).collect();
    let outputs =
        entry.run::<F>(&inputs, &resources, &RunOptions::default()).expect("the shader runs");
    let color = outputs.location(FLOAT_COLOR_LOCATION).expect("the float colour output");
    color.components().try_into().expect("a vec4")
}

/// The one renderer of this test binary. Without an adapter every GPU test fails, saying why.
fn renderer() -> &'static Renderer {
    static RENDERER: OnceLock<Result<Renderer, String>> = OnceLock::new();
    match RENDERER.get_or_init(|| Renderer::new().map_err(|error| error.to_string())) {
        Ok(renderer) => renderer,
        Err(error) => panic!(
            "this test compares the interpreter with the GPU backend and needs a wgpu adapter \
             (lavapipe from mesa-vulkan-drivers is enough): {error}"
        ),
    }
}

/// A triangle covering the 1x1 view, so the one pixel runs the fragment shader once.
struct Cover {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    triangles: Vec<[u32; 3]>,
}

fn cover() -> &'static Cover {
    static COVER: OnceLock<Cover> = OnceLock::new();
    COVER.get_or_init(|| Cover {
        positions: vec![[-1.0, -1.0, 0.0], [3.0, -1.0, 0.0], [-1.0, 3.0, 0.0]],
        normals: vec![[0.0, 0.0, 1.0]; 3],
        triangles: vec![[0, 1, 2]],
    })
}

/// The GPU backend's unclamped colour for each set of uniforms, in one GPU submission.
fn gpu_colors(program: &Program, uniform_sets: &[BTreeMap<String, Vec<f32>>]) -> Vec<[f32; 4]> {
    let renderer = renderer();
    let pipeline = renderer
        .pipeline(program, &PipelineOptions { float_image: true, ..PipelineOptions::default() })
        .expect("the GPU takes the shaders");
    let cover = cover();
    let inputs: Vec<RenderInput<'_>> = uniform_sets
        .iter()
        .map(|uniforms| RenderInput {
            mesh: MeshRef {
                positions: &cover.positions,
                normals: &cover.normals,
                triangles: &cover.triangles,
            },
            uniforms,
            resolution: [1, 1],
            background: [0.0; 4],
        })
        .collect();
    let frames = renderer.render_all(&pipeline, &inputs).expect("the GPU renders");
    frames.iter().map(|frame| frame.color[0]).collect()
}

/// How far a result may be from what it is compared with.
#[derive(Debug, Clone, Copy)]
enum Tolerance {
    /// The same f32 (+0 and -0 equal, any NaN equals any NaN).
    Exact,
    /// At most this many f32 steps apart (or both NaN, or the same infinity).
    Ulps(u32),
    /// At most this far apart, or within one f32 step.
    Absolute(f64),
    /// At most this fraction of the expected magnitude apart, or within one f32 step.
    Relative(f64),
    /// At most `n + |log2(expected)|` steps apart: the error of `exp2(t)` computed from a
    /// rounded `t`, which grows with `|t|` (llvmpipe's `exp(x)` is `exp2(x * log2(e))` and its
    /// `pow(x, y)` is `exp2(y * log2(x))`).
    Exponential(u32),
}

/// The position of an f32 on the line of all f32s, so that neighbours differ by one.
fn ordinal(x: f32) -> i64 {
    let bits = i64::from(x.to_bits() as i32);
    if bits < 0 { i64::from(i32::MIN) - bits } else { bits }
}

fn agrees(actual: f64, expected: f64, tolerance: Tolerance) -> bool {
    if expected.is_nan() || actual.is_nan() {
        return expected.is_nan() && actual.is_nan();
    }
    let (actual, expected) = (actual as f32, expected as f32);
    if actual == expected {
        return true;
    }
    if actual.is_infinite() || expected.is_infinite() {
        return false;
    }
    let steps = (ordinal(actual) - ordinal(expected)).unsigned_abs();
    match tolerance {
        Tolerance::Exact => false,
        Tolerance::Ulps(ulps) => steps <= u64::from(ulps),
        Tolerance::Absolute(limit) => steps <= 1 || f64::from((actual - expected).abs()) <= limit,
        Tolerance::Relative(fraction) => {
            steps <= 1
                || f64::from((actual - expected).abs()) <= fraction * f64::from(expected.abs())
        }
        Tolerance::Exponential(ulps) => {
            steps <= u64::from(ulps) + f64::from(expected.abs()).log2().abs().ceil() as u64
        }
    }
}

// ---- operations one by one ----

/// One expression over the uniforms `a`..`d` (a `vec4` constructor's arguments) and its rows:
/// uniform values and the expected components (hand-computed, or in f64, or the f32 formula
/// the module documents), compared with `cpu` tolerance; on lavapipe the interpreter's result
/// is the expectation, with `gpu` tolerance.
struct Case {
    expression: &'static str,
    cpu: Tolerance,
    gpu: Tolerance,
    rows: Vec<([f32; 4], Vec<f64>)>,
}

fn case(
    expression: &'static str,
    cpu: Tolerance,
    gpu: Tolerance,
    rows: Vec<([f32; 4], Vec<f64>)>,
) -> Case {
    Case { expression, cpu, gpu, rows }
}

/// The tables, one case per operator or built-in family. Rows are `([a, b, c, d], expected)`.
fn cases() -> Vec<Case> {
    use Tolerance::*;
    let nan = f32::NAN;
    let inf = f32::INFINITY;
    let f = |x: f32| f64::from(x);
    // f32 formulas the module documents, computed here step by step.
    let rsqrt = |x: f32| f(1.0 / x.sqrt());
    vec![
        case(
            "a + b, a - b, a * b, a / b",
            Exact,
            Exact,
            vec![
                ([1.5, 2.25, 0.0, 0.0], vec![3.75, -0.75, 3.375, 1.5 / 2.25]),
                (
                    [0.1, 0.2, 0.0, 0.0],
                    vec![
                        f(0.1f32 + 0.2f32),
                        f(0.1f32 - 0.2f32),
                        f(0.1f32 * 0.2f32),
                        f(0.1f32 / 0.2f32),
                    ],
                ),
                ([3e38, 3e38, 0.0, 0.0], vec![INF, 0.0, INF, 1.0]),
                ([2e-38, 2e-38, 0.0, 0.0], vec![4e-38, 0.0, 0.0, 1.0]),
                // A subnormal operand reads as zero, and a subnormal result is flushed (llvmpipe).
                ([1e-39, 1.0, 0.0, 0.0], vec![1.0, -1.0, 0.0, 0.0]),
                ([1e-20, 1e-20, 0.0, 0.0], vec![2e-20, 0.0, 0.0, 1.0]),
                ([nan, 1.0, 0.0, 0.0], vec![NAN, NAN, NAN, NAN]),
                ([inf, inf, 0.0, 0.0], vec![INF, NAN, INF, NAN]),
                ([inf, -inf, 0.0, 0.0], vec![NAN, INF, -INF, NAN]),
                ([1.0, 0.0, 0.0, 0.0], vec![1.0, 1.0, 0.0, INF]),
                ([-1.0, 0.0, 0.0, 0.0], vec![-1.0, -1.0, -0.0, -INF]),
                ([0.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, NAN]),
            ],
        ),
        // Copies, negation and abs are bit operations: a subnormal goes through unflushed.
        case(
            "a, -a, abs(-a), a * 1.5 + b",
            Exact,
            Exact,
            vec![([1e-39, 0.0, 0.0, 0.0], vec![1e-39, -1e-39, 1e-39, 0.0])],
        ),
        case(
            "-a, a * -b, (a + b) * (c - d), a / b * c",
            Exact,
            Exact,
            vec![
                ([2.0, 3.0, 5.0, 1.0], vec![-2.0, -6.0, 20.0, f(2.0f32 / 3.0 * 5.0)]),
                ([nan, 0.0, inf, inf], vec![NAN, NAN, NAN, NAN]),
            ],
        ),
        case(
            "float(a < b), float(a == b), float(a != b), float(a >= b)",
            Exact,
            Exact,
            vec![
                ([1.0, 2.0, 0.0, 0.0], vec![1.0, 0.0, 1.0, 0.0]),
                ([2.0, 2.0, 0.0, 0.0], vec![0.0, 1.0, 0.0, 1.0]),
                // Every comparison with NaN is false, `!=` included (naga's OpFOrdNotEqual).
                ([nan, 1.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0]),
                ([nan, nan, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0]),
                ([inf, inf, 0.0, 0.0], vec![0.0, 1.0, 0.0, 1.0]),
                ([-0.0, 0.0, 0.0, 0.0], vec![0.0, 1.0, 0.0, 1.0]),
            ],
        ),
        case(
            "float(bool(a)), float(!(a > b)), float(a > b || c > d), float(a > b && c > d)",
            Exact,
            Exact,
            vec![
                ([0.0, 1.0, 2.0, 1.0], vec![0.0, 1.0, 1.0, 0.0]),
                // bool(NaN) is true (naga's OpFUnordNotEqual against zero).
                ([nan, 1.0, 0.0, 1.0], vec![1.0, 1.0, 0.0, 0.0]),
                ([-0.0, -1.0, 2.0, 1.0], vec![0.0, 0.0, 1.0, 1.0]),
            ],
        ),
        case(
            "float(int(a)), float(uint(a)), float(int(b)), float(uint(b))",
            Exact,
            Exact,
            vec![
                ([2.7, -2.7, 0.0, 0.0], vec![2.0, 2.0, -2.0, 0.0]),
                ([3e9, -3e9, 0.0, 0.0], vec![2147483520.0, 3e9, -2147483648.0, 0.0]),
                // naga clamps before converting: NaN gives INT_MIN and 0.
                ([nan, inf, 0.0, 0.0], vec![-2147483648.0, 0.0, 2147483520.0, 4294967040.0]),
                ([-inf, 1e10, 0.0, 0.0], vec![-2147483648.0, 0.0, 2147483520.0, 4294967040.0]),
                ([-0.5, 16777217.0, 0.0, 0.0], vec![0.0, 0.0, 16777216.0, 16777216.0]),
            ],
        ),
        case(
            "float(int(a) / int(b)), float(int(a) % int(b)), float(int(a) * int(b)), float(int(a) - int(b))",
            Exact,
            Exact,
            vec![
                ([7.0, 2.0, 0.0, 0.0], vec![3.0, 1.0, 14.0, 5.0]),
                ([-7.0, 2.0, 0.0, 0.0], vec![-3.0, -1.0, -14.0, -9.0]),
                ([7.0, -2.0, 0.0, 0.0], vec![-3.0, 1.0, -14.0, 9.0]),
                // Division by zero gives the dividend, modulo zero gives 0 (naga's guard).
                ([7.0, 0.0, 0.0, 0.0], vec![7.0, 0.0, 0.0, 7.0]),
                (
                    [-2147483648.0, -1.0, 0.0, 0.0],
                    vec![-2147483648.0, 0.0, -2147483648.0, -2147483647.0],
                ),
                // Overflow wraps.
                ([2147483520.0, 2.0, 0.0, 0.0], vec![1073741760.0, 0.0, -256.0, 2147483518.0]),
            ],
        ),
        case(
            "float(uint(a) / uint(b)), float(uint(a) % uint(b)), float(uint(a) - uint(b)), float(uint(a) + uint(b))",
            Exact,
            Exact,
            vec![
                ([7.0, 2.0, 0.0, 0.0], vec![3.0, 1.0, 5.0, 9.0]),
                ([7.0, 0.0, 0.0, 0.0], vec![7.0, 0.0, 7.0, 7.0]),
                ([1.0, 2.0, 0.0, 0.0], vec![0.0, 1.0, 4294967295.0, 3.0]),
            ],
        ),
        case(
            "float(int(a) << int(b)), float(int(a) >> int(b)), float(uint(a) >> uint(b)), float(-int(a) >> int(b))",
            Exact,
            Exact,
            vec![
                ([1.0, 3.0, 0.0, 0.0], vec![8.0, 0.0, 0.0, -1.0]),
                // Shift amounts are taken modulo 32 (NIR's shifts).
                ([1.0, 33.0, 0.0, 0.0], vec![2.0, 0.0, 0.0, -1.0]),
                ([3.0, 32.0, 0.0, 0.0], vec![3.0, 3.0, 3.0, -3.0]),
                ([4.0, -1.0, 0.0, 0.0], vec![0.0, 0.0, 4.0, -1.0]),
            ],
        ),
        case(
            "float(int(a) & int(b)), float(int(a) | int(b)), float(int(a) ^ int(b)), float(~int(a))",
            Exact,
            Exact,
            vec![
                ([12.0, 10.0, 0.0, 0.0], vec![8.0, 14.0, 6.0, -13.0]),
                ([-1.0, 0.0, 0.0, 0.0], vec![0.0, -1.0, -1.0, 0.0]),
            ],
        ),
        case(
            "float(abs(int(a))), float(sign(int(a))), float(min(int(a), int(b))), float(clamp(int(a), 0, int(b)))",
            Exact,
            Exact,
            vec![
                ([-5.0, 3.0, 0.0, 0.0], vec![5.0, -1.0, -5.0, 0.0]),
                ([7.0, 3.0, 0.0, 0.0], vec![7.0, 1.0, 3.0, 3.0]),
                ([-2147483648.0, 3.0, 0.0, 0.0], vec![-2147483648.0, -1.0, -2147483648.0, 0.0]),
                // clamp with lo > hi: max then min, as naga writes integer clamp.
                ([5.0, -1.0, 0.0, 0.0], vec![5.0, 1.0, -1.0, -1.0]),
            ],
        ),
        case(
            "float(max(uint(a), uint(b))), float(min(uint(a), uint(b))), float(clamp(uint(a), 2u, uint(b))), float(abs(int(a) - int(b)))",
            Exact,
            Exact,
            vec![
                ([5.0, 9.0, 0.0, 0.0], vec![9.0, 5.0, 5.0, 4.0]),
                ([1.0, 9.0, 0.0, 0.0], vec![9.0, 1.0, 2.0, 8.0]),
            ],
        ),
        case(
            "float(bitCount(int(a))), float(findLSB(int(a))), float(findMSB(int(a))), float(findMSB(-int(a)))",
            Exact,
            Exact,
            vec![
                ([12.0, 0.0, 0.0, 0.0], vec![2.0, 2.0, 3.0, 3.0]),
                ([0.0, 0.0, 0.0, 0.0], vec![0.0, -1.0, -1.0, -1.0]),
                ([-1.0, 0.0, 0.0, 0.0], vec![32.0, 0.0, -1.0, 0.0]),
            ],
        ),
        case(
            "float(bitfieldExtract(int(a), 1, 3)), float(bitfieldExtract(uint(a), 1, 3)), float(bitfieldInsert(int(a), int(b), 4, 4)), float(bitfieldReverse(uint(a)) >> 28u)",
            Exact,
            Exact,
            vec![
                ([14.0, 5.0, 0.0, 0.0], vec![-1.0, 7.0, 94.0, 7.0]),
                ([1.0, 255.0, 0.0, 0.0], vec![0.0, 0.0, 241.0, 8.0]),
            ],
        ),
        case(
            "min(a, b), max(a, b), min(b, a), max(b, a)",
            Exact,
            Exact,
            vec![
                ([1.0, 2.0, 0.0, 0.0], vec![1.0, 2.0, 1.0, 2.0]),
                // A NaN argument gives the other one (IEEE minNum, as llvmpipe).
                ([nan, 1.0, 0.0, 0.0], vec![1.0, 1.0, 1.0, 1.0]),
                ([nan, nan, 0.0, 0.0], vec![NAN, NAN, NAN, NAN]),
                ([-inf, inf, 0.0, 0.0], vec![-INF, INF, -INF, INF]),
                ([3e38, -3e38, 0.0, 0.0], vec![-3e38, 3e38, -3e38, 3e38]),
            ],
        ),
        case(
            "clamp(a, b, c), clamp(a, 0.0, 1.0), clamp(a, c, b), clamp(-a, b, c)",
            Exact,
            Exact,
            vec![
                ([0.5, 0.0, 1.0, 0.0], vec![0.5, 0.5, 0.0, 0.0]),
                // clamp(NaN, lo, hi) is lo: min(max(NaN, lo), hi).
                ([nan, 0.0, 1.0, 0.0], vec![0.0, 0.0, 0.0, 0.0]),
                ([2.0, 0.0, 1.0, 0.0], vec![1.0, 1.0, 0.0, 0.0]),
                ([inf, 0.0, 1.0, 0.0], vec![1.0, 1.0, 0.0, 0.0]),
                ([0.5, nan, 1.0, 0.0], vec![0.5, 0.5, 1.0, -0.5]),
            ],
        ),
        case(
            "abs(a), sign(a), abs(-a), sign(-a)",
            Exact,
            Exact,
            vec![
                ([-2.5, 0.0, 0.0, 0.0], vec![2.5, -1.0, 2.5, 1.0]),
                ([0.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0]),
                ([-0.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0]),
                // sign(NaN) is 0: llvmpipe computes (x > 0) - (x < 0).
                ([nan, 0.0, 0.0, 0.0], vec![NAN, 0.0, NAN, 0.0]),
                ([-inf, 0.0, 0.0, 0.0], vec![INF, -1.0, INF, 1.0]),
                ([1e-30, 0.0, 0.0, 0.0], vec![1e-30, 1.0, 1e-30, -1.0]),
            ],
        ),
        case(
            "floor(a), ceil(a), trunc(a), round(a)",
            Exact,
            Exact,
            vec![
                ([2.5, 0.0, 0.0, 0.0], vec![2.0, 3.0, 2.0, 2.0]),
                ([-2.5, 0.0, 0.0, 0.0], vec![-3.0, -2.0, -2.0, -2.0]),
                // round() rounds half to even (naga's RoundEven).
                ([3.5, 0.0, 0.0, 0.0], vec![3.0, 4.0, 3.0, 4.0]),
                ([-0.5, 0.0, 0.0, 0.0], vec![-1.0, -0.0, -0.0, -0.0]),
                ([1e30, 0.0, 0.0, 0.0], vec![1e30, 1e30, 1e30, 1e30]),
                ([inf, 0.0, 0.0, 0.0], vec![INF, INF, INF, INF]),
                ([nan, 0.0, 0.0, 0.0], vec![NAN, NAN, NAN, NAN]),
            ],
        ),
        case(
            "fract(a), roundEven(a), mod(a, b), a - b * floor(a / b)",
            Exact,
            Exact,
            vec![
                ([2.75, 1.0, 0.0, 0.0], vec![0.75, 3.0, 0.75, 0.75]),
                ([-2.75, 1.0, 0.0, 0.0], vec![0.25, -3.0, 0.25, 0.25]),
                ([5.5, -2.5, 0.0, 0.0], vec![0.5, 6.0, -2.0, -2.0]),
                // fract(Inf) = Inf - floor(Inf) is NaN; mod(x, 0) is x - 0 * Inf, NaN.
                ([inf, 1.0, 0.0, 0.0], vec![NAN, INF, NAN, NAN]),
                ([1.0, 0.0, 0.0, 0.0], vec![0.0, 1.0, NAN, NAN]),
            ],
        ),
        // `d` is the first edge again, as a second variable: llvmpipe folds `e - e` of one.
        case(
            "mix(a, b, c), step(a, b), smoothstep(a, b, c), smoothstep(a, d, c)",
            Exact,
            Exact,
            vec![
                (
                    [0.0, 10.0, 0.25, 0.0],
                    vec![2.5, 1.0, f(0.025f32 * (0.025 * (3.0 - 2.0 * 0.025))), 1.0],
                ),
                ([1.0, -1.0, 0.5, 1.0], vec![0.0, 0.0, 0.15625, 0.0]),
                // step(NaN, x) is 1 (x < NaN is false); a NaN t clamps to 0.
                ([nan, 1.0, 0.5, nan], vec![NAN, 1.0, 0.0, 0.0]),
                ([1.0, 1.0, 1.0, 1.0], vec![1.0, 1.0, 0.0, 0.0]),
                ([0.1, 0.3, 0.7, 0.1], vec![f(0.1f32 * (1.0 - 0.7) + 0.3 * 0.7), 1.0, 1.0, 1.0]),
                // mix(x, x, a) of two equal values is not exactly x: each step rounds.
                (
                    [968.93756, 968.93756, -1.25, 968.93756],
                    vec![f(968.93756f32 * (1.0 - -1.25) + 968.93756 * -1.25), 1.0, 0.0, 0.0],
                ),
            ],
        ),
        case(
            "fma(a, b, c), a * b + c, fma(a, b, -c), a * b - c",
            Exact,
            Exact,
            vec![
                // llvmpipe does not fuse: each product and sum is rounded.
                (
                    [1.1, 1.3, 1.7, 0.0],
                    vec![
                        f(1.1f32 * 1.3 + 1.7),
                        f(1.1f32 * 1.3 + 1.7),
                        f(1.1f32 * 1.3 - 1.7),
                        f(1.1f32 * 1.3 - 1.7),
                    ],
                ),
                ([3e38, 10.0, -inf, 0.0], vec![NAN, NAN, INF, INF]),
            ],
        ),
        case(
            "sqrt(a), inversesqrt(a), sqrt(b), inversesqrt(b)",
            Exact,
            Exact,
            vec![
                ([4.0, 2.0, 0.0, 0.0], vec![2.0, 0.5, 2f64.sqrt(), rsqrt(2.0)]),
                ([0.0, -1.0, 0.0, 0.0], vec![0.0, INF, NAN, NAN]),
                ([inf, nan, 0.0, 0.0], vec![INF, 0.0, NAN, NAN]),
                (
                    [2e-38, 3e38, 0.0, 0.0],
                    vec![f(2e-38).sqrt(), rsqrt(2e-38), f(3e38).sqrt(), rsqrt(3e38)],
                ),
                ([-0.0, 3.0, 0.0, 0.0], vec![-0.0, -INF, 3f64.sqrt(), rsqrt(3.0)]),
            ],
        ),
        case(
            "exp(a), exp2(a), log(b), log2(b)",
            Ulps(1),
            Exponential(3),
            vec![
                (
                    [1.1, 2.3, 0.0, 0.0],
                    vec![1.1f64.exp(), 1.1f64.exp2(), 2.3f64.ln(), 2.3f64.log2()],
                ),
                ([0.0, 1.0, 0.0, 0.0], vec![1.0, 1.0, 0.0, 0.0]),
                (
                    [-10.5, 1e-30, 0.0, 0.0],
                    vec![
                        (-10.5f64).exp(),
                        (-10.5f64).exp2(),
                        f64::from(1e-30f32).ln(),
                        f64::from(1e-30f32).log2(),
                    ],
                ),
                // log(0) is -Inf, log of a negative number NaN; exp(-100) is subnormal: flushed.
                ([100.0, 0.0, 0.0, 0.0], vec![INF, 2f64.powi(100), -INF, -INF]),
                ([-100.0, -1.0, 0.0, 0.0], vec![0.0, 2f64.powi(-100), NAN, NAN]),
                ([nan, inf, 0.0, 0.0], vec![NAN, NAN, INF, INF]),
                ([-inf, nan, 0.0, 0.0], vec![0.0, 0.0, NAN, NAN]),
            ],
        ),
        case(
            "pow(a, b), pow(b, a), pow(a, c), pow(c, a)",
            Ulps(1),
            Exponential(4),
            vec![
                ([2.0, 0.5, 0.0, 0.0], vec![2f64.sqrt(), 0.25, 1.0, 0.0]),
                ([1.1, 2.3, 3.0, 0.0], {
                    let (x, y, z) = (f(1.1), f(2.3), f(3.0));
                    vec![x.powf(y), y.powf(x), x.powf(z), z.powf(x)]
                }),
                // A negative base gives NaN, even with an integral exponent; pow(0, y) and
                // pow(NaN, y) are 0 for every y, even y <= 0, as llvmpipe computes it.
                ([-1.0, 0.5, 2.0, 0.0], vec![NAN, 2.0, NAN, 0.5]),
                ([0.0, 0.0, -1.0, 0.0], vec![0.0, 0.0, 0.0, NAN]),
                // Where y * log2(x) is NaN the result is NaN: pow(Inf, 0), pow(1, Inf).
                ([inf, 0.0, 2.0, 0.0], vec![NAN, 0.0, INF, INF]),
                ([1.0, inf, nan, 0.0], vec![NAN, INF, NAN, 0.0]),
                ([nan, -1.0, -inf, 0.0], vec![0.0, NAN, 0.0, NAN]),
                ([10.0, 50.0, -50.0, 0.0], vec![INF, 50f64.powi(10), 0.0, NAN]),
            ],
        ),
        case(
            "sin(a), cos(a), tan(a), atan(a)",
            Ulps(1),
            Relative(3e-5),
            vec![
                ([1.1, 0.0, 0.0, 0.0], {
                    let x = f(1.1);
                    vec![x.sin(), x.cos(), x.tan(), x.atan()]
                }),
                ([0.0, 0.0, 0.0, 0.0], vec![0.0, 1.0, 0.0, 0.0]),
                ([-0.0, 0.0, 0.0, 0.0], vec![-0.0, 1.0, -0.0, -0.0]),
                (
                    [100.0, 0.0, 0.0, 0.0],
                    vec![100f64.sin(), 100f64.cos(), 100f64.tan(), 100f64.atan()],
                ),
                ([inf, 0.0, 0.0, 0.0], vec![NAN, NAN, NAN, std::f64::consts::FRAC_PI_2]),
                // atan(NaN) is 0, as NIR's range reduction gives it.
                ([nan, 0.0, 0.0, 0.0], vec![NAN, NAN, NAN, 0.0]),
            ],
        ),
        // llvmpipe's asin and acos are a short polynomial (about 1e-4 off): the GPU tolerance is
        // absolute, and its edges are exact.
        case(
            "asin(a), acos(a), asin(b), acos(b)",
            Ulps(1),
            Absolute(5e-4),
            vec![
                (
                    [0.7, 2.0, 0.0, 0.0],
                    vec![f64::from(0.7f32).asin(), f64::from(0.7f32).acos(), NAN, NAN],
                ),
                (
                    [1.0, -1.0, 0.0, 0.0],
                    vec![
                        std::f64::consts::FRAC_PI_2,
                        0.0,
                        -std::f64::consts::FRAC_PI_2,
                        std::f64::consts::PI,
                    ],
                ),
                ([nan, 0.0, 0.0, 0.0], vec![NAN, NAN, 0.0, std::f64::consts::FRAC_PI_2]),
                (
                    [0.25, -0.5, 0.0, 0.0],
                    vec![
                        f64::from(0.25f32).asin(),
                        f64::from(0.25f32).acos(),
                        (-0.5f64).asin(),
                        (-0.5f64).acos(),
                    ],
                ),
            ],
        ),
        case(
            "atan(a, b), atan(b, a), atan(-a, b), atan(a, -b)",
            Ulps(2),
            Relative(3e-5),
            vec![
                // atan(±0, ±0) is ±3π/4 by the sign of y, as NIR builds atan2.
                (
                    [0.0, 0.0, 0.0, 0.0],
                    vec![
                        0.75 * std::f64::consts::PI,
                        0.75 * std::f64::consts::PI,
                        -0.75 * std::f64::consts::PI,
                        0.75 * std::f64::consts::PI,
                    ],
                ),
                (
                    [inf, inf, 0.0, 0.0],
                    vec![
                        std::f64::consts::FRAC_PI_4,
                        std::f64::consts::FRAC_PI_4,
                        -std::f64::consts::FRAC_PI_4,
                        0.75 * std::f64::consts::PI,
                    ],
                ),
                (
                    [1.0, 0.0, 0.0, 0.0],
                    vec![
                        std::f64::consts::FRAC_PI_2,
                        0.0,
                        -std::f64::consts::FRAC_PI_2,
                        std::f64::consts::FRAC_PI_2,
                    ],
                ),
                (
                    [0.0, -1.0, 0.0, 0.0],
                    vec![
                        std::f64::consts::PI,
                        -std::f64::consts::FRAC_PI_2,
                        -std::f64::consts::PI,
                        0.0,
                    ],
                ),
                (
                    [1.0, 2.0, 0.0, 0.0],
                    vec![
                        0.5f64.atan(),
                        2f64.atan(),
                        -(0.5f64.atan()),
                        std::f64::consts::PI - 0.5f64.atan(),
                    ],
                ),
                // A NaN gives 0, or π/2 on the left half-plane.
                ([nan, 1.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2]),
            ],
        ),
        case(
            "sinh(a), cosh(a), tanh(a), asinh(a)",
            Ulps(1),
            Ulps(4),
            vec![
                (
                    [1.1, 0.0, 0.0, 0.0],
                    vec![
                        f64::from(1.1f32).sinh(),
                        f64::from(1.1f32).cosh(),
                        f64::from(1.1f32).tanh(),
                        f64::from(1.1f32).asinh(),
                    ],
                ),
                ([0.0, 0.0, 0.0, 0.0], vec![0.0, 1.0, 0.0, 0.0]),
                ([100.0, 0.0, 0.0, 0.0], vec![INF, INF, 1.0, 100f64.asinh()]),
            ],
        ),
        case(
            "acosh(a), atanh(b), radians(a), degrees(b)",
            Ulps(1),
            Ulps(4),
            vec![
                (
                    [2.3, 0.7, 0.0, 0.0],
                    vec![
                        f64::from(2.3f32).acosh(),
                        f64::from(0.7f32).atanh(),
                        f(2.3f32 * (std::f64::consts::PI / 180.0) as f32),
                        f(0.7f32 * (180.0 / std::f64::consts::PI) as f32),
                    ],
                ),
                (
                    [1.0, 1.0, 0.0, 0.0],
                    vec![
                        0.0,
                        INF,
                        f((std::f64::consts::PI / 180.0) as f32),
                        f((180.0 / std::f64::consts::PI) as f32),
                    ],
                ),
                (
                    [0.5, 2.0, 0.0, 0.0],
                    vec![
                        NAN,
                        NAN,
                        f(0.5f32 * (std::f64::consts::PI / 180.0) as f32),
                        f(2.0f32 * (180.0 / std::f64::consts::PI) as f32),
                    ],
                ),
            ],
        ),
        case(
            "normalize(vec3(a, b, c)), length(vec3(a, b, c))",
            Exact,
            Ulps(1),
            vec![
                ([3.0, 4.0, 0.0, 0.0], vec![0.6, 0.8, 0.0, 5.0]),
                ([0.1, 0.2, 0.3, 0.0], {
                    let length = (0.1f32 * 0.1 + 0.2 * 0.2 + 0.3 * 0.3).sqrt();
                    vec![f(0.1 / length), f(0.2 / length), f(0.3 / length), f(length)]
                }),
                // normalize(0) is 0 / 0: NaN in every component.
                ([0.0, 0.0, 0.0, 0.0], vec![NAN, NAN, NAN, 0.0]),
                // The squared length overflows: x / Inf = 0, so the result is zeros.
                ([1e20, 1e20, 0.0, 0.0], vec![0.0, 0.0, 0.0, INF]),
                // It underflows: x / 0 = Inf.
                ([1e-25, 0.0, 0.0, 0.0], vec![INF, NAN, NAN, 0.0]),
                ([inf, 0.0, 0.0, 0.0], vec![NAN, 0.0, 0.0, INF]),
                ([nan, 1.0, 1.0, 0.0], vec![NAN, NAN, NAN, NAN]),
            ],
        ),
        case(
            "dot(vec3(a, b, c), vec3(d, c, b)), distance(vec2(a, b), vec2(c, d)), cross(vec3(a, b, c), vec3(b, c, a)).xy",
            Exact,
            Ulps(1),
            vec![
                ([1.0, 2.0, 3.0, 4.0], vec![16.0, 8f64.sqrt(), -7.0, 5.0]),
                (
                    [0.1, 0.2, 0.3, 0.4],
                    vec![
                        f(0.1f32 * 0.4 + 0.2 * 0.3 + 0.3 * 0.2),
                        f(((0.1f32 - 0.3) * (0.1 - 0.3) + (0.2 - 0.4) * (0.2 - 0.4)).sqrt()),
                        f(0.2f32 * 0.1 - 0.3 * 0.3),
                        f(0.3f32 * 0.2 - 0.1 * 0.1),
                    ],
                ),
                ([inf, 0.0, 0.0, 0.0], vec![NAN, INF, NAN, -INF]),
            ],
        ),
        case(
            "reflect(vec2(a, b), vec2(0.0, 1.0)), faceforward(vec2(1.0, 0.0), vec2(a, b), vec2(c, d))",
            Exact,
            Exact,
            vec![
                ([1.0, -1.0, 1.0, 1.0], vec![1.0, 1.0, -1.0, -0.0]),
                ([1.0, -1.0, -1.0, 0.0], vec![1.0, 1.0, 1.0, 0.0]),
            ],
        ),
        case(
            "refract(vec2(a, b), vec2(0.0, 1.0), c), refract(vec2(a, b), vec2(0.0, 1.0), d)",
            Exact,
            Ulps(1),
            vec![
                // eta 1 leaves the direction; total internal reflection gives zero.
                (
                    [0.6, -0.8, 1.0, 2.0],
                    vec![
                        f(0.6f32),
                        f(-0.8f32 - (-0.8f32 + (1.0f32 - (1.0 - 0.8f32 * 0.8)).sqrt())),
                        0.0,
                        0.0,
                    ],
                ),
            ],
        ),
        case(
            "mat2(a, b, c, d) * vec2(1.0, 2.0), vec2(1.0, 2.0) * mat2(a, b, c, d)",
            Exact,
            Exact,
            vec![
                ([1.0, 2.0, 3.0, 4.0], vec![7.0, 10.0, 5.0, 11.0]),
                ([nan, 0.0, 0.0, 1.0], vec![NAN, 2.0, NAN, 2.0]),
            ],
        ),
        case(
            "determinant(mat2(a, b, c, d)), inverse(mat2(a, b, c, d))[0], inverse(mat2(a, b, c, d))[1].x",
            Exact,
            Ulps(1),
            vec![
                ([1.0, 2.0, 3.0, 4.0], vec![-2.0, -2.0, 1.0, 1.5]),
                // A singular matrix: 1 / determinant is Inf.
                ([1.0, 2.0, 2.0, 4.0], vec![0.0, INF, -INF, -INF]),
            ],
        ),
        case(
            "determinant(mat3(a, 0.0, 0.0, 0.0, b, 0.0, 0.0, 0.0, c)), inverse(mat3(a, 0.0, 0.0, 0.0, b, 0.0, d, 0.0, c))[2].xz, determinant(mat4(a))",
            Exact,
            Ulps(1),
            vec![([2.0, 4.0, 8.0, 1.0], vec![64.0, -0.0625, 0.125, 16.0])],
        ),
        case(
            "transpose(mat2(a, b, c, d))[0], outerProduct(vec2(a, b), vec2(c, d))[1]",
            Exact,
            Exact,
            vec![([1.0, 2.0, 3.0, 4.0], vec![1.0, 3.0, 4.0, 8.0])],
        ),
        case(
            "(mat2(a, b, c, d) * mat2(d, c, b, a))[0], (mat2(a, b, c, d) * mat2(d, c, b, a))[1]",
            Exact,
            Exact,
            vec![([1.0, 2.0, 3.0, 4.0], vec![13.0, 20.0, 5.0, 8.0])],
        ),
        case(
            "float(isnan(a)), float(isinf(a)), float(all(bvec2(a, b))), float(any(bvec2(a, b)))",
            Exact,
            Exact,
            vec![
                ([nan, 0.0, 0.0, 0.0], vec![1.0, 0.0, 0.0, 1.0]),
                ([inf, 1.0, 0.0, 0.0], vec![0.0, 1.0, 1.0, 1.0]),
                ([-inf, 0.0, 0.0, 0.0], vec![0.0, 1.0, 0.0, 1.0]),
                ([0.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0]),
            ],
        ),
        case(
            "vec2(lessThan(vec2(a, b), vec2(c, d))), vec2(notEqual(vec2(a, b), vec2(c, d)))",
            Exact,
            Exact,
            vec![
                ([1.0, 2.0, 2.0, 2.0], vec![1.0, 0.0, 1.0, 0.0]),
                ([nan, 1.0, 1.0, 3.0], vec![0.0, 1.0, 0.0, 1.0]),
            ],
        ),
        case(
            "vec2(lessThanEqual(vec2(a, b), vec2(c, d))), vec2(greaterThan(vec2(a, b), vec2(c, d)))",
            Exact,
            Exact,
            vec![
                ([1.0, 2.0, 2.0, 2.0], vec![1.0, 1.0, 0.0, 0.0]),
                ([nan, 3.0, 1.0, 2.0], vec![0.0, 0.0, 0.0, 1.0]),
                ([-0.0, inf, 0.0, inf], vec![1.0, 1.0, 0.0, 0.0]),
            ],
        ),
        case(
            "vec2(greaterThanEqual(vec2(a, b), vec2(c, d))), vec2(not(equal(vec2(a, b), vec2(c, d))))",
            Exact,
            Exact,
            vec![
                ([1.0, 2.0, 2.0, 2.0], vec![0.0, 1.0, 1.0, 0.0]),
                // Every comparison with NaN is false, so `not(equal(..))` of a NaN is true.
                ([nan, 3.0, nan, 2.0], vec![0.0, 1.0, 1.0, 1.0]),
                ([-0.0, inf, 0.0, inf], vec![1.0, 1.0, 0.0, 0.0]),
            ],
        ),
        case(
            "ldexp(a, int(b)), ldexp(c, int(d)), 0.0, 0.0",
            Exact,
            Exact,
            vec![
                ([1.5, 3.0, 1.0, -126.0], vec![12.0, f(f32::MIN_POSITIVE), 0.0, 0.0]),
                // Past the largest exponent it overflows; a subnormal result is flushed.
                ([1.0, 128.0, 1.0, -127.0], vec![INF, 0.0, 0.0, 0.0]),
                ([nan, 1.0, -3e38, 1.0], vec![NAN, -INF, 0.0, 0.0]),
                ([0.0, 100.0, inf, -5.0], vec![0.0, INF, 0.0, 0.0]),
            ],
        ),
        case(
            "float(floatBitsToInt(a)), intBitsToFloat(int(b)), float(floatBitsToUint(-a)), uintBitsToFloat(uint(c))",
            Exact,
            Exact,
            vec![(
                [1.0, 1065353216.0, 1077936128.0, 0.0],
                vec![1065353216.0, 1.0, 3212836864.0, 3.0],
            )],
        ),
    ]
}

/// Every operation gives its table's values on the CPU, in f32.
#[test]
fn operations_give_their_table_values() {
    let mut failures = Vec::new();
    for case in cases() {
        let (_, program) = compile(PASS_THROUGH_VERTEX, &expression_fragment(case.expression));
        let entry = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
        for (inputs, expected) in &case.rows {
            let actual = cpu_color::<f32>(&entry, &program, &uniforms_abcd(*inputs));
            for (component, &want) in expected.iter().enumerate() {
                if !agrees(actual[component], want, case.cpu) {
                    failures.push(format!(
                        "vec4({}) with (a, b, c, d) = {inputs:?}: component {component} is {}, expected {want} ({:?})",
                        case.expression, actual[component], case.cpu
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

/// The same tables on lavapipe: the GPU backend agrees with the interpreter, bit for bit where
/// the tolerance says `Exact` (arithmetic, conversions, comparisons, the edge cases the module
/// documents), and within the stated tolerance for transcendental functions, which llvmpipe
/// evaluates with its own polynomials.
#[test]
fn operations_agree_with_lavapipe() {
    let mut failures = Vec::new();
    for case in cases() {
        let (_, program) = compile(PASS_THROUGH_VERTEX, &expression_fragment(case.expression));
        let entry = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
        let uniform_sets: Vec<_> =
            case.rows.iter().map(|(inputs, _)| uniforms_abcd(*inputs)).collect();
        let gpu = gpu_colors(&program, &uniform_sets);
        for (((inputs, expected), uniforms), gpu) in case.rows.iter().zip(&uniform_sets).zip(gpu) {
            let cpu = cpu_color::<f32>(&entry, &program, uniforms);
            for component in 0..expected.len() {
                if !agrees(f64::from(gpu[component]), cpu[component], case.gpu) {
                    failures.push(format!(
                        "vec4({}) with (a, b, c, d) = {inputs:?}: component {component}: GPU {} ({:08x}), CPU {} ({:08x}), tolerance {:?}",
                        case.expression,
                        gpu[component],
                        gpu[component].to_bits(),
                        cpu[component],
                        (cpu[component] as f32).to_bits(),
                        case.gpu
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements with lavapipe:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

// ---- random expression shaders against the GPU backend ----

/// Decodes a random expression from a list of choices (proptest draws and shrinks the list).
/// Every scalar and vector leaf is a uniform of its own (`s[k]`, `q[k]`), never one read
/// twice: llvmpipe's compiler (NIR) rewrites expressions that use one value twice, inexactly
/// (`a * b + a * c` into `a * (b + c)`, `mix(a, a, t)` into `a`, `a - a` into 0), which is the
/// driver's choice, not the interpreter's to copy.
struct Choices<'a> {
    values: &'a [u32],
    at: usize,
    scalars: u32,
    vectors: u32,
    /// Allow the built-ins NIR lowers to several operations and then optimizes together with
    /// their neighbours (`mix`, `smoothstep`, `reflect`).
    composite: bool,
}

const SCALAR_LEAVES: u32 = 64;
const VECTOR_LEAVES: u32 = 32;

impl Choices<'_> {
    fn new(values: &[u32], composite: bool) -> Choices<'_> {
        Choices { values, at: 0, scalars: 0, vectors: 0, composite }
    }

    fn pick(&mut self, count: u32) -> u32 {
        let round = (self.at / self.values.len()) as u32;
        let value = self.values[self.at % self.values.len()].wrapping_add(round);
        self.at += 1;
        value % count
    }

    fn one<'s>(&mut self, options: &[&'s str]) -> &'s str {
        options[self.pick(options.len() as u32) as usize]
    }

    fn scalar(&mut self) -> String {
        self.scalars += 1;
        format!("s[{}]", (self.scalars - 1) % SCALAR_LEAVES)
    }

    /// A swizzle of `size` different components.
    fn swizzle(&mut self, size: u32) -> String {
        let mut components = [0usize, 1, 2, 3];
        for i in 0..3 {
            let j = i + self.pick(4 - i as u32) as usize;
            components.swap(i, j);
        }
        components[..size as usize].iter().map(|&c| SWIZZLE[c]).collect()
    }

    /// A fresh uniform vector, swizzled without repeating a component.
    fn vector(&mut self, size: u32) -> String {
        self.vectors += 1;
        let pattern = self.swizzle(size);
        format!("q[{}].{pattern}", (self.vectors - 1) % VECTOR_LEAVES)
    }
}

const SWIZZLE: [&str; 4] = ["x", "y", "z", "w"];

/// A float expression made of operations the GPU computes exactly as the interpreter does.
fn float_expression(choices: &mut Choices<'_>, depth: u32) -> String {
    if depth == 0 || choices.pick(5) == 0 {
        return choices.scalar();
    }
    let next = depth - 1;
    let sub = |c: &mut Choices<'_>| float_expression(c, next);
    match choices.pick(15) {
        0..=3 => {
            format!("({} {} {})", sub(choices), choices.one(&["+", "-", "*", "/"]), sub(choices))
        }
        4 => format!("(-{})", sub(choices)),
        5 => {
            format!("{}({}, {})", choices.one(&["min", "max", "step"]), sub(choices), sub(choices))
        }
        6 => {
            let x = sub(choices);
            match choices.pick(2) {
                0 => format!("clamp({x}, -1.5, 2.0)"),
                _ => format!("clamp({x}, {}, {})", sub(choices), sub(choices)),
            }
        }
        // No fract: it turns an ulp of a large operand into thousands of ulps of its result
        // (and NIR folds fract(floor(x)) to 0, wrong for an infinite x); the tables test it.
        7 => format!(
            "{}({})",
            choices.one(&["abs", "floor", "ceil", "trunc", "round", "sign", "sqrt", "inversesqrt"]),
            sub(choices)
        ),
        8 => {
            let size = 2 + choices.pick(3);
            let function = choices.one(&["dot", "distance"]);
            format!(
                "{function}({}, {})",
                vector_expression(choices, size, next),
                vector_expression(choices, size, next)
            )
        }
        9 => {
            let size = 2 + choices.pick(3);
            format!("length({})", vector_expression(choices, size, next))
        }
        10 => format!("float({})", int_expression(choices, next)),
        11 => {
            let size = 2 + choices.pick(3);
            let component = SWIZZLE[choices.pick(size) as usize];
            format!("{}.{component}", vector_expression(choices, size, next))
        }
        12 if choices.composite => {
            let function = choices.one(&["mix", "smoothstep"]);
            format!("{function}({}, {}, {})", sub(choices), sub(choices), sub(choices))
        }
        12 | 13 => {
            let comparison = choices.one(&["<", ">=", "=="]);
            format!(
                "({} {comparison} {} ? {} : {})",
                sub(choices),
                sub(choices),
                sub(choices),
                sub(choices)
            )
        }
        // Comparisons feed selects only: `float(x < y)` in arithmetic is left out, because NIR
        // rewrites arithmetic on a bool's float into a select (`mix(x, y, float(c))` becomes
        // `c ? y : x`), which differs from the formula only when the operand not selected is
        // NaN or Inf, a case GLSL leaves open ("not required to return a NaN").
        _ => {
            let comparison = choices.one(&["<", ">", "<=", "!="]);
            format!(
                "({} {comparison} {} ? {} : {})",
                sub(choices),
                sub(choices),
                choices.scalar(),
                choices.scalar()
            )
        }
    }
}

fn vector_type(size: u32) -> String {
    format!("vec{size}")
}

fn vector_expression(choices: &mut Choices<'_>, size: u32, depth: u32) -> String {
    if depth == 0 || choices.pick(4) == 0 {
        return match choices.pick(2) {
            0 => choices.vector(size),
            _ => {
                let parts: Vec<String> = (0..size).map(|_| choices.scalar()).collect();
                format!("{}({})", vector_type(size), parts.join(", "))
            }
        };
    }
    let next = depth - 1;
    let sub = |c: &mut Choices<'_>| vector_expression(c, size, next);
    match choices.pick(12) {
        0..=2 => {
            format!("({} {} {})", sub(choices), choices.one(&["+", "-", "*", "/"]), sub(choices))
        }
        3 => format!(
            "({} {} {})",
            sub(choices),
            choices.one(&["*", "/", "+"]),
            float_expression(choices, next)
        ),
        4 => format!("normalize({})", sub(choices)),
        5 => format!("{}({}, {})", choices.one(&["min", "max"]), sub(choices), sub(choices)),
        6 => format!("{}({})", choices.one(&["abs", "floor", "sign", "-"]), sub(choices)),
        7 if choices.composite => {
            format!("mix({}, {}, {})", sub(choices), sub(choices), float_expression(choices, next))
        }
        8 => format!("clamp({}, -0.75, 1.25)", sub(choices)),
        9 if choices.composite => format!("reflect({}, {})", sub(choices), sub(choices)),
        7 | 9 => format!("({} - {})", sub(choices), sub(choices)),
        10 if size == 3 => match choices.pick(3) {
            0 => format!(
                "(mat3({}, {}, {}) * {})",
                choices.vector(3),
                choices.vector(3),
                choices.vector(3),
                sub(choices)
            ),
            1 => format!(
                "({} * mat3({}, {}, {}))",
                sub(choices),
                choices.vector(3),
                choices.vector(3),
                choices.vector(3)
            ),
            _ => format!("cross({}, {})", sub(choices), sub(choices)),
        },
        10 if size == 4 => format!(
            "(mat4({}, {}, {}, {}) * {})",
            choices.vector(4),
            choices.vector(4),
            choices.vector(4),
            choices.vector(4),
            sub(choices)
        ),
        _ => {
            // A constructor from a float and a smaller vector, or a swizzle of a bigger one.
            if size > 2 && choices.pick(2) == 0 {
                format!(
                    "{}({}, {})",
                    vector_type(size),
                    float_expression(choices, next),
                    vector_expression(choices, size - 1, next)
                )
            } else {
                let pattern = choices.swizzle(size);
                format!("{}.{pattern}", vector_expression(choices, 4, next))
            }
        }
    }
}

fn int_expression(choices: &mut Choices<'_>, depth: u32) -> String {
    if depth == 0 || choices.pick(4) == 0 {
        return choices.one(&["i", "j", "3", "-2"]).to_owned();
    }
    let next = depth - 1;
    let sub = |c: &mut Choices<'_>| int_expression(c, next);
    match choices.pick(6) {
        0..=1 => format!(
            "({} {} {})",
            sub(choices),
            choices.one(&["+", "-", "*", "/", "%", "&", "|", "^"]),
            sub(choices)
        ),
        2 => format!("{}({}, {})", choices.one(&["min", "max"]), sub(choices), sub(choices)),
        3 => format!("abs({})", sub(choices)),
        4 => format!("({} {} ({} & 7))", sub(choices), choices.one(&["<<", ">>"]), sub(choices)),
        _ => format!("int({})", float_expression(choices, next)),
    }
}

/// Transcendental built-ins with the tolerance the GPU comparison allows, and why: llvmpipe
/// evaluates each with its own approximation (gallivm's and NIR's polynomials), libm is within
/// an ulp of the exact value.
fn transcendental(choices: &mut Choices<'_>, depth: u32) -> (String, Tolerance) {
    let x = float_expression(choices, depth);
    match choices.pick(12) {
        // Cephes-style range reduction and polynomials: an absolute error of a few 1e-7.
        0 => (format!("sin(clamp({x}, -100.0, 100.0))"), Tolerance::Absolute(5e-7)),
        1 => (format!("cos(clamp({x}, -100.0, 100.0))"), Tolerance::Absolute(5e-7)),
        // exp2(x * log2(e)): the rounding of the product grows with |x|.
        2 => (format!("exp(clamp({x}, -80.0, 80.0))"), Tolerance::Exponential(4)),
        3 => (format!("exp2(clamp({x}, -120.0, 120.0))"), Tolerance::Exponential(4)),
        // log2 from the exponent and a polynomial of the mantissa: absolute near 1.
        4 => (format!("log(abs({x}))"), Tolerance::Absolute(4e-7)),
        5 => (format!("log2(abs({x}))"), Tolerance::Absolute(4e-7)),
        6 => {
            let y = float_expression(choices, depth);
            // exp2(y * log2(x)): log2's absolute error of about 1e-7 is multiplied by y.
            (format!("pow(abs({x}), clamp({y}, -8.0, 8.0))"), Tolerance::Exponential(16))
        }
        // NIR's degree-11 polynomial for atan: about 2e-5 relative.
        7 => (format!("atan({x})"), Tolerance::Relative(3e-5)),
        8 => {
            let y = float_expression(choices, depth);
            (format!("atan({x}, {y})"), Tolerance::Relative(3e-5))
        }
        // A short polynomial with a square root (Abramowitz and Stegun): about 2e-4 absolute.
        9 => (format!("asin(clamp({x}, -1.0, 1.0))"), Tolerance::Absolute(5e-4)),
        10 => (format!("acos(clamp({x}, -1.0, 1.0))"), Tolerance::Absolute(5e-4)),
        _ => (format!("tan(clamp({x}, -1.5, 1.5))"), Tolerance::Relative(2e-6)),
    }
}

const RANDOM_FRAGMENT_HEADER: &str = "#version 330\nuniform float s[64];\nuniform vec4 q[32];\nuniform int i;\nuniform int j;\nout vec4 color;\n";

/// A uniform value: mostly ordinary numbers, sometimes the extremes.
fn float_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => (-16i32..16).prop_map(|n| n as f32 * 0.25),
        6 => -1000.0f32..1000.0,
        1 => prop::sample::select(vec![0.0f32, -0.0, 1e30, -1e30, 1e-30, 3e38, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, 1e-39]),
    ]
}

fn int_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => (-20i32..20).prop_map(|n| n as f32),
        1 => prop::sample::select(vec![0.0f32, 2147483520.0, -2147483648.0, 65536.0]),
    ]
}

/// The same without -0.0, for the transcendental test: NIR rewrites `atan(sqrt(y), x)` so that
/// `sqrt(-0.0)` there gives NaN instead of the -π that `atan(-0.0, x)` gives (the signed-zero
/// cases of every built-in are rows of the tables above).
fn float_value_without_negative_zero() -> impl Strategy<Value = f32> {
    float_value().prop_map(|x| if x == 0.0 { 0.0 } else { x })
}

fn uniform_set() -> impl Strategy<Value = BTreeMap<String, Vec<f32>>> {
    uniform_set_of(float_value().boxed())
}

fn uniform_set_of(float: BoxedStrategy<f32>) -> impl Strategy<Value = BTreeMap<String, Vec<f32>>> {
    (
        prop::collection::vec(float.clone(), SCALAR_LEAVES as usize),
        prop::collection::vec(float, 4 * VECTOR_LEAVES as usize),
        prop::collection::vec(int_value(), 2),
    )
        .prop_map(|(scalars, vectors, ints)| {
            BTreeMap::from([
                ("s".to_owned(), scalars),
                ("q".to_owned(), vectors),
                ("i".to_owned(), vec![ints[0]]),
                ("j".to_owned(), vec![ints[1]]),
            ])
        })
}

/// Runs one random shader on both backends and returns the disagreements.
fn compare_random_shader(
    body: &str,
    tolerances: [Tolerance; 4],
    uniform_sets: &[BTreeMap<String, Vec<f32>>],
) -> Result<Vec<String>, TestCaseError> {
    let fragment = format!("{RANDOM_FRAGMENT_HEADER}void main() {{ color = {body}; }}\n");
    let submission = shadegrade::reference::from_shaders("random", PASS_THROUGH_VERTEX, &fragment);
    let program = glsl::compile_program(&submission, 0, 1);
    // naga folds constant subexpressions and refuses, say, a constant division by zero.
    prop_assume!(program.linked(), "does not compile");
    let entry = EntryPoint::for_stage(&program.fragment)
        .expect("the interpreter takes every random shader");
    let gpu = gpu_colors(&program, uniform_sets);
    let mut failures = Vec::new();
    for (uniforms, gpu) in uniform_sets.iter().zip(gpu) {
        let cpu = cpu_color::<f32>(&entry, &program, uniforms);
        for component in 0..4 {
            if !agrees(f64::from(gpu[component]), cpu[component], tolerances[component]) {
                let listed: Vec<String> = uniforms
                    .iter()
                    .map(|(name, values)| {
                        let values: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
                        format!("{name}={}", values.join(","))
                    })
                    .collect();
                let uniforms = listed.join(";");
                failures.push(format!(
                    "component {component}: GPU {} ({:08x}), CPU {} ({:08x}), {:?}\n  uniforms {uniforms}\n  shader: color = {body};",
                    gpu[component],
                    gpu[component].to_bits(),
                    cpu[component],
                    (cpu[component] as f32).to_bits(),
                    tolerances[component],
                ));
            }
        }
    }
    Ok(failures)
}

proptest! {
    // The seed is fixed so that every run checks the same shaders; each case compiles one
    // random shader and runs it under several sets of uniforms in one GPU submission.
    #![proptest_config(ProptestConfig {
        cases: 48,
        max_shrink_iters: 256,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_e7ec),
        ..ProptestConfig::default()
    })]

    /// Arithmetic, comparisons, conversions, swizzles, constructors, matrix products and the
    /// built-ins computed exactly (min, max, clamp, floor, sqrt, normalize, dot, cross, ...):
    /// the interpreter's f32 is the GPU's, bit for bit (NaN as NaN, +0 as -0).
    #[test]
    fn random_exact_expressions_match_the_gpu_bit_for_bit(
        choices in prop::collection::vec(any::<u32>(), 64),
        uniform_sets in prop::collection::vec(uniform_set(), 6),
    ) {
        let mut choices = Choices::new(&choices, false);
        let body = vector_expression(&mut choices, 4, 4);
        let failures = compare_random_shader(&body, [Tolerance::Exact; 4], &uniform_sets)?;
        prop_assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// The same with `mix`, `smoothstep` and `reflect` too, within 2 ulps: NIR lowers
    /// these to several operations and optimizes them together with the operations around
    /// them (it reassociates and refactors inexactly), so about one shader in a hundred rounds
    /// its last bit differently; alone, each is bit-exact (the tables above).
    #[test]
    fn random_composite_expressions_match_the_gpu_within_two_ulps(
        choices in prop::collection::vec(any::<u32>(), 64),
        uniform_sets in prop::collection::vec(uniform_set(), 6),
    ) {
        let mut choices = Choices::new(&choices, true);
        let body = vector_expression(&mut choices, 4, 4);
        let failures = compare_random_shader(&body, [Tolerance::Ulps(2); 4], &uniform_sets)?;
        prop_assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// Transcendental built-ins of exact expressions, each within its tolerance.
    #[test]
    fn random_transcendental_expressions_match_the_gpu_within_tolerance(
        choices in prop::collection::vec(any::<u32>(), 64),
        uniform_sets in prop::collection::vec(uniform_set_of(float_value_without_negative_zero().boxed()), 6),
    ) {
        let mut choices = Choices::new(&choices, true);
        let parts: Vec<(String, Tolerance)> = (0..4).map(|_| transcendental(&mut choices, 2)).collect();
        let body = format!("vec4({})", parts.iter().map(|(text, _)| text.as_str()).collect::<Vec<_>>().join(", "));
        let tolerances = [parts[0].1, parts[1].1, parts[2].1, parts[3].1];
        let failures = compare_random_shader(&body, tolerances, &uniform_sets)?;
        prop_assert!(failures.is_empty(), "{}", failures.join("\n"));
    }
}

// ---- whole programs ----

/// The uniforms of a rubric scene on the built-in teapot, rounded to f32 as a GPU gets them,
/// and the same values back in f64 for the model (so both sides start from the same numbers).
fn scene_uniforms(scene: &str) -> (BTreeMap<String, Vec<f32>>, BTreeMap<String, Vec<f64>>) {
    let rubric = Rubric::builtin();
    let scene = rubric.scenes.iter().find(|s| s.name == scene).expect("the rubric has the scene");
    let mesh = scene.load_model().expect("the built-in teapot");
    let uniforms = scene.uniforms_for(&mesh);
    let single: BTreeMap<String, Vec<f32>> = uniforms
        .iter()
        .map(|(name, values)| (name.clone(), values.iter().map(|&v| v as f32).collect()))
        .collect();
    let widened = single
        .iter()
        .map(|(name, values)| (name.clone(), values.iter().map(|&v| f64::from(v)).collect()))
        .collect();
    (single, widened)
}

fn vertex_inputs(position: [f32; 3], normal: [f32; 3]) -> [Value; 2] {
    let p = position.map(f64::from);
    let n = normal.map(f64::from);
    [Value::vec(&[p[0], p[1], p[2], 1.0]), Value::vec(&[n[0], n[1], n[2], 0.0])]
}

fn relative_error(actual: f64, expected: f64) -> f64 {
    (actual - expected).abs() / expected.abs().max(1e-3)
}

/// Runs a Phong vertex program (the lecture's form: `aPosition`, `aNormal` in, `vColor` and
/// `gl_Position` out) at teapot vertices in f32 and f64 and compares with the f64 model of
/// `src/phong/` (`shade_vertex`): f64 to 1e-12, f32 to 1e-5 (relative).
fn check_against_model(program: &Program, scene: &str) {
    let (uniforms, widened) = scene_uniforms(scene);
    let lighting = Lighting::from_uniforms(&widened);
    let transform = Transform::from_uniforms(&widened);
    let packed = pack_uniforms(program, &uniforms).expect("the scene's uniforms pack");
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let entry = EntryPoint::for_stage(&program.vertex).expect("the interpreter takes the shader");
    let mesh = shadegrade::model::builtin_teapot();
    let mut single = entry.invocation::<f32>(&resources, &RunOptions::default()).unwrap();
    let mut double = entry.invocation::<f64>(&resources, &RunOptions::default()).unwrap();
    for index in [0, 17, 250, 399, mesh.positions.len() - 1] {
        let (position, normal) = (mesh.positions[index], mesh.normals[index]);
        let model = phong::shade_vertex(
            &lighting,
            &transform,
            glam::DVec3::from(position.map(f64::from)),
            glam::DVec3::from(normal.map(f64::from)),
        );
        let inputs = vertex_inputs(position, normal);
        for (precision, outputs, limit) in [
            ("f32", single.run(&inputs).unwrap().clone(), 1e-5),
            ("f64", double.run(&inputs).unwrap().clone(), 1e-12),
        ] {
            let color = outputs.location(0).expect("vColor").components().to_vec();
            let position = outputs.position().expect("gl_Position").components().to_vec();
            // The rewrite's main maps GL's clip z to wgpu's: z' = (z + w) / 2.
            let clip = model.clip;
            let expected_position = [clip.x, clip.y, 0.5 * (clip.z + clip.w), clip.w];
            for k in 0..4 {
                assert!(
                    relative_error(color[k], model.color[k]) < limit,
                    "{precision} vColor[{k}] at vertex {index}: {} against the model's {}",
                    color[k],
                    model.color[k]
                );
                assert!(
                    relative_error(position[k], expected_position[k]) < limit,
                    "{precision} gl_Position[{k}] at vertex {index}: {} against {}",
                    position[k],
                    expected_position[k]
                );
            }
        }
    }
}

#[test]
fn the_lecture_vertex_shader_matches_the_f64_model() {
    let submission = shadegrade::reference::submission();
    let program = glsl::compile_program(&submission, 0, 1);
    assert!(program.linked());
    for scene in ["diffuse_ambient_1", "diffuse_ambient_3", "colored", "quadratic", "off_center"] {
        check_against_model(&program, scene);
    }
}

#[test]
fn kim_reference_c_matches_the_f64_model() {
    let submission = intake::load(Path::new("submissions/kim_reference.c")).expect("readable");
    let pair = intake::pick_pair(&submission, None, None).expect("a pair");
    let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
    assert!(program.linked());
    check_against_model(&program, "diffuse_ambient_1");
}

/// Describes the lecture's stages: attributes and varyings by location, the built-ins.
#[test]
fn inputs_and_outputs_are_described_by_location_and_built_in() {
    let submission = shadegrade::reference::submission();
    let program = glsl::compile_program(&submission, 0, 1);
    let vertex = EntryPoint::for_stage(&program.vertex).unwrap();
    let described = |interfaces: &[Interface]| -> Vec<(Option<String>, Binding, ValueKind, u32)> {
        interfaces.iter().map(|i| (i.name.clone(), i.binding, i.kind, i.size)).collect()
    };
    assert_eq!(
        described(vertex.inputs()),
        vec![
            (Some("aPosition".into()), Binding::Location(0), ValueKind::Float, 4),
            (Some("aNormal".into()), Binding::Location(1), ValueKind::Float, 4),
        ]
    );
    assert_eq!(
        described(vertex.outputs()),
        vec![
            (Some("vColor".into()), Binding::Location(0), ValueKind::Float, 4),
            (Some("gl_Position".into()), Binding::BuiltIn(BuiltIn::Position), ValueKind::Float, 4),
        ]
    );
    let fragment = EntryPoint::for_stage(&program.fragment).unwrap();
    assert_eq!(
        described(fragment.inputs()),
        vec![(Some("vColor".into()), Binding::Location(0), ValueKind::Float, 4)]
    );
    // The 8-bit colour and its unclamped copy, where the rewrite puts them (the coverage
    // output between them is added by `render` to the module it draws, not to the program).
    assert_eq!(
        described(fragment.outputs()),
        vec![
            (Some("sg_Color".into()), Binding::Location(COLOR_LOCATION), ValueKind::Float, 4),
            (
                Some("sg_FloatColor".into()),
                Binding::Location(FLOAT_COLOR_LOCATION),
                ValueKind::Float,
                4
            ),
        ]
    );

    // Built-in inputs: gl_FragCoord, gl_FrontFacing, and the vertex and instance index (in
    // Vulkan GLSL's names: the rewrite does not map GL's gl_VertexID and gl_InstanceID yet).
    let (_, program) = compile(
        "#version 450\nlayout(location = 0) in vec4 aPosition;\nlayout(location = 0) out float id;\nvoid main() { id = float(gl_VertexIndex * 10 + gl_InstanceIndex); gl_Position = aPosition; }\n",
        "#version 450\nlayout(location = 0) in float id;\nlayout(location = 0) out vec4 color;\nvoid main() { color = vec4(gl_FragCoord.xy, gl_FrontFacing ? 1.0 : -1.0, id); }\n",
    );
    let vertex = EntryPoint::for_stage(&program.vertex).unwrap();
    let bindings: Vec<Binding> = vertex.inputs().iter().map(|i| i.binding).collect();
    assert!(bindings.contains(&Binding::BuiltIn(BuiltIn::VertexIndex)));
    assert!(bindings.contains(&Binding::BuiltIn(BuiltIn::InstanceIndex)));
    let inputs: Vec<Value> = vertex
        .inputs()
        .iter()
        .map(|input| match input.binding {
            Binding::BuiltIn(BuiltIn::VertexIndex) => Value::uint(7),
            Binding::BuiltIn(BuiltIn::InstanceIndex) => Value::uint(2),
            _ => Value::vec(&[0.0, 0.0, 0.0, 1.0]),
        })
        .collect();
    let outputs = vertex.run::<f32>(&inputs, &Resources::new(), &RunOptions::default()).unwrap();
    assert_eq!(outputs.location(0).unwrap().components(), &[72.0]);

    let fragment = EntryPoint::for_stage(&program.fragment).unwrap();
    let inputs: Vec<Value> = fragment
        .inputs()
        .iter()
        .map(|input| match input.binding {
            Binding::BuiltIn(BuiltIn::Position) => Value::vec(&[10.5, 20.5, 0.25, 1.0]),
            Binding::BuiltIn(BuiltIn::FrontFacing) => Value::bool(false),
            _ => Value::float(3.0),
        })
        .collect();
    let outputs = fragment.run::<f32>(&inputs, &Resources::new(), &RunOptions::default()).unwrap();
    assert_eq!(
        outputs.location(FLOAT_COLOR_LOCATION).unwrap().components(),
        &[10.5, 20.5, -1.0, 3.0]
    );
}

/// `modf` and `frexp` are in naga's IR but not in its GLSL front end (naga 30 leaves them out,
/// gfx-rs/naga#2526), so no student shader reaches them: they are checked through a WGSL
/// module, by hand, and not against lavapipe.
#[test]
fn modf_and_frexp_give_both_parts() {
    let wgsl = "
struct U { a: f32, b: f32, c: f32, d: f32 }
@group(0) @binding(0) var<uniform> u: U;
@fragment
fn main() -> @location(0) vec4<f32> {
    let m = modf(u.a);
    let e = frexp(u.b);
    return vec4<f32>(m.fract, m.whole, e.fract, f32(e.exp));
}
";
    let module = naga::front::wgsl::parse_str(wgsl).expect("the WGSL parses");
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .expect("the WGSL validates");
    let entry = EntryPoint::new(&module, &info, naga::ShaderStage::Fragment).unwrap();
    let rows: [([f32; 2], [f64; 4]); 6] = [
        ([2.75, 8.0], [0.75, 2.0, 0.5, 4.0]),
        ([-2.75, -0.375], [-0.75, -2.0, -0.75, -1.0]),
        ([0.0, 0.0], [0.0, 0.0, 0.0, 0.0]),
        ([1e20, 3e38], [0.0, f64::from(1e20f32), f64::from(3e38f32) / 2f64.powi(128), 128.0]),
        // modf is `x - trunc(x)`, so an infinity has a NaN part; frexp is libm's, which gives
        // an infinity or a NaN back with exponent 0.
        ([INF as f32, INF as f32], [NAN, INF, INF, 0.0]),
        ([NAN as f32, -INF as f32], [NAN, NAN, -INF, 0.0]),
    ];
    for (inputs, expected) in rows {
        let bytes: Vec<u8> =
            [inputs[0], inputs[1], 0.0, 0.0].iter().flat_map(|x| x.to_le_bytes()).collect();
        let resources = Resources::new().with_uniform_buffer(0, 0, &bytes);
        let outputs = entry.run::<f32>(&[], &resources, &RunOptions::default()).unwrap();
        let actual = outputs.location(0).unwrap().components();
        let same = actual.iter().zip(expected).all(|(&x, y)| x == y || (x.is_nan() && y.is_nan()));
        assert!(same, "modf({}), frexp({}): {actual:?}, not {expected:?}", inputs[0], inputs[1]);
    }
}

/// A small fragment program over the uniforms `a`..`d` with a body of its own (helper
/// functions before `main`), run on the CPU in f32.
fn run_fragment_program(functions: &str, body: &str, values: [f32; 4]) -> [f64; 4] {
    let fragment = format!(
        "#version 330\nuniform float a;\nuniform float b;\nuniform float c;\nuniform float d;\nout vec4 color;\n{functions}\nvoid main() {{\n{body}\n}}\n"
    );
    let (_, program) = compile(PASS_THROUGH_VERTEX, &fragment);
    let entry = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
    cpu_color::<f32>(&entry, &program, &uniforms_abcd(values))
}

#[test]
fn helper_functions_with_in_out_and_inout_parameters() {
    let functions = "
void split(in vec3 v, out float len, out vec3 direction) { len = length(v); direction = v / len; }
void accumulate(inout vec4 sum, vec4 x) { sum += x; x = vec4(0.0); }
float twice(float x) { x = x * 2.0; return x; }
float early(float x) { if (x > 1.0) { return 1.0; } return x; }";
    let body = "
    float len; vec3 direction; split(vec3(a, b, 0.0), len, direction);
    vec4 sum = vec4(1.0); vec4 x = vec4(c); accumulate(sum, x); accumulate(sum, x);
    float t = twice(d);
    color = vec4(len, direction.y, sum.x + x.x, t + early(a) + early(0.5));";
    // len 5, direction (0.6, 0.8); sum 1 + 2c, x unchanged (an `in` copy); twice(d) = 2d, d unchanged.
    assert_eq!(
        run_fragment_program(functions, body, [3.0, 4.0, 2.0, 0.25]),
        [5.0, 0.8f32 as f64, 7.0, 2.0]
    );
}

#[test]
fn loops_with_break_continue_and_nesting() {
    let body = "
    float sum = 0.0;
    for (int i = 0; i < 10; i++) { if (i == 2) continue; if (i == 6) break; sum += float(i); }
    float product = 1.0; int k = 0;
    while (k < int(a)) { k++; product *= 2.0; }
    float nested = 0.0;
    for (int i = 0; i < 4; i++) { for (int j = 0; j < 4; j++) { if (j > i) break; nested += 1.0; } }
    int n = 0; do { n += 3; } while (n < 10);
    color = vec4(sum, product, nested, float(n));";
    // 0 + 1 + 3 + 4 + 5 = 13; 2^5; 1 + 2 + 3 + 4 = 10; 3, 6, 9, 12.
    assert_eq!(run_fragment_program("", body, [5.0, 0.0, 0.0, 0.0]), [13.0, 32.0, 10.0, 12.0]);
}

#[test]
fn switch_with_fall_through_and_default() {
    let functions = "
float pick(int k) {
    float r = 0.0;
    switch (k) {
        case 0: r = 10.0; break;
        case 1:
        case 2: r = 20.0;
        case 3: r += 1.0; break;
        default: r = -1.0;
        case 5: r -= 5.0;
    }
    return r;
}";
    let body = "color = vec4(pick(int(a)), pick(int(b)), pick(int(c)), pick(int(d)));";
    // 0 -> 10; 1 -> 21 (falls into 2 and 3); 4 -> default -1 then falls into 5: -6; 5 -> -5.
    assert_eq!(
        run_fragment_program(functions, body, [0.0, 1.0, 4.0, 5.0]),
        [10.0, 21.0, -6.0, -5.0]
    );
    assert_eq!(
        run_fragment_program(functions, body, [2.0, 3.0, 7.0, -1.0]),
        [21.0, 1.0, -6.0, -6.0]
    );
}

#[test]
fn struct_uniforms_and_arrays_of_them() {
    let fragment = "#version 330
struct Light { vec4 position; vec3 color; float k; };
uniform Light light;
uniform Light lights[2];
uniform float a;
out vec4 color;
void main() { color = vec4(light.color * light.k, lights[int(a)].k + lights[1].position.y); }
";
    let (_, program) = compile(PASS_THROUGH_VERTEX, fragment);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let uniforms = BTreeMap::from([
        ("light".to_owned(), vec![1.0, 2.0, 3.0, 4.0, 0.5, 0.25, 1.0, 2.0]),
        (
            "lights".to_owned(),
            vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0, 0.0, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0, 20.0],
        ),
        ("a".to_owned(), vec![0.0]),
    ]);
    assert_eq!(cpu_color::<f32>(&entry, &program, &uniforms), [1.0, 0.5, 2.0, 17.0]);
}

#[test]
fn discard_ends_the_fragment_without_colour() {
    let body = "if (a > 0.5) discard; color = vec4(a);";
    let fragment =
        format!("#version 330\nuniform float a;\nout vec4 color;\nvoid main() {{ {body} }}\n");
    let (_, program) = compile(PASS_THROUGH_VERTEX, &fragment);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    for (value, discarded) in [(0.25f32, false), (0.75, true)] {
        let packed =
            pack_uniforms(&program, &BTreeMap::from([("a".to_owned(), vec![value])])).unwrap();
        let outputs = entry
            .run::<f32>(
                &[],
                &Resources::from_uniform_buffers(&packed.buffers),
                &RunOptions::default(),
            )
            .unwrap();
        assert_eq!(outputs.discarded, discarded, "a = {value}");
        if !discarded {
            assert_eq!(outputs.location(FLOAT_COLOR_LOCATION).unwrap().components(), &[0.25; 4]);
        }
    }
}

/// A local copied into another keeps the value it had then, however the first changes later,
/// and a local declared without a value is zero until written: the fast list reads a copy's
/// source in place of its destination only where the source does not change again, and drops
/// a local's zero only where it is overwritten before it is read.
#[test]
fn a_copy_keeps_the_value_its_source_had() {
    let body = "float x = a; float y = x; x = b; float z; z += y; float w = z; z = c; \
                color = vec4(y, x, w, z + d);";
    let color = run_fragment_program("", body, [3.0, 5.0, 0.25, 1.0]);
    assert_eq!(color, [3.0, 5.0, 3.0, 1.25]);
}

/// Private globals start from their initializer in every invocation: nothing leaks from one
/// invocation to the next.
#[test]
fn every_invocation_starts_afresh() {
    let fragment = "#version 330\nuniform float a;\nin float x;\nout vec4 color;\nfloat total = 1.0;\nvoid add(float v) { total += v; }\nvoid main() { float local; local += x; add(x); color = vec4(total, local, a, 0.0); }\n";
    let (_, program) = compile(
        "#version 330\nin vec4 aPosition;\nout float x;\nvoid main() { x = 1.0; gl_Position = aPosition; }\n",
        fragment,
    );
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let packed = pack_uniforms(&program, &BTreeMap::from([("a".to_owned(), vec![2.0])])).unwrap();
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let mut invocation = entry.invocation::<f32>(&resources, &RunOptions::default()).unwrap();
    for x in [5.0, 7.0, 5.0] {
        let outputs = invocation.run(&[Value::float(x)]).unwrap();
        assert_eq!(
            outputs.location(FLOAT_COLOR_LOCATION).unwrap().components(),
            &[1.0 + x, x, 2.0, 0.0]
        );
    }
}

/// Out-of-range indices, as wgpu's bounds-check policy on Vulkan makes them: clamped into
/// vectors, matrices and local arrays; into a uniform array, the bytes at that offset of the
/// buffer (zero past its end). The GPU agrees.
#[test]
fn out_of_range_indices_follow_the_bounds_check_policy() {
    let fragment = "#version 330
uniform float a;
uniform float b;
uniform float arr[3];
uniform vec4 after;
out vec4 color;
void main() {
    float local[3] = float[3](1.0, 2.0, 3.0);
    vec4 v = vec4(5.0, 6.0, 7.0, 8.0);
    color = vec4(arr[int(a)], local[int(a)], v[int(b)], mat2(1.0, 2.0, 3.0, 4.0)[int(b)].y);
}
";
    let (_, program) = compile(PASS_THROUGH_VERTEX, fragment);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let set = |a: f32, b: f32| {
        BTreeMap::from([
            ("arr".to_owned(), vec![10.0, 20.0, 30.0]),
            ("after".to_owned(), vec![40.0, 50.0, 60.0, 70.0]),
            ("a".to_owned(), vec![a]),
            ("b".to_owned(), vec![b]),
        ])
    };
    // std140: a at 0, b at 4, arr at 16, 32, 48 (a 16-byte stride), after at 64, 80 bytes in all.
    let cases = [
        ((1.0, 1.0), [20.0, 2.0, 6.0, 4.0]),
        // arr[3] is `after.x`; arr[-1] reads 16 bytes before arr: `a` itself.
        ((3.0, 4.0), [40.0, 3.0, 8.0, 4.0]),
        ((-1.0, -1.0), [-1.0, 3.0, 8.0, 4.0]),
        // Past the buffer's end: zero.
        ((4.0, 9.0), [0.0, 3.0, 8.0, 4.0]),
        ((1000.0, 2.0), [0.0, 3.0, 7.0, 4.0]),
    ];
    let sets: Vec<_> = cases.iter().map(|((a, b), _)| set(*a, *b)).collect();
    let gpu = gpu_colors(&program, &sets);
    for ((inputs, expected), (uniforms, gpu)) in cases.iter().zip(sets.iter().zip(gpu)) {
        let cpu = cpu_color::<f32>(&entry, &program, uniforms);
        assert_eq!(&cpu, expected, "CPU with (a, b) = {inputs:?}");
        assert_eq!(gpu.map(f64::from), cpu, "the GPU disagrees with (a, b) = {inputs:?}");
    }
}

/// f32 rounds as the GPU does; f64 widens every float (for the stability analysis).
#[test]
fn f32_and_f64_modes_differ_where_f32_rounds() {
    let body = "color = vec4(a + 1.0, (a + b) - a, d * 1e-3 * 1e-3, c);";
    let fragment = format!(
        "#version 330\nuniform float a;\nuniform float b;\nuniform float c;\nuniform float d;\nout vec4 color;\nvoid main() {{ {body} }}\n"
    );
    let (_, program) = compile(PASS_THROUGH_VERTEX, &fragment);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let uniforms = BTreeMap::from([
        ("a".to_owned(), vec![16777216.0]),
        ("b".to_owned(), vec![1e-3]),
        ("c".to_owned(), vec![0.1]),
        ("d".to_owned(), vec![1e-33]),
    ]);
    let single = cpu_color::<f32>(&entry, &program, &uniforms);
    let double = cpu_color::<f64>(&entry, &program, &uniforms);
    assert_eq!(single[0], 16777216.0, "2^24 + 1 rounds back to 2^24 in f32");
    assert_eq!(double[0], 16777217.0);
    assert_eq!(single[1], 0.0, "1e-3 is lost next to 2^24 in f32");
    assert!((double[1] - f64::from(1e-3f32)).abs() < 1e-8, "{}", double[1]);
    assert_eq!(single[2], 0.0, "1e-39 is subnormal: flushed in f32");
    assert!(double[2] > 0.0, "kept in f64");
    // The same f32 uniform, widened exactly.
    assert_eq!(double[3], f64::from(0.1f32));
}

// ---- the budget ----

/// The fragment program's loop (and whatever else) with a fresh budget.
fn budget_program(body: &str) -> (Submission, Program) {
    let fragment =
        format!("#version 330\nuniform float a;\nout vec4 color;\nvoid main() {{\n{body}\n}}\n");
    compile(PASS_THROUGH_VERTEX, &fragment)
}

fn run_with_budget<F: Float>(program: &Program, budget: u64) -> Result<[f64; 4], ExecError> {
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let packed = pack_uniforms(program, &BTreeMap::from([("a".to_owned(), vec![1.0])])).unwrap();
    let outputs = entry.run::<F>(
        &[],
        &Resources::from_uniform_buffers(&packed.buffers),
        &RunOptions { budget },
    )?;
    Ok(outputs.location(FLOAT_COLOR_LOCATION).unwrap().components().try_into().unwrap())
}

fn line_of(submission: &Submission, program: &Program, error: &ExecError) -> u32 {
    let span = error.span().expect("the error has a span");
    exec::locate(submission, &program.fragment, span).expect("in the student's text").line
}

#[test]
fn an_honest_loop_of_100000_iterations_fits_the_default_budget() {
    let (_, program) = budget_program(
        "    float sum = 0.0;\n    for (int i = 0; i < 100000; i++) { sum += a; }\n    color = vec4(sum);",
    );
    assert_eq!(run_with_budget::<f32>(&program, exec::DEFAULT_BUDGET).unwrap()[0], 100000.0);
    // A smaller budget stops the same loop, at its line.
    let (submission, program) = budget_program(
        "    float sum = 0.0;\n    for (int i = 0; i < 100000; i++) { sum += a; }\n    color = vec4(sum);",
    );
    let error = run_with_budget::<f32>(&program, 10_000).unwrap_err();
    assert!(matches!(error, ExecError::Budget { budget: 10_000, .. }), "{error:?}");
    assert_eq!(line_of(&submission, &program, &error), 6, "the line of the `for`");
}

/// A counter that sticks at 2^24 in f32 never reaches the end: the budget stops it, with the
/// loop's line, the same way on every machine; in f64 the same loop ends after four rounds.
#[test]
fn a_loop_stuck_at_two_to_the_24_spends_the_budget() {
    let (submission, program) = budget_program(
        "    float n = 0.0;\n    for (float i = 16777216.0; i < 16777220.0; i += a) {\n        n += 1.0;\n    }\n    color = vec4(n);",
    );
    let first = run_with_budget::<f32>(&program, exec::DEFAULT_BUDGET).unwrap_err();
    let second = run_with_budget::<f32>(&program, exec::DEFAULT_BUDGET).unwrap_err();
    assert_eq!(first, second, "deterministic");
    assert!(matches!(first, ExecError::Budget { budget: exec::DEFAULT_BUDGET, .. }), "{first:?}");
    assert_eq!(line_of(&submission, &program, &first), 6, "the line of the `for`");
    assert_eq!(run_with_budget::<f64>(&program, exec::DEFAULT_BUDGET).unwrap()[0], 4.0);
}

/// The span is the innermost loop running when the budget runs out, even in a called function.
#[test]
fn the_budget_names_the_innermost_running_loop() {
    let fragment = "#version 330
uniform float a;
out vec4 color;
float spin(float x) {
    while (x > 0.0) {
        x += a;
    }
    return x;
}
void main() {
    float s = 0.0;
    for (int i = 0; i < 3; i++) {
        s += spin(a);
    }
    color = vec4(s);
}
";
    let (submission, program) = compile(PASS_THROUGH_VERTEX, fragment);
    let error = run_with_budget::<f32>(&program, 5000).unwrap_err();
    assert_eq!(line_of(&submission, &program, &error), 5, "the `while` inside spin()");
    assert!(error.to_string().contains("5000 operations"), "{error}");
}

// ---- the trace ----

/// The 1-based line of the first occurrence of `needle` in a file of the submission.
fn line_in_file(submission: &Submission, needle: &str) -> u32 {
    let file = &submission.files[0];
    let offset = file.text.find(needle).unwrap_or_else(|| panic!("`{needle}` is in the file"));
    file.line_column(offset).line
}

/// The text of the student's file a trace step's span covers.
fn step_text<'s>(
    submission: &'s Submission,
    stage: &glsl::CompiledStage,
    span: exec::Span,
) -> Option<&'s str> {
    let location = exec::locate(submission, stage, span)?;
    let file = submission.files.iter().find(|file| file.path == location.file)?;
    file.text.get(location.range)
}

#[test]
fn the_trace_gives_dot_l_n_at_its_line_in_kim_reference_c() {
    let submission = intake::load(Path::new("submissions/kim_reference.c")).unwrap();
    let pair = intake::pick_pair(&submission, None, None).unwrap();
    let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
    let (uniforms, widened) = scene_uniforms("diffuse_ambient_1");
    let packed = pack_uniforms(&program, &uniforms).unwrap();
    let entry = EntryPoint::for_stage(&program.vertex).unwrap();
    let mesh = shadegrade::model::builtin_teapot();
    let (position, normal) = (mesh.positions[250], mesh.normals[250]);
    let trace = entry
        .trace::<f32>(
            &vertex_inputs(position, normal),
            &Resources::from_uniform_buffers(&packed.buffers),
            &RunOptions::default(),
        )
        .unwrap();
    assert!(trace.result.is_ok());
    assert!(trace.first_non_finite.is_none());

    let texts: Vec<Option<&str>> =
        trace.steps.iter().map(|step| step_text(&submission, &program.vertex, step.span)).collect();
    // Every step is in the student's own text (none in the rewrite's `main`).
    assert!(texts.iter().all(Option::is_some), "{texts:?}");
    let dot =
        texts.iter().position(|text| *text == Some("dot(L, N)")).expect("dot(L, N) is traced");
    let step = &trace.steps[dot];
    assert_eq!(step.operation, "dot");
    let location = exec::locate(&submission, &program.vertex, step.span).unwrap();
    assert_eq!(location.line, line_in_file(&submission, "max(dot(L, N), 0.0)"));
    assert!(location.file.ends_with("kim_reference.c"));

    let model = phong::shade_vertex(
        &Lighting::from_uniforms(&widened),
        &Transform::from_uniforms(&widened),
        glam::DVec3::from(position.map(f64::from)),
        glam::DVec3::from(normal.map(f64::from)),
    );
    let exec::Scalar::Float(value) = step.value[0] else { panic!("a float") };
    assert!(relative_error(value, model.n_dot_l) < 1e-5, "{value} against {}", model.n_dot_l);

    // In evaluation order: L and N are loaded before the dot, its max after.
    let before = |text: &str| texts[..dot].contains(&Some(text));
    assert!(before("L") && before("N"));
    assert!(texts[dot + 1..].contains(&Some("max(dot(L, N), 0.0)")));
    // Sub-expressions have whole spans: field selections and built-in calls.
    assert!(texts.contains(&Some("light_att.x")));
    assert!(texts.contains(&Some("normalize(vNormal.xyz)")));
}

/// A constructor of constants runs once, when the invocation is set up, yet the trace still
/// shows it, with its value, before the expression that uses it.
#[test]
fn the_trace_shows_constants_computed_once() {
    let (submission, program) = budget_program(
        "    vec4 tint = vec4(0.25, 0.5, 0.75, 1.0);\n    vec4 grey = vec4(0.5);\n    color = tint * grey * a;",
    );
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let packed = pack_uniforms(&program, &BTreeMap::from([("a".to_owned(), vec![2.0])])).unwrap();
    let trace = entry
        .trace::<f32>(
            &[],
            &Resources::from_uniform_buffers(&packed.buffers),
            &RunOptions::default(),
        )
        .unwrap();
    let texts: Vec<Option<&str>> = trace
        .steps
        .iter()
        .map(|step| step_text(&submission, &program.fragment, step.span))
        .collect();
    let floats = |index: usize| -> Vec<f64> {
        trace.steps[index]
            .value
            .iter()
            .map(|scalar| match scalar {
                exec::Scalar::Float(x) => *x,
                other => panic!("a float, not {other:?}"),
            })
            .collect()
    };
    let grey = texts.iter().position(|text| *text == Some("vec4(0.5)")).expect("traced");
    assert_eq!(floats(grey), [0.5; 4]);
    let product = texts.iter().position(|text| *text == Some("tint * grey")).expect("traced");
    assert!(grey < product, "{texts:?}");
    assert_eq!(floats(product), [0.125, 0.25, 0.375, 0.5]);
    assert_eq!(
        trace.result.unwrap().location(FLOAT_COLOR_LOCATION).unwrap().components(),
        &[0.25, 0.5, 0.75, 1.0]
    );
}

#[test]
fn the_trace_names_the_first_nan_normalize_of_a_zero_vector() {
    let vertex = "#version 120
attribute vec4 aPosition;
attribute vec4 aNormal;
uniform vec4 light_position;
varying vec4 vColor;
void main() {
    vec3 N = normalize(aNormal.xyz);
    vec3 L = normalize(light_position.xyz - aPosition.xyz);
    vColor = vec4(max(dot(L, N), 0.0));
    gl_Position = aPosition;
}
";
    let fragment = "#version 120\nvarying vec4 vColor;\nvoid main() { gl_FragColor = vColor; }\n";
    let (submission, program) = compile(vertex, fragment);
    let packed = pack_uniforms(
        &program,
        &BTreeMap::from([("light_position".to_owned(), vec![1.0, 2.0, 3.0, 1.0])]),
    )
    .unwrap();
    let entry = EntryPoint::for_stage(&program.vertex).unwrap();
    let inputs = vertex_inputs([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
    let trace = entry
        .trace::<f32>(
            &inputs,
            &Resources::from_uniform_buffers(&packed.buffers),
            &RunOptions::default(),
        )
        .unwrap();
    let first = trace.first_non_finite.expect("a NaN is made");
    assert_eq!(first.operation, "normalize of a zero vector gives NaN");
    assert!(first.value.is_nan());
    let location = exec::locate(&submission, &program.vertex, first.span).unwrap();
    assert_eq!(location.line, 7);
    assert_eq!(step_text(&submission, &program.vertex, first.span), Some("normalize(aNormal.xyz)"));
    let step = first.step.expect("the step that recorded it");
    assert_eq!(trace.steps[step].span, first.span);
    // The NaN goes on into the colour: max(NaN, 0) is 0 (a NaN argument gives the other).
    let outputs = trace.result.unwrap();
    assert_eq!(outputs.location(0).unwrap().components(), &[0.0; 4]);
}

#[test]
fn the_trace_names_a_division_by_zero_and_survives_the_budget() {
    let body = "    float k = 1.0 / (a - 1.0);\n    float n = 0.0;\n    while (n >= 0.0) { n += k; }\n    color = vec4(n);";
    let (submission, program) = budget_program(body);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let packed = pack_uniforms(&program, &BTreeMap::from([("a".to_owned(), vec![1.0])])).unwrap();
    let trace = entry
        .trace::<f32>(
            &[],
            &Resources::from_uniform_buffers(&packed.buffers),
            &RunOptions { budget: 2000 },
        )
        .unwrap();
    let first = trace.first_non_finite.as_ref().expect("1 / 0");
    assert_eq!(first.operation, "division by zero gives an infinity");
    assert_eq!(exec::locate(&submission, &program.fragment, first.span).unwrap().line, 5);
    // The loop never ends (n is +Inf): the steps up to the budget are kept.
    let error = trace.result.as_ref().unwrap_err();
    assert_eq!(line_of(&submission, &program, error), 7);
    assert!(trace.steps.len() > 100);
}

// ---- refused constructs ----

#[test]
fn derivatives_are_refused_with_the_students_line() {
    let fragment = "#version 330\nuniform float a;\nout vec4 color;\nvoid main() {\n    color = vec4(dFdx(a));\n}\n";
    let (submission, program) = compile(PASS_THROUGH_VERTEX, fragment);
    let error = EntryPoint::for_stage(&program.fragment).unwrap_err();
    let ExecError::Unsupported { construct, span } = &error else { panic!("{error:?}") };
    assert!(construct.contains("derivatives (`dFdx`"), "{construct}");
    assert_eq!(exec::locate(&submission, &program.fragment, *span).unwrap().line, 5);
    assert!(error.to_string().starts_with("the CPU interpreter does not support derivatives"));
}

/// Textures never reach the interpreter from a student's legacy GLSL (the rewrite reports a
/// sampler first), but a module that has one is refused by name, at the sampling call.
#[test]
fn texture_sampling_is_refused_naming_it() {
    let source = "#version 450
layout(set = 0, binding = 0) uniform texture2D t;
layout(set = 0, binding = 1) uniform sampler s;
layout(location = 0) out vec4 color;
void main() { color = texture(sampler2D(t, s), vec2(0.5)); }
";
    let options = naga::front::glsl::Options::from(naga::ShaderStage::Fragment);
    let module =
        naga::front::glsl::Frontend::default().parse(&options, source).expect("naga parses it");
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .expect("valid");
    let error = EntryPoint::new(&module, &info, naga::ShaderStage::Fragment).unwrap_err();
    let ExecError::Unsupported { construct, span } = &error else { panic!("{error:?}") };
    assert!(construct.contains("texture"), "{construct}");
    let text = &source[span.to_range().expect("a span")];
    assert!(text.contains("sampler2D(t, s)"), "the span covers the sampling call: `{text}`");
    // No vertex entry point in a fragment module.
    assert!(matches!(
        EntryPoint::new(&module, &info, naga::ShaderStage::Vertex),
        Err(ExecError::NoEntryPoint { stage: "vertex" })
    ));
}

// ---- coverage ----

/// One row of the coverage table.
struct Coverage {
    shader: String,
    outcome: Result<usize, String>,
}

/// Every compiling shader of every submission under `root`, translated and run once (zero
/// inputs, zero uniforms).
fn coverage(root: &Path) -> Vec<Coverage> {
    let mut entries: Vec<_> =
        std::fs::read_dir(root).expect("readable").map(|e| e.unwrap().path()).collect();
    entries.sort();
    let mut rows = Vec::new();
    for path in entries {
        let Ok(submission) = intake::load(&path) else { continue };
        for index in 0..submission.shaders.len() {
            let (stage, _) = glsl::compile_shader(&submission, index);
            if !stage.compiled() {
                continue;
            }
            let name = format!(
                "{}: {} ({})",
                path.file_name().unwrap().to_string_lossy(),
                submission.shaders[index].name,
                glsl::stage_word(stage.stage)
            );
            let outcome = EntryPoint::for_stage(&stage)
                .map_err(|error| {
                    let line = error
                        .span()
                        .and_then(|span| exec::locate(&submission, &stage, span))
                        .map_or(String::new(), |location| format!(" (line {})", location.line));
                    format!("refused: {error}{line}")
                })
                .and_then(|entry| {
                    let buffers: Vec<(u32, Vec<u8>)> = stage
                        .buffer_sizes
                        .iter()
                        .map(|&(binding, size)| {
                            (binding, vec![0u8; size.next_multiple_of(16) as usize])
                        })
                        .collect();
                    let mut resources = Resources::new();
                    for (binding, bytes) in &buffers {
                        resources = resources.with_uniform_buffer(0, *binding, bytes);
                    }
                    let inputs: Vec<Value> = entry.inputs().iter().map(Value::zero).collect();
                    entry
                        .run::<f32>(&inputs, &resources, &RunOptions::default())
                        .map(|_| entry.operation_count())
                        .map_err(|error| format!("failed: {error}"))
                });
            rows.push(Coverage { shader: name, outcome });
        }
    }
    rows
}

fn print_coverage(title: &str, rows: &[Coverage]) {
    println!("{title}: {} compiling shaders", rows.len());
    println!("| shader | on the CPU |\n| --- | --- |");
    for row in rows {
        match &row.outcome {
            Ok(operations) => println!("| {} | supported ({operations} operations) |", row.shader),
            Err(why) => println!("| {} | {why} |", row.shader),
        }
    }
    let supported = rows.iter().filter(|row| row.outcome.is_ok()).count();
    println!("{title}: {supported} of {} supported", rows.len());
}

/// Every compiling shader of the example class and of the corpus runs on the CPU: they are the
/// coverage target. The table is printed (`cargo test --test tests exec::coverage -- --nocapture`).
#[test]
fn coverage_of_the_example_class_and_the_corpus() {
    let class = coverage(&Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions"));
    print_coverage("submissions/", &class);
    assert!(class.len() >= 16, "the example class has its shaders");
    let refused: Vec<&Coverage> = class.iter().filter(|row| row.outcome.is_err()).collect();
    assert!(
        refused.is_empty(),
        "{:?}",
        refused.iter().map(|r| (&r.shader, &r.outcome)).collect::<Vec<_>>()
    );

    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus/submissions");
    if !corpus.is_dir() {
        assert!(
            std::env::var("SHADEGRADE_REQUIRE_CORPUS").as_deref() != Ok("1"),
            "SHADEGRADE_REQUIRE_CORPUS=1 but ../shared/corpus/submissions is not in this checkout"
        );
        println!("skipped: ../shared/corpus/submissions is not in this checkout");
        return;
    }
    let rows = coverage(&corpus);
    print_coverage("corpus", &rows);
    assert!(rows.len() >= 40, "the corpus has its compiling shaders");
    let refused: Vec<&Coverage> = rows.iter().filter(|row| row.outcome.is_err()).collect();
    assert!(
        refused.is_empty(),
        "{:?}",
        refused.iter().map(|r| (&r.shader, &r.outcome)).collect::<Vec<_>>()
    );
}

// ---- work done once: what depends only on uniforms, computed when an invocation is set up ----

/// Each output's components as bits (so that NaNs compare), or the error.
fn output_bits(result: Result<&Outputs, &ExecError>) -> Result<(bool, Vec<Vec<u64>>), String> {
    match result {
        Ok(outputs) => Ok((
            outputs.discarded,
            outputs
                .values
                .iter()
                .map(|(_, value)| value.components().iter().map(|x| x.to_bits()).collect())
                .collect(),
        )),
        Err(error) => Err(format!("{error:?}")),
    }
}

/// Runs every compiling shader under `root` on uniform bytes and inputs that vary, the way a
/// run does (what depends only on uniforms computed once, at set-up) and the way a trace does
/// (every operation in every invocation), in f32 and f64, three invocations each on the same
/// registers: the same bits. Returns how many shaders ran and how many operations moved.
fn hoisting_changes_nothing_under(root: &Path) -> (usize, usize) {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        state =
            state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        // Floats in [-2, 2), a few of them zero.
        let x = ((state >> 40) as f64 / (1u64 << 24) as f64) * 4.0 - 2.0;
        if (state >> 20).is_multiple_of(16) { 0.0 } else { x }
    };
    let mut entries: Vec<_> =
        std::fs::read_dir(root).expect("readable").map(|e| e.unwrap().path()).collect();
    entries.sort();
    let (mut shaders, mut moved) = (0, 0);
    for path in entries {
        let Ok(submission) = intake::load(&path) else { continue };
        for index in 0..submission.shaders.len() {
            let (stage, _) = glsl::compile_shader(&submission, index);
            let Ok(entry) = stage.compiled().then(|| EntryPoint::for_stage(&stage)).transpose()
            else {
                continue;
            };
            let Some(entry) = entry else { continue };
            let buffers: Vec<(u32, Vec<u8>)> = stage
                .buffer_sizes
                .iter()
                .map(|&(binding, size)| {
                    let words = size.next_multiple_of(16) as usize / 4;
                    let bytes = (0..words).flat_map(|_| (next() as f32).to_le_bytes()).collect();
                    (binding, bytes)
                })
                .collect();
            let mut resources = Resources::new();
            for (binding, bytes) in &buffers {
                resources = resources.with_uniform_buffer(0, *binding, bytes);
            }
            let options = RunOptions { budget: 20_000 };
            let inputs: Vec<Vec<Value>> = (0..3)
                .map(|_| {
                    entry
                        .inputs()
                        .iter()
                        .map(|interface| {
                            let components: Vec<f64> =
                                (0..interface.size).map(|_| next()).collect();
                            match interface.kind {
                                ValueKind::Float => Value::vec(&components),
                                _ => Value::zero(interface),
                            }
                        })
                        .collect()
                })
                .collect();
            let name = format!("{}: {}", path.display(), submission.shaders[index].name);
            fn compare<F: Float>(
                entry: &EntryPoint,
                resources: &Resources<'_>,
                options: &RunOptions,
                inputs: &[Vec<Value>],
                name: &str,
            ) {
                let mut fast = entry.invocation::<F>(resources, options).expect("sets up");
                let mut full = entry.invocation::<F>(resources, options).expect("sets up");
                for (round, inputs) in inputs.iter().enumerate() {
                    let ran = output_bits(fast.run(inputs).as_ref().map(|outputs| *outputs));
                    let trace = full.trace(inputs);
                    let traced = output_bits(trace.result.as_ref());
                    assert_eq!(ran, traced, "{name}, invocation {round} in {}", F::NAME);
                }
            }
            compare::<f32>(&entry, &resources, &options, &inputs, &name);
            compare::<f64>(&entry, &resources, &options, &inputs, &name);
            shaders += 1;
            moved += entry.set_up_once_count();
        }
    }
    (shaders, moved)
}

/// Every shader of the class and the corpus gives the same bits with what depends only on
/// uniforms done once or every time.
#[test]
fn work_that_depends_only_on_uniforms_is_done_once_and_changes_nothing() {
    let (shaders, moved) =
        hoisting_changes_nothing_under(&Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions"));
    assert!(shaders >= 16 && moved > 0, "{shaders} shaders, {moved} operations moved");
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus/submissions");
    if !corpus.is_dir() {
        assert!(
            std::env::var("SHADEGRADE_REQUIRE_CORPUS").as_deref() != Ok("1"),
            "SHADEGRADE_REQUIRE_CORPUS=1 but ../shared/corpus/submissions is not in this checkout"
        );
        return;
    }
    let (shaders, moved) = hoisting_changes_nothing_under(&corpus);
    println!("corpus: {shaders} shaders, {moved} operations done once");
    assert!(shaders >= 40 && moved > 0, "{shaders} shaders, {moved} operations moved");
}

/// The lecture's vertex shader computes `uscale * utranslate`, its inverse and transpose, and
/// `light_ambient * material_ambient` from uniforms only; its fragment shader reads none.
#[test]
fn the_lecture_shaders_uniform_only_work_is_done_once() {
    let program = glsl::compile_program(&shadegrade::reference::submission(), 0, 1);
    let vertex = EntryPoint::for_stage(&program.vertex).expect("the interpreter takes it");
    // The uniform loads, the two products, inverse, transpose and the ambient product at least.
    assert!(vertex.set_up_once_count() >= 6, "{} operations done once", vertex.set_up_once_count());
    let fragment = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
    assert_eq!(fragment.set_up_once_count(), 0, "the fragment shader reads no uniform");
}

// ---- lanes and pass-through: the CPU backend's fast paths give run()'s results ----

/// A fragment shader as students write one with branches: a lit and an unlit side, a loop
/// whose trip count depends on the input, a switch, and a `discard` on part of the range.
const BRANCHY_FRAGMENT: &str = "#version 330
in vec3 vNormal;
in float vDepth;
uniform vec3 lightDir;
out vec4 fragColor;
void main() {
    vec3 n = normalize(vNormal);
    float lambert = dot(n, lightDir);
    vec3 color;
    if (lambert > 0.0) {
        color = vec3(lambert);
    } else {
        color = vec3(0.1, 0.0, -lambert);
    }
    int steps = int(vDepth * 4.0);
    for (int i = 0; i < steps; i++) {
        color *= 0.9;
        if (i == 2) continue;
        color += 0.01;
    }
    switch (steps) {
        case 0: color.g += 0.5; break;
        case 3: color.r = 1.0; break;
        default: break;
    }
    if (vDepth > 1.7) discard;
    fragColor = vec4(color, 1.0);
}
";

const VARYING_VERTEX: &str = "#version 330
in vec4 aPosition;
out vec3 vNormal;
out float vDepth;
void main() { vNormal = aPosition.xyz; vDepth = aPosition.w; gl_Position = aPosition; }
";

/// Inputs over the branches: normals on both sides of the light, depths 0 to 2 (0 to 8 loop
/// rounds, past the discard), a zero normal (a NaN), in an order that mixes them.
fn branchy_inputs() -> Vec<Vec<Value>> {
    (0..75)
        .map(|i| {
            let t = f64::from(i);
            let normal = if i == 40 {
                [0.0, 0.0, 0.0]
            } else {
                [(t * 0.7).sin(), (t * 1.3).cos(), 0.5 - (t * 0.37) % 1.0]
            };
            vec![Value::vec(&normal), Value::float((t * 0.61) % 2.0)]
        })
        .collect()
}

fn branchy_entry() -> (Program, EntryPoint) {
    let (_, program) = compile(VARYING_VERTEX, BRANCHY_FRAGMENT);
    let entry = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
    (program, entry)
}

fn light_uniforms() -> BTreeMap<String, Vec<f32>> {
    BTreeMap::from([("lightDir".to_string(), vec![0.0, 0.6, 0.8])])
}

/// Every output of every lane of `inputs`, run in batches of `exec::LANES`, and the same by
/// run(): equal bit for bit (NaN included) where the lane finished, discards in the same lanes.
fn lanes_agree_with_run<F: Float>(budget: u64) -> Result<usize, (ExecError, ExecError)> {
    let (program, entry) = branchy_entry();
    let packed = pack_uniforms(&program, &light_uniforms()).expect("uniforms pack");
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let options = RunOptions { budget };
    let mut single = entry.invocation::<F>(&resources, &options).expect("binds");
    let mut lanes = single.lanes();
    let inputs = branchy_inputs();
    let mut discarded = 0;
    for (number, batch) in inputs.chunks(exec::LANES).enumerate() {
        if number % 2 == 0 {
            for (lane, values) in batch.iter().enumerate() {
                for (index, value) in values.iter().enumerate() {
                    lanes.set_input(lane, index, value.components());
                }
            }
        } else {
            // Each component of every lane's input at once, as the CPU backend sets a run of
            // fragments (a component past an input's size reads as zero, and is ignored).
            for index in 0..batch[0].len() {
                for component in 0..4 {
                    lanes.set_input_component(index, component, 0, batch.len(), |lane| {
                        batch[lane][index].components().get(component).copied().unwrap_or(0.0)
                    });
                }
            }
        }
        let together = lanes.run(batch.len());
        let alone: Vec<Result<exec::Outputs, ExecError>> =
            batch.iter().map(|values| single.run(values).cloned()).collect();
        // A batch fails as the first of its lanes that fails alone fails.
        if let Err(error) = together {
            let first = alone.iter().find_map(|result| result.as_ref().err());
            return Err((error, first.expect("a lane that fails alone").clone()));
        }
        for (lane, (values, alone)) in batch.iter().zip(alone).enumerate() {
            let alone = alone.unwrap_or_else(|error| panic!("lanes ran, run() gave {error:?}"));
            assert_eq!(lanes.finished(lane), !alone.discarded, "lane {lane}'s discard");
            discarded += usize::from(alone.discarded);
            if alone.discarded {
                continue;
            }
            for (index, (_, value)) in alone.values.iter().enumerate() {
                let expected: Vec<u64> = value.components().iter().map(|x| x.to_bits()).collect();
                let got: Vec<u64> = lanes.output(lane, index)[..expected.len()]
                    .iter()
                    .map(|x| x.to_bits())
                    .collect();
                assert_eq!(got, expected, "lane {lane}, output {index}, {values:?}");
                let at_once = lanes.output_lanes(index)[lane].map(f64::to_bits);
                assert_eq!(at_once, lanes.output(lane, index).map(f64::to_bits), "output_lanes");
            }
        }
    }
    Ok(discarded)
}

#[test]
fn lanes_give_what_one_invocation_at_a_time_gives() {
    // Divergent branches, loops and discards, in f32 and f64; some lanes discard.
    let discarded = lanes_agree_with_run::<f32>(exec::DEFAULT_BUDGET).expect("within budget");
    assert!(discarded > 0 && discarded < 75, "{discarded} of 75 discarded: the test needs both");
    lanes_agree_with_run::<f64>(exec::DEFAULT_BUDGET).expect("within budget");
    // A budget too small for the longest loop stops the lanes as it stops run(), at the
    // same place.
    let (together, alone) =
        lanes_agree_with_run::<f32>(40).expect_err("40 operations are too few for 8 rounds");
    assert_eq!(format!("{together:?}"), format!("{alone:?}"));
    assert!(matches!(together, ExecError::Budget { budget: 40, .. }), "{together:?}");
}

#[test]
fn a_fragment_shader_that_only_moves_values_is_a_pass_through() {
    let moves = "#version 330
in vec3 vColor;
in float vAlpha;
out vec4 fragColor;
void main() {
    vec3 c = vColor;
    vec4 result = vec4(c.x, c.y, c.z, vAlpha);
    fragColor = result;
}
";
    let vertex = "#version 330
in vec4 aPosition;
out vec3 vColor;
out float vAlpha;
void main() { vColor = aPosition.xyz; vAlpha = aPosition.w; gl_Position = aPosition; }
";
    let (_, program) = compile(vertex, moves);
    let entry = EntryPoint::for_stage(&program.fragment).expect("the interpreter takes it");
    let packed = pack_uniforms(&program, &BTreeMap::new()).expect("uniforms pack");
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let mut invocation = entry.invocation::<f32>(&resources, &RunOptions::default()).unwrap();
    let pass_through = invocation.pass_through().expect("only copies: a pass-through");
    // Values that f32 rounds, a NaN and an infinity come out as run() gives them.
    for (color, alpha) in [([0.1, 0.7, 1.0 / 3.0], 0.9), ([NAN, INF, -0.0], 1e-40)] {
        let inputs = [Value::vec(&color), Value::float(alpha)];
        let outputs = invocation.run(&inputs).expect("runs").clone();
        for (index, (_, value)) in outputs.values.iter().enumerate() {
            let got = pass_through.output(index, |input| {
                let mut components = [0.0; 4];
                let given = inputs[input].components();
                components[..given.len()].copy_from_slice(given);
                components
            });
            let expected: Vec<u64> = value.components().iter().map(|x| x.to_bits()).collect();
            let got: Vec<u64> = got[..expected.len()].iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, expected, "output {index} for {inputs:?}");
        }
    }
    // Any arithmetic, a branch or a discard is not.
    let (program, entry) = branchy_entry();
    let packed = pack_uniforms(&program, &light_uniforms()).expect("uniforms pack");
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let invocation = entry.invocation::<f32>(&resources, &RunOptions::default()).unwrap();
    assert!(invocation.pass_through().is_none());
    let scaled = moves.replace("vec3 c = vColor;", "vec3 c = vColor * 0.5;");
    let (_, program) = compile(vertex, &scaled);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let resources = Resources::new();
    let invocation = entry.invocation::<f32>(&resources, &RunOptions::default()).unwrap();
    assert!(invocation.pass_through().is_none(), "vColor * 0.5 is arithmetic");
    // Arithmetic on uniforms alone is done when the invocation is set up: what is left moves
    // its result, a constant.
    let lit = expression_fragment("a * b, c, d, 1.0");
    let (_, program) = compile(PASS_THROUGH_VERTEX, &lit);
    let entry = EntryPoint::for_stage(&program.fragment).unwrap();
    let packed = pack_uniforms(&program, &uniforms_abcd([1.5, 2.0, 3.0, 4.0])).unwrap();
    let resources = Resources::from_uniform_buffers(&packed.buffers);
    let invocation = entry.invocation::<f32>(&resources, &RunOptions::default()).unwrap();
    let pass_through = invocation.pass_through().expect("a * b is done at set-up");
    let constant = pass_through.output(0, |_| unreachable!("no input"));
    assert_eq!(constant, [3.0, 3.0, 4.0, 1.0]);
}
