//! Work that is the same in every invocation, done once when an invocation is set up: the
//! operations at the start of an entry point that compute only from uniforms and constants
//! (the lecture's `transpose(inverse(uscale * utranslate))`, `light_ambient *
//! material_ambient`), moved to the end of the prologue. [`Program::fast_prologue`] and
//! [`Program::fast_ops`] are what every run without a trace executes; a trace runs
//! [`Program::ops`], which computes the same values again, so every step is still recorded.
//!
//! An operation moves when
//! - it is in the straight-line start of the list (before the first branch, jump target,
//!   `discard` or finish), so it runs exactly once in every invocation;
//! - it only computes: no jump, no charge, no index by a register's value (those read or
//!   write where the lowering cannot say);
//! - every slot it reads is one no operation of the list writes (a literal, a constant of the
//!   prologue, an earlier moved result): the same in every invocation;
//! - no other operation of the list writes a slot it writes (so the value it leaves there is
//!   still there in the next invocation, which reuses the registers), nor reads one before it.
//!
//! A moved operation leaves a jump over it (one for a run of them), so the list keeps its
//! indices (and the budget's charges, which count it as before: the budget is the same).
//!
//! Tests: `tests/exec.rs` (results, budgets and traces with hoisting; the count the lecture's
//! vertex shader moves).

use std::ops::Range;

use super::program::{NO_SLOT, Op, Program, Slot};

/// The slots an operation reads and writes, when it reads and writes only slots the
/// operation itself names (`None`: control flow, or an index by a register's value).
struct Footprint {
    reads: Vec<Range<usize>>,
    writes: Vec<Range<usize>>,
}

/// `n` slots from `slot`.
fn span(slot: Slot, n: u32) -> Range<usize> {
    slot as usize..slot as usize + n as usize
}

/// The slots an operand of `n` components read with `step` (0: one scalar for all) covers.
fn stepped(slot: Slot, n: u32, step: u32) -> Range<usize> {
    if slot == NO_SLOT || n == 0 {
        return 0..0;
    }
    span(slot, (n - 1) * step + 1)
}

