//! The lowered form of an entry point: a flat list of operations over numbered 64-bit register
//! slots, made once by [`super::lower`] and run many times by [`super::run`].
//!
//! Every value of the shader (an expression's result, a local or private variable, an input or
//! an output) occupies consecutive slots, one per scalar: a `vec4` four, a `mat4` sixteen
//! (column-major: column `c`, row `r` at `c * rows + r`), a struct its members in order, an array
//! its elements. A float slot holds the bits of the precision the invocation runs in, an `int`
//! or `uint` its 32 bits, a `bool` 0 or 1. Pointers do not exist at run time: the lowering
//! resolves each one to a base slot plus, for a dynamic index, a slot holding the offset.
//! Functions are inlined at every call (GLSL has no recursion), so the slot of every value is
//! known before the first invocation and an invocation allocates nothing.
//!
//! Control flow is jumps within the list, all of them from structured statements (if, switch,
//! loop, break, continue, return). `run::execute_lanes` runs several invocations side by side
//! while they take the same branches and each alone from the first branch they do not.
//!
//! Tests: `tests/exec.rs`.

use std::sync::Arc;

use super::Span;

/// A register index.
pub(crate) type Slot = u32;

/// "No slot": a static offset, or an operation without that operand.
pub(crate) const NO_SLOT: Slot = u32::MAX;

/// "Not inside any loop" for [`Op::Charge`].
pub(crate) const NO_LOOP: u32 = u32::MAX;

