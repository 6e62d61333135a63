//! Translation of a validated naga entry point into the flat [`Program`] of `program.rs`, once,
//! before the first invocation: every function it calls is inlined, every value gets its slots,
//! every pointer becomes a base slot plus an optional offset slot, constants go into slots the
//! prologue fills once, and anything the interpreter does not model is refused here, naming the
//! construct in GLSL's words and its span.
//!
//! Out-of-range indices follow the bounds-check policies wgpu 30 gives naga on Vulkan
//! (`wgpu-hal/src/vulkan/adapter.rs`): `Restrict` for values, locals and private globals (the
//! index is clamped to the last element, a negative `int` index counting as a huge `uint`), and
//! `Unchecked` for uniform buffers because lavapipe has `robustBufferAccess2`: the byte offset
//! is computed as is and a read past the buffer's end gives zero, so `a[3]` of a `float a[3]`
//! uniform reads whatever the next 16 bytes of the block hold.
//!
//! Tests: `tests/exec.rs`.

use std::collections::HashMap;
use std::sync::Arc;

use naga::{
    ArraySize, BinaryOperator, Expression, Handle, MathFunction, RelationalFunction, ScalarKind,
    Statement, TypeInner, UnaryOperator,
};

use super::program::*;
use super::{Binding, BuiltIn, ExecError, Interface, Interpolation, Span, ValueKind};

/// The text naga parsed (the adapted GLSL) and, optionally, which of its bytes are the
/// student's own: spans are widened where naga's are too narrow, and spans in text the rewrite
/// added are dropped.
#[derive(Clone, Copy)]
pub(crate) struct SourceText<'a> {
    pub text: &'a str,
    /// For each byte of `text`, the byte of the student's text it came from (the rewrite's map).
    pub map: Option<&'a [u32]>,
}

/// The most operations an inlined entry point may have (a guard against a call tree that
/// multiplies out, not a limit any homework shader comes near).
const MAX_OPERATIONS: usize = 1_000_000;

pub(crate) struct Lowered {
    pub program: Program,
    pub inputs: Vec<Interface>,
    pub outputs: Vec<Interface>,
}

pub(crate) fn lower(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    stage: naga::ShaderStage,
    source: Option<SourceText<'_>>,
) -> Result<Lowered, ExecError> {
    let Some(index) = module.entry_points.iter().position(|entry| entry.stage == stage) else {
        return Err(ExecError::NoEntryPoint { stage: stage_name(stage) });
    };
    let entry = &module.entry_points[index];
    let mut lowerer = Lowerer {
        module,
        info,
        source,
        program: Program::default(),
        in_prologue: false,
        charge_at: 0,
        loop_index: NO_LOOP,
        globals: HashMap::new(),
        global_constants: HashMap::new(),
        shapes: HashMap::new(),
        pending_trace: Vec::new(),
    };
    lowerer.program.body_span = lowerer.clean_span(entry.function.body.span_iter().fold(
        Span::UNDEFINED,
        |mut span, (_, statement_span)| {
            span.subsume(*statement_span);
            span
        },
    ));
    lowerer.start_block();

    // Private globals start from their initializer (or zero) in every invocation.
    for (handle, global) in module.global_variables.iter() {
        if global.space != naga::AddressSpace::Private {
            continue;
        }
        let words = lowerer.type_words(global.ty);
        let slot = lowerer.alloc(words);
        lowerer.globals.insert(handle, Place::words(slot));
        match global.init {
            Some(init) => {
                let value = lowerer.global_constant(init)?;
                lowerer.push(Op::Copy { dst: slot, src: value, n: words });
            }
            None => {
                lowerer.push(Op::Zero { dst: slot, n: words });
            }
        }
    }

    // The entry point's arguments are the inputs, its result the outputs.
    let function = &entry.function;
    let function_info = info.get_entry_point(index);
    let mut inputs = Vec::new();
    let mut arguments = Vec::new();
    for argument in &function.arguments {
        let words = lowerer.type_words(argument.ty);
        let slot = lowerer.alloc(words);
        lowerer.interface(
            argument.ty,
            argument.binding.as_ref(),
            argument.name.as_deref(),
            slot,
            &mut inputs,
            true,
        )?;
        arguments.push(Bound::Value(slot));
    }
    let mut outputs = Vec::new();
    let result = match &function.result {
        Some(result) => {
            let words = lowerer.type_words(result.ty);
            let slot = lowerer.alloc(words);
            lowerer.interface(
                result.ty,
                result.binding.as_ref(),
                None,
                slot,
                &mut outputs,
                false,
            )?;
            Some(slot)
        }
        None => None,
    };
    let mut frame = Frame::new(function, function_info, arguments, result, true);
    lowerer.function_body(&mut frame)?;
    lowerer.push(Op::Finish);
    lowerer.flush_trace_into_last();

    let mut program = lowerer.program;
    program.prologue.push(Op::Finish);
    compact(&mut program);
    program.inputs = inputs.iter().map(|(_, port)| *port).collect();
    program.outputs = outputs.iter().map(|(_, port)| *port).collect();
    super::hoist::hoist(&mut program);
    debug_assert_eq!(program.trace_ranges.len(), program.ops.len());
    Ok(Lowered {
        program,
        inputs: inputs.into_iter().map(|(interface, _)| interface).collect(),
        outputs: outputs.into_iter().map(|(interface, _)| interface).collect(),
    })
}

fn stage_name(stage: naga::ShaderStage) -> &'static str {
    match stage {
        naga::ShaderStage::Vertex => "vertex",
        naga::ShaderStage::Fragment => "fragment",
        _ => "compute",
    }
}

/// Where a pointer points: a base slot (or a uniform buffer and a byte offset) plus, after a
/// dynamic index, the slot holding the extra offset.
#[derive(Debug, Clone, Copy)]
struct Place {
    root: Root,
    /// Static offset: slots for [`Root::Words`], bytes for [`Root::Uniform`].
    offset: u32,
    dynamic: Slot,
}

#[derive(Debug, Clone, Copy)]
enum Root {
    Words(Slot),
    Uniform(u32),
}

impl Place {
    fn words(slot: Slot) -> Place {
        Place { root: Root::Words(slot), offset: 0, dynamic: NO_SLOT }
    }
}

/// What an expression of a function instance turned into.
#[derive(Debug, Clone, Copy)]
enum Lowered1 {
    Pending,
    Value(Slot),
    Pointer(Place),
}

/// A function argument as the inlined body sees it.
#[derive(Debug, Clone, Copy)]
enum Bound {
    Value(Slot),
    Pointer(Place),
}

/// A loop or switch being lowered: the jumps its `break` (and a loop's `continue`) make, to be
/// pointed at their targets when those are known.
struct Breakable {
    is_loop: bool,
    breaks: Vec<usize>,
    continues: Vec<usize>,
}

/// One inlined instance of a function.
struct Frame<'a> {
    function: &'a naga::Function,
    info: &'a naga::valid::FunctionInfo,
    expressions: Vec<Lowered1>,
    spans: Vec<Option<Span>>,
    locals: Vec<Slot>,
    arguments: Vec<Bound>,
    /// Where `return value;` writes.
    result: Option<Slot>,
    /// The jumps of `return` statements, to the end of the inlined body.
    returns: Vec<usize>,
    breakables: Vec<Breakable>,
    is_entry: bool,
    /// Expressions that appear in an `Emit`: the others are constants or handles.
    emitted: Vec<bool>,
    /// Expressions whose value is a constant (computed once, in the prologue).
    constant: Vec<bool>,
}

impl<'a> Frame<'a> {
    fn new(
        function: &'a naga::Function,
        info: &'a naga::valid::FunctionInfo,
        arguments: Vec<Bound>,
        result: Option<Slot>,
        is_entry: bool,
    ) -> Frame<'a> {
        let count = function.expressions.len();
        let mut emitted = vec![false; count];
        mark_emitted(&function.body, &mut emitted);
        Frame {
            function,
            info,
            expressions: vec![Lowered1::Pending; count],
            spans: vec![None; count],
            locals: Vec::new(),
            arguments,
            result,
            returns: Vec::new(),
            breakables: Vec::new(),
            is_entry,
            emitted,
            constant: vec![false; count],
        }
    }
}

fn mark_emitted(block: &naga::Block, emitted: &mut [bool]) {
    for statement in block.iter() {
        match statement {
            Statement::Emit(range) => {
                for handle in range.clone() {
                    emitted[handle.index()] = true;
                }
            }
            Statement::Block(inner) => mark_emitted(inner, emitted),
            Statement::If { accept, reject, .. } => {
                mark_emitted(accept, emitted);
                mark_emitted(reject, emitted);
            }
            Statement::Switch { cases, .. } => {
                for case in cases {
                    mark_emitted(&case.body, emitted);
                }
            }
            Statement::Loop { body, continuing, .. } => {
                mark_emitted(body, emitted);
                mark_emitted(continuing, emitted);
            }
            _ => {}
        }
    }
}

struct Lowerer<'a> {
    module: &'a naga::Module,
    info: &'a naga::valid::ModuleInfo,
    source: Option<SourceText<'a>>,
    program: Program,
    /// New operations go to the prologue (constants) instead of the main list.
    in_prologue: bool,
    /// The index of the current straight-line run's [`Op::Charge`].
    charge_at: usize,
    loop_index: u32,
    globals: HashMap<Handle<naga::GlobalVariable>, Place>,
    global_constants: HashMap<Handle<Expression>, Slot>,
    shapes: HashMap<(String, Vec<WordKind>), u32>,
    /// Trace points of expressions that needed no operation (an alias of another value's
    /// slots), recorded after the next operation.
    pending_trace: Vec<TracePoint>,
}

/// The result of lowering a statement list: does control fall off its end?
type Flow = Result<(), ExecError>;

fn unsupported(construct: impl Into<String>, span: Span) -> ExecError {
    ExecError::Unsupported { construct: construct.into(), span }
}

impl<'a> Lowerer<'a> {
    // ---- slots, operations and blocks ----

    fn alloc(&mut self, words: u32) -> Slot {
        let slot = self.program.slot_count;
        self.program.slot_count += words.max(1);
        slot
    }

