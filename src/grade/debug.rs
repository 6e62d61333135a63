//! The debugger's data (`shadegrade debug`): at one pixel of one scene, which triangle's
//! fragment the CPU backend writes there, the vertex stage traced at that triangle's three
//! vertices and the fragment stage at the pixel, each as the student's own source lines with
//! the values computed on them, the first NaN or Inf named, and the lecture's formula (the f64
//! reference) at the same pixel. `report::debug` says it in words; this only computes.
//!
//! Tests: `tests/debug.rs`.

use std::collections::BTreeMap;

use serde::Serialize;

use super::scenes::PreparedScene;
use crate::bind::Bindings;
use crate::exec::{self, Resources, RunOptions, Trace};
use crate::glsl::{CompiledStage, Program};
use crate::intake::files::file_name;
use crate::intake::{Stage, Submission};
use crate::phong::{self, Interpolation, Lighting, Transform};
use crate::render::{self, PipelineOptions, RenderError, RenderInput};

/// One expression of a line and its value in each traced invocation (the three vertices, or
/// the one fragment); `None` where an invocation did not evaluate it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpressionValues {
    /// The expression as the student wrote it (whitespace collapsed).
    pub expression: String,
    /// Its GLSL type.
    #[serde(rename = "type")]
    pub glsl_type: String,
    pub values: Vec<Option<Vec<f64>>>,
    /// Some value is NaN or infinite.
    pub non_finite: bool,
}

/// One source line that computed something.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineValues {
    pub file: String,
    pub line: u32,
    /// The line as the student wrote it.
    pub text: String,
    /// Its outermost expressions (a sub-expression's value is inside its parent's), in order.
    pub expressions: Vec<ExpressionValues>,
}

/// Where the first NaN or infinity came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstNonFinite {
    pub file: String,
    pub line: u32,
    /// "normalize of a zero vector", "division by zero".
    pub operation: String,
    /// Which invocation: the vertex (0 to 2) or 0 for the fragment.
    pub invocation: usize,
}

/// One stage's traces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageTrace {
    pub stage: Stage,
    pub lines: Vec<LineValues>,
    pub first_non_finite: Option<FirstNonFinite>,
    /// An invocation that did not finish (its budget), in words.
    pub error: Option<String>,
}

/// The lecture's formula at the pixel, in f64 (per-vertex shading, as the lecture's program).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceAtPixel {
    pub n_dot_l: f64,
    pub distance: f64,
    pub attenuation: f64,
    pub ambient: [f64; 4],
    pub diffuse: [f64; 4],
    pub color: [f64; 4],
}

/// The lecture's vertex shader at one vertex, in f64: the quantities a student's vertex lines
/// compute, to line up beside them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LectureVertex {
    /// `N`, the transformed normal, normalized.
    pub normal: [f64; 3],
    /// `L`, from the vertex to the light, normalized.
    pub light: [f64; 3],
    pub distance: f64,
    /// `dot(L, N)` before the clamp.
    pub n_dot_l: f64,
    pub attenuation: f64,
    pub ambient: [f64; 4],
    pub diffuse: [f64; 4],
    /// `vColor`, unclamped.
    pub color: [f64; 4],
}

/// Everything the debugger found at one pixel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PixelDebug {
    pub scene: String,
    /// `[column, row from the top]`.
    pub pixel: [u32; 2],
    pub covered: bool,
    /// When not covered: the nearest pixel the model covers.
    pub nearest: Option<[u32; 2]>,
    pub triangle: Option<usize>,
    pub vertices: Option<[u32; 3]>,
    /// The vertices' perspective-correct weights at the pixel.
    pub weights: Option<[f64; 3]>,
    pub vertex: Option<StageTrace>,
    pub fragment: Option<StageTrace>,
    /// The fragment's unclamped colour.
    pub color: Option<[f64; 4]>,
    /// The lecture's formula at the pixel, when the reference covers it.
    pub reference: Option<ReferenceAtPixel>,
    /// The lecture's vertex shader at the triangle's three vertices, with the scene's values.
    pub reference_vertices: Option<[LectureVertex; 3]>,
}

