//! The student's line where a wrong quantity is computed, read from the trace of one probe the
//! way a TA reads a program beside the lecture's: the first operation whose operands all agree
//! with the lecture's quantities at that probe (or are the program's inputs and constants) and
//! whose result agrees with none of them, when nothing computed from that result ever agrees
//! with the lecture again and it reaches the colour. A line is given only then: students use
//! `vec4` where the lecture uses `vec3`, other spaces and other factorings, so an operation
//! that leaves the lecture's quantities is only the mistake when the program never comes back
//! to them (`a + d * (b + c * d)` leaves and comes back at the denominator; `c * d` in place of
//! `c * d * d` never does).
//!
//! Tests: `tests/probe.rs` (the wrong-line rate over `tests/data/mistakes/`).

use glam::{DVec3, DVec4};
use serde::Serialize;

use super::Probe;
use crate::exec::{self, Trace, TraceStep};
use crate::glsl::Program;
use crate::intake::Submission;

/// The most traced steps (both stages) a probe's line is looked for in: fifty times what the
/// lecture's program evaluates at a point (61 steps), room for any honest homework shader.
pub const MAX_STEPS: usize = 3000;

/// Where a probe's quantity leaves the lecture's, in the student's file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Divergence {
    pub file: String,
    pub line: u32,
    /// The student's expression, as written (whitespace folded).
    pub expression: String,
    /// Its value at the probe.
    pub value: Vec<f64>,
}

/// The lecture's quantities at `probe`, in f64: those compared exactly (to f32 rounding) and
/// the directions compared after normalizing (a normal matrix may scale).
struct Quantities {
    exact: Vec<Vec<f64>>,
    directions: Vec<DVec3>,
    /// The model matrix and the normal matrix (4x4 and 3x3, the latter up to a scale).
    matrices: Vec<Vec<f64>>,
}

fn quantities(probe: &Probe) -> Quantities {
    let lighting = &probe.lighting;
    let (uscale, utranslate) = probe.matrices();
    let model = uscale * utranslate;
    let position = model * probe.position().extend(1.0);
    let point = position.truncate();
    let normal_matrix = crate::phong::normal_matrix(model).unwrap_or(glam::DMat3::NAN);
    let transformed = normal_matrix * probe.normal();
    let normal = transformed.normalize();
    let to_light = lighting.light_point() - point;
    let d = to_light.length();
    let light = to_light / d;
    let n_dot_l = light.dot(normal);
    let clamped = n_dot_l.max(0.0);
    let [a, b, c, _] = lighting.light_att;
    let denominator = lighting.attenuation_denominator(d);
    let attenuation = 1.0 / denominator;
    let ambient = lighting.ambient();
    let kd_ld =
        DVec4::from_array(lighting.light_diffuse) * DVec4::from_array(lighting.material_diffuse);
    let lambert = kd_ld * clamped;
    let diffuse = lambert * attenuation;
    let color = ambient + diffuse;
    let vector = |v: DVec4| v.to_array().to_vec();
    let scalars = [
        d,
        d * d,
        n_dot_l,
        clamped,
        b * d,
        c * d * d,
        a + b * d,
        b * d + c * d * d,
        denominator,
        attenuation,
        clamped * attenuation,
        n_dot_l * attenuation,
    ];
    let mut exact: Vec<Vec<f64>> = scalars.iter().map(|&x| vec![x]).collect();
    exact.extend(
        [
            position,
            to_light.extend(0.0),
            light.extend(0.0),
            normal.extend(0.0),
            ambient,
            kd_ld,
            lambert,
            diffuse,
            color,
            color.clamp(DVec4::ZERO, DVec4::ONE),
            kd_ld * attenuation,
            DVec4::from_array(lighting.light_diffuse) * clamped,
            DVec4::from_array(lighting.material_diffuse) * clamped,
        ]
        .map(vector),
    );
    let inverse_transpose = model.inverse().transpose();
    let matrices = vec![
        model.to_cols_array().to_vec(),
        glam::DMat3::from_mat4(model).to_cols_array().to_vec(),
        inverse_transpose.to_cols_array().to_vec(),
        glam::DMat3::from_mat4(inverse_transpose).to_cols_array().to_vec(),
        normal_matrix.to_cols_array().to_vec(),
    ];
    Quantities { exact, directions: vec![normal, light], matrices }
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-4 * want.abs() + 1e-5
}