    /// Appends an operation and returns its index.
    fn push(&mut self, op: Op) -> usize {
        if self.in_prologue {
            self.program.prologue.push(op);
            return self.program.prologue.len() - 1;
        }
        let index = self.program.ops.len();
        let cost = op.cost();
        self.program.ops.push(op);
        if cost > 0
            && let Op::Charge { cost: charge, .. } = &mut self.program.ops[self.charge_at]
        {
            *charge += cost;
        }
        // Aliases evaluated before this operation are recorded after it.
        let start = self.program.trace_points.len() as u32;
        let pending = std::mem::take(&mut self.pending_trace);
        self.program.trace_points.extend(pending);
        let end = self.program.trace_points.len() as u32;
        self.program.trace_ranges.push((start, end));
        self.program.own_points.push(u32::MAX);
        index
    }

    /// Records the value in `slot` as the result of the last operation pushed.
    fn record_own(&mut self, point: TracePoint) {
        if self.in_prologue || self.program.ops.is_empty() {
            return;
        }
        let index = self.program.trace_points.len() as u32;
        self.program.trace_points.push(point);
        let last = self.program.ops.len() - 1;
        self.program.trace_ranges[last].1 = index + 1;
        self.program.own_points[last] = index;
    }

    fn flush_trace_into_last(&mut self) {
        if self.pending_trace.is_empty() || self.program.ops.is_empty() {
            return;
        }
        let pending = std::mem::take(&mut self.pending_trace);
        let last = self.program.ops.len() - 1;
        let (start, end) = self.program.trace_ranges[last];
        if end as usize == self.program.trace_points.len() {
            self.program.trace_points.extend(pending);
            self.program.trace_ranges[last] = (start, self.program.trace_points.len() as u32);
        }
    }

    /// Starts a straight-line run: the operations up to the next jump or jump target are
    /// charged against the budget together, when the run starts.
    fn start_block(&mut self) {
        self.flush_trace_into_last();
        self.charge_at = self.push(Op::Charge { cost: 0, loop_index: self.loop_index });
    }

    fn here(&self) -> u32 {
        self.program.ops.len() as u32
    }

    fn patch(&mut self, jumps: &[usize], target: u32) {
        for &jump in jumps {
            match &mut self.program.ops[jump] {
                Op::Jump { target: to }
                | Op::JumpIfFalse { target: to, .. }
                | Op::JumpIfTrue { target: to, .. } => *to = target,
                _ => unreachable!("only jumps are patched"),
            }
        }
    }

    fn check_size(&self, span: Span) -> Result<(), ExecError> {
        if self.program.ops.len() > MAX_OPERATIONS {
            return Err(ExecError::TooLarge { operations: self.program.ops.len(), span });
        }
        Ok(())
    }

    // ---- types ----

    fn type_words(&self, ty: Handle<naga::Type>) -> u32 {
        self.inner_words(&self.module.types[ty].inner)
    }

    fn inner_words(&self, inner: &TypeInner) -> u32 {
        match *inner {
            TypeInner::Scalar(_) => 1,
            TypeInner::Vector { size, .. } => size as u32,
            TypeInner::Matrix { columns, rows, .. } => columns as u32 * rows as u32,
            TypeInner::Array { base, size: ArraySize::Constant(count), .. } => {
                count.get() * self.type_words(base)
            }
            TypeInner::Struct { ref members, .. } => {
                members.iter().map(|member| self.type_words(member.ty)).sum()
            }
            _ => 1,
        }
    }

    fn kinds(&self, inner: &TypeInner, out: &mut Vec<WordKind>) {
        match *inner {
            TypeInner::Scalar(scalar) => out.push(word_kind(scalar.kind)),
            TypeInner::Vector { size, scalar } => {
                out.extend(std::iter::repeat_n(word_kind(scalar.kind), size as usize))
            }
            TypeInner::Matrix { columns, rows, scalar } => out.extend(std::iter::repeat_n(
                word_kind(scalar.kind),
                columns as usize * rows as usize,
            )),
            TypeInner::Array { base, size: ArraySize::Constant(count), .. } => {
                for _ in 0..count.get() {
                    self.kinds(&self.module.types[base].inner, out);
                }
            }
            TypeInner::Struct { ref members, .. } => {
                for member in members {
                    self.kinds(&self.module.types[member.ty].inner, out);
                }
            }
            _ => out.push(WordKind::Uint),
        }
    }

    /// The byte offset and kind of each slot of a value of type `inner` in a uniform buffer
    /// (std140, as naga laid it out: member offsets, array strides, matrix column strides).
    fn uniform_layout(&self, inner: &TypeInner, at: u32, out: &mut Vec<(u32, WordKind)>) {
        match *inner {
            TypeInner::Scalar(scalar) => out.push((at, word_kind(scalar.kind))),
            TypeInner::Vector { size, scalar } => {
                for component in 0..size as u32 {
                    out.push((at + 4 * component, word_kind(scalar.kind)));
                }
            }
            TypeInner::Matrix { columns, rows, scalar } => {
                let stride = column_stride(rows);
                for column in 0..columns as u32 {
                    for row in 0..rows as u32 {
                        out.push((at + column * stride + 4 * row, word_kind(scalar.kind)));
                    }
                }
            }
            TypeInner::Array { base, size: ArraySize::Constant(count), stride } => {
                for element in 0..count.get() {
                    self.uniform_layout(&self.module.types[base].inner, at + element * stride, out);
                }
            }
            TypeInner::Struct { ref members, .. } => {
                for member in members {
                    self.uniform_layout(
                        &self.module.types[member.ty].inner,
                        at + member.offset,
                        out,
                    );
                }
            }
            _ => {}
        }
    }

    fn shape(&mut self, inner: &TypeInner) -> u32 {
        let name = glsl_type_name(self.module, inner);
        let mut kinds = Vec::new();
        self.kinds(inner, &mut kinds);
        let key = (name, kinds);
        if let Some(&index) = self.shapes.get(&key) {
            return index;
        }
        let index = self.program.shapes.len() as u32;
        self.program
            .shapes
            .push(Shape { glsl_type: Arc::from(key.0.as_str()), kinds: key.1.clone() });
        self.shapes.insert(key, index);
        index
    }

