//! Probes: the student's whole pipeline run at chosen points, the way a TA tries a formula on
//! a few numbers. A probe is a synthetic vertex (model-space position and normal) with the
//! rubric's roles set to chosen values; the vertex stage runs there and the fragment stage on
//! that vertex's own outputs (`render::PointPipeline`), in f32 as the GPU computes and again in
//! f64, and the colour the window would show is compared with the lecture's formula at the same
//! inputs. Per-vertex and per-fragment programs are probed alike.
//!
//! From the samples, [`judge`] says which quantity is computed wrongly (each probe measures
//! one: ambient alone, the change diffuse light makes, the ratio attenuation makes), names a
//! mistake only when one formula of the catalogue (`formula`) gives the student's colour at
//! every probe or the attenuation law fits a simple law other than the lecture's (`law`), and
//! finds the student's line of the first NaN or infinity in the traced invocations, even when
//! a later `max()` hides it from the picture.
//!
//! Cost: the HW#22 set (`hw22`) is 43 probes, each two traced invocations and two plain ones,
//! a few milliseconds per submission (`shadegrade bench`).
//!
//! Tests: `tests/probe.rs`.

pub mod formula;
pub mod hw22;
mod law;
mod line;
pub mod stability;

use std::collections::BTreeMap;

use glam::{DMat4, DVec3};
use serde::Serialize;

pub use law::{Law, Term};
pub use line::Divergence;
pub(crate) use line::divergence;

use crate::bind::Bindings;
use crate::exec;
use crate::glsl::Program;
use crate::intake::Submission;
use crate::phong::Lighting;
use crate::render::{PipelineOptions, PointPipeline, Precision, RenderError};
use crate::result::{CheckId, MistakeId};

/// How far, in colour units, a student's quantity may be from the lecture's at every probe and
/// still count as right: four 8-bit steps, what the scenes allow on average
/// (`checks::MAX_MEAN_STEP`) and less than anyone sees side by side (a correct program, however
/// written, is within f32 rounding, about 1e-6).
pub const TOLERANCE: f64 = 4.0 / 255.0;

/// How closely a mistake's formula must give the student's colour at every probe to name it:
/// two 8-bit steps (a student's own way of writing the mistake differs by f32 rounding).
pub const MATCH: f64 = 2.0 / 255.0;

/// The window the probes' `gl_FragCoord` is taken in.
pub const WINDOW: [u32; 2] = [500, 500];

/// How a probe's quantity is read from the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The colour itself.
    Direct,
    /// The change from another probe's colour (the same setting with one light off).
    Difference(usize),
    /// The ratio to another probe's colour (the same point with one factor neutral).
    Ratio(usize),
}

/// One probe: a point on the model and the roles' values there.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// `diffuse.-0.5`, `attenuation.d2.0,0,1`.
    pub id: String,
    /// The check whose quantity this probe measures.
    pub check: CheckId,
    pub measure: Measure,
    pub lighting: Lighting,
    pub uscale: [f64; 16],
    pub utranslate: [f64; 16],
    /// Model space, as `aPosition.xyz` and `aNormal.xyz`.
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// l·n and d in the lecture's space, as designed (the lecture's formula computes them
    /// again from the f32 inputs).
    pub n_dot_l: f64,
    pub distance: f64,
}

impl Probe {
    fn matrices(&self) -> (DMat4, DMat4) {
        formula::matrices(&self.uscale, &self.utranslate)
    }

    fn position(&self) -> DVec3 {
        DVec3::from_array(self.position.map(f64::from))
    }

    fn normal(&self) -> DVec3 {
        DVec3::from_array(self.normal.map(f64::from))
    }

    /// The roles' values, by role, as a scene gives uniforms.
    pub fn values(&self) -> BTreeMap<String, Vec<f32>> {
        let mut values: BTreeMap<String, Vec<f32>> = self
            .lighting
            .named_values()
            .into_iter()
            .map(|(name, value)| (name.to_owned(), value.map(|v| v as f32).to_vec()))
            .collect();
        values.insert("uscale".to_owned(), self.uscale.map(|v| v as f32).to_vec());
        values.insert("utranslate".to_owned(), self.utranslate.map(|v| v as f32).to_vec());
        values
    }