/// What a slot holds, for decoding uniform bytes, inputs, outputs and trace values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum WordKind {
    Float,
    Sint,
    Uint,
    Bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum UnaryOp {
    FloatNegate,
    IntNegate,
    LogicalNot,
    BitwiseNot,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BinaryOp {
    FloatAdd,
    FloatSubtract,
    FloatMultiply,
    FloatDivide,
    /// naga's float `%`: `x - y * trunc(x / y)`.
    FloatModulo,
    IntAdd,
    IntSubtract,
    IntMultiply,
    SintDivide,
    UintDivide,
    SintModulo,
    UintModulo,
    FloatEqual,
    FloatNotEqual,
    FloatLess,
    FloatLessEqual,
    FloatGreater,
    FloatGreaterEqual,
    IntEqual,
    IntNotEqual,
    SintLess,
    SintLessEqual,
    SintGreater,
    SintGreaterEqual,
    UintLess,
    UintLessEqual,
    UintGreater,
    UintGreaterEqual,
    /// Bitwise on 32-bit words; on bools (0 or 1) the same as logical.
    And,
    Or,
    Xor,
    ShiftLeft,
    SintShiftRight,
    UintShiftRight,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ConvertOp {
    FloatToSint,
    FloatToUint,
    SintToFloat,
    UintToFloat,
    /// `bool(x)` of a number: `x != 0`.
    FloatToBool,
    IntToBool,
    BoolToFloat,
    /// `int(b)`, `uint(b)`: 0 or 1.
    BoolToInt,
    /// `floatBitsToInt` and `floatBitsToUint`: the f32 bits.
    FloatBitsToInt,
    /// `intBitsToFloat` and `uintBitsToFloat`.
    IntBitsToFloat,
}

/// Component-wise built-ins over floats (or ints where noted), one to three arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MathOp {
    FloatAbs,
    SintAbs,
    FloatMin,
    SintMin,
    UintMin,
    FloatMax,
    SintMax,
    UintMax,
    FloatClamp,
    SintClamp,
    UintClamp,
    Saturate,
    Cos,
    Cosh,
    Sin,
    Sinh,
    Tan,
    Tanh,
    Acos,
    Asin,
    Atan,
    Atan2,
    Asinh,
    Acosh,
    Atanh,
    Radians,
    Degrees,
    Ceil,
    Floor,
    Round,
    Fract,
    Trunc,
    Exp,
    Exp2,
    Log,
    Log2,
    Pow,
    FloatSign,
    SintSign,
    Fma,
    Mix,
    Step,
    SmoothStep,
    Sqrt,
    InverseSqrt,
    QuantizeToF16,
    /// `ldexp(x, e)`: the second argument is an int.
    Ldexp,
    CountOneBits,
    ReverseBits,
    CountTrailingZeros,
    CountLeadingZeros,
    /// `findLSB`.
    FirstTrailingBit,
    /// `findMSB` of an int (the first bit that differs from the sign).
    SintFirstLeadingBit,
    /// `findMSB` of a uint.
    UintFirstLeadingBit,
    /// `bitfieldExtract` of an int (sign-extended) and of a uint.
    SintExtractBits,
    UintExtractBits,
    /// `bitfieldInsert(base, insert, offset, count)`: four arguments (the fourth in `extra`).
    InsertBits,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RelationalOp {
    All,
    Any,
    IsNan,
    IsInf,
}

/// One operation. Slots are register indices; `n` is a component count; a `*_step` of 0 reuses
/// a scalar operand for every component (GLSL's `vec * float`), 1 walks a vector.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Op {
    /// The start of a straight-line run of `cost` budgeted operations, inside the loop
    /// `loop_index` of [`Program::loops`] (or [`NO_LOOP`]).
    Charge {
        cost: u32,
        loop_index: u32,
    },
    Jump {
        target: u32,
    },
    JumpIfFalse {
        condition: Slot,
        target: u32,
    },
    JumpIfTrue {
        condition: Slot,
        target: u32,
    },
    Switch {
        selector: Slot,
        table: u32,
    },
    /// `discard`: the invocation ends without outputs.
    Discard,
    /// The entry point returned; its outputs are in their slots.
    Finish,
    Zero {
        dst: Slot,
        n: u32,
    },
    Copy {
        dst: Slot,
        src: Slot,
        n: u32,
    },
    /// `dst[..n] = registers[base + registers[offset]..]`.
    LoadDynamic {
        dst: Slot,
        base: Slot,
        offset: Slot,
        n: u32,
    },
    /// `registers[base + registers[offset]..][..n] = src[..n]`.
    StoreDynamic {
        base: Slot,
        offset: Slot,
        src: Slot,
        n: u32,
    },
    /// Decodes a value from a uniform buffer: [`Program::layouts`]`[layout]` lists the byte
    /// offset (from `byte_offset` plus the dynamic offset in `offset`, if any) and kind of each
    /// slot. Bytes past the buffer's end read as zero (robust buffer access, as lavapipe).
    LoadUniform {
        dst: Slot,
        buffer: u32,
        byte_offset: u32,
        offset: Slot,
        layout: u32,
    },
    /// `dst = (base or 0) + index' * stride` where `index'` is `min(index as u32, length - 1)`
    /// when `clamp` (naga's `Restrict` policy) and the index itself, wrapping, when not.
    Offset {
        dst: Slot,
        base: Slot,
        index: Slot,
        length: u32,
        stride: u32,
        clamp: bool,
    },
    /// `dst[..n] = src[min(index as u32, length - 1) * n..]`: a dynamic index into a value.
    Extract {
        dst: Slot,
        src: Slot,
        index: Slot,
        length: u32,
        n: u32,
    },
    Splat {
        dst: Slot,
        src: Slot,
        n: u32,
    },
    Swizzle {
        dst: Slot,
        src: Slot,
        pattern: [u8; 4],
        n: u32,
    },
    Unary {
        op: UnaryOp,
        dst: Slot,
        src: Slot,
        n: u32,
    },
    Binary {
        op: BinaryOp,
        dst: Slot,
        a: Slot,
        b: Slot,
        n: u32,
        a_step: u32,
        b_step: u32,
    },
    Select {
        dst: Slot,
        condition: Slot,
        accept: Slot,
        reject: Slot,
        n: u32,
        condition_step: u32,
    },
    Convert {
        op: ConvertOp,
        dst: Slot,
        src: Slot,
        n: u32,
    },
    Math {
        op: MathOp,
        dst: Slot,
        args: [Slot; 3],
        steps: [u32; 3],
        extra: Slot,
        n: u32,
    },
    Dot {
        dst: Slot,
        a: Slot,
        b: Slot,
        n: u32,
        float: bool,
    },
    Length {
        dst: Slot,
        src: Slot,
        n: u32,
    },
    Distance {
        dst: Slot,
        a: Slot,
        b: Slot,
        n: u32,
    },
    Normalize {
        dst: Slot,
        src: Slot,
        n: u32,
    },
    Cross {
        dst: Slot,
        a: Slot,
        b: Slot,
    },
    FaceForward {
        dst: Slot,
        normal: Slot,
        incident: Slot,
        reference: Slot,
        n: u32,
    },
    Reflect {
        dst: Slot,
        incident: Slot,
        normal: Slot,
        n: u32,
    },
    Refract {
        dst: Slot,
        incident: Slot,
        normal: Slot,
        eta: Slot,
        n: u32,
    },
    /// `a` has `inner` columns of `rows`, `b` has `columns` columns of `inner`: a matrix times a
    /// vector is `columns == 1`.
    MatrixProduct {
        dst: Slot,
        a: Slot,
        b: Slot,
        rows: u32,
        inner: u32,
        columns: u32,
    },
    /// A row vector of `rows` times a matrix of `columns` columns of `rows`.
    VectorMatrixProduct {
        dst: Slot,
        vector: Slot,
        matrix: Slot,
        rows: u32,
        columns: u32,
    },
    Outer {
        dst: Slot,
        a: Slot,
        b: Slot,
        rows: u32,
        columns: u32,
    },
    Transpose {
        dst: Slot,
        src: Slot,
        columns: u32,
        rows: u32,
    },
    Determinant {
        dst: Slot,
        src: Slot,
        size: u32,
    },
    Inverse {
        dst: Slot,
        src: Slot,
        size: u32,
    },
    /// `modf`: `dst[..n]` the fraction, `dst[n..2n]` the whole part.
    Modf {
        dst: Slot,
        src: Slot,
        n: u32,
    },
    /// `frexp`: `dst[..n]` the mantissa, `dst[n..2n]` the exponent (ints).
    Frexp {
        dst: Slot,
        src: Slot,
        n: u32,
    },
    Relational {
        op: RelationalOp,
        dst: Slot,
        src: Slot,
        n: u32,
    },
}

impl Op {
    /// Control flow: what the interpreter loop runs itself (the rest is data, `run::data`).
    pub(crate) fn is_control(&self) -> bool {
        matches!(
            self,
            Op::Charge { .. }
                | Op::Jump { .. }
                | Op::JumpIfFalse { .. }
                | Op::JumpIfTrue { .. }
                | Op::Switch { .. }
                | Op::Discard
                | Op::Finish
        )
    }

    /// What one execution costs against the budget. Data movement (copies, loads, stores,
    /// pointer offsets) and unconditional jumps are free; every computation and every decision
    /// costs one, and so does the jump back to a loop's start, so that no loop iterates for
    /// free.
    pub(crate) fn cost(&self) -> u32 {
        match self {
            Op::Charge { .. }
            | Op::Jump { .. }
            | Op::Finish
            | Op::Discard
            | Op::Zero { .. }
            | Op::Copy { .. }
            | Op::LoadDynamic { .. }
            | Op::StoreDynamic { .. }
            | Op::LoadUniform { .. }
            | Op::Offset { .. } => 0,
            _ => 1,
        }
    }
}

/// A switch's jump table.
#[derive(Debug, Clone, Default)]
pub(crate) struct SwitchTable {
    /// Case value (as the selector's 32 bits) and the operation its body starts at.
    pub cases: Vec<(u32, u32)>,
    pub default: u32,
}

/// A loop of the shader, for the budget's message.
#[derive(Debug, Clone)]
pub(crate) struct LoopInfo {
    pub span: Span,
}

/// The shape of a traced value: its GLSL type and the kind of each slot.
#[derive(Debug, Clone)]
pub(crate) struct Shape {
    pub glsl_type: Arc<str>,
    pub kinds: Vec<WordKind>,
}

/// A value the trace records after an operation: an expression of the shader with a span.
#[derive(Debug, Clone)]
pub(crate) struct TracePoint {
    pub span: Span,
    /// A short name of what computed it (`dot`, `*`, `load`), for the debugger.
    pub operation: &'static str,
    pub slot: Slot,
    pub shape: u32,
}

/// A literal of the shader, written into its slot when an invocation is set up (in the
/// precision of that invocation).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Literal {
    Float(f32),
    /// A word that does not depend on the precision (int, uint, bool).
    Word(u64),
}