    fn expression_inner<'f>(
        &'f self,
        frame: &'f Frame<'a>,
        handle: Handle<Expression>,
    ) -> &'f TypeInner
    where
        'a: 'f,
    {
        frame.info[handle].ty.inner_with(&self.module.types)
    }

    // ---- interface ----

    fn interface(
        &mut self,
        ty: Handle<naga::Type>,
        binding: Option<&naga::Binding>,
        name: Option<&str>,
        slot: Slot,
        out: &mut Vec<(Interface, Port)>,
        is_input: bool,
    ) -> Result<(), ExecError> {
        let inner = &self.module.types[ty].inner;
        match (binding, inner) {
            (Some(binding), _) => {
                let (kind, size) = match *inner {
                    TypeInner::Scalar(scalar) => (scalar.kind, 1),
                    TypeInner::Vector { size, scalar } => (scalar.kind, size as u32),
                    _ => {
                        return Err(unsupported(
                            format!(
                                "a shader {} of type `{}`",
                                if is_input { "input" } else { "output" },
                                glsl_type_name(self.module, inner)
                            ),
                            Span::UNDEFINED,
                        ));
                    }
                };
                let value_kind = value_kind(kind).ok_or_else(|| {
                    unsupported("a 64-bit or 16-bit shader input or output", Span::UNDEFINED)
                })?;
                let (binding, interpolation) = match *binding {
                    naga::Binding::BuiltIn(builtin) => (Binding::BuiltIn(built_in(builtin)?), None),
                    naga::Binding::Location { location, interpolation, .. } => (
                        Binding::Location(location),
                        interpolation.map(|interpolation| match interpolation {
                            naga::Interpolation::Flat => Interpolation::Flat,
                            naga::Interpolation::Linear => Interpolation::Linear,
                            _ => Interpolation::Perspective,
                        }),
                    ),
                };
                out.push((
                    Interface {
                        name: name.map(str::to_owned),
                        binding,
                        kind: value_kind,
                        size,
                        interpolation,
                    },
                    Port { slot, kind: word_kind(kind), size },
                ));
                Ok(())
            }
            (None, TypeInner::Struct { members, .. }) => {
                let mut offset = 0;
                for member in members.clone() {
                    self.interface(
                        member.ty,
                        member.binding.as_ref(),
                        member.name.as_deref(),
                        slot + offset,
                        out,
                        is_input,
                    )?;
                    offset += self.type_words(member.ty);
                }
                Ok(())
            }
            (None, _) => {
                Err(unsupported("an entry point value without a binding", Span::UNDEFINED))
            }
        }
    }

    // ---- spans ----

    /// An expression's span in the adapted text, with naga's gaps filled: built-in calls and
    /// field selections get the span of their arguments or base, widened to the whole call or
    /// selection when the source text is known; spans in text the rewrite added are dropped.
    fn span_of(&self, frame: &mut Frame<'a>, handle: Handle<Expression>) -> Span {
        if let Some(span) = frame.spans[handle.index()] {
            return span;
        }
        let function = frame.function;
        let mut span = function.expressions.get_span(handle);
        let expression = &function.expressions[handle];
        let mut derived = false;
        if !span.is_defined() {
            derived = true;
            for operand in operands(expression) {
                let operand_span = self.span_of(frame, operand);
                span.subsume(operand_span);
            }
        }
        if let Some(source) = self.source {
            span = widen(
                source.text,
                span,
                derived
                    && matches!(
                        expression,
                        Expression::Math { .. }
                            | Expression::Relational { .. }
                            | Expression::Derivative { .. }
                            | Expression::ImageSample { .. }
                    ),
            );
            // A field or index whose base is an expression: include the base.
            if let Expression::AccessIndex { base, .. }
            | Expression::Access { base, .. }
            | Expression::Swizzle { vector: base, .. } = *expression
            {
                let base_span = self.span_of(frame, base);
                if let (Some(range), Some(base_range)) = (span.to_range(), base_span.to_range())
                    && base_range.end <= range.start
                    && source.text[base_range.end..range.start].trim().is_empty()
                {
                    span = Span::new(base_range.start as u32, range.end as u32);
                }
            }
        }
        let span = self.clean_span(span);
        frame.spans[handle.index()] = Some(span);
        span
    }

    /// Drops a span that does not lie in the student's own text.
    fn clean_span(&self, span: Span) -> Span {
        let (Some(source), Some(range)) = (self.source, span.to_range()) else { return span };
        if range.end > source.text.len() || range.start >= range.end {
            return Span::UNDEFINED;
        }
        let Some(map) = source.map else { return span };
        let original = |index: usize| {
            (index > 0 && map.get(index) == map.get(index - 1).map(|&before| before + 1).as_ref())
                || map.get(index + 1) == map.get(index).map(|&here| here + 1).as_ref()
        };
        if original(range.start) && original(range.end - 1) { span } else { Span::UNDEFINED }
    }

    fn trace_point(
        &mut self,
        frame: &mut Frame<'a>,
        handle: Handle<Expression>,
        slot: Slot,
        operation: &'static str,
    ) -> Option<TracePoint> {
        let span = self.span_of(frame, handle);
        if !span.is_defined() {
            return None;
        }
        let inner = self.expression_inner(frame, handle).clone();
        let shape = self.shape(&inner);
        Some(TracePoint { span, operation, slot, shape })
    }

    // ---- constants ----

    fn literal(&mut self, literal: naga::Literal, span: Span) -> Result<Slot, ExecError> {
        let value = match literal {
            naga::Literal::F32(value) => Literal::Float(value),
            naga::Literal::U32(value) => Literal::Word(u64::from(value)),
            naga::Literal::I32(value) => Literal::Word(u64::from(value as u32)),
            naga::Literal::Bool(value) => Literal::Word(u64::from(value)),
            naga::Literal::AbstractInt(value) => Literal::Word(u64::from(value as i32 as u32)),
            naga::Literal::AbstractFloat(value) => Literal::Float(value as f32),
            naga::Literal::F64(_) => return Err(unsupported("a `double` value", span)),
            _ => return Err(unsupported("a 16-bit or 64-bit integer", span)),
        };
        let slot = self.alloc(1);
        self.program.literals.push((slot, value));
        Ok(slot)
    }

    /// A constant of [`naga::Module::global_expressions`], in slots the prologue fills.
    fn global_constant(&mut self, handle: Handle<Expression>) -> Result<Slot, ExecError> {
        if let Some(&slot) = self.global_constants.get(&handle) {
            return Ok(slot);
        }
        let span = self.module.global_expressions.get_span(handle);
        let inner = self.info[handle].inner_with(&self.module.types).clone();
        let words = self.inner_words(&inner);
        let slot = match self.module.global_expressions[handle] {
            Expression::Literal(literal) => self.literal(literal, span)?,
            Expression::Constant(constant) => {
                self.global_constant(self.module.constants[constant].init)?
            }
            Expression::Override(handle) => match self.module.overrides[handle].init {
                Some(init) => self.global_constant(init)?,
                None => {
                    return Err(unsupported(
                        "a specialization constant without a default value",
                        span,
                    ));
                }
            },
            Expression::ZeroValue(_) => self.alloc(words),
            Expression::Compose { ref components, .. } => {
                let slot = self.alloc(words);
                let mut offset = 0;
                for &component in components {
                    let value = self.global_constant(component)?;
                    let component_words =
                        self.inner_words(self.info[component].inner_with(&self.module.types));
                    self.in_prologue(|lowerer| {
                        lowerer.push(Op::Copy {
                            dst: slot + offset,
                            src: value,
                            n: component_words,
                        })
                    });
                    offset += component_words;
                }
                slot
            }
            Expression::Splat { value, .. } => {
                let source = self.global_constant(value)?;
                let slot = self.alloc(words);
                self.in_prologue(|lowerer| {
                    lowerer.push(Op::Splat { dst: slot, src: source, n: words })
                });
                slot
            }
            ref other => {
                return Err(unsupported(
                    format!("a constant expression of the form {}", expression_word(other)),
                    span,
                ));
            }
        };
        self.global_constants.insert(handle, slot);
        Ok(slot)
    }

    fn in_prologue<R>(&mut self, f: impl FnOnce(&mut Self) -> R) -> R {
        let before = self.in_prologue;
        self.in_prologue = true;
        let result = f(self);
        self.in_prologue = before;
        result
    }

    // ---- expressions ----

    /// The lowered form of an expression, lowering it now if it needs no `Emit` (constants,
    /// variables, arguments).
    fn expression(
        &mut self,
        frame: &mut Frame<'a>,
        handle: Handle<Expression>,
    ) -> Result<Lowered1, ExecError> {
        match frame.expressions[handle.index()] {
            Lowered1::Pending => {}
            done => return Ok(done),
        }
        if frame.emitted[handle.index()] && !self.in_prologue {
            // Used before its Emit: naga's validator does not allow it.
            let span = self.span_of(frame, handle);
            return Err(unsupported("an expression used before it is evaluated", span));
        }
        // A constant or handle: constants are computed once, in the prologue.
        let constant = !matches!(
            frame.function.expressions[handle],
            Expression::GlobalVariable(_)
                | Expression::LocalVariable(_)
                | Expression::FunctionArgument(_)
                | Expression::CallResult(_)
        );
        let lowered = if constant {
            self.in_prologue(|lowerer| lowerer.lower_expression(frame, handle))?
        } else {
            self.lower_expression(frame, handle)?
        };
        frame.expressions[handle.index()] = lowered;
        frame.constant[handle.index()] = constant;
        Ok(lowered)
    }

    fn value(
        &mut self,
        frame: &mut Frame<'a>,
        handle: Handle<Expression>,
    ) -> Result<Slot, ExecError> {
        match self.expression(frame, handle)? {
            Lowered1::Value(slot) => Ok(slot),
            _ => {
                let span = self.span_of(frame, handle);
                Err(unsupported("a pointer used as a value", span))
            }
        }
    }

    fn pointer(
        &mut self,
        frame: &mut Frame<'a>,
        handle: Handle<Expression>,
    ) -> Result<Place, ExecError> {
        match self.expression(frame, handle)? {
            Lowered1::Pointer(place) => Ok(place),
            _ => {
                let span = self.span_of(frame, handle);
                Err(unsupported("a value used as a pointer", span))
            }
        }
    }

    /// Lowers an expression of an `Emit`.
    fn emit(&mut self, frame: &mut Frame<'a>, handle: Handle<Expression>) -> Result<(), ExecError> {
        // A rearrangement of constants (naga's front end emits `vec4(0.0)` and the like) is
        // computed once, in the prologue, with the same semantics. Its trace point is recorded
        // after the next operation, as an alias's is, so the trace still shows it.
        let expression = &frame.function.expressions[handle];
        let folded = folded_word(expression)
            .filter(|_| operands(expression).iter().all(|&operand| is_constant(frame, operand)));
        let foldable = folded.is_some();
        let lowered = match folded {
            Some(word) => {
                let lowered =
                    self.in_prologue(|lowerer| lowerer.lower_expression(frame, handle))?;
                if let Lowered1::Value(slot) = lowered
                    && let Some(point) = self.trace_point(frame, handle, slot, word)
                {
                    self.pending_trace.push(point);
                }
                lowered
            }
            None => self.lower_expression(frame, handle)?,
        };
        frame.expressions[handle.index()] = lowered;
        frame.constant[handle.index()] = foldable;
        Ok(())
    }

    /// Size and scalar kind of a value type (scalar or vector).
    fn numeric(&self, inner: &TypeInner) -> (u32, Option<ScalarKind>) {
        match *inner {
            TypeInner::Scalar(scalar) => (1, Some(scalar.kind)),
            TypeInner::Vector { size, scalar } => (size as u32, Some(scalar.kind)),
            TypeInner::Matrix { columns, rows, scalar } => {
                (columns as u32 * rows as u32, Some(scalar.kind))
            }
            _ => (self.inner_words(inner), None),
        }
    }

    fn lower_expression(
        &mut self,
        frame: &mut Frame<'a>,
        handle: Handle<Expression>,
    ) -> Result<Lowered1, ExecError> {
        let function = frame.function;
        let expression = &function.expressions[handle];
        let inner = self.expression_inner(frame, handle).clone();
        let words = self.inner_words(&inner);
        let span_now = |lowerer: &Self, frame: &mut Frame<'a>| lowerer.span_of(frame, handle);
        macro_rules! refuse {
            ($what:expr) => {{
                let span = span_now(self, frame);
                return Err(unsupported($what, span));
            }};
        }
        let value = |lowerer: &mut Self, frame: &mut Frame<'a>, slot: Slot, operation| {
            if let Some(point) = lowerer.trace_point(frame, handle, slot, operation) {
                lowerer.record_own(point);
            }
            Ok(Lowered1::Value(slot))
        };
        // An expression that needs no operation: recorded after the next one.
        let alias = |lowerer: &mut Self, frame: &mut Frame<'a>, slot: Slot, operation| {
            if !lowerer.in_prologue
                && let Some(point) = lowerer.trace_point(frame, handle, slot, operation)
            {
                lowerer.pending_trace.push(point);
            }
            Ok(Lowered1::Value(slot))
        };
        match *expression {
            Expression::Literal(literal) => {
                let span = span_now(self, frame);
                Ok(Lowered1::Value(self.literal(literal, span)?))
            }
            Expression::Constant(constant) => {
                Ok(Lowered1::Value(self.global_constant(self.module.constants[constant].init)?))
            }
            Expression::Override(over) => match self.module.overrides[over].init {
                Some(init) => Ok(Lowered1::Value(self.global_constant(init)?)),
                None => refuse!("a specialization constant without a default value"),
            },
            Expression::ZeroValue(_) => Ok(Lowered1::Value(self.alloc(words))),
            Expression::Compose { ref components, .. } => {
                let mut parts = Vec::with_capacity(components.len());
                for &component in components {
                    let slot = self.value(frame, component)?;
                    let component_words = self.inner_words(self.expression_inner(frame, component));
                    parts.push((slot, component_words));
                }
                // Components already side by side (`vec3(v.x, v.y, v.z)`) need no copy.
                let contiguous = parts.windows(2).all(|pair| pair[0].0 + pair[0].1 == pair[1].0)
                    && !parts.is_empty();
                if contiguous {
                    return alias(self, frame, parts[0].0, "constructor");
                }
                let slot = self.alloc(words);
                let mut offset = 0;
                let mut run: Option<(Slot, Slot, u32)> = None;
                for (source, count) in parts {
                    run = match run {
                        Some((dst, src, n)) if src + n == source => Some((dst, src, n + count)),
                        Some((dst, src, n)) => {
                            self.push(Op::Copy { dst, src, n });
                            Some((slot + offset, source, count))
                        }
                        None => Some((slot + offset, source, count)),
                    };
                    offset += count;
                }
                if let Some((dst, src, n)) = run {
                    self.push(Op::Copy { dst, src, n });
                }
                value(self, frame, slot, "constructor")
            }
            Expression::Access { base, index } => {
                let index_slot = self.value(frame, index)?;
                match self.expression(frame, base)? {
                    Lowered1::Pointer(place) => {
                        let base_inner = self.expression_inner(frame, base).clone();
                        let pointee = self.pointee(&base_inner);
                        let (length, word_stride, byte_stride) =
                            match self.element_strides(&pointee) {
                                Some(strides) => strides,
                                None => refuse!("an index into a value of this type"),
                            };
                        let (stride, clamp) = match place.root {
                            Root::Words(_) => (word_stride, true),
                            Root::Uniform(_) => (byte_stride, false),
                        };
                        let dst = self.alloc(1);
                        self.push(Op::Offset {
                            dst,
                            base: place.dynamic,
                            index: index_slot,
                            length,
                            stride,
                            clamp,
                        });
                        Ok(Lowered1::Pointer(Place { dynamic: dst, ..place }))
                    }
                    Lowered1::Value(base_slot) => {
                        let base_inner = self.expression_inner(frame, base).clone();
                        let Some((length, word_stride, _)) = self.element_strides(&base_inner)
                        else {
                            refuse!("an index into a value of this type")
                        };
                        let dst = self.alloc(words);
                        self.push(Op::Extract {
                            dst,
                            src: base_slot,
                            index: index_slot,
                            length,
                            n: word_stride,
                        });
                        value(self, frame, dst, "index")
                    }
                    Lowered1::Pending => unreachable!("lowered above"),
                }
            }
            Expression::AccessIndex { base, index } => match self.expression(frame, base)? {
                Lowered1::Pointer(place) => {
                    let base_inner = self.expression_inner(frame, base).clone();
                    let pointee = self.pointee(&base_inner);
                    let Some((word_offset, byte_offset)) = self.member_offset(&pointee, index)
                    else {
                        refuse!("a field or index of a value of this type")
                    };
                    let offset = match place.root {
                        Root::Words(_) => place.offset + word_offset,
                        Root::Uniform(_) => place.offset + byte_offset,
                    };
                    Ok(Lowered1::Pointer(Place { offset, ..place }))
                }
                Lowered1::Value(base_slot) => {
                    let base_inner = self.expression_inner(frame, base).clone();
                    let Some((word_offset, _)) = self.member_offset(&base_inner, index) else {
                        refuse!("a field or index of a value of this type")
                    };
                    alias(self, frame, base_slot + word_offset, "field")
                }
                Lowered1::Pending => unreachable!("lowered above"),
            },
            Expression::Splat { value: source, .. } => {
                let src = self.value(frame, source)?;
                let dst = self.alloc(words);
                self.push(Op::Splat { dst, src, n: words });
                value(self, frame, dst, "constructor")
            }
            Expression::Swizzle { size, vector, pattern } => {
                let src = self.value(frame, vector)?;
                let n = size as u32;
                let pattern = pattern.map(|component| component as u8);
                let first = pattern[0];
                if (0..n as usize).all(|i| pattern[i] == first + i as u8) {
                    return alias(self, frame, src + u32::from(first), "swizzle");
                }
                let dst = self.alloc(n);
                self.push(Op::Swizzle { dst, src, pattern, n });
                value(self, frame, dst, "swizzle")
            }
            Expression::FunctionArgument(index) => Ok(match frame.arguments[index as usize] {
                Bound::Value(slot) => Lowered1::Value(slot),
                Bound::Pointer(place) => Lowered1::Pointer(place),
            }),
            Expression::GlobalVariable(global) => {
                if let Some(&place) = self.globals.get(&global) {
                    return Ok(Lowered1::Pointer(place));
                }
                let variable = &self.module.global_variables[global];
                match variable.space {
                    naga::AddressSpace::Uniform => {
                        let binding = variable
                            .binding
                            .unwrap_or(naga::ResourceBinding { group: 0, binding: 0 });
                        let key = BufferBinding { group: binding.group, binding: binding.binding };
                        let buffer = match self.program.buffers.iter().position(|b| *b == key) {
                            Some(index) => index as u32,
                            None => {
                                self.program.buffers.push(key);
                                self.program.buffers.len() as u32 - 1
                            }
                        };
                        let place =
                            Place { root: Root::Uniform(buffer), offset: 0, dynamic: NO_SLOT };
                        self.globals.insert(global, place);
                        Ok(Lowered1::Pointer(place))
                    }
                    naga::AddressSpace::Handle => {
                        refuse!("a texture or sampler (`sampler2D` and the like)")
                    }
                    naga::AddressSpace::Storage { .. } => {
                        refuse!("a shader storage block (`buffer`)")
                    }
                    naga::AddressSpace::WorkGroup => refuse!("`shared` workgroup memory"),
                    naga::AddressSpace::Immediate => refuse!("push constants"),
                    _ => refuse!("a global variable in this address space"),
                }
            }
            Expression::LocalVariable(local) => {
                Ok(Lowered1::Pointer(Place::words(frame.locals[local.index()])))
            }
            Expression::Load { pointer } => {
                let place = self.pointer(frame, pointer)?;
                let dst = self.alloc(words);
                match place.root {
                    Root::Words(base) if place.dynamic == NO_SLOT => {
                        self.push(Op::Copy { dst, src: base + place.offset, n: words });
                    }
                    Root::Words(base) => {
                        self.push(Op::LoadDynamic {
                            dst,
                            base: base + place.offset,
                            offset: place.dynamic,
                            n: words,
                        });
                    }
                    Root::Uniform(buffer) => {
                        let mut layout = Vec::new();
                        self.uniform_layout(&inner, 0, &mut layout);
                        let layout_index = self.program.layouts.len() as u32;
                        self.program.layouts.push(layout);
                        self.push(Op::LoadUniform {
                            dst,
                            buffer,
                            byte_offset: place.offset,
                            offset: place.dynamic,
                            layout: layout_index,
                        });
                    }
                }
                value(self, frame, dst, "load")
            }
            Expression::ImageSample { .. } => refuse!("texture sampling (`texture2D`, `texture`)"),
            Expression::ImageLoad { .. } => refuse!("`texelFetch` or `imageLoad`"),
            Expression::ImageQuery { .. } => refuse!("`textureSize` and other texture queries"),
            Expression::Unary { op, expr } => {
                let src = self.value(frame, expr)?;
                let (n, kind) = self.numeric(self.expression_inner(frame, expr));
                let op = match (op, kind) {
                    (UnaryOperator::Negate, Some(ScalarKind::Float)) => UnaryOp::FloatNegate,
                    (UnaryOperator::Negate, Some(ScalarKind::Sint | ScalarKind::Uint)) => {
                        UnaryOp::IntNegate
                    }
                    (UnaryOperator::LogicalNot, _)
                    | (UnaryOperator::BitwiseNot, Some(ScalarKind::Bool)) => UnaryOp::LogicalNot,
                    (UnaryOperator::BitwiseNot, Some(ScalarKind::Sint | ScalarKind::Uint)) => {
                        UnaryOp::BitwiseNot
                    }
                    _ => refuse!("this unary operator on this type"),
                };
                let dst = self.alloc(n);
                self.push(Op::Unary { op, dst, src, n });
                value(self, frame, dst, unary_word(op))
            }
            Expression::Binary { op, left, right } => {
                let a = self.value(frame, left)?;
                let b = self.value(frame, right)?;
                let left_inner = self.expression_inner(frame, left).clone();
                let right_inner = self.expression_inner(frame, right).clone();
                let dst = self.alloc(words);
                if let Some(product) = self.matrix_product(op, &left_inner, &right_inner, dst, a, b)
                {
                    self.push(product);
                    return value(self, frame, dst, "*");
                }
                let (left_n, kind) = self.numeric(&left_inner);
                let (right_n, _) = self.numeric(&right_inner);
                let Some(kind) = kind else { refuse!("this operator on this type") };
                let Some(binary) = binary_op(op, kind) else {
                    refuse!(format!("the operator `{}` on this type", binary_word(op)))
                };
                let n = left_n.max(right_n);
                self.push(Op::Binary {
                    op: binary,
                    dst,
                    a,
                    b,
                    n,
                    a_step: u32::from(left_n == n),
                    b_step: u32::from(right_n == n),
                });
                value(self, frame, dst, binary_word(op))
            }
            Expression::Select { condition, accept, reject } => {
                let condition_slot = self.value(frame, condition)?;
                let accept_slot = self.value(frame, accept)?;
                let reject_slot = self.value(frame, reject)?;
                let (condition_n, _) = self.numeric(self.expression_inner(frame, condition));
                let dst = self.alloc(words);
                self.push(Op::Select {
                    dst,
                    condition: condition_slot,
                    accept: accept_slot,
                    reject: reject_slot,
                    n: words,
                    condition_step: u32::from(condition_n > 1),
                });
                value(self, frame, dst, "select")
            }
            Expression::Derivative { .. } => refuse!("derivatives (`dFdx`, `dFdy`, `fwidth`)"),
            Expression::Relational { fun, argument } => {
                let src = self.value(frame, argument)?;
                let (n, _) = self.numeric(self.expression_inner(frame, argument));
                let (op, word) = match fun {
                    RelationalFunction::All => (RelationalOp::All, "all"),
                    RelationalFunction::Any => (RelationalOp::Any, "any"),
                    RelationalFunction::IsNan => (RelationalOp::IsNan, "isnan"),
                    RelationalFunction::IsInf => (RelationalOp::IsInf, "isinf"),
                };
                let dst = self.alloc(words);
                self.push(Op::Relational { op, dst, src, n });
                value(self, frame, dst, word)
            }
            Expression::Math { fun, arg, arg1, arg2, arg3 } => {
                let arguments: Vec<Handle<Expression>> =
                    [Some(arg), arg1, arg2, arg3].into_iter().flatten().collect();
                let mut slots = Vec::with_capacity(4);
                let mut argument_types = Vec::with_capacity(4);
                for &argument in &arguments {
                    slots.push(self.value(frame, argument)?);
                    argument_types.push(self.expression_inner(frame, argument).clone());
                }
                let dst = self.alloc(words);
                let op = match self.math(fun, &slots, &argument_types, &inner, dst) {
                    Some(op) => op,
                    None => refuse!(format!("the built-in function `{}`", math_word(fun))),
                };
                self.push(op);
                value(self, frame, dst, math_word(fun))
            }
            Expression::As { expr, kind, convert } => {
                let src = self.value(frame, expr)?;
                let (n, from) = self.numeric(self.expression_inner(frame, expr));
                let Some(from) = from else { refuse!("a conversion of this type") };
                if convert.is_some_and(|width| width == 8) {
                    refuse!("a conversion to `double`")
                }
                let op = match (from, kind, convert.is_some()) {
                    (from, to, true) if from == to => None,
                    (
                        ScalarKind::Sint | ScalarKind::Uint,
                        ScalarKind::Sint | ScalarKind::Uint,
                        _,
                    ) => None,
                    (ScalarKind::Float, ScalarKind::Float, false) => None,
                    (ScalarKind::Float, ScalarKind::Sint, true) => Some(ConvertOp::FloatToSint),
                    (ScalarKind::Float, ScalarKind::Uint, true) => Some(ConvertOp::FloatToUint),
                    (ScalarKind::Sint, ScalarKind::Float, true) => Some(ConvertOp::SintToFloat),
                    (ScalarKind::Uint, ScalarKind::Float, true) => Some(ConvertOp::UintToFloat),
                    (ScalarKind::Float, ScalarKind::Bool, true) => Some(ConvertOp::FloatToBool),
                    (ScalarKind::Sint | ScalarKind::Uint, ScalarKind::Bool, true) => {
                        Some(ConvertOp::IntToBool)
                    }
                    (ScalarKind::Bool, ScalarKind::Float, true) => Some(ConvertOp::BoolToFloat),
                    (ScalarKind::Bool, ScalarKind::Sint | ScalarKind::Uint, true) => {
                        Some(ConvertOp::BoolToInt)
                    }
                    (ScalarKind::Float, ScalarKind::Sint | ScalarKind::Uint, false) => {
                        Some(ConvertOp::FloatBitsToInt)
                    }
                    (ScalarKind::Sint | ScalarKind::Uint, ScalarKind::Float, false) => {
                        Some(ConvertOp::IntBitsToFloat)
                    }
                    _ => refuse!("this conversion"),
                };
                match op {
                    // Same bits: `int(u)`, `uint(i)`, `float(f)`.
                    None => alias(self, frame, src, "conversion"),
                    Some(op) => {
                        let dst = self.alloc(n);
                        self.push(Op::Convert { op, dst, src, n });
                        value(self, frame, dst, "conversion")
                    }
                }
            }
            Expression::CallResult(_) => refuse!("a function result used before the call"),
            Expression::AtomicResult { .. } => refuse!("atomic operations"),
            Expression::WorkGroupUniformLoadResult { .. } => refuse!("workgroup memory"),
            Expression::ArrayLength(_) => refuse!("`.length()` of a runtime-sized array"),
            Expression::SubgroupBallotResult | Expression::SubgroupOperationResult { .. } => {
                refuse!("subgroup operations")
            }
            _ => refuse!("ray queries or cooperative matrices"),
        }
    }

    /// The type a pointer of type `inner` points to.
    fn pointee(&self, inner: &TypeInner) -> TypeInner {
        match *inner {
            TypeInner::Pointer { base, .. } => self.module.types[base].inner.clone(),
            TypeInner::ValuePointer { size: Some(size), scalar, .. } => {
                TypeInner::Vector { size, scalar }
            }
            TypeInner::ValuePointer { size: None, scalar, .. } => TypeInner::Scalar(scalar),
            ref other => other.clone(),
        }
    }

    /// For a dynamic index into `inner`: element count, slots per element, bytes per element
    /// in a uniform buffer.
    fn element_strides(&self, inner: &TypeInner) -> Option<(u32, u32, u32)> {
        match *inner {
            TypeInner::Vector { size, .. } => Some((size as u32, 1, 4)),
            TypeInner::Matrix { columns, rows, .. } => {
                Some((columns as u32, rows as u32, column_stride(rows)))
            }
            TypeInner::Array { base, size: ArraySize::Constant(count), stride } => {
                Some((count.get(), self.type_words(base), stride))
            }
            _ => None,
        }
    }

    /// For a constant index into `inner`: the slot offset and the uniform byte offset.
    fn member_offset(&self, inner: &TypeInner, index: u32) -> Option<(u32, u32)> {
        match *inner {
            TypeInner::Struct { ref members, .. } => {
                let member = members.get(index as usize)?;
                let words =
                    members[..index as usize].iter().map(|member| self.type_words(member.ty)).sum();
                Some((words, member.offset))
            }
            _ => {
                let (length, word_stride, byte_stride) = self.element_strides(inner)?;
                // naga's validator refuses a constant index past the end.
                let index = index.min(length.saturating_sub(1));
                Some((index * word_stride, index * byte_stride))
            }
        }
    }

    fn matrix_product(
        &self,
        op: BinaryOperator,
        left: &TypeInner,
        right: &TypeInner,
        dst: Slot,
        a: Slot,
        b: Slot,
    ) -> Option<Op> {
        if op != BinaryOperator::Multiply {
            return None;
        }
        match (left, right) {
            (
                &TypeInner::Matrix { columns, rows, .. },
                &TypeInner::Matrix { columns: right_columns, .. },
            ) => Some(Op::MatrixProduct {
                dst,
                a,
                b,
                rows: rows as u32,
                inner: columns as u32,
                columns: right_columns as u32,
            }),
            (&TypeInner::Matrix { columns, rows, .. }, &TypeInner::Vector { .. }) => {
                Some(Op::MatrixProduct {
                    dst,
                    a,
                    b,
                    rows: rows as u32,
                    inner: columns as u32,
                    columns: 1,
                })
            }
            (&TypeInner::Vector { .. }, &TypeInner::Matrix { columns, rows, .. }) => {
                Some(Op::VectorMatrixProduct {
                    dst,
                    vector: a,
                    matrix: b,
                    rows: rows as u32,
                    columns: columns as u32,
                })
            }
            _ => None,
        }
    }

    fn math(
        &self,
        fun: MathFunction,
        slots: &[Slot],
        arguments: &[TypeInner],
        result: &TypeInner,
        dst: Slot,
    ) -> Option<Op> {
        use MathFunction as M;
        let (n, kind) = self.numeric(&arguments[0]);
        let kind = kind?;
        let sizes: Vec<u32> = arguments.iter().map(|argument| self.numeric(argument).0).collect();
        let arg = |index: usize| slots.get(index).copied().unwrap_or(NO_SLOT);
        let result_n = self.numeric(result).0;
        let component = |op: MathOp| {
            let steps =
                [0, 1, 2].map(|index| u32::from(sizes.get(index).is_some_and(|&size| size > 1)));
            Op::Math { op, dst, args: [arg(0), arg(1), arg(2)], steps, extra: arg(3), n: result_n }
        };
        let float = kind == ScalarKind::Float;
        let by_kind = |float_op, sint_op, uint_op| match kind {
            ScalarKind::Float => Some(component(float_op)),
            ScalarKind::Sint => Some(component(sint_op)),
            ScalarKind::Uint => Some(component(uint_op)),
            _ => None,
        };
        let float_only = |op: MathOp| float.then(|| component(op));
        let integer_only = |op: MathOp| (!float).then(|| component(op));
        let matrix = |inner: &TypeInner| match *inner {
            TypeInner::Matrix { columns, rows, .. } => Some((columns as u32, rows as u32)),
            _ => None,
        };
        match fun {
            M::Abs if kind == ScalarKind::Uint => Some(Op::Copy { dst, src: arg(0), n }),
            M::Abs => by_kind(MathOp::FloatAbs, MathOp::SintAbs, MathOp::SintAbs),
            M::Min => by_kind(MathOp::FloatMin, MathOp::SintMin, MathOp::UintMin),
            M::Max => by_kind(MathOp::FloatMax, MathOp::SintMax, MathOp::UintMax),
            M::Clamp => by_kind(MathOp::FloatClamp, MathOp::SintClamp, MathOp::UintClamp),
            M::Saturate => float_only(MathOp::Saturate),
            M::Cos => float_only(MathOp::Cos),
            M::Cosh => float_only(MathOp::Cosh),
            M::Sin => float_only(MathOp::Sin),
            M::Sinh => float_only(MathOp::Sinh),
            M::Tan => float_only(MathOp::Tan),
            M::Tanh => float_only(MathOp::Tanh),
            M::Acos => float_only(MathOp::Acos),
            M::Asin => float_only(MathOp::Asin),
            M::Atan => float_only(MathOp::Atan),
            M::Atan2 => float_only(MathOp::Atan2),
            M::Asinh => float_only(MathOp::Asinh),
            M::Acosh => float_only(MathOp::Acosh),
            M::Atanh => float_only(MathOp::Atanh),
            M::Radians => float_only(MathOp::Radians),
            M::Degrees => float_only(MathOp::Degrees),
            M::Ceil => float_only(MathOp::Ceil),
            M::Floor => float_only(MathOp::Floor),
            M::Round => float_only(MathOp::Round),
            M::Fract => float_only(MathOp::Fract),
            M::Trunc => float_only(MathOp::Trunc),
            M::Exp => float_only(MathOp::Exp),
            M::Exp2 => float_only(MathOp::Exp2),
            M::Log => float_only(MathOp::Log),
            M::Log2 => float_only(MathOp::Log2),
            M::Pow => float_only(MathOp::Pow),
            M::Sign => match kind {
                ScalarKind::Float => Some(component(MathOp::FloatSign)),
                ScalarKind::Sint => Some(component(MathOp::SintSign)),
                _ => None,
            },
            M::Fma => float_only(MathOp::Fma),
            M::Mix => float_only(MathOp::Mix),
            M::Step => float_only(MathOp::Step),
            M::SmoothStep => float_only(MathOp::SmoothStep),
            M::Sqrt => float_only(MathOp::Sqrt),
            M::InverseSqrt => float_only(MathOp::InverseSqrt),
            M::QuantizeToF16 => float_only(MathOp::QuantizeToF16),
            M::Ldexp => float_only(MathOp::Ldexp),
            M::CountOneBits => integer_only(MathOp::CountOneBits),
            M::ReverseBits => integer_only(MathOp::ReverseBits),
            M::CountTrailingZeros => integer_only(MathOp::CountTrailingZeros),
            M::CountLeadingZeros => integer_only(MathOp::CountLeadingZeros),
            M::FirstTrailingBit => integer_only(MathOp::FirstTrailingBit),
            M::FirstLeadingBit => match kind {
                ScalarKind::Sint => Some(component(MathOp::SintFirstLeadingBit)),
                ScalarKind::Uint => Some(component(MathOp::UintFirstLeadingBit)),
                _ => None,
            },
            M::ExtractBits => match kind {
                ScalarKind::Sint => Some(component(MathOp::SintExtractBits)),
                ScalarKind::Uint => Some(component(MathOp::UintExtractBits)),
                _ => None,
            },
            M::InsertBits => integer_only(MathOp::InsertBits),
            M::Dot if matches!(kind, ScalarKind::Float | ScalarKind::Sint | ScalarKind::Uint) => {
                Some(Op::Dot { dst, a: arg(0), b: arg(1), n, float })
            }
            M::Length if float => Some(Op::Length { dst, src: arg(0), n }),
            M::Distance if float => Some(Op::Distance { dst, a: arg(0), b: arg(1), n }),
            M::Normalize if float => Some(Op::Normalize { dst, src: arg(0), n }),
            M::Cross if float => Some(Op::Cross { dst, a: arg(0), b: arg(1) }),
            M::FaceForward if float => Some(Op::FaceForward {
                dst,
                normal: arg(0),
                incident: arg(1),
                reference: arg(2),
                n,
            }),
            M::Reflect if float => Some(Op::Reflect { dst, incident: arg(0), normal: arg(1), n }),
            M::Refract if float => {
                Some(Op::Refract { dst, incident: arg(0), normal: arg(1), eta: arg(2), n })
            }
            M::Outer if float => {
                Some(Op::Outer { dst, a: arg(0), b: arg(1), rows: n, columns: sizes[1] })
            }
            M::Transpose => {
                let (columns, rows) = matrix(&arguments[0])?;
                Some(Op::Transpose { dst, src: arg(0), columns, rows })
            }
            M::Determinant if float => {
                let (size, _) = matrix(&arguments[0])?;
                Some(Op::Determinant { dst, src: arg(0), size })
            }
            M::Inverse if float => {
                let (size, _) = matrix(&arguments[0])?;
                Some(Op::Inverse { dst, src: arg(0), size })
            }
            M::Modf if float => Some(Op::Modf { dst, src: arg(0), n }),
            M::Frexp if float => Some(Op::Frexp { dst, src: arg(0), n }),
            _ => None,
        }
    }

    // ---- statements ----

    fn function_body(&mut self, frame: &mut Frame<'a>) -> Flow {
        let function = frame.function;
        // Locals start from their initializer, or zero, every time the function is entered.
        for (_, local) in function.local_variables.iter() {
            let words = self.type_words(local.ty);
            let slot = self.alloc(words);
            frame.locals.push(slot);
            match local.init {
                Some(init) => {
                    // naga requires a constant here, though its GLSL front end may also emit
                    // it later in the body: evaluate it once, in the prologue.
                    let value = self.in_prologue(|lowerer| lowerer.value(frame, init))?;
                    self.push(Op::Copy { dst: slot, src: value, n: words });
                }
                None => {
                    self.push(Op::Zero { dst: slot, n: words });
                }
            }
        }
        self.block(frame, &function.body)?;
        // Returns jump here, past the end of the inlined body.
        if !frame.returns.is_empty() {
            let returns = std::mem::take(&mut frame.returns);
            let target = self.here();
            self.patch(&returns, target);
            self.start_block();
        }
        Ok(())
    }

    fn block(&mut self, frame: &mut Frame<'a>, block: &'a naga::Block) -> Flow {
        for (statement, &span) in block.span_iter() {
            self.statement(frame, statement, span)?;
        }
        Ok(())
    }

    fn statement(&mut self, frame: &mut Frame<'a>, statement: &'a Statement, span: Span) -> Flow {
        let span = self.clean_span(span);
        match *statement {
            Statement::Emit(ref range) => {
                for handle in range.clone() {
                    self.emit(frame, handle)?;
                }
            }
            Statement::Block(ref block) => self.block(frame, block)?,
            Statement::If { condition, ref accept, ref reject } => {
                let condition = self.value(frame, condition)?;
                if accept.is_empty() {
                    let skip = self.push(Op::JumpIfTrue { condition, target: 0 });
                    self.start_block();
                    self.block(frame, reject)?;
                    let end = self.here();
                    self.patch(&[skip], end);
                    self.start_block();
                } else {
                    let to_reject = self.push(Op::JumpIfFalse { condition, target: 0 });
                    self.start_block();
                    self.block(frame, accept)?;
                    if reject.is_empty() {
                        let end = self.here();
                        self.patch(&[to_reject], end);
                        self.start_block();
                    } else {
                        let to_end = self.push(Op::Jump { target: 0 });
                        let reject_start = self.here();
                        self.patch(&[to_reject], reject_start);
                        self.start_block();
                        self.block(frame, reject)?;
                        let end = self.here();
                        self.patch(&[to_end], end);
                        self.start_block();
                    }
                }
            }
            Statement::Switch { selector, ref cases } => {
                let selector = self.value(frame, selector)?;
                let table = self.program.switches.len() as u32;
                self.program.switches.push(SwitchTable::default());
                self.push(Op::Switch { selector, table });
                frame.breakables.push(Breakable {
                    is_loop: false,
                    breaks: Vec::new(),
                    continues: Vec::new(),
                });
                let mut entries = Vec::new();
                let mut default = None;
                for case in cases {
                    let start = self.here();
                    self.start_block();
                    match case.value {
                        naga::SwitchValue::I32(value) => entries.push((value as u32, start)),
                        naga::SwitchValue::U32(value) => entries.push((value, start)),
                        naga::SwitchValue::Default => default = Some(start),
                    }
                    self.block(frame, &case.body)?;
                    if !case.fall_through {
                        let jump = self.push(Op::Jump { target: 0 });
                        frame.breakables.last_mut().expect("pushed above").breaks.push(jump);
                    }
                }
                let end = self.here();
                let breakable = frame.breakables.pop().expect("pushed above");
                self.patch(&breakable.breaks, end);
                // A `continue` inside the switch belongs to the enclosing loop.
                if let Some(outer) = frame.breakables.iter_mut().rev().find(|b| b.is_loop) {
                    outer.continues.extend(breakable.continues);
                }
                self.program.switches[table as usize] =
                    SwitchTable { cases: entries, default: default.unwrap_or(end) };
                self.start_block();
            }
            Statement::Loop { ref body, ref continuing, break_if } => {
                let outer_loop = self.loop_index;
                self.loop_index = self.program.loops.len() as u32;
                self.program.loops.push(LoopInfo { span });
                let head = self.here();
                self.start_block();
                frame.breakables.push(Breakable {
                    is_loop: true,
                    breaks: Vec::new(),
                    continues: Vec::new(),
                });
                self.block(frame, body)?;
                let continue_target = self.here();
                self.start_block();
                self.block(frame, continuing)?;
                let mut breakable = frame.breakables.pop().expect("pushed above");
                if let Some(condition) = break_if {
                    let condition = self.value(frame, condition)?;
                    let jump = self.push(Op::JumpIfTrue { condition, target: 0 });
                    breakable.breaks.push(jump);
                }
                // The jump back costs one, so that even an empty loop spends the budget.
                if let Op::Charge { cost, .. } = &mut self.program.ops[self.charge_at] {
                    *cost += 1;
                }
                self.push(Op::Jump { target: head });
                self.patch(&breakable.continues, continue_target);
                self.loop_index = outer_loop;
                let exit = self.here();
                self.patch(&breakable.breaks, exit);
                self.start_block();
                self.check_size(span)?;
            }
            Statement::Break => {
                let jump = self.push(Op::Jump { target: 0 });
                match frame.breakables.last_mut() {
                    Some(breakable) => breakable.breaks.push(jump),
                    None => return Err(unsupported("`break` outside a loop or switch", span)),
                }
            }
            Statement::Continue => {
                let jump = self.push(Op::Jump { target: 0 });
                match frame.breakables.iter_mut().rev().find(|breakable| breakable.is_loop) {
                    Some(breakable) => breakable.continues.push(jump),
                    None => return Err(unsupported("`continue` outside a loop", span)),
                }
            }
            Statement::Return { value } => {
                if let (Some(value), Some(result)) = (value, frame.result) {
                    let source = self.value(frame, value)?;
                    let words = self.inner_words(self.expression_inner(frame, value));
                    self.push(Op::Copy { dst: result, src: source, n: words });
                }
                if frame.is_entry {
                    self.push(Op::Finish);
                } else {
                    let jump = self.push(Op::Jump { target: 0 });
                    frame.returns.push(jump);
                }
            }
            Statement::Kill => {
                self.push(Op::Discard);
            }
            Statement::ControlBarrier(_) | Statement::MemoryBarrier(_) => {
                return Err(unsupported("`barrier()` and memory barriers", span));
            }
            Statement::Store { pointer, value } => {
                let place = self.pointer(frame, pointer)?;
                let source = self.value(frame, value)?;
                let words = self.inner_words(self.expression_inner(frame, value));
                match place.root {
                    Root::Words(base) if place.dynamic == NO_SLOT => {
                        self.push(Op::Copy { dst: base + place.offset, src: source, n: words });
                    }
                    Root::Words(base) => {
                        self.push(Op::StoreDynamic {
                            base: base + place.offset,
                            offset: place.dynamic,
                            src: source,
                            n: words,
                        });
                    }
                    Root::Uniform(_) => return Err(unsupported("a store to a uniform", span)),
                }
            }
            Statement::ImageStore { .. } => return Err(unsupported("`imageStore`", span)),
            Statement::Atomic { .. } | Statement::ImageAtomic { .. } => {
                return Err(unsupported("atomic operations", span));
            }
            Statement::WorkGroupUniformLoad { .. } => {
                return Err(unsupported("workgroup memory", span));
            }
            Statement::Call { function, ref arguments, result } => {
                let callee = &self.module.functions[function];
                let callee_info = &self.info[function];
                let mut bound = Vec::with_capacity(arguments.len());
                for &argument in arguments {
                    bound.push(match self.expression(frame, argument)? {
                        Lowered1::Value(slot) => Bound::Value(slot),
                        Lowered1::Pointer(place) => Bound::Pointer(place),
                        Lowered1::Pending => unreachable!("lowered above"),
                    });
                }
                let result_slot = callee.result.as_ref().map(|result| {
                    let words = self.type_words(result.ty);
                    self.alloc(words)
                });
                let mut callee_frame = Frame::new(callee, callee_info, bound, result_slot, false);
                self.function_body(&mut callee_frame)?;
                self.check_size(span)?;
                if let (Some(handle), Some(slot)) = (result, result_slot) {
                    frame.expressions[handle.index()] = Lowered1::Value(slot);
                    if let Some(point) = self.trace_point(frame, handle, slot, "call") {
                        self.pending_trace.push(point);
                    }
                }
            }
            Statement::RayQuery { .. } => return Err(unsupported("ray queries", span)),
            Statement::SubgroupBallot { .. }
            | Statement::SubgroupGather { .. }
            | Statement::SubgroupCollectiveOperation { .. } => {
                return Err(unsupported("subgroup operations", span));
            }
            _ => return Err(unsupported("this statement", span)),
        }
        Ok(())
    }
}