impl Quantities {
    /// Whether `value` is one of the lecture's quantities: a `vec4` agrees with a `vec3` by
    /// its `xyz`, and a `vec3` with a `vec4` quantity by its first three components.
    fn agrees(&self, value: &[f64]) -> bool {
        if value.iter().any(|x| !x.is_finite()) {
            return false;
        }
        let exact = self.exact.iter().any(|quantity| {
            let compared = match (value.len(), quantity.len()) {
                (1, 1) => 1,
                (3 | 4, 4) => 3,
                _ => return false,
            };
            value[..compared].iter().zip(&quantity[..compared]).all(|(&x, &y)| close(x, y))
        });
        exact
            || (value.len() >= 3 && {
                let v = DVec3::new(value[0], value[1], value[2]);
                v.length() > 0.0 && {
                    let v = v.normalize();
                    self.directions.iter().any(|d| (0..3).all(|i| close(v[i], d[i])))
                }
            })
    }
}

impl Quantities {
    /// Whether `value` is the lecture's model or normal matrix (the latter up to a scale).
    fn agrees_matrix(&self, value: &[f64]) -> bool {
        let unit = |m: &[f64]| {
            let norm = m.iter().map(|x| x * x).sum::<f64>().sqrt();
            m.iter().map(|x| x / norm).collect::<Vec<f64>>()
        };
        let value = unit(value);
        self.matrices.iter().any(|matrix| {
            matrix.len() == value.len()
                && unit(matrix).iter().zip(&value).all(|(&want, &got)| close(got, want))
        })
    }
}

/// Whether `small` is a run of `big`'s components, bit for bit (a swizzle of it, a variable
/// that holds it, a vector built from it). A scalar 0 or ±1 is never taken for a component.
fn within(small: &[f64], big: &[f64]) -> bool {
    if small.is_empty() || small.len() > big.len() {
        return false;
    }
    if small.len() == 1 && [0.0, 1.0, -1.0].contains(&small[0]) && big.len() > 1 {
        return false;
    }
    big.windows(small.len())
        .any(|run| run.iter().zip(small).all(|(x, y)| x.to_bits() == y.to_bits()))
}

fn related(a: &[f64], b: &[f64]) -> bool {
    within(a, b) || within(b, a)
}

/// An operation the rule reads: arithmetic or a float built-in, not a matrix (a student's
/// normal matrix is checked by what it does to the normal).
fn computes(step: &TraceStep) -> bool {
    !step.operands.is_empty() && step.value.len() <= 4
}

fn floats(step: &TraceStep) -> Vec<f64> {
    step.value.iter().map(|scalar| scalar.to_f64()).collect()
}