/// Traces `program` at `pixel` of `prepared`, its inputs bound by `bindings`.
pub fn debug_pixel(
    submission: &Submission,
    program: &Program,
    bindings: &Bindings,
    prepared: &PreparedScene,
    pixel: [u32; 2],
) -> Result<PixelDebug, RenderError> {
    let (uniforms, _) = bindings.fitted(program, &prepared.uniforms);
    let input = RenderInput {
        mesh: (&prepared.mesh).into(),
        uniforms: &uniforms,
        resolution: prepared.scene.resolution,
        background: prepared.scene.background.map(|value| value as f32),
    };
    let options = PipelineOptions {
        attributes: bindings.attributes.clone(),
        float_image: true,
        ..PipelineOptions::default()
    };
    let traced = render::trace_pixel(program, &options, &input, pixel)?;
    let lecture_uniforms = traced_uniforms(prepared);
    let mut debug = PixelDebug {
        scene: prepared.scene.name.clone(),
        pixel,
        covered: false,
        nearest: None,
        triangle: None,
        vertices: None,
        weights: None,
        vertex: None,
        fragment: None,
        color: None,
        reference: reference_at(prepared, &lecture_uniforms, pixel),
        reference_vertices: None,
    };
    let (hit, vertex_inputs) = match traced.hit {
        Ok(hit) => hit,
        Err(nearest) => {
            debug.nearest = nearest;
            return Ok(debug);
        }
    };
    let resources = Resources::from_uniform_buffers(&traced.buffers);
    let options = RunOptions::default();
    let vertex_traces: Vec<Trace> = vertex_inputs
        .iter()
        .map(|inputs| traced.vertex.trace::<f32>(inputs, &resources, &options))
        .collect::<Result<_, _>>()
        .map_err(|error| RenderError::Unsupported { stage: Stage::Vertex, error })?;
    let fragment_trace =
        traced
            .fragment
            .trace::<f32>(&hit.fragment_inputs, &resources, &options)
            .map_err(|error| RenderError::Unsupported { stage: Stage::Fragment, error })?;
    debug.color = fragment_trace.result.as_ref().ok().and_then(|outputs| {
        let value = outputs.location(crate::glsl::adapt::FLOAT_COLOR_LOCATION)?;
        let c = value.components();
        Some([0, 1, 2, 3].map(|i| c.get(i).copied().unwrap_or(1.0)))
    });
    debug.covered = true;
    debug.triangle = Some(hit.triangle);
    debug.vertices = Some(hit.vertices);
    debug.reference_vertices =
        Some(hit.vertices.map(|index| lecture_vertex(prepared, &lecture_uniforms, index as usize)));
    debug.weights = Some(hit.weights);
    debug.vertex = Some(stage_trace(submission, &program.vertex, &vertex_traces));
    debug.fragment =
        Some(stage_trace(submission, &program.fragment, std::slice::from_ref(&fragment_trace)));
    Ok(debug)
}