/// Is the expression a constant: lowered as one, or not lowered yet and not emitted, and not a
/// variable, argument or call result (so it will be lowered as a constant when first used)?
fn is_constant(frame: &Frame<'_>, handle: Handle<Expression>) -> bool {
    let index = handle.index();
    frame.constant[index]
        || (matches!(frame.expressions[index], Lowered1::Pending)
            && !frame.emitted[index]
            && !matches!(
                frame.function.expressions[handle],
                Expression::GlobalVariable(_)
                    | Expression::LocalVariable(_)
                    | Expression::FunctionArgument(_)
                    | Expression::CallResult(_)
            ))
}

/// For an expression that may be computed once when its operands are constants, the word its
/// trace step carries. Only rearrangements and exact conversions qualify: they read no memory,
/// call nothing, and cannot turn finite operands into a NaN or an infinity, so folding them
/// hides no [`super::NonFinite`] origin from the trace (naga's front end already folds the
/// constant arithmetic it can; what it leaves, such as `1.0 / 0.0`, runs as written).
fn folded_word(expression: &Expression) -> Option<&'static str> {
    match *expression {
        Expression::Compose { .. } | Expression::Splat { .. } => Some("constructor"),
        Expression::Swizzle { .. } => Some("swizzle"),
        Expression::Access { .. } => Some("index"),
        Expression::AccessIndex { .. } => Some("field"),
        Expression::Select { .. } => Some("select"),
        Expression::As { convert: Some(_), .. } => Some("conversion"),
        _ => None,
    }
}