fn footprint(program: &Program, op: &Op) -> Option<Footprint> {
    let f = |reads: Vec<Range<usize>>, writes: Vec<Range<usize>>| Some(Footprint { reads, writes });
    match *op {
        Op::Charge { .. }
        | Op::Jump { .. }
        | Op::JumpIfFalse { .. }
        | Op::JumpIfTrue { .. }
        | Op::Switch { .. }
        | Op::Discard
        | Op::Finish
        | Op::LoadDynamic { .. }
        | Op::StoreDynamic { .. } => None,
        // A uniform at a dynamic offset reads a register's value as a byte offset, not a slot.
        Op::LoadUniform { offset, .. } if offset != NO_SLOT => None,
        Op::LoadUniform { dst, layout, .. } => {
            f(vec![], vec![span(dst, program.layouts[layout as usize].len() as u32)])
        }
        Op::Offset { dst, base, index, .. } => {
            f(vec![stepped(base, 1, 0), span(index, 1)], vec![span(dst, 1)])
        }
        Op::Extract { dst, src, index, length, n } => {
            f(vec![span(src, length * n), span(index, 1)], vec![span(dst, n)])
        }
        Op::Zero { dst, n } => f(vec![], vec![span(dst, n)]),
        Op::Copy { dst, src, n }
        | Op::Unary { dst, src, n, .. }
        | Op::Convert { dst, src, n, .. }
        | Op::Normalize { dst, src, n } => f(vec![span(src, n)], vec![span(dst, n)]),
        Op::Splat { dst, src, n } => f(vec![span(src, 1)], vec![span(dst, n)]),
        Op::Swizzle { dst, src, pattern, n } => {
            // Every component of the pattern is read, those past `n` included.
            let last = pattern.iter().copied().max().unwrap_or(0);
            f(vec![span(src, u32::from(last) + 1)], vec![span(dst, n)])
        }
        Op::Binary { dst, a, b, n, a_step, b_step, .. } => {
            f(vec![stepped(a, n, a_step), stepped(b, n, b_step)], vec![span(dst, n)])
        }
        Op::Select { dst, condition, accept, reject, n, condition_step } => f(
            vec![stepped(condition, n, condition_step), span(accept, n), span(reject, n)],
            vec![span(dst, n)],
        ),
        Op::Math { dst, args, steps, extra, n, .. } => {
            let mut reads: Vec<_> = (0..3).map(|i| stepped(args[i], n, steps[i])).collect();
            // Scalars read whatever the step (the offset and count of `bitfieldInsert`).
            reads.extend(args.iter().map(|&slot| stepped(slot, 1, 0)));
            reads.push(stepped(extra, 1, 0));
            f(reads, vec![span(dst, n)])
        }
        Op::Dot { dst, a, b, n, .. } | Op::Distance { dst, a, b, n } => {
            f(vec![span(a, n), span(b, n)], vec![span(dst, 1)])
        }
        Op::Length { dst, src, n } => f(vec![span(src, n)], vec![span(dst, 1)]),
        Op::Cross { dst, a, b } => f(vec![span(a, 3), span(b, 3)], vec![span(dst, 3)]),
        Op::FaceForward { dst, normal, incident, reference, n } => {
            f(vec![span(normal, n), span(incident, n), span(reference, n)], vec![span(dst, n)])
        }
        Op::Reflect { dst, incident, normal, n } => {
            f(vec![span(incident, n), span(normal, n)], vec![span(dst, n)])
        }
        Op::Refract { dst, incident, normal, eta, n } => {
            f(vec![span(incident, n), span(normal, n), span(eta, 1)], vec![span(dst, n)])
        }
        Op::MatrixProduct { dst, a, b, rows, inner, columns } => f(
            vec![span(a, inner * rows), span(b, columns * inner)],
            vec![span(dst, columns * rows)],
        ),
        Op::VectorMatrixProduct { dst, vector, matrix, rows, columns } => {
            f(vec![span(vector, rows), span(matrix, columns * rows)], vec![span(dst, columns)])
        }
        Op::Outer { dst, a, b, rows, columns } => {
            f(vec![span(a, rows), span(b, columns)], vec![span(dst, rows * columns)])
        }
        Op::Transpose { dst, src, columns, rows } => {
            f(vec![span(src, columns * rows)], vec![span(dst, columns * rows)])
        }
        Op::Determinant { dst, src, size } => f(vec![span(src, size * size)], vec![span(dst, 1)]),
        Op::Inverse { dst, src, size } => {
            f(vec![span(src, size * size)], vec![span(dst, size * size)])
        }
        Op::Modf { dst, src, n } | Op::Frexp { dst, src, n } => {
            f(vec![span(src, n)], vec![span(dst, 2 * n)])
        }
        Op::Relational { op, dst, src, n } => {
            let written = match op {
                super::program::RelationalOp::All | super::program::RelationalOp::Any => 1,
                _ => n,
            };
            f(vec![span(src, n)], vec![span(dst, written)])
        }
    }
}

/// The slots an operation may write, whether or not it can move: `None` where it is not
/// known (a store at an offset a register holds).
fn writes(program: &Program, op: &Op) -> Option<Vec<Range<usize>>> {
    match *op {
        Op::StoreDynamic { .. } => None,
        Op::LoadDynamic { dst, n, .. } => Some(vec![span(dst, n)]),
        Op::LoadUniform { dst, layout, .. } => {
            Some(vec![span(dst, program.layouts[layout as usize].len() as u32)])
        }
        _ => Some(footprint(program, op).map_or_else(Vec::new, |footprint| footprint.writes)),
    }
}

