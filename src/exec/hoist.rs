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
//! Two kinds of operation of the straight-line start are not run at all ([`dead_zeros`],
//! [`forward_copies`]): the zero a function's local starts from, where the local is written
//! before it is read; and a copy whose every later read can read its source instead (a load
//! of a local into a temporary, a store of a temporary into a local): half the operations of
//! the per-fragment reference's fragment shader were such copies.
//!
//! What moves or goes leaves a jump over it (one for a run of them), so the list keeps its
//! indices (and the budget's charges, which count it as before: the budget is the same).
//!
//! Tests: `tests/exec.rs` (every shader of the class and the corpus, run and traced; a copy
//! whose source changes later; the count the lecture's vertex shader moves) and the unit
//! tests below.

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

/// The slot operands an operation reads: each field and how many slots from it it reads,
/// and `from`, where it may also read any slot from that one on (an index by a register's
/// value into the registers).
struct Reads<'a> {
    named: Vec<(&'a mut Slot, u32)>,
    from: Option<Slot>,
}

fn reads(op: &mut Op) -> Reads<'_> {
    let mut named: Vec<(&mut Slot, u32)> = Vec::new();
    let mut from = None;
    let stepped = |n: u32, step: u32| n.saturating_sub(1) * step + 1;
    match op {
        Op::Charge { .. }
        | Op::Jump { .. }
        | Op::Discard
        | Op::Finish
        | Op::Zero { .. }
        | Op::LoadUniform { offset: NO_SLOT, .. } => {}
        Op::JumpIfFalse { condition, .. } | Op::JumpIfTrue { condition, .. } => {
            named.push((condition, 1))
        }
        Op::Switch { selector, .. } => named.push((selector, 1)),
        Op::LoadUniform { offset, .. } => named.push((offset, 1)),
        Op::LoadDynamic { base, offset, .. } => {
            from = Some(*base);
            named.push((offset, 1));
        }
        Op::StoreDynamic { offset, src, n, .. } => {
            let n = *n;
            named.push((offset, 1));
            named.push((src, n));
        }
        Op::Offset { base, index, .. } => {
            if *base != NO_SLOT {
                named.push((base, 1));
            }
            named.push((index, 1));
        }
        Op::Extract { src, index, length, n, .. } => {
            let len = *length * *n;
            named.push((src, len));
            named.push((index, 1));
        }
        Op::Copy { src, n, .. }
        | Op::Unary { src, n, .. }
        | Op::Convert { src, n, .. }
        | Op::Normalize { src, n, .. }
        | Op::Length { src, n, .. }
        | Op::Modf { src, n, .. }
        | Op::Frexp { src, n, .. }
        | Op::Relational { src, n, .. } => {
            let n = *n;
            named.push((src, n));
        }
        Op::Splat { src, .. } => named.push((src, 1)),
        Op::Swizzle { src, pattern, .. } => {
            // Every component of the pattern is read, those past `n` included.
            let last = pattern.iter().copied().max().unwrap_or(0);
            named.push((src, u32::from(last) + 1));
        }
        Op::Binary { a, b, n, a_step, b_step, .. } => {
            let (len_a, len_b) = (stepped(*n, *a_step), stepped(*n, *b_step));
            named.push((a, len_a));
            named.push((b, len_b));
        }
        Op::Select { condition, accept, reject, n, condition_step, .. } => {
            let (n, len) = (*n, stepped(*n, *condition_step));
            named.push((condition, len));
            named.push((accept, n));
            named.push((reject, n));
        }
        Op::Math { args, steps, extra, n, .. } => {
            let n = *n;
            for (arg, &step) in args.iter_mut().zip(steps.iter()) {
                if *arg != NO_SLOT {
                    // A scalar whatever the step (`bitfieldInsert`'s offset) reads one.
                    named.push((arg, stepped(n, step).max(1)));
                }
            }
            if *extra != NO_SLOT {
                named.push((extra, 1));
            }
        }
        Op::Dot { a, b, n, .. } | Op::Distance { a, b, n, .. } => {
            let n = *n;
            named.push((a, n));
            named.push((b, n));
        }
        Op::Cross { a, b, .. } => {
            named.push((a, 3));
            named.push((b, 3));
        }
        Op::FaceForward { normal, incident, reference, n, .. } => {
            let n = *n;
            named.push((normal, n));
            named.push((incident, n));
            named.push((reference, n));
        }
        Op::Reflect { incident, normal, n, .. } => {
            let n = *n;
            named.push((incident, n));
            named.push((normal, n));
        }
        Op::Refract { incident, normal, eta, n, .. } => {
            let n = *n;
            named.push((incident, n));
            named.push((normal, n));
            named.push((eta, 1));
        }
        Op::MatrixProduct { a, b, rows, inner, columns, .. } => {
            let (len_a, len_b) = (*inner * *rows, *columns * *inner);
            named.push((a, len_a));
            named.push((b, len_b));
        }
        Op::VectorMatrixProduct { vector, matrix, rows, columns, .. } => {
            let (len_vector, len_matrix) = (*rows, *columns * *rows);
            named.push((vector, len_vector));
            named.push((matrix, len_matrix));
        }
        Op::Outer { a, b, rows, columns, .. } => {
            let (len_a, len_b) = (*rows, *columns);
            named.push((a, len_a));
            named.push((b, len_b));
        }
        Op::Transpose { src, columns, rows, .. } => {
            let len = *columns * *rows;
            named.push((src, len));
        }
        Op::Determinant { src, size, .. } | Op::Inverse { src, size, .. } => {
            let len = *size * *size;
            named.push((src, len));
        }
    }
    Reads { named, from }
}