/// The operands an expression reads, for spans derived from theirs.
fn operands(expression: &Expression) -> Vec<Handle<Expression>> {
    match *expression {
        Expression::Compose { ref components, .. } => components.clone(),
        Expression::Access { base, index } => vec![base, index],
        Expression::AccessIndex { base, .. } => vec![base],
        Expression::Splat { value, .. } => vec![value],
        Expression::Swizzle { vector, .. } => vec![vector],
        Expression::Load { pointer } => vec![pointer],
        Expression::Unary { expr, .. } => vec![expr],
        Expression::Binary { left, right, .. } => vec![left, right],
        Expression::Select { condition, accept, reject } => vec![condition, accept, reject],
        Expression::Relational { argument, .. } => vec![argument],
        Expression::Math { arg, arg1, arg2, arg3, .. } => {
            [Some(arg), arg1, arg2, arg3].into_iter().flatten().collect()
        }
        Expression::As { expr, .. } => vec![expr],
        Expression::Derivative { expr, .. } => vec![expr],
        Expression::ImageSample { image, sampler, coordinate, .. } => {
            vec![image, sampler, coordinate]
        }
        Expression::ImageLoad { image, coordinate, .. } => vec![image, coordinate],
        _ => Vec::new(),
    }
}

/// Widens a span naga made too narrow, using the adapted text: a field or index selection
/// (`.x`, `[i]`) takes in what it selects from (`light_att.x`, `lights[k].k`), and a span
/// derived from a built-in call's arguments (`L, N`) takes in the call (`dot(L, N)`).
fn widen(text: &str, span: Span, call: bool) -> Span {
    let Some(range) = span.to_range() else { return span };
    if range.end > text.len()
        || !text.is_char_boundary(range.start)
        || !text.is_char_boundary(range.end)
    {
        return span;
    }
    let bytes = text.as_bytes();
    let mut start = range.start;
    let mut end = range.end;
    let is_name = |byte: u8| byte.is_ascii_alphanumeric() || byte == b'_';
    if call {
        // `name ( args )`: only when both the opening name and the closing parenthesis are there.
        let mut before = start;
        while before > 0 && bytes[before - 1].is_ascii_whitespace() {
            before -= 1;
        }
        let mut after = end;
        while after < bytes.len() && bytes[after].is_ascii_whitespace() {
            after += 1;
        }
        if before > 0 && bytes[before - 1] == b'(' && after < bytes.len() && bytes[after] == b')' {
            let mut name_end = before - 1;
            while name_end > 0 && bytes[name_end - 1].is_ascii_whitespace() {
                name_end -= 1;
            }
            let mut name_start = name_end;
            while name_start > 0 && is_name(bytes[name_start - 1]) {
                name_start -= 1;
            }
            if name_start < name_end {
                start = name_start;
                end = after + 1;
            }
        }
    }
    // A selection: walk back over `name`, `name[...]`, `f(...)` and further selections.
    if matches!(bytes.get(start), Some(b'.') | Some(b'[')) {
        let mut position = start;
        loop {
            if position > 0 && is_name(bytes[position - 1]) {
                while position > 0 && is_name(bytes[position - 1]) {
                    position -= 1;
                }
            } else if position > 0 && matches!(bytes[position - 1], b']' | b')') {
                let (close, open) =
                    if bytes[position - 1] == b']' { (b']', b'[') } else { (b')', b'(') };
                let mut depth = 0;
                let mut index = position;
                while index > 0 {
                    index -= 1;
                    if bytes[index] == close {
                        depth += 1;
                    } else if bytes[index] == open {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                }
                if depth != 0 {
                    break;
                }
                position = index;
                continue;
            } else {
                break;
            }
            if position > 0 && bytes[position - 1] == b'.' {
                position -= 1;
                continue;
            }
            break;
        }
        start = position;
    }
    Span::new(start as u32, end as u32)
}

fn word_kind(kind: ScalarKind) -> WordKind {
    match kind {
        ScalarKind::Float | ScalarKind::AbstractFloat => WordKind::Float,
        ScalarKind::Sint | ScalarKind::AbstractInt => WordKind::Sint,
        ScalarKind::Uint => WordKind::Uint,
        ScalarKind::Bool => WordKind::Bool,
    }
}

fn value_kind(kind: ScalarKind) -> Option<ValueKind> {
    match kind {
        ScalarKind::Float => Some(ValueKind::Float),
        ScalarKind::Sint => Some(ValueKind::Sint),
        ScalarKind::Uint => Some(ValueKind::Uint),
        ScalarKind::Bool => Some(ValueKind::Bool),
        _ => None,
    }
}

/// Bytes between the columns of a matrix in a uniform buffer, as naga lays it out: 8 for
/// two-row columns, 16 otherwise.
fn column_stride(rows: naga::VectorSize) -> u32 {
    if rows == naga::VectorSize::Bi { 8 } else { 16 }
}

fn built_in(builtin: naga::BuiltIn) -> Result<BuiltIn, ExecError> {
    use naga::BuiltIn as B;
    Ok(match builtin {
        B::Position { .. } => BuiltIn::Position,
        B::VertexIndex => BuiltIn::VertexIndex,
        B::InstanceIndex => BuiltIn::InstanceIndex,
        B::FrontFacing => BuiltIn::FrontFacing,
        B::FragDepth => BuiltIn::FragDepth,
        B::PointSize => BuiltIn::PointSize,
        B::PointCoord => BuiltIn::PointCoord,
        B::SampleIndex => BuiltIn::SampleIndex,
        B::SampleMask => BuiltIn::SampleMask,
        B::PrimitiveIndex => BuiltIn::PrimitiveIndex,
        other => {
            return Err(unsupported(format!("the built-in variable {other:?}"), Span::UNDEFINED));
        }
    })
}

fn binary_op(op: BinaryOperator, kind: ScalarKind) -> Option<BinaryOp> {
    use BinaryOperator as B;
    use ScalarKind as K;
    Some(match (op, kind) {
        (B::Add, K::Float) => BinaryOp::FloatAdd,
        (B::Subtract, K::Float) => BinaryOp::FloatSubtract,
        (B::Multiply, K::Float) => BinaryOp::FloatMultiply,
        (B::Divide, K::Float) => BinaryOp::FloatDivide,
        (B::Modulo, K::Float) => BinaryOp::FloatModulo,
        (B::Add, K::Sint | K::Uint) => BinaryOp::IntAdd,
        (B::Subtract, K::Sint | K::Uint) => BinaryOp::IntSubtract,
        (B::Multiply, K::Sint | K::Uint) => BinaryOp::IntMultiply,
        (B::Divide, K::Sint) => BinaryOp::SintDivide,
        (B::Divide, K::Uint) => BinaryOp::UintDivide,
        (B::Modulo, K::Sint) => BinaryOp::SintModulo,
        (B::Modulo, K::Uint) => BinaryOp::UintModulo,
        (B::Equal, K::Float) => BinaryOp::FloatEqual,
        (B::NotEqual, K::Float) => BinaryOp::FloatNotEqual,
        (B::Less, K::Float) => BinaryOp::FloatLess,
        (B::LessEqual, K::Float) => BinaryOp::FloatLessEqual,
        (B::Greater, K::Float) => BinaryOp::FloatGreater,
        (B::GreaterEqual, K::Float) => BinaryOp::FloatGreaterEqual,
        (B::Equal, K::Sint | K::Uint | K::Bool) => BinaryOp::IntEqual,
        (B::NotEqual, K::Sint | K::Uint | K::Bool) => BinaryOp::IntNotEqual,
        (B::Less, K::Sint) => BinaryOp::SintLess,
        (B::LessEqual, K::Sint) => BinaryOp::SintLessEqual,
        (B::Greater, K::Sint) => BinaryOp::SintGreater,
        (B::GreaterEqual, K::Sint) => BinaryOp::SintGreaterEqual,
        (B::Less, K::Uint) => BinaryOp::UintLess,
        (B::LessEqual, K::Uint) => BinaryOp::UintLessEqual,
        (B::Greater, K::Uint) => BinaryOp::UintGreater,
        (B::GreaterEqual, K::Uint) => BinaryOp::UintGreaterEqual,
        (B::And | B::LogicalAnd, K::Sint | K::Uint | K::Bool) => BinaryOp::And,
        (B::InclusiveOr | B::LogicalOr, K::Sint | K::Uint | K::Bool) => BinaryOp::Or,
        (B::ExclusiveOr, K::Sint | K::Uint | K::Bool) => BinaryOp::Xor,
        (B::ShiftLeft, K::Sint | K::Uint) => BinaryOp::ShiftLeft,
        (B::ShiftRight, K::Sint) => BinaryOp::SintShiftRight,
        (B::ShiftRight, K::Uint) => BinaryOp::UintShiftRight,
        _ => return None,
    })
}

fn binary_word(op: BinaryOperator) -> &'static str {
    use BinaryOperator as B;
    match op {
        B::Add => "+",
        B::Subtract => "-",
        B::Multiply => "*",
        B::Divide => "/",
        B::Modulo => "%",
        B::Equal => "==",
        B::NotEqual => "!=",
        B::Less => "<",
        B::LessEqual => "<=",
        B::Greater => ">",
        B::GreaterEqual => ">=",
        B::And => "&",
        B::ExclusiveOr => "^",
        B::InclusiveOr => "|",
        B::LogicalAnd => "&&",
        B::LogicalOr => "||",
        B::ShiftLeft => "<<",
        B::ShiftRight => ">>",
    }
}

