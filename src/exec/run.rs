//! The interpreter loop: runs a [`Program`]'s operations over a register file, in one
//! precision ([`Float`]), charging the budget at the start of every straight-line run and
//! telling an [`Observer`] about each operation it executed (the trace; the normal path's
//! observer does nothing and compiles away).
//!
//! Integer semantics are those naga's SPIR-V backend gives and llvmpipe runs: `+ - *` wrap;
//! `x / 0 == x`, `x % 0 == 0`, `i32::MIN / -1 == i32::MIN` and `i32::MIN % -1 == 0` (naga's
//! guarded division); shift amounts are taken modulo 32 (NIR's shifts); float comparisons are
//! ordered, so every comparison with NaN is false, `!=` included (naga emits
//! `OpFOrdNotEqual`), while `bool(NaN)` is true (`OpFUnordNotEqual`).
//!
//! Tests: `tests/exec.rs`.

use super::ExecError;
use super::float::{self, Float};
use super::program::*;

/// Watches an invocation operation by operation. `ENABLED` is a constant, so the interpreter
/// for [`Silent`] has no trace code in it at all.
pub(crate) trait Observer {
    const ENABLED: bool;
    /// Called after the operation at `index` of [`Program::ops`] ran.
    fn after(&mut self, program: &Program, index: usize, registers: &[u64]);
}

/// The observer of the normal path.
pub(crate) struct Silent;

impl Observer for Silent {
    const ENABLED: bool = false;
    fn after(&mut self, _: &Program, _: usize, _: &[u64]) {}
}

/// How an invocation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Exit {
    Finished,
    Discarded,
}

/// Runs `ops` (the program's main list, or its prologue) from the first operation.
pub(crate) fn execute<F: Float, O: Observer>(
    program: &Program,
    ops: &[Op],
    registers: &mut [u64],
    buffers: &[Vec<u8>],
    budget: u64,
    observer: &mut O,
) -> Result<Exit, ExecError> {
    resume::<F, O>(program, ops, registers, buffers, budget, observer, 0, 0)
}

/// Runs `ops` from operation `pc`, `spent` of the budget already spent.
#[allow(clippy::too_many_arguments)]
fn resume<F: Float, O: Observer>(
    program: &Program,
    ops: &[Op],
    registers: &mut [u64],
    buffers: &[Vec<u8>],
    budget: u64,
    observer: &mut O,
    mut pc: usize,
    mut spent: u64,
) -> Result<Exit, ExecError> {
    let r = registers;
    loop {
        let index = pc;
        let op = ops[pc];
        pc += 1;
        match op {
            Op::Charge { cost, loop_index } => {
                charge(program, &mut spent, cost, loop_index, budget)?
            }
            Op::Jump { target } => pc = target as usize,
            Op::JumpIfFalse { condition, target } => {
                if r[condition as usize] == 0 {
                    pc = target as usize;
                }
            }
            Op::JumpIfTrue { condition, target } => {
                if r[condition as usize] != 0 {
                    pc = target as usize;
                }
            }
            Op::Switch { selector, table } => {
                pc = switch_target(program, r[selector as usize], table)
            }
            Op::Discard => {
                if O::ENABLED {
                    observer.after(program, index, r);
                }
                return Ok(Exit::Discarded);
            }
            Op::Finish => {
                if O::ENABLED {
                    observer.after(program, index, r);
                }
                return Ok(Exit::Finished);
            }
            op => data::<F>(program, op, r, buffers),
        }
        if O::ENABLED {
            observer.after(program, index, r);
        }
    }
}