/// The slots an operation writes: `None` where it is not known (a store at an offset a
/// register holds).
fn writes(program: &Program, op: &Op) -> Option<Vec<Range<usize>>> {
    let one = |range| Some(vec![range]);
    match *op {
        Op::Charge { .. }
        | Op::Jump { .. }
        | Op::JumpIfFalse { .. }
        | Op::JumpIfTrue { .. }
        | Op::Switch { .. }
        | Op::Discard
        | Op::Finish => Some(Vec::new()),
        Op::StoreDynamic { .. } => None,
        Op::LoadUniform { dst, layout, .. } => {
            one(span(dst, program.layouts[layout as usize].len() as u32))
        }
        Op::Offset { dst, .. }
        | Op::Dot { dst, .. }
        | Op::Distance { dst, .. }
        | Op::Length { dst, .. }
        | Op::Determinant { dst, .. } => one(span(dst, 1)),
        Op::Zero { dst, n }
        | Op::Copy { dst, n, .. }
        | Op::LoadDynamic { dst, n, .. }
        | Op::Extract { dst, n, .. }
        | Op::Splat { dst, n, .. }
        | Op::Swizzle { dst, n, .. }
        | Op::Unary { dst, n, .. }
        | Op::Binary { dst, n, .. }
        | Op::Select { dst, n, .. }
        | Op::Convert { dst, n, .. }
        | Op::Math { dst, n, .. }
        | Op::Normalize { dst, n, .. }
        | Op::FaceForward { dst, n, .. }
        | Op::Reflect { dst, n, .. }
        | Op::Refract { dst, n, .. } => one(span(dst, n)),
        Op::Cross { dst, .. } => one(span(dst, 3)),
        Op::MatrixProduct { dst, rows, columns, .. } | Op::Outer { dst, rows, columns, .. } => {
            one(span(dst, columns * rows))
        }
        Op::VectorMatrixProduct { dst, columns, .. } => one(span(dst, columns)),
        Op::Transpose { dst, columns, rows, .. } => one(span(dst, columns * rows)),
        Op::Inverse { dst, size, .. } => one(span(dst, size * size)),
        Op::Modf { dst, n, .. } | Op::Frexp { dst, n, .. } => one(span(dst, 2 * n)),
        Op::Relational { op, dst, n, .. } => {
            let written = match op {
                super::program::RelationalOp::All | super::program::RelationalOp::Any => 1,
                _ => n,
            };
            one(span(dst, written))
        }
    }
}