    /// What evidence shows of the inputs: the lighting roles and the point.
    pub fn inputs(&self) -> BTreeMap<String, Vec<f64>> {
        let mut inputs: BTreeMap<String, Vec<f64>> = self
            .lighting
            .named_values()
            .into_iter()
            .map(|(name, value)| (name.to_owned(), value.to_vec()))
            .collect();
        let scale = DMat4::from_cols_array(&self.uscale);
        if scale != DMat4::IDENTITY {
            inputs.insert("uscale".to_owned(), self.uscale.to_vec());
        }
        if DMat4::from_cols_array(&self.utranslate) != DMat4::IDENTITY {
            inputs.insert("utranslate".to_owned(), self.utranslate.to_vec());
        }
        inputs.insert("position".to_owned(), self.position.map(f64::from).to_vec());
        inputs.insert("normal".to_owned(), self.normal.map(f64::from).to_vec());
        inputs
    }
}

/// Where the first NaN or infinity of a probe was computed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonFiniteAt {
    pub file: String,
    pub line: u32,
    /// "normalize of a zero vector", "division by zero".
    pub operation: String,
}

/// The first NaN or infinity of a traced point (vertex stage first), at the student's line.
pub(crate) fn first_non_finite(
    submission: &Submission,
    program: &Program,
    [vertex, fragment]: &[exec::Trace; 2],
) -> Option<NonFiniteAt> {
    [(vertex, &program.vertex), (fragment, &program.fragment)].into_iter().find_map(
        |(trace, stage)| {
            let found = trace.first_non_finite.as_ref()?;
            let place = exec::locate(submission, stage, found.span)?;
            Some(NonFiniteAt {
                file: crate::intake::files::file_name(&place.file),
                line: place.line,
                operation: found.operation.clone(),
            })
        },
    )
}

/// What the student's program gave at one probe.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The lecture's colour (RGB, clamped as the window shows it).
    pub expected: [f64; 3],
    /// The student's, in f32; `None` when the fragment was discarded.
    pub got: Option<[f64; 3]>,
    /// The same in f64.
    pub got_f64: Option<[f64; 3]>,
    /// The student's `gl_Position`.
    pub clip: [f64; 4],
    pub non_finite: Option<NonFiniteAt>,
    /// Where the trace shows the student's quantities leave the lecture's for good.
    pub divergence: Option<Divergence>,
}

/// Every probe of a set and what the student's program gave there.
#[derive(Debug, Clone)]
pub struct Run {
    pub probes: Vec<Probe>,
    pub samples: Vec<Sample>,
}

/// The student's program ready to be probed, its attributes bound by `bindings`: made once
/// and shared by [`run`], [`curves`] and [`stability::check`].
pub fn pipeline(program: &Program, bindings: &Bindings) -> Result<PointPipeline, RenderError> {
    let options =
        PipelineOptions { attributes: bindings.attributes.clone(), ..PipelineOptions::default() };
    PointPipeline::new(program, &options)
}

/// Runs `probes` through the student's program on `pipeline` ([`pipeline`]), its inputs bound
/// by `bindings`.
pub fn run(
    submission: &Submission,
    program: &Program,
    bindings: &Bindings,
    pipeline: &PointPipeline,
    probes: Vec<Probe>,
) -> Result<Run, RenderError> {
    let lecture = formula::Formula::LECTURE;
    let mut samples = Vec::with_capacity(probes.len());
    for probe in &probes {
        let (uniforms, _) = bindings.fitted(program, &probe.values());
        let at = |precision, trace| {
            pipeline.run(&uniforms, probe.position, probe.normal, WINDOW, precision, trace)
        };
        let traced = at(Precision::F32, true)?;
        let wide = at(Precision::F64, false)?;
        let rgb = |color: Option<[f64; 4]>| {
            color.map(|[r, g, b, _]| [r, g, b].map(|value| value.clamp(0.0, 1.0)))
        };
        // clamp() keeps a NaN; the window shows it as 0, but the samples keep it as NaN so
        // nothing matches it.
        let non_finite =
            traced.traces.as_ref().and_then(|traces| first_non_finite(submission, program, traces));
        let divergence = traced
            .traces
            .as_ref()
            .and_then(|traces| line::divergence(submission, program, probe, traces, traced.color));
        samples.push(Sample {
            expected: lecture.color(probe),
            got: rgb(traced.color),
            got_f64: rgb(wide.color),
            clip: traced.clip,
            non_finite,
            divergence,
        });
    }
    Ok(Run { probes, samples })
}

/// The student's quantity against one input, beside the lecture's (`hw22::curves`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// `diffuse`, `attenuation`.
    pub quantity: String,
    /// The input along the curve: `l.n`, `d`.
    pub input: String,
    /// The lecture's formula for it, in its words.
    pub formula: String,
    pub points: Vec<CurvePoint>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    pub x: f64,
    pub lecture: f64,
    /// `None` where the student's program shows nothing to read it from (a fragment
    /// discarded, a base of zero).
    pub student: Option<f64>,
}