/// Runs `ops` for `lanes` invocations side by side. `registers` holds each lane's register
/// file, `stride` slots each, one after another. While the lanes agree on every branch, each
/// operation runs for all of them in turn (one dispatch for all: the interpreter's cost is
/// mostly its dispatch); from the first branch they disagree on, each lane goes on alone.
/// `exits` gets each lane's exit. The budget is charged as each lane alone would charge it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn execute_lanes<F: Float>(
    program: &Program,
    ops: &[Op],
    registers: &mut [u64],
    stride: usize,
    lanes: usize,
    buffers: &[Vec<u8>],
    budget: u64,
    exits: &mut [Exit],
) -> Result<(), ExecError> {
    let mut spent: u64 = 0;
    let mut pc = 0usize;
    loop {
        let index = pc;
        let op = ops[pc];
        pc += 1;
        // Where each lane goes next, for the branches; `None`: the op is no branch.
        let branch = |registers: &[u64], lane: usize| -> Option<usize> {
            let r = &registers[lane * stride..(lane + 1) * stride];
            match op {
                Op::JumpIfFalse { condition, target } => {
                    Some(if r[condition as usize] == 0 { target as usize } else { pc })
                }
                Op::JumpIfTrue { condition, target } => {
                    Some(if r[condition as usize] != 0 { target as usize } else { pc })
                }
                Op::Switch { selector, table } => {
                    Some(switch_target(program, r[selector as usize], table))
                }
                _ => None,
            }
        };
        match op {
            Op::Charge { cost, loop_index } => {
                charge(program, &mut spent, cost, loop_index, budget)?
            }
            Op::Jump { target } => pc = target as usize,
            Op::JumpIfFalse { .. } | Op::JumpIfTrue { .. } | Op::Switch { .. } => {
                let first = branch(registers, 0).expect("a branch");
                if (1..lanes).all(|lane| branch(registers, lane) == Some(first)) {
                    pc = first;
                } else {
                    for (lane, exit) in exits.iter_mut().enumerate().take(lanes) {
                        let r = &mut registers[lane * stride..(lane + 1) * stride];
                        *exit = resume::<F, Silent>(
                            program,
                            ops,
                            r,
                            buffers,
                            budget,
                            &mut Silent,
                            index,
                            spent,
                        )?;
                    }
                    return Ok(());
                }
            }
            Op::Discard => {
                exits[..lanes].fill(Exit::Discarded);
                return Ok(());
            }
            Op::Finish => {
                exits[..lanes].fill(Exit::Finished);
                return Ok(());
            }
            // The commonest operations, each as one loop over the lanes.
            Op::Zero { dst, n } => {
                for lane in 0..lanes {
                    let at = lane * stride + dst as usize;
                    registers[at..at + n as usize].fill(0);
                }
            }
            Op::Copy { dst, src, n } => {
                for lane in 0..lanes {
                    let r = &mut registers[lane * stride..(lane + 1) * stride];
                    copy(r, dst as usize, src as usize, n as usize);
                }
            }
            // A uniform at a static place is the same in every lane: read once.
            Op::LoadUniform { dst, offset: NO_SLOT, layout, .. } => {
                data::<F>(program, op, &mut registers[..stride], buffers);
                let n = program.layouts[layout as usize].len();
                let (first, rest) = registers.split_at_mut(stride);
                for lane in 1..lanes {
                    let at = (lane - 1) * stride + dst as usize;
                    rest[at..at + n].copy_from_slice(&first[dst as usize..dst as usize + n]);
                }
            }
            Op::Binary { op, dst, a, b, n, a_step, b_step } => {
                for lane in 0..lanes {
                    let r = &mut registers[lane * stride..(lane + 1) * stride];
                    binary::<F>(
                        r,
                        op,
                        dst as usize,
                        a as usize,
                        b as usize,
                        n as usize,
                        a_step,
                        b_step,
                    );
                }
            }
            op => {
                for lane in 0..lanes {
                    data::<F>(
                        program,
                        op,
                        &mut registers[lane * stride..(lane + 1) * stride],
                        buffers,
                    );
                }
            }
        }
    }
}

/// Spends `cost` of the budget; past it, the error names the innermost loop running (or the
/// body when none is).
fn charge(
    program: &Program,
    spent: &mut u64,
    cost: u32,
    loop_index: u32,
    budget: u64,
) -> Result<(), ExecError> {
    *spent += u64::from(cost);
    if *spent <= budget {
        return Ok(());
    }
    let span = match program.loops.get(loop_index as usize) {
        Some(info) if loop_index != NO_LOOP => info.span,
        _ => program.body_span,
    };
    Err(ExecError::Budget { budget, span })
}

fn switch_target(program: &Program, selector: u64, table: u32) -> usize {
    let value = selector as u32;
    let table = &program.switches[table as usize];
    table.cases.iter().find(|(case, _)| *case == value).map_or(table.default, |(_, target)| *target)
        as usize
}