/// What an operation that may move reads and writes; `None` for one that may not: control
/// flow, and an index by a register's value (which reads or writes where the lowering cannot
/// say).
fn footprint(program: &Program, op: &Op) -> Option<Footprint> {
    if op.is_control()
        || matches!(op, Op::LoadDynamic { .. } | Op::StoreDynamic { .. })
        || matches!(op, Op::LoadUniform { offset, .. } if *offset != NO_SLOT)
    {
        return None;
    }
    let mut copy = *op;
    let reads = reads(&mut copy).named.into_iter().map(|(slot, n)| span(*slot, n)).collect();
    Some(Footprint { reads, writes: writes(program, op)? })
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
    // Zeros that a later operation of the start overwrites before anything reads them, then
    // the copies that can go; neither runs, and only the moved operations join the prologue.
    let zeros = dead_zeros(program, &ops, &moved, start);
    for (op, _) in ops.iter().zip(&zeros).filter(|(_, dead)| **dead) {
        if let Op::Zero { dst, n } = *op {
            writers[span(dst, n)].iter_mut().for_each(|count| *count -= 1);
        }
    }
    let skipped: Vec<bool> =
        moved.iter().zip(&zeros).map(|(&moved, &dead)| moved || dead).collect();
    let forwarded = forward_copies(program, &mut ops, &skipped, start, &writers);
    let gone: Vec<bool> =
        skipped.iter().zip(&forwarded).map(|(&skipped, &forwarded)| skipped || forwarded).collect();
    let mut index = 0;
    while index < ops.len() {
        if !gone[index] {
            index += 1;
            continue;
        }
        let end = (index..ops.len()).find(|&i| !gone[i]).unwrap_or(ops.len());
        for (op, _) in
            program.ops[index..end].iter().zip(&moved[index..end]).filter(|(_, moved)| **moved)
        {
            prologue.push(*op);
        }
        ops[index] = Op::Jump { target: end as u32 };
        index = end;
    }
    prologue.push(Op::Finish);
    let count = moved.iter().filter(|&&moved| moved).count();
    program.fast_prologue = prologue;
    program.fast_ops = ops;
    count
}

/// The `Zero`s of the straight-line start (a function's locals, set to zero at its start)
/// whose every slot a later operation of the start writes before any operation reads it: the
/// zero is never seen, in this run or the next.
fn dead_zeros(program: &Program, ops: &[Op], moved: &[bool], start: usize) -> Vec<bool> {
    let mut dead = vec![false; ops.len()];
    for zero in 0..start {
        let Op::Zero { dst, n } = ops[zero] else { continue };
        if moved[zero] {
            continue;
        }
        // The first operation after the zero that reads or writes the slot writes it.
        let overwritten = |slot: usize| {
            for (index, op) in ops.iter().enumerate().take(start).skip(zero + 1) {
                if moved[index] {
                    continue;
                }
                let mut copy = *op;
                let reads = reads(&mut copy);
                if reads.named.iter().any(|(read, len)| span(**read, *len).contains(&slot))
                    || reads.from.is_some_and(|from| slot >= from as usize)
                {
                    return false;
                }
                if writes(program, op)
                    .is_some_and(|ranges| ranges.iter().any(|r| r.contains(&slot)))
                {
                    return true;
                }
            }
            false
        };
        dead[zero] = span(dst, n).all(overwritten);
    }
    dead
}