fn unary_word(op: UnaryOp) -> &'static str {
    match op {
        UnaryOp::FloatNegate | UnaryOp::IntNegate => "-",
        UnaryOp::LogicalNot => "!",
        UnaryOp::BitwiseNot => "~",
    }
}

/// The GLSL name of a naga built-in function.
pub(crate) fn math_word(fun: MathFunction) -> &'static str {
    use MathFunction as M;
    match fun {
        M::Abs => "abs",
        M::Min => "min",
        M::Max => "max",
        M::Clamp => "clamp",
        M::Saturate => "saturate",
        M::Cos => "cos",
        M::Cosh => "cosh",
        M::Sin => "sin",
        M::Sinh => "sinh",
        M::Tan => "tan",
        M::Tanh => "tanh",
        M::Acos => "acos",
        M::Asin => "asin",
        M::Atan => "atan",
        M::Atan2 => "atan",
        M::Asinh => "asinh",
        M::Acosh => "acosh",
        M::Atanh => "atanh",
        M::Radians => "radians",
        M::Degrees => "degrees",
        M::Ceil => "ceil",
        M::Floor => "floor",
        M::Round => "round",
        M::Fract => "fract",
        M::Trunc => "trunc",
        M::Modf => "modf",
        M::Frexp => "frexp",
        M::Ldexp => "ldexp",
        M::Exp => "exp",
        M::Exp2 => "exp2",
        M::Log => "log",
        M::Log2 => "log2",
        M::Pow => "pow",
        M::Dot => "dot",
        M::Outer => "outerProduct",
        M::Cross => "cross",
        M::Distance => "distance",
        M::Length => "length",
        M::Normalize => "normalize",
        M::FaceForward => "faceforward",
        M::Reflect => "reflect",
        M::Refract => "refract",
        M::Sign => "sign",
        M::Fma => "fma",
        M::Mix => "mix",
        M::Step => "step",
        M::SmoothStep => "smoothstep",
        M::Sqrt => "sqrt",
        M::InverseSqrt => "inversesqrt",
        M::Inverse => "inverse",
        M::Transpose => "transpose",
        M::Determinant => "determinant",
        M::QuantizeToF16 => "quantizeToF16",
        M::CountTrailingZeros => "countTrailingZeros",
        M::CountLeadingZeros => "countLeadingZeros",
        M::CountOneBits => "bitCount",
        M::ReverseBits => "bitfieldReverse",
        M::ExtractBits => "bitfieldExtract",
        M::InsertBits => "bitfieldInsert",
        M::FirstTrailingBit => "findLSB",
        M::FirstLeadingBit => "findMSB",
        M::Pack4x8snorm => "packSnorm4x8",
        M::Pack4x8unorm => "packUnorm4x8",
        M::Pack2x16snorm => "packSnorm2x16",
        M::Pack2x16unorm => "packUnorm2x16",
        M::Pack2x16float => "packHalf2x16",
        M::Unpack4x8snorm => "unpackSnorm4x8",
        M::Unpack4x8unorm => "unpackUnorm4x8",
        M::Unpack2x16snorm => "unpackSnorm2x16",
        M::Unpack2x16unorm => "unpackUnorm2x16",
        M::Unpack2x16float => "unpackHalf2x16",
        _ => "a packing function",
    }
}