/// Runs one operation that is not control flow.
#[inline(always)]
fn data<F: Float>(program: &Program, op: Op, r: &mut [u64], buffers: &[Vec<u8>]) {
    match op {
        Op::Zero { dst, n } => r[dst as usize..(dst + n) as usize].fill(0),
        Op::Copy { dst, src, n } => copy(r, dst as usize, src as usize, n as usize),
        Op::LoadDynamic { dst, base, offset, n } => {
            let from = base as usize + r[offset as usize] as u32 as usize;
            copy(r, dst as usize, from, n as usize);
        }
        Op::StoreDynamic { base, offset, src, n } => {
            let to = base as usize + r[offset as usize] as u32 as usize;
            copy(r, to, src as usize, n as usize);
        }
        Op::LoadUniform { dst, buffer, byte_offset, offset, layout } => {
            let bytes = &buffers[buffer as usize];
            let mut at = byte_offset;
            if offset != NO_SLOT {
                at = at.wrapping_add(r[offset as usize] as u32);
            }
            for (i, &(relative, kind)) in program.layouts[layout as usize].iter().enumerate() {
                let start = at.wrapping_add(relative) as usize;
                // Robust buffer access: a read past the end of the buffer gives zero.
                let word = match bytes.get(start..start + 4) {
                    Some(word) => u32::from_le_bytes(word.try_into().expect("four bytes")),
                    None => 0,
                };
                r[dst as usize + i] = match kind {
                    WordKind::Float => F::from_f32(f32::from_bits(word)).to_word(),
                    WordKind::Sint | WordKind::Uint => u64::from(word),
                    WordKind::Bool => u64::from(word != 0),
                };
            }
        }
        Op::Offset { dst, base, index, length, stride, clamp } => {
            let mut element = r[index as usize] as u32;
            if clamp {
                element = element.min(length - 1);
            }
            let start = if base == NO_SLOT { 0 } else { r[base as usize] as u32 };
            r[dst as usize] = u64::from(start.wrapping_add(element.wrapping_mul(stride)));
        }
        Op::Extract { dst, src, index, length, n } => {
            let element = (r[index as usize] as u32).min(length - 1);
            copy(r, dst as usize, (src + element * n) as usize, n as usize);
        }
        Op::Splat { dst, src, n } => {
            let value = r[src as usize];
            r[dst as usize..(dst + n) as usize].fill(value);
        }
        Op::Swizzle { dst, src, pattern, n } => {
            let picked = pattern.map(|component| r[src as usize + component as usize]);
            r[dst as usize..(dst + n) as usize].copy_from_slice(&picked[..n as usize]);
        }
        Op::Unary { op, dst, src, n } => {
            for i in 0..n as usize {
                let x = r[src as usize + i];
                r[dst as usize + i] = match op {
                    UnaryOp::FloatNegate => (-F::from_word(x)).to_word(),
                    UnaryOp::IntNegate => u64::from((x as u32).wrapping_neg()),
                    UnaryOp::LogicalNot => u64::from(x == 0),
                    UnaryOp::BitwiseNot => u64::from(!(x as u32)),
                };
            }
        }
        Op::Binary { op, dst, a, b, n, a_step, b_step } => {
            binary::<F>(r, op, dst as usize, a as usize, b as usize, n as usize, a_step, b_step)
        }
        Op::Select { dst, condition, accept, reject, n, condition_step } => {
            for i in 0..n as usize {
                let chosen = if r[condition as usize + i * condition_step as usize] != 0 {
                    accept
                } else {
                    reject
                };
                r[dst as usize + i] = r[chosen as usize + i];
            }
        }
        Op::Convert { op, dst, src, n } => {
            for i in 0..n as usize {
                let x = r[src as usize + i];
                r[dst as usize + i] = match op {
                    ConvertOp::FloatToSint => {
                        u64::from(float::to_i32(F::from_word(x).flush()) as u32)
                    }
                    ConvertOp::FloatToUint => u64::from(float::to_u32(F::from_word(x).flush())),
                    ConvertOp::SintToFloat => F::from_i32(x as u32 as i32).to_word(),
                    ConvertOp::UintToFloat => F::from_u32(x as u32).to_word(),
                    ConvertOp::FloatToBool => u64::from(F::from_word(x).flush() != F::ZERO),
                    ConvertOp::IntToBool => u64::from(x as u32 != 0),
                    ConvertOp::BoolToFloat => {
                        if x != 0 {
                            F::ONE.to_word()
                        } else {
                            F::ZERO.to_word()
                        }
                    }
                    ConvertOp::BoolToInt => u64::from(x != 0),
                    ConvertOp::FloatBitsToInt => u64::from(F::from_word(x).to_f32().to_bits()),
                    ConvertOp::IntBitsToFloat => F::from_f32(f32::from_bits(x as u32)).to_word(),
                };
            }
        }
        Op::Math { op, dst, args, steps, extra, n } => math::<F>(r, op, dst, args, steps, extra, n),
        Op::Dot { dst, a, b, n, float } => {
            r[dst as usize] = if float {
                dot::<F>(r, a as usize, b as usize, n as usize).to_word()
            } else {
                let mut sum = 0u32;
                for i in 0..n as usize {
                    sum = sum.wrapping_add(
                        (r[a as usize + i] as u32).wrapping_mul(r[b as usize + i] as u32),
                    );
                }
                u64::from(sum)
            };
        }
        Op::Length { dst, src, n } => {
            r[dst as usize] = dot::<F>(r, src as usize, src as usize, n as usize).sqrt().to_word();
        }
        Op::Distance { dst, a, b, n } => {
            let mut difference = [F::ZERO; 4];
            for (i, value) in difference.iter_mut().enumerate().take(n as usize) {
                *value = (f::<F>(r, a as usize + i) - f::<F>(r, b as usize + i)).flush();
            }
            let squared = sum_of_products(&difference[..n as usize], &difference[..n as usize]);
            r[dst as usize] = squared.sqrt().to_word();
        }
        Op::Normalize { dst, src, n } => {
            // llvmpipe divides by the length (rather than multiply by inversesqrt).
            let length = dot::<F>(r, src as usize, src as usize, n as usize).sqrt();
            for i in 0..n as usize {
                r[dst as usize + i] = (f::<F>(r, src as usize + i) / length).flush().to_word();
            }
        }
        Op::Cross { dst, a, b } => {
            let x = |slot: Slot, i: u32| f::<F>(r, (slot + i) as usize);
            let product = |p: F, q: F| (p * q).flush();
            let result = [
                (product(x(a, 1), x(b, 2)) - product(x(a, 2), x(b, 1))).flush(),
                (product(x(a, 2), x(b, 0)) - product(x(a, 0), x(b, 2))).flush(),
                (product(x(a, 0), x(b, 1)) - product(x(a, 1), x(b, 0))).flush(),
            ];
            for (i, value) in result.into_iter().enumerate() {
                r[dst as usize + i] = value.to_word();
            }
        }
        Op::FaceForward { dst, normal, incident, reference, n } => {
            let facing = dot::<F>(r, reference as usize, incident as usize, n as usize);
            for i in 0..n as usize {
                // A select of N or -N: bit operations, no flush.
                let value = F::from_word(r[normal as usize + i]);
                r[dst as usize + i] = if facing < F::ZERO { value } else { -value }.to_word();
            }
        }
        Op::Reflect { dst, incident, normal, n } => {
            let twice = (dot::<F>(r, normal as usize, incident as usize, n as usize)
                * F::from_f32(2.0))
            .flush();
            for i in 0..n as usize {
                let value = (f::<F>(r, incident as usize + i)
                    - (twice * f::<F>(r, normal as usize + i)).flush())
                .flush();
                r[dst as usize + i] = value.to_word();
            }
        }
        Op::Refract { dst, incident, normal, eta, n } => {
            let eta = f::<F>(r, eta as usize);
            let d = dot::<F>(r, normal as usize, incident as usize, n as usize);
            let k = (F::ONE - ((eta * eta).flush() * (F::ONE - (d * d).flush()).flush()).flush())
                .flush();
            for i in 0..n as usize {
                let value = if k < F::ZERO {
                    F::ZERO
                } else {
                    let scale = ((eta * d).flush() + k.sqrt()).flush();
                    ((eta * f::<F>(r, incident as usize + i)).flush()
                        - (scale * f::<F>(r, normal as usize + i)).flush())
                    .flush()
                };
                r[dst as usize + i] = value.to_word();
            }
        }
        // The destination is a fresh slot, never an operand: results go straight there.
        Op::MatrixProduct { dst, a, b, rows, inner, columns } => {
            let (dst, a, b) = (dst as usize, a as usize, b as usize);
            let (rows, inner) = (rows as usize, inner as usize);
            for column in 0..columns as usize {
                let right = b + column * inner;
                for row in 0..rows {
                    let term =
                        |k: usize| (f::<F>(r, a + k * rows + row) * f::<F>(r, right + k)).flush();
                    r[dst + column * rows + row] = matrix_sum(inner, term).to_word();
                }
            }
        }
        Op::VectorMatrixProduct { dst, vector, matrix, rows, columns } => {
            let (dst, vector, matrix, rows) =
                (dst as usize, vector as usize, matrix as usize, rows as usize);
            for column in 0..columns as usize {
                let left = matrix + column * rows;
                let term = |k: usize| (f::<F>(r, left + k) * f::<F>(r, vector + k)).flush();
                r[dst + column] = matrix_sum(rows, term).to_word();
            }
        }
        Op::Outer { dst, a, b, rows, columns } => {
            for column in 0..columns as usize {
                for row in 0..rows as usize {
                    let value =
                        (f::<F>(r, a as usize + row) * f::<F>(r, b as usize + column)).flush();
                    r[dst as usize + column * rows as usize + row] = value.to_word();
                }
            }
        }
        Op::Transpose { dst, src, columns, rows } => {
            let mut result = [0u64; 16];
            for column in 0..columns as usize {
                for row in 0..rows as usize {
                    result[row * columns as usize + column] =
                        r[src as usize + column * rows as usize + row];
                }
            }
            let count = (columns * rows) as usize;
            r[dst as usize..dst as usize + count].copy_from_slice(&result[..count]);
        }
        Op::Determinant { dst, src, size } => {
            let matrix = read_matrix::<F>(r, src as usize, size as usize);
            r[dst as usize] = determinant(&matrix, size as usize).to_word();
        }
        Op::Inverse { dst, src, size } => {
            let matrix = read_matrix::<F>(r, src as usize, size as usize);
            let inverse = inverse(&matrix, size as usize);
            for (i, value) in inverse.iter().take((size * size) as usize).enumerate() {
                r[dst as usize + i] = value.to_word();
            }
        }
        Op::Modf { dst, src, n } => {
            for i in 0..n as usize {
                let x = f::<F>(r, src as usize + i);
                let whole = x.trunc();
                r[dst as usize + i] = (x - whole).flush().to_word();
                r[dst as usize + n as usize + i] = whole.to_word();
            }
        }
        Op::Frexp { dst, src, n } => {
            for i in 0..n as usize {
                let (mantissa, exponent) = f::<F>(r, src as usize + i).frexp();
                r[dst as usize + i] = mantissa.to_word();
                r[dst as usize + n as usize + i] = u64::from(exponent as u32);
            }
        }
        Op::Relational { op, dst, src, n } => {
            let words = &r[src as usize..(src + n) as usize];
            match op {
                RelationalOp::All => r[dst as usize] = u64::from(words.iter().all(|&w| w != 0)),
                RelationalOp::Any => r[dst as usize] = u64::from(words.iter().any(|&w| w != 0)),
                RelationalOp::IsNan | RelationalOp::IsInf => {
                    for i in 0..n as usize {
                        let x = f::<F>(r, src as usize + i);
                        let test =
                            if op == RelationalOp::IsNan { x.is_nan() } else { x.is_infinite() };
                        r[dst as usize + i] = u64::from(test);
                    }
                }
            }
        }
        Op::Charge { .. }
        | Op::Jump { .. }
        | Op::JumpIfFalse { .. }
        | Op::JumpIfTrue { .. }
        | Op::Switch { .. }
        | Op::Discard
        | Op::Finish => unreachable!("control flow is the interpreter loop's"),
    }
}