/// One input or output of the entry point and the slots that hold it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Port {
    pub slot: Slot,
    pub kind: WordKind,
    pub size: u32,
}

/// A uniform buffer the program reads, by the index [`Op::LoadUniform`] names it with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct BufferBinding {
    pub group: u32,
    pub binding: u32,
}

/// The lowered entry point.
#[derive(Debug, Clone, Default)]
pub(crate) struct Program {
    /// Run once when an invocation is set up: composite constants of the shader.
    pub prologue: Vec<Op>,
    /// Run for every invocation, from the first to [`Op::Finish`] or [`Op::Discard`].
    pub ops: Vec<Op>,
    pub slot_count: u32,
    pub literals: Vec<(Slot, Literal)>,
    pub layouts: Vec<Vec<(u32, WordKind)>>,
    pub switches: Vec<SwitchTable>,
    pub loops: Vec<LoopInfo>,
    pub buffers: Vec<BufferBinding>,
    pub inputs: Vec<Port>,
    pub outputs: Vec<Port>,
    /// For each operation of `ops`, the range of `trace_points` recorded after it runs.
    pub trace_ranges: Vec<(u32, u32)>,
    pub trace_points: Vec<TracePoint>,
    /// For each operation of `ops`, the index in `trace_points` of the value it computes
    /// (`u32::MAX`: none), where a NaN or Inf it produces is reported.
    pub own_points: Vec<u32>,
    pub shapes: Vec<Shape>,
    /// The span of the entry point's own body, for a budget spent outside any loop.
    pub body_span: Span,
    /// `prologue`, then the operations of `ops` that compute the same in every invocation
    /// (`hoist.rs`): what an invocation runs when it is set up.
    pub fast_prologue: Vec<Op>,
    /// `ops` with a jump over those operations, and over the zeros and copies `hoist.rs` finds
    /// need not run (their reads renamed): what every run without a trace executes.
    pub fast_ops: Vec<Op>,
}