fn expression_word(expression: &Expression) -> &'static str {
    match expression {
        Expression::Binary { .. } => "an operator",
        Expression::Math { .. } => "a built-in call",
        Expression::As { .. } => "a conversion",
        Expression::Access { .. } | Expression::AccessIndex { .. } => "an index",
        Expression::Swizzle { .. } => "a swizzle",
        _ => "this expression",
    }
}

/// The GLSL name of a type: `vec3`, `mat4`, `float[3]`, a struct's own name.
pub(crate) fn glsl_type_name(module: &naga::Module, inner: &TypeInner) -> String {
    let prefix = |kind: ScalarKind| match kind {
        ScalarKind::Sint | ScalarKind::AbstractInt => "i",
        ScalarKind::Uint => "u",
        ScalarKind::Bool => "b",
        _ => "",
    };
    match *inner {
        TypeInner::Scalar(scalar) => match scalar.kind {
            ScalarKind::Sint | ScalarKind::AbstractInt => "int".into(),
            ScalarKind::Uint => "uint".into(),
            ScalarKind::Bool => "bool".into(),
            _ => "float".into(),
        },
        TypeInner::Vector { size, scalar } => format!("{}vec{}", prefix(scalar.kind), size as u8),
        TypeInner::Matrix { columns, rows, .. } if columns == rows => {
            format!("mat{}", columns as u8)
        }
        TypeInner::Matrix { columns, rows, .. } => format!("mat{}x{}", columns as u8, rows as u8),
        TypeInner::Array { base, size: ArraySize::Constant(count), .. } => {
            format!("{}[{count}]", glsl_type_name(module, &module.types[base].inner))
        }
        TypeInner::Struct { .. } => module
            .types
            .iter()
            .find(|(_, ty)| ty.inner == *inner)
            .and_then(|(_, ty)| ty.name.clone())
            .unwrap_or_else(|| "struct".into()),
        _ => "value".into(),
    }
}