fn copy(r: &mut [u64], dst: usize, src: usize, n: usize) {
    // Small copies (a scalar, a vector) are the common case: a loop beats a memmove call.
    if n <= 4 {
        for i in 0..n {
            r[dst + i] = r[src + i];
        }
    } else {
        r.copy_within(src..src + n, dst);
    }
}

/// An arithmetic operand: a subnormal reads as zero (DAZ).
#[inline]
fn f<F: Float>(r: &[u64], slot: usize) -> F {
    F::from_word(r[slot]).flush()
}

/// `a[0] * b[0] + a[1] * b[1] + ...`, left to right, every step rounded (and flushed), as
/// llvmpipe evaluates `dot`.
fn sum_of_products<F: Float>(a: &[F], b: &[F]) -> F {
    let mut sum = (a[0] * b[0]).flush();
    for i in 1..a.len() {
        sum = (sum + (a[i] * b[i]).flush()).flush();
    }
    sum
}

fn dot<F: Float>(r: &[u64], a: usize, b: usize, n: usize) -> F {
    let mut sum = (f::<F>(r, a) * f::<F>(r, b)).flush();
    for i in 1..n {
        sum = (sum + (f::<F>(r, a + i) * f::<F>(r, b + i)).flush()).flush();
    }
    sum
}