/// The traces of one stage as source lines with values.
fn stage_trace(submission: &Submission, stage: &CompiledStage, traces: &[Trace]) -> StageTrace {
    // (file, line) -> (file byte range -> (type, is a call, one value per invocation)).
    type Expressions = BTreeMap<(usize, usize), (String, bool, Vec<Option<Vec<f64>>>)>;
    let mut lines: BTreeMap<(String, u32), Expressions> = BTreeMap::new();
    let mut texts: BTreeMap<(String, u32), String> = BTreeMap::new();
    let mut first_non_finite = None;
    let mut error = None;
    for (invocation, trace) in traces.iter().enumerate() {
        for step in &trace.steps {
            let Some(place) = exec::locate(submission, stage, step.span) else { continue };
            let Some(file) = submission.files.iter().find(|file| file.path == place.file) else {
                continue;
            };
            let name = file_name(&place.file);
            let key = (name.clone(), place.line);
            let line_range = file.line_range(place.line);
            let line_text = file.text.get(line_range.clone()).unwrap_or("").trim_end().to_owned();
            texts.entry(key.clone()).or_insert(line_text);
            let values: Vec<f64> = step.value.iter().map(|scalar| scalar.to_f64()).collect();
            let entry = lines
                .entry(key)
                .or_default()
                .entry((place.range.start, place.range.end))
                .or_insert_with(|| {
                    let call = CALLS.contains(&step.operation);
                    (step.glsl_type.to_string(), call, vec![None; traces.len()])
                });
            entry.2[invocation] = Some(values);
        }
        if first_non_finite.is_none()
            && let Some(found) = &trace.first_non_finite
            && let Some(place) = exec::locate(submission, stage, found.span)
        {
            first_non_finite = Some(FirstNonFinite {
                file: file_name(&place.file),
                line: place.line,
                operation: found.operation.clone(),
                invocation,
            });
        }
        if error.is_none()
            && let Err(failed) = &trace.result
        {
            error = Some(failed.to_string());
        }
    }
    let mut out = Vec::new();
    for ((name, line), expressions) in lines {
        let text = texts.remove(&(name.clone(), line)).unwrap_or_default();
        let file = submission.files.iter().find(|file| file_name(&file.path) == name);
        // The outermost expressions (one inside another is part of its value), and the
        // built-in calls inside them (`dot(L, N)` inside `max(dot(L, N), 0.0) * ...`).
        let ranges: Vec<(usize, usize)> = expressions.keys().copied().collect();
        let outermost = |range: &(usize, usize)| {
            !ranges.iter().any(|other| other != range && other.0 <= range.0 && range.1 <= other.1)
        };
        // In the order they are computed: the inner ones first.
        let mut shown: Vec<_> =
            expressions.iter().filter(|(range, (_, call, _))| *call || outermost(range)).collect();
        shown.sort_by_key(|((start, end), _)| (*end, std::cmp::Reverse(*start)));
        let expressions = shown
            .into_iter()
            .map(|(&(start, end), (glsl_type, _, values))| {
                let expression = file
                    .and_then(|file| file.text.get(start..end))
                    .unwrap_or("")
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" ");
                let non_finite = values.iter().flatten().flatten().any(|value| !value.is_finite());
                ExpressionValues {
                    expression,
                    glsl_type: glsl_type.clone(),
                    values: values.clone(),
                    non_finite,
                }
            })
            .collect();
        out.push(LineValues { file: name, line, text, expressions });
    }
    StageTrace { stage: stage.stage, lines: out, first_non_finite, error }
}

/// The built-in functions whose value the debugger shows even inside a larger expression.
const CALLS: [&str; 22] = [
    "dot",
    "cross",
    "normalize",
    "length",
    "distance",
    "max",
    "min",
    "clamp",
    "pow",
    "sqrt",
    "inversesqrt",
    "reflect",
    "mix",
    "inverse",
    "transpose",
    "abs",
    "exp",
    "log",
    "step",
    "smoothstep",
    "faceforward",
    "refract",
];

/// The lecture's vertex shader at vertex `index` of the scene's model, with `uniforms`
/// ([`traced_uniforms`]).
fn lecture_vertex(
    prepared: &PreparedScene,
    uniforms: &BTreeMap<String, Vec<f64>>,
    index: usize,
) -> LectureVertex {
    let lighting = Lighting::from_uniforms(uniforms);
    let position = glam::DVec3::from_array(prepared.mesh.positions[index].map(f64::from));
    let normal = glam::DVec3::from_array(prepared.mesh.normals[index].map(f64::from));
    let shade =
        phong::shade_vertex(&lighting, &Transform::from_uniforms(uniforms), position, normal);
    LectureVertex {
        normal: shade.normal.to_array(),
        light: (lighting.light_point() - shade.position).normalize().to_array(),
        distance: shade.distance,
        n_dot_l: shade.n_dot_l,
        attenuation: shade.attenuation,
        ambient: shade.ambient.to_array(),
        diffuse: shade.diffuse.to_array(),
        color: shade.color.to_array(),
    }
}