/// Sets [`Program::fast_prologue`] and [`Program::fast_ops`]; returns how many operations
/// moved.
pub(crate) fn hoist(program: &mut Program) -> usize {
    let slots = program.slot_count as usize;
    // How many operations of the list write each slot (the inputs count as written: the caller
    // sets them before every run); `u32::MAX` for the slots a dynamic store may reach, which
    // are all those from its base on.
    let mut writers = vec![0u32; slots];
    for port in &program.inputs {
        writers[span(port.slot, port.size)].fill(u32::MAX);
    }
    for op in &program.ops {
        match writes(program, op) {
            Some(ranges) => {
                for range in ranges {
                    for count in &mut writers[range] {
                        *count = count.saturating_add(1);
                    }
                }
            }
            None => {
                if let Op::StoreDynamic { base, .. } = *op {
                    writers[base as usize..].fill(u32::MAX);
                }
            }
        }
    }
    // The straight-line start: up to the first control flow or jump target.
    let mut start = program.ops.len();
    for (index, op) in program.ops.iter().enumerate() {
        let target = match *op {
            Op::Jump { target }
            | Op::JumpIfFalse { target, .. }
            | Op::JumpIfTrue { target, .. } => target as usize,
            _ => continue,
        };
        start = start.min(target).min(index);
    }
    for table in &program.switches {
        start = start.min(table.default as usize);
        for &(_, target) in &table.cases {
            start = start.min(target as usize);
        }
    }
    if let Some(first) =
        program.ops.iter().position(|op| matches!(op, Op::Switch { .. } | Op::Discard | Op::Finish))
    {
        start = start.min(first);
    }

    let mut read_before = vec![false; slots];
    let mut moved = vec![false; program.ops.len()];
    for (index, op) in program.ops[..start].iter().enumerate() {
        let Some(footprint) = footprint(program, op) else {
            // What it reads is not known: every slot from its base on, as far as a later
            // operation's writes are concerned.
            match *op {
                Op::LoadDynamic { base, offset, .. } => {
                    read_before[base as usize..].fill(true);
                    read_before[offset as usize] = true;
                }
                Op::StoreDynamic { base, offset, src, n } => {
                    read_before[base as usize..].fill(true);
                    read_before[offset as usize] = true;
                    read_before[span(src, n)].fill(true);
                }
                Op::LoadUniform { offset, .. } if offset != NO_SLOT => {
                    read_before[offset as usize] = true;
                }
                _ => {}
            }
            continue;
        };
        let invariant =
            footprint.reads.iter().all(|range| writers[range.clone()].iter().all(|&n| n == 0));
        let own = footprint.writes.iter().all(|range| {
            writers[range.clone()].iter().all(|&n| n == 1)
                && !read_before[range.clone()].iter().any(|&read| read)
        });
        if invariant && own {
            moved[index] = true;
            for range in &footprint.writes {
                writers[range.clone()].fill(0);
            }
        }
        for range in footprint.reads {
            read_before[range].fill(true);
        }
    }

    let finish = program.prologue.len().saturating_sub(1);
    debug_assert!(matches!(program.prologue.get(finish), Some(Op::Finish)));
    let mut prologue = program.prologue[..finish].to_vec();
    let mut ops = program.ops.clone();
    let mut index = 0;
    while index < ops.len() {
        if !moved[index] {
            index += 1;
            continue;
        }
        let end = (index..ops.len()).find(|&i| !moved[i]).unwrap_or(ops.len());
        prologue.extend_from_slice(&program.ops[index..end]);
        ops[index] = Op::Jump { target: end as u32 };
        index = end;
    }
    prologue.push(Op::Finish);
    let count = moved.iter().filter(|&&moved| moved).count();
    program.fast_prologue = prologue;
    program.fast_ops = ops;
    count
}

#[cfg(test)]
mod tests {
    use super::super::program::{BinaryOp, Literal, Op, Program};

    /// `slot 2 = 1.5 + 1.5; slot 0 = slot 2`, with the read of slot 2 before or after its write.
    fn program(read_first: bool) -> Program {
        let add =
            Op::Binary { op: BinaryOp::FloatAdd, dst: 2, a: 1, b: 1, n: 1, a_step: 0, b_step: 0 };
        let copy = Op::Copy { dst: 0, src: 2, n: 1 };
        let ops =
            if read_first { vec![copy, add, Op::Finish] } else { vec![add, copy, Op::Finish] };
        Program {
            prologue: vec![Op::Finish],
            ops,
            slot_count: 3,
            literals: vec![(1, Literal::Float(1.5))],
            ..Program::default()
        }
    }

    /// Work on constants moves, and so does a copy of its result; but a slot read before its
    /// one write keeps that write in place (moved, the first invocation's read would see the
    /// value it only gets later), and so the copy too.
    #[test]
    fn only_what_reads_values_fixed_before_it_moves() {
        let mut after = program(false);
        assert_eq!(super::hoist(&mut after), 2);
        assert!(matches!(after.fast_ops[0], Op::Jump { target: 2 }));
        assert_eq!(after.fast_prologue.len(), 3);
        let mut before = program(true);
        assert_eq!(super::hoist(&mut before), 0);
        assert_eq!(before.fast_ops.len(), 3);
    }
}