/// One component of a matrix product, `term(0) + ... + term(count - 1)` summed from the last
/// term to the first, as Mesa's SPIR-V translation builds it (`vtn_ssa_matrix_multiply`: the
/// last product, then a multiply-add per earlier column, which llvmpipe does unfused).
fn matrix_sum<F: Float>(count: usize, term: impl Fn(usize) -> F) -> F {
    let mut sum = term(count - 1);
    for k in (0..count - 1).rev() {
        sum = (term(k) + sum).flush();
    }
    sum
}

fn read_matrix<F: Float>(r: &[u64], src: usize, size: usize) -> [[F; 4]; 4] {
    let mut matrix = [[F::ZERO; 4]; 4];
    for (column, values) in matrix.iter_mut().enumerate().take(size) {
        for (row, value) in values.iter_mut().enumerate().take(size) {
            *value = f::<F>(r, src + column * size + row);
        }
    }
    matrix
}

/// The determinant by cofactor expansion along the first column (`m[column][row]`).
fn determinant<F: Float>(m: &[[F; 4]; 4], size: usize) -> F {
    let mul = |a: F, b: F| (a * b).flush();
    match size {
        2 => (mul(m[0][0], m[1][1]) - mul(m[1][0], m[0][1])).flush(),
        3 => {
            let minor =
                |r0: usize, r1: usize| (mul(m[1][r0], m[2][r1]) - mul(m[2][r0], m[1][r1])).flush();
            let t0 = mul(m[0][0], minor(1, 2));
            let t1 = mul(m[0][1], minor(0, 2));
            let t2 = mul(m[0][2], minor(0, 1));
            ((t0 - t1).flush() + t2).flush()
        }
        _ => {
            let mut sum = F::ZERO;
            for row in 0..4 {
                let cofactor = cofactor(m, 4, 0, row);
                sum = (sum + mul(m[0][row], cofactor)).flush();
            }
            sum
        }
    }
}