/// The values the student's program is traced with (the viewer's sliders move them), in f64:
/// the scene's own where they are the scene's, to the last bit, else the f32 values widened.
fn traced_uniforms(prepared: &PreparedScene) -> BTreeMap<String, Vec<f64>> {
    let own = prepared.scene.uniforms_for(&prepared.mesh);
    prepared
        .uniforms
        .iter()
        .map(|(name, values)| {
            let widened: Vec<f64> = values.iter().map(|&value| f64::from(value)).collect();
            let scene_value = own.get(name).filter(|exact| {
                exact.len() == values.len()
                    && exact.iter().zip(values).all(|(&exact, &value)| exact as f32 == value)
            });
            (name.clone(), scene_value.cloned().unwrap_or(widened))
        })
        .collect()
}

/// The lecture's formula at the pixel, from the f64 reference's per-vertex drawing with
/// `uniforms` ([`traced_uniforms`]).
fn reference_at(
    prepared: &PreparedScene,
    uniforms: &BTreeMap<String, Vec<f64>>,
    pixel: [u32; 2],
) -> Option<ReferenceAtPixel> {
    let image = phong::render_reference(
        &prepared.mesh.positions,
        &prepared.mesh.normals,
        &prepared.mesh.triangles,
        &Lighting::from_uniforms(uniforms),
        &Transform::from_uniforms(uniforms),
        prepared.scene.resolution,
        prepared.scene.background,
        Interpolation::PerVertex,
    )
    .ok()?;
    if pixel[0] >= image.width || pixel[1] >= image.height {
        return None;
    }
    let index = image.index(pixel[0], pixel[1]);
    let probe = image.probe[index]?;
    Some(ReferenceAtPixel {
        n_dot_l: probe.n_dot_l,
        distance: probe.distance,
        attenuation: probe.attenuation,
        ambient: probe.ambient.to_array(),
        diffuse: probe.diffuse.to_array(),
        color: image.color[index].to_array(),
    })
}

/// The debugger at one of the probes grading ran (`shadegrade debug --probe ID`): the
/// student's program at the probe's point, its lines with their values, and the lecture's
/// colour there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeDebug {
    /// The probe's id, as evidence names it (`attenuation.d8.1,1,1`).
    pub probe: String,
    /// The roles' values and the model-space point and normal.
    pub inputs: BTreeMap<String, Vec<f64>>,
    pub n_dot_l: f64,
    pub distance: f64,
    pub vertex: StageTrace,
    pub fragment: StageTrace,
    /// The student's unclamped colour; `None` when the fragment was discarded.
    pub color: Option<[f64; 4]>,
    /// What the lecture's formula gives there.
    pub expected: [f64; 3],
    /// The first computation at this probe that leaves the lecture's quantities for good
    /// (`probe::Divergence`), read from this probe's trace as grading reads each probe's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub leaves: Option<crate::probe::Divergence>,
}