/// Measures the curves of `plans` on the student's program on `pipeline` ([`pipeline`]; f32,
/// untraced: a few dozen invocations).
pub fn curves(
    program: &Program,
    bindings: &Bindings,
    pipeline: &PointPipeline,
    plans: &[hw22::CurvePlan],
) -> Result<Vec<Curve>, RenderError> {
    let lecture = formula::Formula::LECTURE;
    let color = |probe: &Probe| -> Result<Option<[f64; 3]>, RenderError> {
        let (uniforms, _) = bindings.fitted(program, &probe.values());
        let run =
            pipeline.run(&uniforms, probe.position, probe.normal, WINDOW, Precision::F32, false)?;
        Ok(run.color.map(|[r, g, b, _]| [r, g, b].map(|value| value.clamp(0.0, 1.0))))
    };
    let mut curves = Vec::with_capacity(plans.len());
    for plan in plans {
        let read = |value: [f64; 3], base: [f64; 3]| {
            let mean = |v: [f64; 3]| (v[0] + v[1] + v[2]) / 3.0;
            match plan.reading {
                hw22::Reading::Difference => {
                    Some((mean(value) - mean(base)) / hw22::CURVE_DIFFUSE_LIGHT)
                }
                hw22::Reading::Ratio => (mean(base) > 1e-4).then(|| mean(value) / mean(base)),
            }
        };
        let mut points = Vec::with_capacity(plan.points.len());
        for (x, probe, base) in &plan.points {
            let Some(expected) = read(lecture.color(probe), lecture.color(base)) else {
                continue;
            };
            let student = match (color(probe)?, color(base)?) {
                (Some(value), Some(base)) => read(value, base).filter(|y| y.is_finite()),
                _ => None,
            };
            points.push(CurvePoint { x: *x, lecture: expected, student });
        }
        curves.push(Curve {
            quantity: plan.quantity.to_owned(),
            input: plan.input.to_owned(),
            formula: plan.lecture.to_owned(),
            points,
        });
    }
    Ok(curves)
}

/// A probe where the student's value and the lecture's differ, as evidence shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evidence {
    pub probe: String,
    /// The roles' values and the point (`position`, `normal`, model space).
    pub inputs: BTreeMap<String, Vec<f64>>,
    /// l·n and d as the lecture computes them there.
    pub n_dot_l: f64,
    pub distance: f64,
    /// The colour the lecture's formula gives, and the student's (RGB, as the window shows).
    pub expected: [f64; 3],
    pub got: Option<[f64; 3]>,
    /// The student's file and line, when the trace singles it out.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    /// What made the first NaN or infinity there ("normalize of a zero vector").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub operation: Option<String>,
    /// The student's expression on that line where the quantities leave the lecture's, and
    /// its value there (not for the first NaN's evidence, which `operation` explains; a value
    /// may still hold a NaN).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expression: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<Vec<f64>>,
}

/// A check whose quantity the probes show computed wrongly.
#[derive(Debug, Clone, PartialEq)]
pub struct Wrong {
    pub check: CheckId,
    /// The largest error of the quantity, in colour units (0 to 1).
    pub error: f64,
    pub evidence: Evidence,
}

/// What the probes established.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Judgement {
    /// The checks whose quantity is wrong, each with its worst probe, in check order.
    pub wrong: Vec<Wrong>,
    /// `gl_Position` differs from the lecture's at some probe.
    pub transform_wrong: bool,
    /// The mistake the probes establish, with the probe that shows it best.
    pub mistake: Option<(MistakeId, Evidence)>,
    /// The catalogue formula that gives the student's colour at every probe, when one does.
    pub formula: Option<formula::Formula>,
    /// The attenuation law the student computes, when it fits a simple law.
    pub law: Option<Law>,
    /// The first NaN or infinity computed at a probe, with its line.
    pub non_finite: Option<Evidence>,
    /// The checks some of whose probes could not be read (a ratio to a colour of zero: a
    /// program without diffuse light shows no attenuation to measure).
    pub unmeasured: Vec<CheckId>,
    /// The student's measured curves beside the lecture's (filled by the grader).
    pub curves: Vec<Curve>,
    /// The extreme inputs where the student's result breaks and the lecture's does not
    /// (`stability`; filled by the grader).
    pub unstable: Vec<stability::Unstable>,
}