/// Removes the operations that do nothing, a jump to the next operation and a straight-line
/// run that charges nothing, pointing every jump at the operation that followed the removed
/// ones; their trace points move to that operation, which runs at the same moment.
fn compact(program: &mut Program) {
    let count = program.ops.len();
    let removable = |index: usize, op: &Op| match *op {
        Op::Jump { target } => target as usize == index + 1,
        Op::Charge { cost, .. } => cost == 0,
        _ => false,
    };
    let keep: Vec<bool> = program.ops.iter().enumerate().map(|(i, op)| !removable(i, op)).collect();
    // new_index[i]: where operation i (or, if it goes, the next one kept) ends up.
    let mut new_index = Vec::with_capacity(count + 1);
    let mut kept = 0u32;
    for &keeps in &keep {
        new_index.push(kept);
        kept += u32::from(keeps);
    }
    new_index.push(kept);
    let mut ops = Vec::with_capacity(kept as usize);
    let mut ranges = Vec::with_capacity(kept as usize);
    let mut own = Vec::with_capacity(kept as usize);
    let mut carried: Option<u32> = None;
    for (index, &keeps) in keep.iter().enumerate() {
        let (start, end) = program.trace_ranges[index];
        if !keeps {
            carried.get_or_insert(start);
            continue;
        }
        let mut op = program.ops[index];
        match &mut op {
            Op::Jump { target }
            | Op::JumpIfFalse { target, .. }
            | Op::JumpIfTrue { target, .. } => {
                *target = new_index[*target as usize];
            }
            _ => {}
        }
        ops.push(op);
        ranges.push((carried.take().unwrap_or(start), end));
        own.push(program.own_points[index]);
    }
    for table in &mut program.switches {
        for (_, target) in &mut table.cases {
            *target = new_index[*target as usize];
        }
        table.default = new_index[table.default as usize];
    }
    program.ops = ops;
    program.trace_ranges = ranges;
    program.own_points = own;
}