/// What `--probe ID` can fail with besides rendering.
#[derive(Debug, thiserror::Error)]
pub enum ProbeDebugError {
    #[error("no probe `{id}`; the probes are named like {examples}")]
    Unknown { id: String, examples: String },
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Traces `program` at the HW#22 probe `id`, its inputs bound by `bindings`.
pub fn debug_probe(
    submission: &Submission,
    program: &Program,
    bindings: &Bindings,
    id: &str,
) -> Result<ProbeDebug, ProbeDebugError> {
    let probes = crate::probe::hw22::probes();
    let Some(probe) = probes.iter().find(|probe| probe.id == id) else {
        let examples: Vec<&str> =
            probes.iter().step_by(10).map(|probe| probe.id.as_str()).collect();
        return Err(ProbeDebugError::Unknown { id: id.to_owned(), examples: examples.join(", ") });
    };
    let (uniforms, _) = bindings.fitted(program, &probe.values());
    let point = [probe.position, probe.normal];
    let (vertex, fragment, run) =
        trace_point(submission, program, bindings, &uniforms, point, crate::probe::WINDOW)?;
    let traces = run.traces.as_ref().expect("traced when asked");
    let leaves = crate::probe::divergence(submission, program, probe, traces, run.color);
    let color = run.color;
    Ok(ProbeDebug {
        probe: probe.id.clone(),
        inputs: probe.inputs(),
        n_dot_l: probe.n_dot_l,
        distance: probe.distance,
        vertex,
        fragment,
        color,
        expected: crate::probe::formula::Formula::LECTURE.color(probe),
        leaves,
    })
}

/// The student's program at one model-space point (`[position, normal]`), traced in f32 on the
/// CPU interpreter: the vertex stage there and the fragment stage as a fragment exactly at it
/// (`render::PointPipeline`, as the probes run), as source lines, and the run itself (its
/// unclamped colour and both traces).
fn trace_point(
    submission: &Submission,
    program: &Program,
    bindings: &Bindings,
    uniforms: &BTreeMap<String, Vec<f32>>,
    [position, normal]: [[f32; 3]; 2],
    resolution: [u32; 2],
) -> Result<(StageTrace, StageTrace, render::PointRun), RenderError> {
    let options =
        PipelineOptions { attributes: bindings.attributes.clone(), ..PipelineOptions::default() };
    let pipeline = render::PointPipeline::new(program, &options)?;
    let run = pipeline.run(uniforms, position, normal, resolution, render::Precision::F32, true)?;
    let [vertex, fragment] = run.traces.as_ref().expect("traced when asked");
    Ok((
        stage_trace(submission, &program.vertex, std::slice::from_ref(vertex)),
        stage_trace(submission, &program.fragment, std::slice::from_ref(fragment)),
        run,
    ))
}

/// The debugger at one vertex of a scene's model (`shadegrade debug --vertex N`): the vertex
/// stage there, and the fragment stage as a fragment exactly at that vertex gets its outputs,
/// beside the lecture's vertex shader in f64 at the same vertex.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VertexDebug {
    pub scene: String,
    pub vertex: usize,
    /// Model space, as `aPosition.xyz` and `aNormal.xyz`.
    pub position: [f64; 3],
    pub normal: [f64; 3],
    #[serde(rename = "vertex_stage")]
    pub vertex_trace: StageTrace,
    pub fragment: StageTrace,
    /// The student's unclamped colour there; `None` when the fragment was discarded.
    pub color: Option<[f64; 4]>,
    /// The lecture's vertex shader there: l·n before the clamp, d, and the colour.
    pub reference_n_dot_l: f64,
    pub reference_distance: f64,
    pub reference_color: [f64; 4],
}

/// What `--vertex N` can fail with besides rendering.
#[derive(Debug, thiserror::Error)]
pub enum VertexDebugError {
    #[error("vertex {vertex}: the model of scene {scene} has {count} vertices (0 to {last})")]
    OutOfRange { vertex: usize, scene: String, count: usize, last: usize },
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Traces `program` at vertex `vertex` of `prepared`'s model, its inputs bound by `bindings`.
pub fn debug_vertex(
    submission: &Submission,
    program: &Program,
    bindings: &Bindings,
    prepared: &PreparedScene,
    vertex: usize,
) -> Result<VertexDebug, VertexDebugError> {
    let count = prepared.mesh.positions.len();
    let (Some(&position), Some(&normal)) =
        (prepared.mesh.positions.get(vertex), prepared.mesh.normals.get(vertex))
    else {
        return Err(VertexDebugError::OutOfRange {
            vertex,
            scene: prepared.scene.name.clone(),
            count,
            last: count.saturating_sub(1),
        });
    };
    let (uniforms, _) = bindings.fitted(program, &prepared.uniforms);
    let point = [position, normal];
    let (vertex_trace, fragment, run) =
        trace_point(submission, program, bindings, &uniforms, point, prepared.scene.resolution)?;
    let color = run.color;
    let lecture = lecture_vertex(prepared, &traced_uniforms(prepared), vertex);
    Ok(VertexDebug {
        scene: prepared.scene.name.clone(),
        vertex,
        position: position.map(f64::from),
        normal: normal.map(f64::from),
        vertex_trace,
        fragment,
        color,
        reference_n_dot_l: lecture.n_dot_l,
        reference_distance: lecture.distance,
        reference_color: lecture.color,
    })
}
