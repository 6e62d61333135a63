//! Stability at the extremes: the student's pipeline at inputs far outside the course's
//! (`hw22::extremes`), against the lecture's own program run the same way. A note is made
//! where the lecture's program still computes its colour in f32 (as the window shows it, within
//! one 8-bit step of its f64 colour) and the student's f32 colour is NaN or infinite, or plainly
//! off the lecture's on screen (by more than 0.1): what breaks there is the student's way of
//! computing it, not f32 itself (a program that loses precision where the lecture's does too
//! gets no note). Colours are compared as the window shows them, so a program that clamps its
//! colour, as legacy GL does, is not noted for it. A note, not a deduction (DESIGN.md), and
//! only for a program the course's own inputs find right (the grader does not look further
//! for one they find wrong: its extremes would repeat the mistake already said).
//!
//! Tests: `tests/probe.rs`.

use std::sync::OnceLock;

use serde::Serialize;

use super::{NonFiniteAt, Probe, WINDOW};
use crate::bind::Bindings;
use crate::glsl::Program;
use crate::intake::Submission;
use crate::render::{PipelineOptions, PointPipeline, Precision, RenderError};

/// How far the student's colour may be from the lecture's on screen (0 to 1) before a note
/// says the result broke.
pub const LOST: f64 = 0.1;

/// Where the lecture's own program counts as computing its colour in f32: one 8-bit step.
const LECTURE_F32: f64 = 1.0 / 255.0;

/// One extreme input where the student's result breaks and the lecture's does not.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unstable {
    pub probe: String,
    /// The inputs in the lecture's terms: "d = 1e-6, (a, b, c) = (0, 0, 1), model scale 1".
    pub inputs: String,
    /// The colour before the window clamps it (RGB): the lecture's program in f64, and the
    /// student's in f32 and f64.
    pub lecture: [f64; 3],
    pub got: Option<[f64; 3]>,
    pub got_f64: Option<[f64; 3]>,
    /// The student's first NaN or infinity there, with its line.
    pub non_finite: Option<NonFiniteAt>,
}

/// The lecture's program, ready to run at points (built once per process).
struct Lecture {
    program: Program,
    bindings: Bindings,
    pipeline: PointPipeline,
}

fn lecture() -> Option<&'static Lecture> {
    static LECTURE: OnceLock<Option<Lecture>> = OnceLock::new();
    LECTURE
        .get_or_init(|| {
            let submission = crate::reference::submission();
            let pair = crate::intake::pick_pair(&submission, None, None).ok()?;
            let program = crate::glsl::compile_program(&submission, pair.vertex, pair.fragment);
            let rubric = crate::scene::rubric::Rubric::builtin();
            let bindings = crate::bind::bind(
                &rubric,
                &std::collections::BTreeMap::new(),
                &program,
                &submission,
            );
            let options = PipelineOptions {
                attributes: bindings.attributes.clone(),
                ..PipelineOptions::default()
            };
            let pipeline = PointPipeline::new(&program, &options).ok()?;
            Some(Lecture { program, bindings, pipeline })
        })
        .as_ref()
}

fn rgb(color: Option<[f64; 4]>) -> Option<[f64; 3]> {
    color.map(|[r, g, b, _]| [r, g, b])
}

/// A probe's inputs as the note says them.
fn describe(probe: &Probe) -> String {
    let [a, b, c, _] = probe.lighting.light_att;
    let scale = [probe.uscale[0], probe.uscale[5], probe.uscale[10]];
    let number = |x: f64| {
        if x != 0.0 && (x.abs() >= 1e4 || x.abs() < 1e-2) {
            format!("{x:.0e}")
        } else {
            format!("{x}")
        }
    };
    let scale = if scale[0] == scale[1] && scale[1] == scale[2] {
        number(scale[0])
    } else {
        format!("({}, {}, {})", number(scale[0]), number(scale[1]), number(scale[2]))
    };
    format!(
        "d = {}, (a, b, c) = ({}, {}, {}), model scale {scale}",
        number(probe.distance),
        number(a),
        number(b),
        number(c)
    )
}

/// The largest difference of `got` from `want` over the channels as the window shows them
/// (clamped to [0, 1]); infinite where `got` is not finite.
fn shown_difference(got: [f64; 3], want: [f64; 3]) -> f64 {
    (0..3)
        .map(|c| {
            if !got[c].is_finite() {
                return f64::INFINITY;
            }
            (got[c].clamp(0.0, 1.0) - want[c].clamp(0.0, 1.0)).abs()
        })
        .fold(0.0, f64::max)
}

/// Runs `probes` through the student's program (on `pipeline`, `super::pipeline`) and the
/// lecture's, and notes each probe where the student's result breaks alone.
pub fn check(
    submission: &Submission,
    program: &Program,
    bindings: &Bindings,
    pipeline: &PointPipeline,
    probes: &[Probe],
) -> Result<Vec<Unstable>, RenderError> {
    let Some(lecture) = lecture() else { return Ok(Vec::new()) };
    let mut notes = Vec::new();
    for probe in probes {
        let values = probe.values();
        let (lecture_uniforms, _) = lecture.bindings.fitted(&lecture.program, &values);
        let run_lecture = |precision| {
            lecture.pipeline.run(
                &lecture_uniforms,
                probe.position,
                probe.normal,
                WINDOW,
                precision,
                false,
            )
        };
        let Some(want) = rgb(run_lecture(Precision::F64)?.color) else { continue };
        let Some(want_f32) = rgb(run_lecture(Precision::F32)?.color) else { continue };
        if want.iter().any(|x| !x.is_finite()) || shown_difference(want_f32, want) > LECTURE_F32 {
            continue;
        }
        let (uniforms, _) = bindings.fitted(program, &values);
        let at = |precision, trace| {
            pipeline.run(&uniforms, probe.position, probe.normal, WINDOW, precision, trace)
        };
        let got = rgb(at(Precision::F32, false)?.color);
        let broken = got.is_none_or(|got| shown_difference(got, want) > LOST);
        if !broken {
            continue;
        }
        let traced = at(Precision::F32, true)?;
        let non_finite = traced
            .traces
            .as_ref()
            .and_then(|traces| super::first_non_finite(submission, program, traces));
        notes.push(Unstable {
            probe: probe.id.clone(),
            inputs: describe(probe),
            lecture: want,
            got,
            got_f64: rgb(at(Precision::F64, false)?.color),
            non_finite,
        });
    }
    Ok(notes)
}
