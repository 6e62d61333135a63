//! Trace mode: the value of every evaluated expression that has a span in the student's source,
//! in evaluation order, and the first operation that produced a NaN or an infinity from finite
//! operands, named in the student's terms ("normalize of a zero vector", "division by zero").
//! The recorder is an [`Observer`] of the interpreter, so the normal path does not pay for it.
//!
//! Tests: `tests/exec.rs` (the line of `dot(L, N)` in the lecture's shader, the first NaN of a
//! shader that normalizes a zero vector).

use std::fmt;
use std::marker::PhantomData;
use std::sync::Arc;

use super::float::Float;
use super::program::*;
use super::run::Observer;
use super::{ExecError, Outputs, Span};

/// One scalar of a traced value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scalar {
    Float(f64),
    Sint(i32),
    Uint(u32),
    Bool(bool),
}

impl Scalar {
    /// The scalar as a number (a bool as 0 or 1).
    pub fn to_f64(self) -> f64 {
        match self {
            Scalar::Float(value) => value,
            Scalar::Sint(value) => f64::from(value),
            Scalar::Uint(value) => f64::from(value),
            Scalar::Bool(value) => f64::from(u8::from(value)),
        }
    }
}

impl fmt::Display for Scalar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scalar::Float(value) => write!(f, "{value}"),
            Scalar::Sint(value) => write!(f, "{value}"),
            Scalar::Uint(value) => write!(f, "{value}u"),
            Scalar::Bool(value) => write!(f, "{value}"),
        }
    }
}

/// The value of one evaluated expression.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceStep {
    /// Where the expression is, in the adapted text naga parsed (map it to the student's file
    /// with [`super::locate`]).
    pub span: Span,
    /// What computed it, in GLSL's words: `dot`, `*`, `load`, `swizzle`, `constructor`.
    pub operation: &'static str,
    /// Its GLSL type: `float`, `vec3`, `mat4`, a struct's name.
    pub glsl_type: Arc<str>,
    /// Its scalars in slot order (column-major for matrices).
    pub value: Vec<Scalar>,
    /// For an arithmetic operation or a float built-in: the values it computed from, one per
    /// operand (a scalar operand of `vec * float` as one value); empty for anything else
    /// (loads, swizzles, constructors, comparisons).
    pub operands: Vec<Vec<f64>>,
}

impl TraceStep {
    /// The value as GLSL would write it: `0.5`, `vec3(1, 0, 0)`.
    pub fn value_text(&self) -> String {
        let parts: Vec<String> = self.value.iter().map(Scalar::to_string).collect();
        if parts.len() == 1 {
            parts[0].clone()
        } else {
            format!("{}({})", self.glsl_type, parts.join(", "))
        }
    }
}

/// The first operation of an invocation whose result is NaN or infinite while its operands
/// were all finite: where a non-finite value came from.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFinite {
    /// The expression's span (undefined for an input that was already non-finite).
    pub span: Span,
    /// What happened: "normalize of a zero vector", "division by zero", "the input `x` is NaN".
    pub operation: String,
    /// The first non-finite component of the result.
    pub value: f64,
    /// The index in [`Trace::steps`] of the step that recorded this value, when one did.
    pub step: Option<usize>,
}

/// What one traced invocation did.
#[derive(Debug, Clone)]
pub struct Trace {
    pub steps: Vec<TraceStep>,
    pub first_non_finite: Option<NonFinite>,
    /// The outputs, or why the invocation stopped (the budget); the steps up to that point are
    /// kept either way.
    pub result: Result<Outputs, ExecError>,
}

impl Trace {
    /// The steps whose span starts at `start` (an adapted-text byte offset), in order.
    pub fn steps_at(&self, start: usize) -> impl Iterator<Item = &TraceStep> {
        self.steps.iter().filter(move |step| step.span.to_range().is_some_and(|r| r.start == start))
    }
}

/// The steps whose operands are kept: a loop of a million operations keeps its values but not
/// twice as many vectors again (`probe`'s line search stops well before).
const OPERAND_STEPS: usize = 10_000;