/// The line where the quantities of `probe` leave the lecture's for good in the traced
/// invocations (vertex, then fragment), when one operation singles itself out; `color` is the
/// fragment's colour output.
pub(crate) fn divergence(
    submission: &Submission,
    program: &Program,
    probe: &Probe,
    traces: &[Trace; 2],
    color: Option<[f64; 4]>,
) -> Option<Divergence> {
    // A loop's thousands of steps are not a lighting formula a TA reads line by line (and
    // the search below is quadratic in the steps).
    if traces.iter().map(|trace| trace.steps.len()).sum::<usize>() > MAX_STEPS {
        return None;
    }
    let quantities = quantities(probe);
    let steps: Vec<(usize, &TraceStep, Vec<f64>)> = traces
        .iter()
        .enumerate()
        .flat_map(|(stage, trace)| trace.steps.iter().map(move |step| (stage, step)))
        .map(|(stage, step)| (stage, step, floats(step)))
        .collect();
    // Which operations leave the lecture's quantities from operands that agree with them.
    let mut wrong: Vec<Vec<f64>> = Vec::new();
    let mut candidates = Vec::new();
    for (index, (_, step, value)) in steps.iter().enumerate() {
        if !step.operands.is_empty() && !computes(step) {
            if step.operands.iter().any(|operand| wrong.iter().any(|w| related(operand, w))) {
                wrong.push(value.clone());
            }
            continue;
        }
        if !computes(step) || quantities.agrees(value) {
            continue;
        }
        let operand_wrong = |operand: &Vec<f64>| {
            !quantities.agrees(operand) && wrong.iter().any(|w| related(operand, w))
        };
        if !step.operands.iter().any(operand_wrong) {
            candidates.push(index);
        }
        wrong.push(value.clone());
    }
    let color = color.map(|c| c.to_vec());
    let stays_wrong = |start: usize| {
        let mut tainted = vec![steps[start].2.clone()];
        for (_, step, value) in &steps[start + 1..] {
            if !step.operands.iter().any(|operand| tainted.iter().any(|t| related(operand, t))) {
                // The same value computed again from untainted operands (`length(P - light)`
                // on the line after `normalize(P - light)`): what uses it next may use this
                // one, so it no longer tells that the candidate's value went on.
                if computes(step) {
                    tainted.retain(|t| t != value);
                }
                continue;
            }
            if computes(step) && quantities.agrees(value) {
                return false;
            }
            tainted.push(value.clone());
        }
        color.as_ref().is_some_and(|color| tainted.iter().any(|t| related(t, &color[..])))
    };
    let &first = candidates.iter().find(|&&index| stays_wrong(index))?;
    // A matrix the program computed, unlike the lecture's, is where the operation went wrong
    // (`utranslate * uscale` on one line, used on the next).
    let matrix = steps[first].1.operands.iter().filter(|operand| operand.len() > 4).find_map(|m| {
        (!quantities.agrees_matrix(m))
            .then(|| {
                steps[..first].iter().rposition(|(_, step, value)| {
                    !step.operands.is_empty() && value.len() > 4 && value == m
                })
            })
            .flatten()
    });
    let (stage, step, value) = &steps[matrix.unwrap_or(first)];
    let compiled = if *stage == 0 { &program.vertex } else { &program.fragment };
    let place = exec::locate(submission, compiled, step.span)?;
    let file = submission.files.iter().find(|file| file.path == place.file)?;
    let expression =
        balanced(&file.text, place.range.clone()).split_whitespace().collect::<Vec<_>>().join(" ");
    Some(Divergence {
        file: crate::intake::files::file_name(&place.file),
        line: place.line,
        expression,
        value: value.clone(),
    })
}

/// The text of `range`, widened to the parentheses it leaves open on either side (naga's span
/// of `f * (a + b)` ends at `b`, and that of `(a + b) / c` starts at `a`).
fn balanced(text: &str, range: std::ops::Range<usize>) -> &str {
    let Some(inside) = text.get(range.clone()) else { return "" };
    let opens = inside.matches('(').count();
    let closes = inside.matches(')').count();
    let (mut start, mut end) = (range.start, range.end);
    // Closing parentheses without their opening one: take in what comes before, back to it.
    let mut missing = closes.saturating_sub(opens);
    for (offset, c) in text[..range.start].char_indices().rev() {
        if missing == 0 || c == ';' || c == '\n' || c == '=' {
            break;
        }
        if c == '(' {
            missing -= 1;
        }
        start = offset;
    }
    let mut open = opens.saturating_sub(closes);
    for (offset, c) in text[range.end..].char_indices() {
        if open == 0 || c == ';' || c == '\n' {
            break;
        }
        if c == ')' {
            open -= 1;
        }
        end = range.end + offset + c.len_utf8();
    }
    if open == 0 && missing == 0 { &text[start..end] } else { inside }
}
