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
//! Registers: a register file of `L` lanes holds slot `s` of lane `k` at `s * L + k`. One
//! invocation is `L == 1`; [`execute_lanes`] runs [`LANES`] side by side, where one slot of
//! every lane is contiguous and each operation is one loop over the lanes ([`data`]).
//!
//! Tests: `tests/exec.rs`.

use super::float::{self, Float};
use super::program::*;
use super::{ExecError, LANES};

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
            op => data::<F, 1>(program, op, r, 1, buffers),
        }
        if O::ENABLED {
            observer.after(program, index, r);
        }
    }
}

/// Runs `ops` for `lanes` invocations side by side in a register file of [`LANES`] lanes
/// (slot `s` of lane `k` at `s * LANES + k`, so that one slot of every lane is contiguous and
/// each operation is one loop over the lanes, which the compiler vectorizes). While the lanes
/// agree on every branch, each operation runs for all of them at once; from the first branch
/// they disagree on, each lane goes on alone (copied out into a register file of its own, its
/// outputs copied back). `exits` gets each lane's exit. The budget is charged as each lane
/// alone would charge it.
///
/// Lanes past `lanes` compute along with the others (on whatever their registers hold: a
/// previous invocation's values) and are never read: no operation indexes registers by a
/// value in its vectorized form, so they cannot go out of bounds.
#[allow(clippy::too_many_arguments)]
pub(crate) fn execute_lanes<F: Float>(
    program: &Program,
    ops: &[Op],
    registers: &mut [u64],
    lanes: usize,
    buffers: &[Vec<u8>],
    budget: u64,
    exits: &mut [Exit],
) -> Result<(), ExecError> {
    const L: usize = LANES;
    let mut spent: u64 = 0;
    let mut pc = 0usize;
    loop {
        let index = pc;
        let op = ops[pc];
        pc += 1;
        // Where each lane goes next, for the branches; `None`: the op is no branch.
        let branch = |registers: &[u64], lane: usize| -> Option<usize> {
            let word = |slot: Slot| registers[slot as usize * L + lane];
            match op {
                Op::JumpIfFalse { condition, target } => {
                    Some(if word(condition) == 0 { target as usize } else { pc })
                }
                Op::JumpIfTrue { condition, target } => {
                    Some(if word(condition) != 0 { target as usize } else { pc })
                }
                Op::Switch { selector, table } => {
                    Some(switch_target(program, word(selector), table))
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
                    let slots = registers.len() / L;
                    let mut alone = vec![0u64; slots];
                    for (lane, exit) in exits.iter_mut().enumerate().take(lanes) {
                        for (slot, word) in alone.iter_mut().enumerate() {
                            *word = registers[slot * L + lane];
                        }
                        *exit = resume::<F, Silent>(
                            program,
                            ops,
                            &mut alone,
                            buffers,
                            budget,
                            &mut Silent,
                            index,
                            spent,
                        )?;
                        for port in &program.outputs {
                            for slot in port.slot as usize..(port.slot + port.size) as usize {
                                registers[slot * L + lane] = alone[slot];
                            }
                        }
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
            op => data::<F, L>(program, op, registers, lanes, buffers),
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

/// Runs one operation that is not control flow in a register file of `L` lanes (slot `s` of
/// lane `k` at `s * L + k`; a single invocation is `L == 1`), for lanes `0..live`. Arithmetic
/// runs on all `L` lanes as one loop per component (see [`execute_lanes`]); what indexes
/// registers by a value, and the rarer operations, run lane by lane ([`one_lane`]).
#[inline(always)]
fn data<F: Float, const L: usize>(
    program: &Program,
    op: Op,
    r: &mut [u64],
    live: usize,
    buffers: &[Vec<u8>],
) {
    let s = |slot: Slot| slot as usize;
    match op {
        Op::Zero { dst, n } => r[s(dst) * L..s(dst + n) * L].fill(0),
        Op::Copy { dst, src, n } => copy::<L>(r, s(dst), s(src), s(n)),
        // A uniform at a static place is the same in every lane: read once.
        Op::LoadUniform { dst, buffer, byte_offset, offset: NO_SLOT, layout } => {
            let bytes = &buffers[buffer as usize];
            for (i, &(relative, kind)) in program.layouts[layout as usize].iter().enumerate() {
                let word = uniform_word::<F>(bytes, byte_offset.wrapping_add(relative), kind);
                store::<L>(r, s(dst) + i, [word; L]);
            }
        }
        Op::Splat { dst, src, n } => {
            let value = load::<L>(r, s(src));
            for i in 0..s(n) {
                store::<L>(r, s(dst) + i, value);
            }
        }
        Op::Swizzle { dst, src, pattern, n } => {
            let picked = pattern.map(|component| load::<L>(r, s(src) + usize::from(component)));
            for (i, value) in picked.into_iter().enumerate().take(s(n)) {
                store::<L>(r, s(dst) + i, value);
            }
        }
        Op::Unary { op, dst, src, n } => {
            let (dst, src, n) = (s(dst), s(src), s(n));
            match op {
                UnaryOp::FloatNegate => {
                    map_words::<L>(r, dst, src, n, |x| (-F::from_word(x)).to_word())
                }
                UnaryOp::IntNegate => {
                    map_words::<L>(r, dst, src, n, |x| u64::from((x as u32).wrapping_neg()))
                }
                UnaryOp::LogicalNot => map_words::<L>(r, dst, src, n, |x| u64::from(x == 0)),
                UnaryOp::BitwiseNot => map_words::<L>(r, dst, src, n, |x| u64::from(!(x as u32))),
            }
        }
        Op::Binary { op, dst, a, b, n, a_step, b_step } => {
            binary::<F, L>(r, op, s(dst), s(a), s(b), s(n), s(a_step), s(b_step))
        }
        Op::Select { dst, condition, accept, reject, n, condition_step } => {
            for i in 0..s(n) {
                let condition = load::<L>(r, s(condition) + i * s(condition_step));
                let (accept, reject) = (load::<L>(r, s(accept) + i), load::<L>(r, s(reject) + i));
                let chosen =
                    std::array::from_fn(|k| if condition[k] != 0 { accept[k] } else { reject[k] });
                store::<L>(r, s(dst) + i, chosen);
            }
        }
        Op::Convert { op, dst, src, n } => {
            let (dst, src, n) = (s(dst), s(src), s(n));
            match op {
                ConvertOp::FloatToSint => map_words::<L>(r, dst, src, n, |x| {
                    u64::from(float::to_i32(operand::<F>(x)) as u32)
                }),
                ConvertOp::FloatToUint => {
                    map_words::<L>(r, dst, src, n, |x| u64::from(float::to_u32(operand::<F>(x))))
                }
                ConvertOp::SintToFloat => {
                    map_words::<L>(r, dst, src, n, |x| F::from_i32(x as u32 as i32).to_word())
                }
                ConvertOp::UintToFloat => {
                    map_words::<L>(r, dst, src, n, |x| F::from_u32(x as u32).to_word())
                }
                ConvertOp::FloatToBool => {
                    map_words::<L>(r, dst, src, n, |x| u64::from(operand::<F>(x) != F::ZERO))
                }
                ConvertOp::IntToBool => {
                    map_words::<L>(r, dst, src, n, |x| u64::from(x as u32 != 0))
                }
                ConvertOp::BoolToFloat => map_words::<L>(r, dst, src, n, |x| {
                    if x != 0 { F::ONE.to_word() } else { F::ZERO.to_word() }
                }),
                ConvertOp::BoolToInt => map_words::<L>(r, dst, src, n, |x| u64::from(x != 0)),
                ConvertOp::FloatBitsToInt => map_words::<L>(r, dst, src, n, |x| {
                    u64::from(F::from_word(x).to_f32().to_bits())
                }),
                ConvertOp::IntBitsToFloat => map_words::<L>(r, dst, src, n, |x| {
                    F::from_f32(f32::from_bits(x as u32)).to_word()
                }),
            }
        }
        Op::Math { op, dst, args, steps, extra, n } => {
            math::<F, L>(r, op, s(dst), args, steps, extra, s(n))
        }
        Op::Dot { dst, a, b, n, float: true } => {
            let sum = dot::<F, L>(r, s(a), s(b), s(n));
            store_floats::<F, L>(r, s(dst), sum);
        }
        Op::Dot { dst, a, b, n, float: false } => {
            let mut sum = [0u32; L];
            for i in 0..s(n) {
                let (x, y) = (load::<L>(r, s(a) + i), load::<L>(r, s(b) + i));
                for k in 0..L {
                    sum[k] = sum[k].wrapping_add((x[k] as u32).wrapping_mul(y[k] as u32));
                }
            }
            store::<L>(r, s(dst), std::array::from_fn(|k| u64::from(sum[k])));
        }
        Op::Length { dst, src, n } => {
            let squared = dot::<F, L>(r, s(src), s(src), s(n));
            let length: [F; L] = std::array::from_fn(|k| squared[k].sqrt());
            store_floats::<F, L>(r, s(dst), length);
        }
        Op::Distance { dst, a, b, n } => {
            let difference = |r: &[u64], i: usize| {
                let (x, y) = (floats::<F, L>(r, s(a) + i), floats::<F, L>(r, s(b) + i));
                std::array::from_fn::<F, L, _>(|k| (x[k] - y[k]).flush())
            };
            let first = difference(r, 0);
            let mut squared: [F; L] = std::array::from_fn(|k| (first[k] * first[k]).flush());
            for i in 1..s(n) {
                let d = difference(r, i);
                for k in 0..L {
                    squared[k] = (squared[k] + (d[k] * d[k]).flush()).flush();
                }
            }
            store_floats::<F, L>(r, s(dst), std::array::from_fn(|k| squared[k].sqrt()));
        }
        Op::Normalize { dst, src, n } => {
            // llvmpipe divides by the length (rather than multiply by inversesqrt).
            let squared = dot::<F, L>(r, s(src), s(src), s(n));
            let length: [F; L] = std::array::from_fn(|k| squared[k].sqrt());
            for i in 0..s(n) {
                let x = floats::<F, L>(r, s(src) + i);
                store_floats::<F, L>(
                    r,
                    s(dst) + i,
                    std::array::from_fn(|k| (x[k] / length[k]).flush()),
                );
            }
        }
        Op::Cross { dst, a, b } => {
            let x = |r: &[u64], slot: Slot, i: u32| floats::<F, L>(r, s(slot + i));
            let (a0, a1, a2) = (x(r, a, 0), x(r, a, 1), x(r, a, 2));
            let (b0, b1, b2) = (x(r, b, 0), x(r, b, 1), x(r, b, 2));
            let product = |p: F, q: F| (p * q).flush();
            let component = |p: &[F; L], q: &[F; L], u: &[F; L], v: &[F; L]| -> [F; L] {
                std::array::from_fn(|k| (product(p[k], q[k]) - product(u[k], v[k])).flush())
            };
            let result = [
                component(&a1, &b2, &a2, &b1),
                component(&a2, &b0, &a0, &b2),
                component(&a0, &b1, &a1, &b0),
            ];
            for (i, value) in result.into_iter().enumerate() {
                store_floats::<F, L>(r, s(dst) + i, value);
            }
        }
        // The destination is a fresh slot, never an operand: results go straight there.
        Op::MatrixProduct { dst, a, b, rows, inner, columns } => {
            let (dst, a, b) = (s(dst), s(a), s(b));
            let (rows, inner) = (s(rows), s(inner));
            for column in 0..s(columns) {
                let right = b + column * inner;
                for row in 0..rows {
                    let term = |k: usize| {
                        let (x, y) =
                            (floats::<F, L>(r, a + k * rows + row), floats::<F, L>(r, right + k));
                        std::array::from_fn::<F, L, _>(|lane| (x[lane] * y[lane]).flush())
                    };
                    let sum = matrix_sum::<F, L>(inner, term);
                    store_floats::<F, L>(r, dst + column * rows + row, sum);
                }
            }
        }
        Op::VectorMatrixProduct { dst, vector, matrix, rows, columns } => {
            let (dst, vector, matrix, rows) = (s(dst), s(vector), s(matrix), s(rows));
            for column in 0..s(columns) {
                let left = matrix + column * rows;
                let term = |k: usize| {
                    let (x, y) = (floats::<F, L>(r, left + k), floats::<F, L>(r, vector + k));
                    std::array::from_fn::<F, L, _>(|lane| (x[lane] * y[lane]).flush())
                };
                let sum = matrix_sum::<F, L>(rows, term);
                store_floats::<F, L>(r, dst + column, sum);
            }
        }
        op => {
            for lane in 0..live {
                one_lane::<F, L>(program, op, &mut View { r, lane }, buffers);
            }
        }
    }
}

/// One lane of a register file of `L` lanes, for the operations run lane by lane.
struct View<'a, const L: usize> {
    r: &'a mut [u64],
    lane: usize,
}

impl<const L: usize> View<'_, L> {
    #[inline(always)]
    fn get(&self, slot: usize) -> u64 {
        self.r[slot * L + self.lane]
    }

    #[inline(always)]
    fn set(&mut self, slot: usize, word: u64) {
        self.r[slot * L + self.lane] = word;
    }

    /// An arithmetic operand: a subnormal reads as zero (DAZ).
    #[inline(always)]
    fn float<F: Float>(&self, slot: usize) -> F {
        operand::<F>(self.get(slot))
    }

    /// Moves `n` words as [`copy`] does: one by one up to four, else as a memmove.
    fn copy(&mut self, dst: usize, src: usize, n: usize) {
        if n > 4 && dst > src {
            for i in (0..n).rev() {
                self.set(dst + i, self.get(src + i));
            }
        } else {
            for i in 0..n {
                self.set(dst + i, self.get(src + i));
            }
        }
    }

    fn dot<F: Float>(&self, a: usize, b: usize, n: usize) -> F {
        let mut sum = (self.float::<F>(a) * self.float::<F>(b)).flush();
        for i in 1..n {
            sum = (sum + (self.float::<F>(a + i) * self.float::<F>(b + i)).flush()).flush();
        }
        sum
    }
}

/// The operations [`data`] runs lane by lane.
fn one_lane<F: Float, const L: usize>(
    program: &Program,
    op: Op,
    v: &mut View<'_, L>,
    buffers: &[Vec<u8>],
) {
    let s = |slot: Slot| slot as usize;
    match op {
        Op::LoadDynamic { dst, base, offset, n } => {
            let from = s(base) + v.get(s(offset)) as u32 as usize;
            v.copy(s(dst), from, s(n));
        }
        Op::StoreDynamic { base, offset, src, n } => {
            let to = s(base) + v.get(s(offset)) as u32 as usize;
            v.copy(to, s(src), s(n));
        }
        Op::LoadUniform { dst, buffer, byte_offset, offset, layout } => {
            let bytes = &buffers[buffer as usize];
            let mut at = byte_offset;
            if offset != NO_SLOT {
                at = at.wrapping_add(v.get(s(offset)) as u32);
            }
            for (i, &(relative, kind)) in program.layouts[layout as usize].iter().enumerate() {
                v.set(s(dst) + i, uniform_word::<F>(bytes, at.wrapping_add(relative), kind));
            }
        }
        Op::Offset { dst, base, index, length, stride, clamp } => {
            let mut element = v.get(s(index)) as u32;
            if clamp {
                element = element.min(length - 1);
            }
            let start = if base == NO_SLOT { 0 } else { v.get(s(base)) as u32 };
            v.set(s(dst), u64::from(start.wrapping_add(element.wrapping_mul(stride))));
        }
        Op::Extract { dst, src, index, length, n } => {
            let element = (v.get(s(index)) as u32).min(length - 1);
            v.copy(s(dst), s(src + element * n), s(n));
        }
        Op::FaceForward { dst, normal, incident, reference, n } => {
            let facing = v.dot::<F>(s(reference), s(incident), s(n));
            for i in 0..s(n) {
                // A select of N or -N: bit operations, no flush.
                let value = F::from_word(v.get(s(normal) + i));
                v.set(s(dst) + i, if facing < F::ZERO { value } else { -value }.to_word());
            }
        }
        Op::Reflect { dst, incident, normal, n } => {
            let twice = (v.dot::<F>(s(normal), s(incident), s(n)) * F::from_f32(2.0)).flush();
            for i in 0..s(n) {
                let value = (v.float::<F>(s(incident) + i)
                    - (twice * v.float::<F>(s(normal) + i)).flush())
                .flush();
                v.set(s(dst) + i, value.to_word());
            }
        }
        Op::Refract { dst, incident, normal, eta, n } => {
            let eta = v.float::<F>(s(eta));
            let d = v.dot::<F>(s(normal), s(incident), s(n));
            let k = (F::ONE - ((eta * eta).flush() * (F::ONE - (d * d).flush()).flush()).flush())
                .flush();
            for i in 0..s(n) {
                let value = if k < F::ZERO {
                    F::ZERO
                } else {
                    let scale = ((eta * d).flush() + k.sqrt()).flush();
                    ((eta * v.float::<F>(s(incident) + i)).flush()
                        - (scale * v.float::<F>(s(normal) + i)).flush())
                    .flush()
                };
                v.set(s(dst) + i, value.to_word());
            }
        }
        Op::Outer { dst, a, b, rows, columns } => {
            for column in 0..s(columns) {
                for row in 0..s(rows) {
                    let value = (v.float::<F>(s(a) + row) * v.float::<F>(s(b) + column)).flush();
                    v.set(s(dst) + column * s(rows) + row, value.to_word());
                }
            }
        }
        Op::Transpose { dst, src, columns, rows } => {
            let mut result = [0u64; 16];
            for column in 0..s(columns) {
                for row in 0..s(rows) {
                    result[row * s(columns) + column] = v.get(s(src) + column * s(rows) + row);
                }
            }
            for (i, &word) in result.iter().enumerate().take(s(columns * rows)) {
                v.set(s(dst) + i, word);
            }
        }
        Op::Determinant { dst, src, size } => {
            let matrix = read_matrix::<F>(|slot| v.float::<F>(slot), s(src), s(size));
            v.set(s(dst), determinant(&matrix, s(size)).to_word());
        }
        Op::Inverse { dst, src, size } => {
            let matrix = read_matrix::<F>(|slot| v.float::<F>(slot), s(src), s(size));
            let inverse = inverse(&matrix, s(size));
            for (i, value) in inverse.iter().take(s(size * size)).enumerate() {
                v.set(s(dst) + i, value.to_word());
            }
        }
        Op::Modf { dst, src, n } => {
            for i in 0..s(n) {
                let x = v.float::<F>(s(src) + i);
                let whole = x.trunc();
                v.set(s(dst) + i, (x - whole).flush().to_word());
                v.set(s(dst) + s(n) + i, whole.to_word());
            }
        }
        Op::Frexp { dst, src, n } => {
            for i in 0..s(n) {
                let (mantissa, exponent) = v.float::<F>(s(src) + i).frexp();
                v.set(s(dst) + i, mantissa.to_word());
                v.set(s(dst) + s(n) + i, u64::from(exponent as u32));
            }
        }
        Op::Relational { op, dst, src, n } => match op {
            RelationalOp::All => {
                let all = (0..s(n)).all(|i| v.get(s(src) + i) != 0);
                v.set(s(dst), u64::from(all));
            }
            RelationalOp::Any => {
                let any = (0..s(n)).any(|i| v.get(s(src) + i) != 0);
                v.set(s(dst), u64::from(any));
            }
            RelationalOp::IsNan | RelationalOp::IsInf => {
                for i in 0..s(n) {
                    let x = v.float::<F>(s(src) + i);
                    let test = if op == RelationalOp::IsNan { x.is_nan() } else { x.is_infinite() };
                    v.set(s(dst) + i, u64::from(test));
                }
            }
        },
        Op::Zero { .. }
        | Op::Copy { .. }
        | Op::Splat { .. }
        | Op::Swizzle { .. }
        | Op::Unary { .. }
        | Op::Binary { .. }
        | Op::Select { .. }
        | Op::Convert { .. }
        | Op::Math { .. }
        | Op::Dot { .. }
        | Op::Length { .. }
        | Op::Distance { .. }
        | Op::Normalize { .. }
        | Op::Cross { .. }
        | Op::MatrixProduct { .. }
        | Op::VectorMatrixProduct { .. } => unreachable!("run on every lane at once by `data`"),
        Op::Charge { .. }
        | Op::Jump { .. }
        | Op::JumpIfFalse { .. }
        | Op::JumpIfTrue { .. }
        | Op::Switch { .. }
        | Op::Discard
        | Op::Finish => unreachable!("control flow is the interpreter loop's"),
    }
}

/// The word a uniform of `kind` at byte `start` of `bytes` is decoded to. Bytes past the
/// buffer's end read as zero (robust buffer access, as lavapipe).
fn uniform_word<F: Float>(bytes: &[u8], start: u32, kind: WordKind) -> u64 {
    let start = start as usize;
    let word = match bytes.get(start..start + 4) {
        Some(word) => u32::from_le_bytes(word.try_into().expect("four bytes")),
        None => 0,
    };
    match kind {
        WordKind::Float => F::from_f32(f32::from_bits(word)).to_word(),
        WordKind::Sint | WordKind::Uint => u64::from(word),
        WordKind::Bool => u64::from(word != 0),
    }
}

/// `dst[i] = f(src[i])` for the `n` components, in every lane.
#[inline(always)]
fn map_words<const L: usize>(
    r: &mut [u64],
    dst: usize,
    src: usize,
    n: usize,
    f: impl Fn(u64) -> u64,
) {
    for i in 0..n {
        let words = load::<L>(r, src + i);
        let out: [u64; L] = std::array::from_fn(|k| f(words[k]));
        store::<L>(r, dst + i, out);
    }
}

/// Slot `slot` of every lane.
#[inline(always)]
fn load<const L: usize>(r: &[u64], slot: usize) -> [u64; L] {
    r[slot * L..slot * L + L].try_into().expect("a slot of every lane")
}

#[inline(always)]
fn store<const L: usize>(r: &mut [u64], slot: usize, words: [u64; L]) {
    r[slot * L..slot * L + L].copy_from_slice(&words);
}

/// Slot `slot` of every lane as arithmetic operands.
#[inline(always)]
fn floats<F: Float, const L: usize>(r: &[u64], slot: usize) -> [F; L] {
    let words = load::<L>(r, slot);
    std::array::from_fn(|k| operand::<F>(words[k]))
}

#[inline(always)]
fn store_floats<F: Float, const L: usize>(r: &mut [u64], slot: usize, values: [F; L]) {
    for (word, value) in r[slot * L..slot * L + L].iter_mut().zip(values) {
        *word = value.to_word();
    }
}

/// Moves `n` slots of every lane: one by one up to four (the common case: a loop beats a
/// memmove call), else as a memmove.
#[inline(always)]
fn copy<const L: usize>(r: &mut [u64], dst: usize, src: usize, n: usize) {
    if n <= 4 {
        for i in 0..n {
            let words = load::<L>(r, src + i);
            store::<L>(r, dst + i, words);
        }
    } else {
        r.copy_within(src * L..(src + n) * L, dst * L);
    }
}

/// An arithmetic operand: a subnormal reads as zero (DAZ).
#[inline(always)]
fn operand<F: Float>(word: u64) -> F {
    F::from_word(word).flush()
}

/// `dot(a, b)` in every lane: `a[0] * b[0] + a[1] * b[1] + ...`, left to right, every step
/// rounded (and flushed), as llvmpipe evaluates it.
#[inline(always)]
fn dot<F: Float, const L: usize>(r: &[u64], a: usize, b: usize, n: usize) -> [F; L] {
    let (x, y) = (floats::<F, L>(r, a), floats::<F, L>(r, b));
    let mut sum: [F; L] = std::array::from_fn(|k| (x[k] * y[k]).flush());
    for i in 1..n {
        let (x, y) = (floats::<F, L>(r, a + i), floats::<F, L>(r, b + i));
        for k in 0..L {
            sum[k] = (sum[k] + (x[k] * y[k]).flush()).flush();
        }
    }
    sum
}

/// One component of a matrix product in every lane, `term(0) + ... + term(count - 1)` summed
/// from the last term to the first, as Mesa's SPIR-V translation builds it
/// (`vtn_ssa_matrix_multiply`: the last product, then a multiply-add per earlier column, which
/// llvmpipe does unfused).
#[inline(always)]
fn matrix_sum<F: Float, const L: usize>(count: usize, term: impl Fn(usize) -> [F; L]) -> [F; L] {
    let mut sum = term(count - 1);
    for k in (0..count - 1).rev() {
        let t = term(k);
        for lane in 0..L {
            sum[lane] = (t[lane] + sum[lane]).flush();
        }
    }
    sum
}

fn read_matrix<F: Float>(f: impl Fn(usize) -> F, src: usize, size: usize) -> [[F; 4]; 4] {
    let mut matrix = [[F::ZERO; 4]; 4];
    for (column, values) in matrix.iter_mut().enumerate().take(size) {
        for (row, value) in values.iter_mut().enumerate().take(size) {
            *value = f(src + column * size + row);
        }
    }
    matrix
}

/// The determinant by cofactor expansion along the first column (`m[column][row]`).
fn determinant<F: Float>(m: &[[F; 4]; 4], size: usize) -> F {
    match size {
        2 => determinant_2(m),
        3 => determinant_3(m),
        _ => {
            let mut sum = F::ZERO;
            for row in 0..4 {
                sum = (sum + (m[0][row] * cofactor::<F, 4>(m, 0, row)).flush()).flush();
            }
            sum
        }
    }
}

fn determinant_2<F: Float>(m: &[[F; 4]; 4]) -> F {
    ((m[0][0] * m[1][1]).flush() - (m[1][0] * m[0][1]).flush()).flush()
}

fn determinant_3<F: Float>(m: &[[F; 4]; 4]) -> F {
    let mul = |a: F, b: F| (a * b).flush();
    let minor = |r0: usize, r1: usize| (mul(m[1][r0], m[2][r1]) - mul(m[2][r0], m[1][r1])).flush();
    let t0 = mul(m[0][0], minor(1, 2));
    let t1 = mul(m[0][1], minor(0, 2));
    let t2 = mul(m[0][2], minor(0, 1));
    ((t0 - t1).flush() + t2).flush()
}

/// The signed minor of element (`column`, `row`) of an `N` x `N` matrix (`N` a constant, so
/// that the loops unroll: a per-vertex `inverse(mat4)` is the lecture's normal matrix).
#[allow(clippy::needless_range_loop)] // The indices name matrix positions.
#[inline(always)]
fn cofactor<F: Float, const N: usize>(m: &[[F; 4]; 4], column: usize, row: usize) -> F {
    let mut minor = [[F::ZERO; 4]; 4];
    for c in 0..N - 1 {
        for r in 0..N - 1 {
            minor[c][r] = m[c + usize::from(c >= column)][r + usize::from(r >= row)];
        }
    }
    let value = match N {
        2 => minor[0][0],
        3 => determinant_2(&minor),
        _ => determinant_3(&minor),
    };
    if (column + row) % 2 == 1 { -value } else { value }
}

/// The inverse as the adjugate times `1 / determinant`: a singular matrix gives Inf and NaN,
/// as on the GPU.
fn inverse<F: Float>(m: &[[F; 4]; 4], size: usize) -> [F; 16] {
    match size {
        2 => inverse_n::<F, 2>(m),
        3 => inverse_n::<F, 3>(m),
        _ => inverse_n::<F, 4>(m),
    }
}

#[allow(clippy::needless_range_loop)] // The indices name matrix positions.
fn inverse_n<F: Float, const N: usize>(m: &[[F; 4]; 4]) -> [F; 16] {
    let mut adjugate = [[F::ZERO; 4]; 4];
    for column in 0..N {
        for row in 0..N {
            // The adjugate is the transpose of the cofactor matrix.
            adjugate[row][column] = cofactor::<F, N>(m, column, row);
        }
    }
    let mut det = F::ZERO;
    for row in 0..N {
        det = (det + (m[0][row] * adjugate[row][0]).flush()).flush();
    }
    let scale = (F::ONE / det).flush();
    let mut result = [F::ZERO; 16];
    for column in 0..N {
        for row in 0..N {
            result[column * N + row] = (adjugate[column][row] * scale).flush();
        }
    }
    result
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn binary<F: Float, const L: usize>(
    r: &mut [u64],
    op: BinaryOp,
    dst: usize,
    a: usize,
    b: usize,
    n: usize,
    a_step: usize,
    b_step: usize,
) {
    macro_rules! each {
        (|$x:ident, $y:ident| $e:expr) => {
            for i in 0..n {
                let (xs, ys) = (load::<L>(r, a + i * a_step), load::<L>(r, b + i * b_step));
                let out: [u64; L] = std::array::from_fn(|k| {
                    let ($x, $y) = (xs[k], ys[k]);
                    $e
                });
                store::<L>(r, dst + i, out);
            }
        };
    }
    macro_rules! floats {
        (|$x:ident, $y:ident| $e:expr) => {
            each!(|x, y| {
                let ($x, $y) = (operand::<F>(x), operand::<F>(y));
                F::flush($e).to_word()
            })
        };
    }
    macro_rules! compare {
        (|$x:ident, $y:ident| $e:expr) => {
            each!(|x, y| {
                let ($x, $y) = (operand::<F>(x), operand::<F>(y));
                u64::from($e)
            })
        };
    }
    macro_rules! ints {
        (|$x:ident, $y:ident| $e:expr) => {
            each!(|x, y| {
                let ($x, $y) = (x as u32, y as u32);
                u64::from($e)
            })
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
fn math<F: Float, const L: usize>(
    r: &mut [u64],
    op: MathOp,
    dst: usize,
    args: [Slot; 3],
    steps: [u32; 3],
    extra: Slot,
    n: usize,
) {
    // Argument `argument`'s component `i` in every lane; zeros for an argument not given.
    let arg = |r: &[u64], argument: usize, i: usize| -> [u64; L] {
        match args[argument] {
            NO_SLOT => [0; L],
            slot => load::<L>(r, slot as usize + i * steps[argument] as usize),
        }
    };
    macro_rules! each {
        (|$x:ident| $e:expr) => {
            for i in 0..n {
                let xs = arg(r, 0, i);
                let out: [u64; L] = std::array::from_fn(|k| {
                    let $x = xs[k];
                    $e
                });
                store::<L>(r, dst + i, out);
            }
        };
        (|$x:ident, $y:ident| $e:expr) => {
            for i in 0..n {
                let (xs, ys) = (arg(r, 0, i), arg(r, 1, i));
                let out: [u64; L] = std::array::from_fn(|k| {
                    let ($x, $y) = (xs[k], ys[k]);
                    $e
                });
                store::<L>(r, dst + i, out);
            }
        };
        (|$x:ident, $y:ident, $z:ident| $e:expr) => {
            for i in 0..n {
                let (xs, ys, zs) = (arg(r, 0, i), arg(r, 1, i), arg(r, 2, i));
                let out: [u64; L] = std::array::from_fn(|k| {
                    let ($x, $y, $z) = (xs[k], ys[k], zs[k]);
                    $e
                });
                store::<L>(r, dst + i, out);
            }
        };
    }
    macro_rules! floats1 {
        (|$x:ident| $e:expr) => {
            each!(|x| {
                let $x = operand::<F>(x);
                F::flush($e).to_word()
            })
        };
    }
    macro_rules! floats2 {
        (|$x:ident, $y:ident| $e:expr) => {
            each!(|x, y| {
                let ($x, $y) = (operand::<F>(x), operand::<F>(y));
                F::flush($e).to_word()
            })
        };
    }
    macro_rules! floats3 {
        (|$x:ident, $y:ident, $z:ident| $e:expr) => {
            each!(|x, y, z| {
                let ($x, $y, $z) = (operand::<F>(x), operand::<F>(y), operand::<F>(z));
                F::flush($e).to_word()
            })
        };
    }
    macro_rules! ints {
        (|$x:ident, $y:ident, $z:ident| $e:expr) => {
            each!(|x, y, z| {
                let ($x, $y, $z) = (x as u32, y as u32, z as u32);
                u64::from($e)
            })
        };
    }
    match op {
        // A bit operation (clear the sign): a subnormal stays as it is.
        MathOp::FloatAbs => each!(|x| F::from_word(x).abs().to_word()),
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
            each!(|x, exponent| operand::<F>(x).ldexp(exponent as u32 as i32).flush().to_word())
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
            // The offset (the third argument) and the count (`extra`) are scalars.
            let (offsets, counts) = (load::<L>(r, args[2] as usize), load::<L>(r, extra as usize));
            for i in 0..n {
                let (bases, inserts) = (arg(r, 0, i), arg(r, 1, i));
                let out: [u64; L] = std::array::from_fn(|k| {
                    let (base, insert) = (bases[k] as u32, inserts[k] as u32);
                    let offset = (offsets[k] as u32).min(32);
                    let count = (counts[k] as u32).min(32 - offset);
                    let mask = if count == 0 {
                        0
                    } else if count == 32 {
                        u32::MAX
                    } else {
                        ((1u32 << count) - 1) << offset
                    };
                    let shifted = if offset >= 32 { 0 } else { insert << offset };
                    u64::from((base & !mask) | (shifted & mask))
                });
                store::<L>(r, dst + i, out);
            }
        }
    }
}