/// The attenuation law a student computes, as the probes establish it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StudentLaw {
    /// `a + b_term + c_term`, fitted.
    Fitted(Law),
    /// The colour multiplied by `a + b d + c d^2` instead of divided.
    Multiplied,
}

impl Judgement {
    /// The student's attenuation law, when the probes established a wrong one.
    pub fn student_law(&self) -> Option<StudentLaw> {
        if self.formula.is_some_and(|formula| formula.multiplied) {
            return Some(StudentLaw::Multiplied);
        }
        self.law.filter(|law| !law.is_lecture()).map(StudentLaw::Fitted)
    }

    /// The wrong quantity of `check`, if the probes found one.
    pub fn wrong_of(&self, check: CheckId) -> Option<&Wrong> {
        self.wrong.iter().find(|wrong| wrong.check == check)
    }
}

/// The error of one probe's quantity, in colour units; `None` where it cannot be read (its base
/// shows nothing).
fn error(run: &Run, index: usize) -> Option<f64> {
    let sample = &run.samples[index];
    let got = sample.got.unwrap_or([0.0; 3]);
    let expected = sample.expected;
    let worst = |values: [f64; 3]| values.into_iter().fold(0.0f64, |a, b| a.max(b));
    let diff = |a: f64, b: f64| if a.is_nan() || b.is_nan() { 1.0 } else { (a - b).abs() };
    match run.probes[index].measure {
        Measure::Direct => Some(worst([0, 1, 2].map(|c| diff(got[c], expected[c])))),
        Measure::Difference(base) => {
            let base_got = run.samples[base].got.unwrap_or([0.0; 3]);
            let base_expected = run.samples[base].expected;
            Some(worst(
                [0, 1, 2].map(|c| diff(got[c] - base_got[c], expected[c] - base_expected[c])),
            ))
        }
        Measure::Ratio(base) => {
            let base_got = run.samples[base].got?;
            let base_expected = run.samples[base].expected;
            let mut errors = [0.0; 3];
            let mut read = false;
            for c in 0..3 {
                if base_expected[c] > 1e-3 && base_got[c] > 1e-4 {
                    let student = got[c] / base_got[c];
                    let lecture = expected[c] / base_expected[c];
                    errors[c] = diff(student, lecture) * base_expected[c];
                    read = true;
                }
            }
            read.then(|| worst(errors))
        }
    }
}

fn evidence(run: &Run, index: usize) -> Evidence {
    let probe = &run.probes[index];
    let sample = &run.samples[index];
    Evidence {
        probe: probe.id.clone(),
        inputs: probe.inputs(),
        n_dot_l: probe.n_dot_l,
        distance: probe.distance,
        expected: sample.expected,
        got: sample.got,
        file: sample.divergence.as_ref().map(|at| at.file.clone()),
        line: sample.divergence.as_ref().map(|at| at.line),
        operation: None,
        expression: sample.divergence.as_ref().map(|at| at.expression.clone()),
        value: sample.divergence.as_ref().map(|at| at.value.clone()),
    }
}

/// The evidence of a wrong quantity: its worst probe, with the student's line where the probes
/// that show the error (`errors` above [`TOLERANCE`]) agree on one, more of them on it than on
/// any other (probes chosen for round numbers make some quantities coincide, so one probe can
/// point elsewhere); the evidence is then the worst probe that shows that line.
fn shown(run: &Run, worst: usize, errors: &[(usize, f64)]) -> Evidence {
    let showing: Vec<(usize, f64)> =
        errors.iter().copied().filter(|&(_, error)| error > TOLERANCE).collect();
    let line_of =
        |index: usize| run.samples[index].divergence.as_ref().map(|at| (at.file.clone(), at.line));
    let mut counts: BTreeMap<(String, u32), usize> = BTreeMap::new();
    for &(index, _) in &showing {
        if let Some(line) = line_of(index) {
            *counts.entry(line).or_default() += 1;
        }
    }
    let most = counts.values().copied().max().unwrap_or(0);
    let mut agreed = counts.iter().filter(|&(_, &count)| count == most);
    let line = match (agreed.next(), agreed.next()) {
        // One probe alone among many that show the error names no line.
        (Some((line, _)), None) if most >= 2 || showing.len() == 1 => Some(line.clone()),
        _ => None,
    };
    let Some(line) = line else {
        let mut shown = evidence(run, worst);
        (shown.file, shown.line, shown.expression, shown.value) = (None, None, None, None);
        return shown;
    };
    let index = showing
        .iter()
        .filter(|&&(index, _)| line_of(index).as_ref() == Some(&line))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(worst, |&(index, _)| index);
    evidence(run, index)
}