/// The signed minor of element (`column`, `row`).
#[allow(clippy::needless_range_loop)] // The indices name matrix positions.
fn cofactor<F: Float>(m: &[[F; 4]; 4], size: usize, column: usize, row: usize) -> F {
    let mut minor = [[F::ZERO; 4]; 4];
    let mut target_column = 0;
    for c in 0..size {
        if c == column {
            continue;
        }
        let mut target_row = 0;
        for r in 0..size {
            if r == row {
                continue;
            }
            minor[target_column][target_row] = m[c][r];
            target_row += 1;
        }
        target_column += 1;
    }
    let value = if size == 2 { minor[0][0] } else { determinant(&minor, size - 1) };
    if (column + row) % 2 == 1 { -value } else { value }
}

/// The inverse as the adjugate times `1 / determinant`: a singular matrix gives Inf and NaN,
/// as on the GPU.
#[allow(clippy::needless_range_loop)] // The indices name matrix positions.
fn inverse<F: Float>(m: &[[F; 4]; 4], size: usize) -> [F; 16] {
    let mut adjugate = [[F::ZERO; 4]; 4];
    for column in 0..size {
        for row in 0..size {
            // The adjugate is the transpose of the cofactor matrix.
            adjugate[row][column] = cofactor(m, size, column, row);
        }
    }
    let mut det = F::ZERO;
    for row in 0..size {
        det = (det + (m[0][row] * adjugate[row][0]).flush()).flush();
    }
    let scale = (F::ONE / det).flush();
    let mut result = [F::ZERO; 16];
    for column in 0..size {
        for row in 0..size {
            result[column * size + row] = (adjugate[column][row] * scale).flush();
        }
    }
    result
}

#[allow(clippy::too_many_arguments)]
fn binary<F: Float>(
    r: &mut [u64],
    op: BinaryOp,
    dst: usize,
    a: usize,
    b: usize,
    n: usize,
    a_step: u32,
    b_step: u32,
) {
    let (a_step, b_step) = (a_step as usize, b_step as usize);
    macro_rules! floats {
        (|$x:ident, $y:ident| $e:expr) => {
            for i in 0..n {
                let $x = F::from_word(r[a + i * a_step]).flush();
                let $y = F::from_word(r[b + i * b_step]).flush();
                r[dst + i] = F::flush($e).to_word();
            }
        };
    }
    macro_rules! compare {
        (|$x:ident, $y:ident| $e:expr) => {
            for i in 0..n {
                let $x = F::from_word(r[a + i * a_step]).flush();
                let $y = F::from_word(r[b + i * b_step]).flush();
                r[dst + i] = u64::from($e);
            }
        };
    }
    macro_rules! ints {
        (|$x:ident, $y:ident| $e:expr) => {
            for i in 0..n {
                let $x = r[a + i * a_step] as u32;
                let $y = r[b + i * b_step] as u32;
                r[dst + i] = u64::from($e);
            }
        };
    }
    match op {
        BinaryOp::FloatAdd => floats!(|x, y| x + y),
        BinaryOp::FloatSubtract => floats!(|x, y| x - y),
        BinaryOp::FloatMultiply => floats!(|x, y| x * y),
        BinaryOp::FloatDivide => floats!(|x, y| x / y),
        BinaryOp::FloatModulo => floats!(|x, y| x - (y * (x / y).flush().trunc()).flush()),
        BinaryOp::IntAdd => ints!(|x, y| x.wrapping_add(y)),
        BinaryOp::IntSubtract => ints!(|x, y| x.wrapping_sub(y)),
        BinaryOp::IntMultiply => ints!(|x, y| x.wrapping_mul(y)),
        BinaryOp::SintDivide => ints!(|x, y| {
            let (x, y) = (x as i32, y as i32);
            (x / safe_sint_divisor(x, y)) as u32
        }),
        BinaryOp::UintDivide => ints!(|x, y| x / if y == 0 { 1 } else { y }),
        BinaryOp::SintModulo => ints!(|x, y| {
            let (x, y) = (x as i32, y as i32);
            let divisor = safe_sint_divisor(x, y);
            x.wrapping_sub(divisor.wrapping_mul(x / divisor)) as u32
        }),
        BinaryOp::UintModulo => ints!(|x, y| x % if y == 0 { 1 } else { y }),
        BinaryOp::FloatEqual => compare!(|x, y| x == y),
        // Ordered: false when either side is NaN (naga's `OpFOrdNotEqual`).
        BinaryOp::FloatNotEqual => {
            compare!(|x, y| x.partial_cmp(&y).is_some_and(|order| order.is_ne()))
        }
        BinaryOp::FloatLess => compare!(|x, y| x < y),
        BinaryOp::FloatLessEqual => compare!(|x, y| x <= y),
        BinaryOp::FloatGreater => compare!(|x, y| x > y),
        BinaryOp::FloatGreaterEqual => compare!(|x, y| x >= y),
        BinaryOp::IntEqual => ints!(|x, y| x == y),
        BinaryOp::IntNotEqual => ints!(|x, y| x != y),
        BinaryOp::SintLess => ints!(|x, y| (x as i32) < (y as i32)),
        BinaryOp::SintLessEqual => ints!(|x, y| (x as i32) <= (y as i32)),
        BinaryOp::SintGreater => ints!(|x, y| (x as i32) > (y as i32)),
        BinaryOp::SintGreaterEqual => ints!(|x, y| (x as i32) >= (y as i32)),
        BinaryOp::UintLess => ints!(|x, y| x < y),
        BinaryOp::UintLessEqual => ints!(|x, y| x <= y),
        BinaryOp::UintGreater => ints!(|x, y| x > y),
        BinaryOp::UintGreaterEqual => ints!(|x, y| x >= y),
        BinaryOp::And => ints!(|x, y| x & y),
        BinaryOp::Or => ints!(|x, y| x | y),
        BinaryOp::Xor => ints!(|x, y| x ^ y),
        BinaryOp::ShiftLeft => ints!(|x, y| x << (y & 31)),
        BinaryOp::SintShiftRight => ints!(|x, y| ((x as i32) >> (y & 31)) as u32),
        BinaryOp::UintShiftRight => ints!(|x, y| x >> (y & 31)),
    }
}