/// The observer of a traced invocation.
pub(crate) struct Recorder<F> {
    pub steps: Vec<TraceStep>,
    pub first_non_finite: Option<NonFinite>,
    precision: PhantomData<F>,
}

impl<F: Float> Recorder<F> {
    pub fn new() -> Recorder<F> {
        Recorder { steps: Vec::new(), first_non_finite: None, precision: PhantomData }
    }
}

pub(crate) fn read_scalars<F: Float>(
    registers: &[u64],
    slot: Slot,
    kinds: &[WordKind],
) -> Vec<Scalar> {
    kinds
        .iter()
        .enumerate()
        .map(|(i, kind)| {
            let word = registers[slot as usize + i];
            match kind {
                WordKind::Float => Scalar::Float(F::from_word(word).to_f64()),
                WordKind::Sint => Scalar::Sint(word as u32 as i32),
                WordKind::Uint => Scalar::Uint(word as u32),
                WordKind::Bool => Scalar::Bool(word != 0),
            }
        })
        .collect()
}

impl<F: Float> Observer for Recorder<F> {
    const ENABLED: bool = true;

    fn after(&mut self, program: &Program, index: usize, registers: &[u64]) {
        let (start, end) = program.trace_ranges[index];
        let first_step = self.steps.len();
        for point in &program.trace_points[start as usize..end as usize] {
            let shape = &program.shapes[point.shape as usize];
            self.steps.push(TraceStep {
                span: point.span,
                operation: point.operation,
                glsl_type: shape.glsl_type.clone(),
                value: read_scalars::<F>(registers, point.slot, &shape.kinds),
                operands: Vec::new(),
            });
        }
        let own = program.own_points[index];
        let span = program.trace_points.get(own as usize).map_or(Span::UNDEFINED, |p| p.span);
        let step = (own != u32::MAX)
            .then(|| (first_step..self.steps.len()).rev().find(|&i| self.steps[i].span == span))
            .flatten();
        if let Some(step) = step
            && step < OPERAND_STEPS
        {
            self.steps[step].operands = float_operands::<F>(&program.ops[index], registers);
        }
        if self.first_non_finite.is_some() {
            return;
        }
        if let Some((operation, value)) = non_finite_origin::<F>(&program.ops[index], registers) {
            self.first_non_finite = Some(NonFinite { span, operation, value, step });
        }
    }
}

/// The float operands of `op` (just executed), for [`TraceStep::operands`].
fn float_operands<F: Float>(op: &Op, r: &[u64]) -> Vec<Vec<f64>> {
    let read = |slot: Slot, n: u32, step: u32| -> Vec<f64> {
        let n = if step == 0 { 1 } else { n };
        (0..n).map(|i| F::from_word(r[(slot + i * step) as usize]).to_f64()).collect()
    };
    match *op {
        Op::Binary {
            op:
                BinaryOp::FloatAdd
                | BinaryOp::FloatSubtract
                | BinaryOp::FloatMultiply
                | BinaryOp::FloatDivide
                | BinaryOp::FloatModulo,
            a,
            b,
            n,
            a_step,
            b_step,
            ..
        } => vec![read(a, n, a_step), read(b, n, b_step)],
        Op::Unary { op: UnaryOp::FloatNegate, src, n, .. } => vec![read(src, n, 1)],
        Op::Math { op, args, steps, n, .. } if float_math(op) => {
            (0..3).filter(|&i| args[i] != NO_SLOT).map(|i| read(args[i], n, steps[i])).collect()
        }
        Op::Dot { a, b, n, float: true, .. } | Op::Distance { a, b, n, .. } => {
            vec![read(a, n, 1), read(b, n, 1)]
        }
        Op::Length { src, n, .. } | Op::Normalize { src, n, .. } => vec![read(src, n, 1)],
        Op::Cross { a, b, .. } => vec![read(a, 3, 1), read(b, 3, 1)],
        Op::Reflect { incident, normal, n, .. } => vec![read(incident, n, 1), read(normal, n, 1)],
        Op::MatrixProduct { a, b, rows, inner, columns, .. } => {
            vec![read(a, rows * inner, 1), read(b, inner * columns, 1)]
        }
        Op::VectorMatrixProduct { vector, matrix, rows, columns, .. } => {
            vec![read(vector, rows, 1), read(matrix, rows * columns, 1)]
        }
        _ => Vec::new(),
    }
}