/// The copies of the straight-line start (not moved) that can go: each read of the copy's
/// destination reads its source instead, so the copy is not run (a shader's loads of its
/// locals into temporaries, and its stores of temporaries into locals, are most of a
/// per-fragment shader's operations). Returns which went; `ops` is rewritten.
///
/// A copy `t = s` at operation `i` goes when
/// - it is the one operation that writes `t`, which is no output, and nothing reads `t`
///   before `i`: after it, `t` and `s` hold the same;
/// - no operation after `i` writes `s`, nor may a dynamic store: they hold the same until the
///   run ends (a loop after the start included);
/// - every operation that reads any of `t` reads within it, and no dynamic load may reach
///   it: each read can be moved to `s` as it is.
fn forward_copies(
    program: &Program,
    ops: &mut [Op],
    moved: &[bool],
    start: usize,
    writers: &[u32],
) -> Vec<bool> {
    let slots = program.slot_count as usize;
    let mut gone = vec![false; ops.len()];
    let mut output = vec![false; slots];
    for port in &program.outputs {
        output[span(port.slot, port.size)].fill(true);
    }
    // The last operation that writes each slot, and the first slot a dynamic store may write
    // or a dynamic load read.
    let mut last_write: Vec<Option<usize>> = vec![None; slots];
    let (mut stored_from, mut loaded_from) = (slots, slots);
    for (index, op) in ops.iter().enumerate() {
        if moved[index] {
            continue;
        }
        match writes(program, op) {
            Some(ranges) => {
                ranges.into_iter().flatten().for_each(|slot| last_write[slot] = Some(index))
            }
            None => {
                if let Op::StoreDynamic { base, .. } = *op {
                    stored_from = stored_from.min(base as usize);
                }
            }
        }
        let mut copy = *op;
        if let Some(from) = reads(&mut copy).from {
            loaded_from = loaded_from.min(from as usize);
        }
    }
    for i in 0..start {
        let Op::Copy { dst, src, n } = ops[i] else { continue };
        if moved[i] {
            continue;
        }
        let (t, s) = (span(dst, n), span(src, n));
        let overlaps = |r: &Range<usize>, q: &Range<usize>| r.start < q.end && q.start < r.end;
        if overlaps(&t, &s)
            || t.end > stored_from.min(loaded_from)
            || s.end > stored_from
            || writers[t.clone()].iter().any(|&count| count != 1)
            || output[t.clone()].iter().any(|&output| output)
            || s.clone().any(|slot| last_write[slot].is_some_and(|last| last > i))
        {
            continue;
        }
        let readable = ops.iter().enumerate().all(|(j, op)| {
            if j == i || moved[j] || gone[j] {
                return true;
            }
            let mut copy = *op;
            reads(&mut copy).named.iter().all(|(slot, len)| {
                let r = span(**slot, *len);
                !overlaps(&r, &t) || (j > i && r.start >= t.start && r.end <= t.end)
            })
        });
        if !readable {
            continue;
        }
        for (j, op) in ops.iter_mut().enumerate() {
            if j <= i || moved[j] || gone[j] {
                continue;
            }
            for (slot, len) in reads(op).named {
                let r = span(*slot, len);
                if r.start >= t.start && r.end <= t.end && !r.is_empty() {
                    *slot = src + (*slot - dst);
                }
            }
        }
        gone[i] = true;
    }
    gone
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

    /// `slot 3 = 0; slot 3 = slot 4 (an input); slot 5 = slot 3 + slot 3`, then, with
    /// `overwrite`, `slot 4 = 0` (as if the input changed) before `slot 6 = slot 3`.
    fn copies(overwrite: bool) -> Program {
        let add =
            Op::Binary { op: BinaryOp::FloatAdd, dst: 5, a: 3, b: 3, n: 1, a_step: 0, b_step: 0 };
        let mut ops = vec![Op::Zero { dst: 3, n: 1 }, Op::Copy { dst: 3, src: 4, n: 1 }, add];
        if overwrite {
            ops.push(Op::Zero { dst: 4, n: 1 });
        }
        ops.extend([Op::Copy { dst: 6, src: 3, n: 1 }, Op::Finish]);
        Program {
            prologue: vec![Op::Finish],
            ops,
            slot_count: 7,
            inputs: vec![super::super::program::Port {
                slot: 4,
                kind: super::super::program::WordKind::Float,
                size: 1,
            }],
            outputs: vec![
                super::super::program::Port {
                    slot: 5,
                    kind: super::super::program::WordKind::Float,
                    size: 1,
                },
                super::super::program::Port {
                    slot: 6,
                    kind: super::super::program::WordKind::Float,
                    size: 1,
                },
            ],
            ..Program::default()
        }
    }

    /// The zero of slot 3 is overwritten before it is read, so it goes, and the copy into it
    /// too, its reads reading the input instead; unless the input changes before the last
    /// read, when the copy stays (and so its destination's zero is still dead).
    #[test]
    fn copies_go_where_their_source_stays_the_same() {
        let mut forwarded = copies(false);
        assert_eq!(super::hoist(&mut forwarded), 0);
        let ops = &forwarded.fast_ops;
        assert!(matches!(ops[0], Op::Jump { target: 2 }), "{ops:?}");
        assert!(matches!(ops[2], Op::Binary { a: 4, b: 4, .. }), "{ops:?}");
        assert!(matches!(ops[3], Op::Copy { dst: 6, src: 4, .. }), "{ops:?}");
        let mut kept = copies(true);
        super::hoist(&mut kept);
        let ops = &kept.fast_ops;
        assert!(matches!(ops[0], Op::Jump { target: 1 }), "{ops:?}");
        assert!(matches!(ops[1], Op::Copy { dst: 3, src: 4, .. }), "{ops:?}");
        assert!(matches!(ops[4], Op::Copy { dst: 6, src: 3, .. }), "{ops:?}");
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