/// naga's guarded divisor: 1 instead of 0, and instead of -1 under `i32::MIN`.
fn safe_sint_divisor(x: i32, y: i32) -> i32 {
    if y == 0 || (x == i32::MIN && y == -1) { 1 } else { y }
}

#[allow(clippy::too_many_arguments)]
fn math<F: Float>(
    r: &mut [u64],
    op: MathOp,
    dst: Slot,
    args: [Slot; 3],
    steps: [u32; 3],
    extra: Slot,
    n: u32,
) {
    let dst = dst as usize;
    let slot = |argument: usize, i: usize| args[argument] as usize + i * steps[argument] as usize;
    macro_rules! floats1 {
        (|$x:ident| $e:expr) => {
            for i in 0..n as usize {
                let $x = F::from_word(r[slot(0, i)]).flush();
                r[dst + i] = F::flush($e).to_word();
            }
        };
    }
    macro_rules! floats2 {
        (|$x:ident, $y:ident| $e:expr) => {
            for i in 0..n as usize {
                let $x = F::from_word(r[slot(0, i)]).flush();
                let $y = F::from_word(r[slot(1, i)]).flush();
                r[dst + i] = F::flush($e).to_word();
            }
        };
    }
    macro_rules! floats3 {
        (|$x:ident, $y:ident, $z:ident| $e:expr) => {
            for i in 0..n as usize {
                let $x = F::from_word(r[slot(0, i)]).flush();
                let $y = F::from_word(r[slot(1, i)]).flush();
                let $z = F::from_word(r[slot(2, i)]).flush();
                r[dst + i] = F::flush($e).to_word();
            }
        };
    }
    macro_rules! ints {
        (|$x:ident, $y:ident, $z:ident| $e:expr) => {
            for i in 0..n as usize {
                let $x = r[slot(0, i)] as u32;
                let $y = if args[1] == NO_SLOT { 0 } else { r[slot(1, i)] as u32 };
                let $z = if args[2] == NO_SLOT { 0 } else { r[slot(2, i)] as u32 };
                r[dst + i] = u64::from($e);
            }
        };
    }
    match op {
        // A bit operation (clear the sign): a subnormal stays as it is.
        MathOp::FloatAbs => {
            for i in 0..n as usize {
                r[dst + i] = F::from_word(r[slot(0, i)]).abs().to_word();
            }
        }
        MathOp::SintAbs => ints!(|x, _y, _z| (x as i32).wrapping_abs() as u32),
        MathOp::FloatMin => floats2!(|x, y| float::min(x, y)),
        MathOp::SintMin => ints!(|x, y, _z| (x as i32).min(y as i32) as u32),
        MathOp::UintMin => ints!(|x, y, _z| x.min(y)),
        MathOp::FloatMax => floats2!(|x, y| float::max(x, y)),
        MathOp::SintMax => ints!(|x, y, _z| (x as i32).max(y as i32) as u32),
        MathOp::UintMax => ints!(|x, y, _z| x.max(y)),
        MathOp::FloatClamp => floats3!(|x, lo, hi| float::clamp(x, lo, hi)),
        // naga writes integer clamp as max then min.
        MathOp::SintClamp => ints!(|x, lo, hi| (x as i32).max(lo as i32).min(hi as i32) as u32),
        MathOp::UintClamp => ints!(|x, lo, hi| x.max(lo).min(hi)),
        MathOp::Saturate => floats1!(|x| float::clamp(x, F::ZERO, F::ONE)),
        MathOp::Cos => floats1!(|x| x.cos()),
        MathOp::Cosh => floats1!(|x| x.cosh()),
        MathOp::Sin => floats1!(|x| x.sin()),
        MathOp::Sinh => floats1!(|x| x.sinh()),
        MathOp::Tan => floats1!(|x| x.tan()),
        MathOp::Tanh => floats1!(|x| x.tanh()),
        MathOp::Acos => floats1!(|x| x.acos()),
        MathOp::Asin => floats1!(|x| x.asin()),
        MathOp::Atan => floats1!(|x| float::atan(x)),
        MathOp::Atan2 => floats2!(|y, x| float::atan2(y, x)),
        MathOp::Asinh => floats1!(|x| x.asinh()),
        MathOp::Acosh => floats1!(|x| x.acosh()),
        MathOp::Atanh => floats1!(|x| x.atanh()),
        MathOp::Radians => floats1!(|x| float::radians(x)),
        MathOp::Degrees => floats1!(|x| float::degrees(x)),
        MathOp::Ceil => floats1!(|x| x.ceil()),
        MathOp::Floor => floats1!(|x| x.floor()),
        MathOp::Round => floats1!(|x| x.round_ties_even()),
        MathOp::Fract => floats1!(|x| float::fract(x)),
        MathOp::Trunc => floats1!(|x| x.trunc()),
        MathOp::Exp => floats1!(|x| x.exp()),
        MathOp::Exp2 => floats1!(|x| x.exp2()),
        MathOp::Log => floats1!(|x| x.ln()),
        MathOp::Log2 => floats1!(|x| x.log2()),
        MathOp::Pow => floats2!(|x, y| float::pow(x, y)),
        MathOp::FloatSign => floats1!(|x| float::sign(x)),
        MathOp::SintSign => ints!(|x, _y, _z| (x as i32).signum() as u32),
        // llvmpipe lowers `fma` to a multiply and an add, each rounded.
        MathOp::Fma => floats3!(|x, y, z| (x * y).flush() + z),
        MathOp::Mix => floats3!(|x, y, a| float::mix(x, y, a)),
        MathOp::Step => floats2!(|edge, x| float::step(edge, x)),
        MathOp::SmoothStep => floats3!(|e0, e1, x| float::smoothstep(e0, e1, x)),
        MathOp::Sqrt => floats1!(|x| x.sqrt()),
        MathOp::InverseSqrt => floats1!(|x| float::inverse_sqrt(x)),
        MathOp::QuantizeToF16 => floats1!(|x| x.quantize_to_f16()),
        MathOp::Ldexp => {
            for i in 0..n as usize {
                let x = F::from_word(r[slot(0, i)]).flush();
                let exponent = r[slot(1, i)] as u32 as i32;
                r[dst + i] = x.ldexp(exponent).flush().to_word();
            }
        }
        MathOp::CountOneBits => ints!(|x, _y, _z| x.count_ones()),
        MathOp::ReverseBits => ints!(|x, _y, _z| x.reverse_bits()),
        MathOp::CountTrailingZeros => ints!(|x, _y, _z| x.trailing_zeros()),
        MathOp::CountLeadingZeros => ints!(|x, _y, _z| x.leading_zeros()),
        MathOp::FirstTrailingBit => {
            ints!(|x, _y, _z| if x == 0 { u32::MAX } else { x.trailing_zeros() })
        }
        MathOp::SintFirstLeadingBit => ints!(|x, _y, _z| {
            let magnitude = if (x as i32) < 0 { !x } else { x };
            if magnitude == 0 { u32::MAX } else { 31 - magnitude.leading_zeros() }
        }),
        MathOp::UintFirstLeadingBit => {
            ints!(|x, _y, _z| if x == 0 { u32::MAX } else { 31 - x.leading_zeros() })
        }
        MathOp::SintExtractBits | MathOp::UintExtractBits => ints!(|x, offset, count| {
            // WGSL's (and naga's) clamping of offset and count.
            let offset = offset.min(32);
            let count = count.min(32 - offset);
            if count == 0 {
                0
            } else {
                let shifted = (u64::from(x) >> offset) as u32;
                let field = if count == 32 { shifted } else { shifted & ((1u32 << count) - 1) };
                if op == MathOp::SintExtractBits && count < 32 && field >> (count - 1) & 1 == 1 {
                    field | !((1u32 << count) - 1)
                } else {
                    field
                }
            }
        }),
        MathOp::InsertBits => {
            for i in 0..n as usize {
                let base = r[slot(0, i)] as u32;
                let insert = r[slot(1, i)] as u32;
                let offset = (r[args[2] as usize] as u32).min(32);
                let count = (r[extra as usize] as u32).min(32 - offset);
                let mask = if count == 0 {
                    0
                } else if count == 32 {
                    u32::MAX
                } else {
                    ((1u32 << count) - 1) << offset
                };
                let shifted = if offset >= 32 { 0 } else { insert << offset };
                r[dst + i] = u64::from((base & !mask) | (shifted & mask));
            }
        }
    }
}