/// Whether `clip` is the lecture's (or a formula's) `gl_Position`, to f32 rounding.
fn same_clip(clip: [f64; 4], expected: glam::DVec4) -> bool {
    let expected = expected.to_array();
    clip.iter().zip(expected).all(|(a, b)| (a - b).abs() <= 1e-4 * (1.0 + b.abs()))
}

/// What the samples establish (see the module doc).
pub fn judge(run: &Run) -> Judgement {
    let mut judgement = Judgement::default();
    for check in [CheckId::Ambient, CheckId::Diffuse, CheckId::Attenuation] {
        let of_check: Vec<usize> =
            (0..run.probes.len()).filter(|&index| run.probes[index].check == check).collect();
        let errors: Vec<(usize, f64)> =
            of_check.iter().filter_map(|&index| Some((index, error(run, index)?))).collect();
        if errors.len() < of_check.len() {
            judgement.unmeasured.push(check);
        }
        let worst = errors.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((index, error)) = worst
            && error > TOLERANCE
        {
            judgement.wrong.push(Wrong { check, error, evidence: shown(run, index, &errors) });
        }
    }
    let lecture = formula::Formula::LECTURE;
    judgement.transform_wrong = run
        .probes
        .iter()
        .zip(&run.samples)
        .any(|(probe, sample)| !same_clip(sample.clip, lecture.clip(probe)));

    if let Some(index) = run.samples.iter().position(|sample| sample.non_finite.is_some()) {
        let found = run.samples[index].non_finite.as_ref().expect("found above");
        let mut shown = evidence(run, index);
        shown.file = Some(found.file.clone());
        shown.line = Some(found.line);
        shown.operation = Some(found.operation.clone());
        shown.expression = None;
        shown.value = None;
        judgement.non_finite = Some(shown);
    }
    judgement.law = law::fit(run);
    if judgement.wrong.is_empty() && !judgement.transform_wrong {
        return judgement;
    }

    // A catalogue formula that gives the student's colour and position at every probe.
    // Two mistakes that both fit establish neither.
    let candidates = formula::candidates();
    let mut fits: Vec<MistakeId> = Vec::new();
    let mut best: Option<(usize, f64)> = None;
    for (index, (_, formula)) in candidates.iter().enumerate() {
        let mut worst = 0.0f64;
        for (probe, sample) in run.probes.iter().zip(&run.samples) {
            let Some(got) = sample.got else {
                worst = f64::INFINITY;
                break;
            };
            let predicted = formula.color(probe);
            for c in 0..3 {
                let difference = (got[c] - predicted[c]).abs();
                worst = worst.max(if difference.is_nan() { f64::INFINITY } else { difference });
            }
            if !same_clip(sample.clip, formula.clip(probe)) {
                worst = f64::INFINITY;
            }
            if worst > MATCH {
                break;
            }
        }
        if worst <= MATCH {
            fits.push(candidates[index].0);
            if best.is_none_or(|(_, error)| worst < error) {
                best = Some((index, worst));
            }
        }
    }
    fits.dedup();
    if fits.len() > 1 {
        best = None;
    }
    // The same colour whatever the inputs.
    let first = run.samples.first().and_then(|sample| sample.got);
    let constant = first.is_some_and(|first| {
        run.samples.iter().all(|sample| {
            sample.got.is_some_and(|got| (0..3).all(|c| (got[c] - first[c]).abs() <= MATCH))
        })
    });
    let wrong_checks: Vec<CheckId> = judgement.wrong.iter().map(|wrong| wrong.check).collect();
    judgement.formula = best.map(|(index, _)| candidates[index].1);
    let named = match best {
        Some((index, _)) => Some(candidates[index].0),
        None if constant => Some(MistakeId::ConstantColor),
        None if wrong_checks == [CheckId::Attenuation]
            && !judgement.transform_wrong
            && judgement.law.as_ref().is_some_and(|law| !law.is_lecture()) =>
        {
            Some(MistakeId::AttenuationWrongFormula)
        }
        None => None,
    };
    if let Some(id) = named {
        // The probe that shows it best: the largest error of the quantity the mistake is about,
        // else of any.
        let shown = judgement
            .wrong_of(id.check())
            .or_else(|| judgement.wrong.first())
            .map(|wrong| wrong.evidence.clone())
            .unwrap_or_else(|| evidence(run, 0));
        judgement.mistake = Some((id, shown));
    }
    judgement
}