/// The built-ins of [`MathOp`] that compute floats from floats.
fn float_math(op: MathOp) -> bool {
    !matches!(
        op,
        MathOp::SintAbs
            | MathOp::SintMin
            | MathOp::UintMin
            | MathOp::SintMax
            | MathOp::UintMax
            | MathOp::SintClamp
            | MathOp::UintClamp
            | MathOp::SintSign
            | MathOp::Ldexp
            | MathOp::CountOneBits
            | MathOp::ReverseBits
            | MathOp::CountTrailingZeros
            | MathOp::CountLeadingZeros
            | MathOp::FirstTrailingBit
            | MathOp::SintFirstLeadingBit
            | MathOp::UintFirstLeadingBit
            | MathOp::SintExtractBits
            | MathOp::UintExtractBits
            | MathOp::InsertBits
    )
}

/// If `op` (just executed) produced a non-finite float from finite operands: what happened, and
/// the first non-finite component.
fn non_finite_origin<F: Float>(op: &Op, r: &[u64]) -> Option<(String, f64)> {
    let value = |slot: Slot| F::from_word(r[slot as usize]);
    let finite = |slot: Slot, n: u32, step: u32| {
        slot == NO_SLOT || (0..n).all(|i| value(slot + i * step).is_finite())
    };
    let first_non_finite = |slot: Slot, n: u32| {
        (0..n).map(|i| value(slot + i)).find(|x| !x.is_finite()).map(Float::to_f64)
    };
    let kind = |x: f64| if x.is_nan() { "NaN" } else { "an infinity" };
    let says = |what: &str, x: f64| Some((format!("{what} gives {}", kind(x)), x));
    match *op {
        Op::Binary { op, dst, a, b, n, a_step, b_step } => {
            let word = match op {
                BinaryOp::FloatAdd => "an addition overflows and",
                BinaryOp::FloatSubtract => "a subtraction overflows and",
                BinaryOp::FloatMultiply => "a multiplication overflows and",
                BinaryOp::FloatDivide | BinaryOp::FloatModulo => "",
                _ => return None,
            };
            let x = first_non_finite(dst, n)?;
            if !finite(a, n, a_step) || !finite(b, n, b_step) {
                return None;
            }
            if matches!(op, BinaryOp::FloatDivide | BinaryOp::FloatModulo) {
                let by_zero = (0..n).any(|i| value(b + i * b_step) == F::ZERO);
                let what = match (op, by_zero) {
                    (BinaryOp::FloatDivide, true) => "division by zero",
                    (BinaryOp::FloatDivide, false) => "a division overflows and",
                    _ => "`%` by zero",
                };
                return says(what, x);
            }
            says(word, x)
        }
        Op::Math { op, dst, args, steps, n, .. } => {
            let x = first_non_finite(dst, n)?;
            if !(0..3).all(|i| finite(args[i], n, steps[i])) {
                return None;
            }
            let arg = |i: u32| value(args[0] + i * steps[0]);
            let any = |test: &dyn Fn(F) -> bool| (0..n).any(|i| test(arg(i)));
            let what = match op {
                MathOp::Sqrt => "sqrt of a negative number".to_owned(),
                MathOp::InverseSqrt if any(&|v| v == F::ZERO) => "inversesqrt of zero".to_owned(),
                MathOp::InverseSqrt => "inversesqrt of a negative number".to_owned(),
                MathOp::Log | MathOp::Log2 if any(&|v| v == F::ZERO) => "log of zero".to_owned(),
                MathOp::Log | MathOp::Log2 => "log of a negative number".to_owned(),
                MathOp::Pow if any(&|v| v < F::ZERO) => "pow of a negative base".to_owned(),
                MathOp::Asin | MathOp::Acos => "asin or acos of a value outside [-1, 1]".to_owned(),
                MathOp::Acosh => "acosh of a value below 1".to_owned(),
                MathOp::Atanh => "atanh of a value outside (-1, 1)".to_owned(),
                other => format!("{} overflows and", math_name(other)),
            };
            says(&what, x)
        }
        Op::Normalize { dst, src, n } => {
            let x = first_non_finite(dst, n)?;
            if !finite(src, n, 1) {
                return None;
            }
            if (0..n).all(|i| value(src + i) == F::ZERO) {
                says("normalize of a zero vector", x)
            } else {
                says("normalize of a vector too long or too short for its squared length", x)
            }
        }
        Op::Inverse { dst, src, size } => {
            let x = first_non_finite(dst, size * size)?;
            if !finite(src, size * size, 1) {
                return None;
            }
            says("inverse of a singular matrix (determinant 0)", x)
        }
        Op::Dot { dst, a, b, n, float: true } | Op::Distance { dst, a, b, n } => {
            let x = first_non_finite(dst, 1)?;
            (finite(a, n, 1) && finite(b, n, 1)).then_some(())?;
            says("a dot product or distance overflows and", x)
        }
        Op::Length { dst, src, n } => {
            let x = first_non_finite(dst, 1)?;
            finite(src, n, 1).then_some(())?;
            says("length overflows and", x)
        }
        Op::MatrixProduct { dst, a, b, rows, inner, columns } => {
            let x = first_non_finite(dst, rows * columns)?;
            (finite(a, rows * inner, 1) && finite(b, inner * columns, 1)).then_some(())?;
            says("a matrix product overflows and", x)
        }
        Op::VectorMatrixProduct { dst, vector, matrix, rows, columns } => {
            let x = first_non_finite(dst, columns)?;
            (finite(vector, rows, 1) && finite(matrix, rows * columns, 1)).then_some(())?;
            says("a vector-matrix product overflows and", x)
        }
        Op::Cross { dst, a, b } => {
            let x = first_non_finite(dst, 3)?;
            (finite(a, 3, 1) && finite(b, 3, 1)).then_some(())?;
            says("cross overflows and", x)
        }
        Op::Reflect { dst, incident, normal, n } => {
            let x = first_non_finite(dst, n)?;
            (finite(incident, n, 1) && finite(normal, n, 1)).then_some(())?;
            says("reflect overflows and", x)
        }
        Op::Refract { dst, incident, normal, eta, n } => {
            let x = first_non_finite(dst, n)?;
            (finite(incident, n, 1) && finite(normal, n, 1) && finite(eta, 1, 0)).then_some(())?;
            says("refract overflows and", x)
        }
        Op::Determinant { dst, src, size } => {
            let x = first_non_finite(dst, 1)?;
            finite(src, size * size, 1).then_some(())?;
            says("determinant overflows and", x)
        }
        Op::Convert { op: ConvertOp::IntBitsToFloat, dst, n, .. } => {
            let x = first_non_finite(dst, n)?;
            says("intBitsToFloat of the bits of a NaN or an infinity", x)
        }
        Op::LoadUniform { .. } => None,
        _ => None,
    }
}

fn math_name(op: MathOp) -> &'static str {
    match op {
        MathOp::Exp => "exp",
        MathOp::Exp2 => "exp2",
        MathOp::Pow => "pow",
        MathOp::Sinh => "sinh",
        MathOp::Cosh => "cosh",
        MathOp::Tan => "tan",
        MathOp::Ldexp => "ldexp",
        MathOp::Mix => "mix",
        MathOp::Fma => "fma",
        MathOp::Degrees => "degrees",
        MathOp::SmoothStep => "smoothstep",
        _ => "a built-in function",
    }
}
