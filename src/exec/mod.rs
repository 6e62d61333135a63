//! Running a student's shader on the CPU: an interpreter of validated naga IR, one entry point
//! (vertex or fragment) at a time, in `f32` as the GPU computes or in `f64` with every float
//! widened, with an operation budget per invocation and a trace mode.
//!
//! ```no_run
//! use shadegrade::exec::{EntryPoint, Resources, RunOptions, Value};
//! # let submission = shadegrade::intake::load("submissions/kim_reference.c".as_ref()).unwrap();
//! # let program = shadegrade::glsl::compile_program(&submission, 0, 1);
//! # let uniforms = std::collections::BTreeMap::new();
//! let entry = EntryPoint::for_stage(&program.vertex)?;
//! let packed = shadegrade::render::pack_uniforms(&program, &uniforms).unwrap();
//! let resources = Resources::from_uniform_buffers(&packed.buffers);
//! let mut invocation = entry.invocation::<f32>(&resources, &RunOptions::default())?;
//! let position = Value::vec(&[0.0, 1.0, 0.0, 1.0]);
//! let normal = Value::vec(&[0.0, 0.0, -1.0, 0.0]);
//! let outputs = invocation.run(&[position, normal])?;
//! println!("{:?}", outputs.position());
//! # Ok::<(), shadegrade::exec::ExecError>(())
//! ```
//!
//! # Translate once, run many
//!
//! [`EntryPoint::new`] lowers the entry point and every function it calls into one flat list of
//! operations over numbered register slots (`program.rs`): functions are inlined, types and
//! layouts resolved, pointers turned into slots and offsets, constants computed once, and the
//! work at the start that depends only on uniforms and constants done once per invocation's
//! set-up instead of in every run (`hoist.rs`; a trace still computes and records it). Anything
//! the interpreter does not model is refused there, as [`ExecError::Unsupported`] naming the
//! construct in GLSL's words with its span. An [`Invocation`] binds the uniform buffers and owns
//! the registers, so running it allocates nothing (`run.rs`).
//!
//! # Precision
//!
//! [`Float`] is `f32` or `f64`. In `f32` every operation rounds to f32 as the GPU does, NaN and
//! Inf propagate, and subnormal operands and results of arithmetic are flushed to zero (sign
//! kept), as llvmpipe runs with x86's FTZ and DAZ (a copy, a select, negation and `abs` keep a
//! subnormal, as those are bit operations there). In `f64` literals, uniforms and inputs are the same f32 values widened
//! exactly and everything after is f64 (no flushing), for stability analysis. Transcendental
//! functions are the pure-Rust `libm` crate's, so results are the same bits on every OS.
//!
//! # What is supported
//!
//! Scalars (`float`, `int`, `uint`, `bool`), vectors, matrices (column-major), structs, arrays,
//! local variables, private globals with initializers, uniform blocks (std140, read from the
//! same bytes `render::pack_uniforms` gives the GPU), pointers into locals and globals through
//! any chain of fields and indices, function calls with `in`, `out` and `inout` parameters,
//! `if`, `switch` (fall-through included), loops with `break`, `continue` and `continuing`,
//! `?:`, `return`, `discard`. Built-in variables: `gl_Position`, `gl_FragCoord`,
//! `gl_VertexID`, `gl_InstanceID`, `gl_FrontFacing`, `gl_FragDepth`, `gl_PointSize`,
//! `gl_PointCoord`, `gl_SampleID`, `gl_SampleMask`, `gl_PrimitiveID`.
//!
//! Operators follow naga's SPIR-V backend and llvmpipe (see `run.rs`): `+ - *` on integers
//! wrap; `x / 0 == x` and `x % 0 == 0` for integers, `INT_MIN / -1 == INT_MIN`; shift amounts
//! are taken modulo 32; every float comparison with NaN is false, `!=` included; `bool(NaN)`
//! is true. `float(int)` rounds to nearest; `int(x)` and `uint(x)` clamp first, as naga does,
//! so `int(NaN) == INT_MIN`, `int(+Inf) == 2147483520`, `uint(NaN) == uint(-1.0) == 0`.
//!
//! Out-of-range indices behave as wgpu's bounds-check policy on Vulkan makes them (`lower.rs`):
//! into a vector, matrix, local or private array the index is clamped to the last element (a
//! negative `int` counts as a huge `uint`); into a uniform array it is not checked, the bytes at
//! that offset are read, and bytes past the buffer's end read as zero (lavapipe's robust
//! buffer access).
//!
//! Built-in functions, with what they give where GLSL leaves the result undefined (matching
//! llvmpipe, checked by `tests/exec.rs` against lavapipe):
//! - `abs`, `sign` (`sign(NaN) == 0`, `sign(-0.0) == +0`), `floor`, `ceil`, `trunc`, `round`
//!   and `roundEven` (both to nearest even), `fract` (`x - floor(x)`: `fract(±Inf)` is NaN),
//!   `mod` (naga writes it as `x - y * floor(x / y)`), `min` and `max` (a NaN argument gives
//!   the other one), `clamp` (`min(max(x, lo), hi)`: `clamp(NaN, lo, hi) == lo`), `saturate`,
//!   `mix` (`x * (1 - a) + y * a`), `step` (`x < edge ? 0 : 1`, so NaN gives 1),
//!   `smoothstep` (`edge0 == edge1` divides by zero: 0 at or below, 1 above; llvmpipe agrees
//!   for two equal values, but folds `smoothstep(e, e, x)` of one variable), `fma` (a rounded
//!   multiply then a rounded add, as llvmpipe lowers it);
//! - `sqrt` (NaN below zero), `inversesqrt` (`1 / sqrt(x)`: +Inf at +0, -Inf at -0, NaN
//!   below), `exp`, `exp2`, `log` and `log2` (`-Inf` at 0, NaN below), `pow` (`pow(0, y)` and
//!   `pow(NaN, y)` are 0 for every `y`, a negative base gives NaN, and so does every case where
//!   `y * log2(x)` is NaN: `pow(+Inf, 0)`, `pow(1, Inf)`, `pow(x, NaN)`), `ldexp` (a subnormal
//!   result is flushed, past the largest exponent it is Inf), and `frexp` and `modf`, which
//!   naga's GLSL front end does not parse (so `tests/exec.rs` checks them through WGSL, not
//!   against lavapipe): `modf` is `x - trunc(x)` and `trunc(x)` (a NaN part for ±Inf),
//!   `frexp` is libm's (±Inf and NaN come back with exponent 0);
//! - `sin`, `cos`, `tan`, `asin`, `acos` (NaN outside [-1, 1]), `atan(x)` (`atan(NaN)` is 0),
//!   `atan(y, x)` (built as NIR builds it around libm's `atan`: `atan(±0, ±0)` is ±3π/4 by the
//!   sign of `y`, `atan(NaN, x)` is 0 for `x > 0` and π/2 otherwise, `atan(y, NaN)` is 0),
//!   `sinh`, `cosh`, `tanh`, `asinh`, `acosh`, `atanh`, `radians`, `degrees`;
//! - `length` (`sqrt(dot(v, v))`: overflows to Inf above about 1.8e19 per component),
//!   `distance`, `dot` (summed left to right), `normalize` (`v / sqrt(dot(v, v))`, as llvmpipe
//!   computes it: `normalize(vec3(0))` is NaN in every component, a vector longer than about
//!   1.8e19 gives zeros), `cross`, `reflect`, `refract`, `faceforward`;
//! - matrix products (each component summed from the last column to the first, as Mesa builds
//!   them), `outerProduct`, `transpose`,
//!   `determinant`, `inverse` (the adjugate times `1 / determinant`: a singular matrix gives
//!   Inf and NaN);
//! - `all`, `any`, `not`, `isnan`, `isinf`, the component-wise comparisons (`lessThan`, ...);
//! - `floatBitsToInt`, `floatBitsToUint`, `intBitsToFloat`, `uintBitsToFloat` (the f32 bits;
//!   in f64 mode through f32);
//! - `bitCount`, `bitfieldReverse`, `bitfieldExtract`, `bitfieldInsert` (offset and count
//!   clamped as naga does), `findLSB`, `findMSB` (-1 for no bit).
//!
//! Refused with [`ExecError::Unsupported`]: textures and samplers, image loads and stores,
//! derivatives (`dFdx`, `dFdy`, `fwidth`), atomics, barriers, shared memory, storage buffers,
//! subgroup operations, `double`, the packing functions, and any built-in not listed above.
//!
//! # Budget
//!
//! Every invocation may spend [`RunOptions::budget`] operations (default 1 000 000): one per
//! computation, comparison, built-in call or branch, and one per jump back to a loop's start;
//! loads, stores and copies are free. The count is the same on every machine. Past the budget
//! the invocation stops with [`ExecError::Budget`] and the span of the innermost loop running,
//! so a grader can say "the loop on line N does not end". A simple loop costs about six per
//! iteration, so 100 000 honest iterations fit.
//!
//! # Trace
//!
//! [`Invocation::trace`] runs one invocation and records the value of every evaluated
//! expression that has a span in the student's source (sub-expressions such as `dot(L, N)`
//! too), in evaluation order, and the first operation that produced a NaN or an infinity from
//! finite operands ([`NonFinite`]). [`locate`] maps a span to the student's file and line.
//! Entry points made with [`EntryPoint::for_stage`] widen naga's spans where they are too
//! narrow (built-in calls, field selections) and drop those in text the rewrite added.
//!
//! Tests: `tests/exec.rs` (operations one by one with their extremes, whole programs, the
//! budget, the trace, the corpus, and a property test against the GPU backend).

mod float;
mod hoist;
mod lower;
mod program;
mod run;
mod trace;

use std::fmt;
use std::marker::PhantomData;
use std::ops::Range;
use std::path::PathBuf;

pub use float::Float;
pub use trace::{NonFinite, Scalar, Trace, TraceStep};

use program::{Literal, Program, WordKind};
use run::{Exit, Observer, Silent};

use crate::glsl::CompiledStage;
use crate::intake::{Stage, Submission};

/// A span of the adapted GLSL text naga parsed (byte offsets), as naga's IR carries them.
pub type Span = naga::Span;

/// Why an entry point cannot be translated or an invocation cannot finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExecError {
    /// The shader uses something the interpreter does not model; `construct` says what in
    /// GLSL's words, `span` where (undefined when it has no place in the source).
    #[error("the CPU interpreter does not support {construct}")]
    Unsupported { construct: String, span: Span },
    /// The invocation spent its operation budget: `span` is the innermost loop that was
    /// running (or the entry point's body when none was).
    #[error("the shader did not finish within {budget} operations (a loop that does not end?)")]
    Budget { budget: u64, span: Span },
    /// The module has no entry point of the stage asked for.
    #[error("the module has no {stage} entry point")]
    NoEntryPoint { stage: &'static str },
    /// The stage did not compile, so there is no IR to run.
    #[error("the shader did not compile, so it cannot be run")]
    NotCompiled,
    /// Inlining every call made the program larger than the interpreter takes.
    #[error("the shader is too large to run on the CPU ({operations} operations once inlined)")]
    TooLarge { operations: usize, span: Span },
    /// The shader reads a uniform buffer the resources do not provide.
    #[error("no uniform buffer at group {group}, binding {binding}")]
    MissingBuffer { group: u32, binding: u32 },
    /// The inputs do not match [`EntryPoint::inputs`].
    #[error("wrong inputs: {message}")]
    Inputs { message: String },
}

impl ExecError {
    /// The span of the construct or loop the error is about, when it has one.
    pub fn span(&self) -> Option<Span> {
        match self {
            ExecError::Unsupported { span, .. }
            | ExecError::Budget { span, .. }
            | ExecError::TooLarge { span, .. } => span.is_defined().then_some(*span),
            _ => None,
        }
    }
}

/// The scalar kind of an input or output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ValueKind {
    Float,
    Sint,
    Uint,
    Bool,
}

/// A shader built-in variable an entry point reads or writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BuiltIn {
    /// `gl_Position` (vertex output) or `gl_FragCoord` (fragment input).
    Position,
    /// `gl_VertexID`.
    VertexIndex,
    /// `gl_InstanceID`.
    InstanceIndex,
    /// `gl_FrontFacing`.
    FrontFacing,
    /// `gl_FragDepth`.
    FragDepth,
    /// `gl_PointSize`.
    PointSize,
    /// `gl_PointCoord`.
    PointCoord,
    /// `gl_SampleID`.
    SampleIndex,
    /// `gl_SampleMask`.
    SampleMask,
    /// `gl_PrimitiveID`.
    PrimitiveIndex,
}

/// Where an input comes from or an output goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Binding {
    /// `layout(location = N)`: an attribute, a varying or a fragment output.
    Location(u32),
    BuiltIn(BuiltIn),
}

/// How a varying is interpolated (`flat`, `noperspective`, or the default).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interpolation {
    Perspective,
    Linear,
    Flat,
}

/// One input or output of an entry point.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Interface {
    /// The name in the adapted shader (the student's, or the rewrite's: `sg_Color` and
    /// `sg_FloatColor` are the fragment colour at `glsl::adapt::COLOR_LOCATION` (0) and
    /// `glsl::adapt::FLOAT_COLOR_LOCATION` (2); location 1, the coverage, is added by `render`
    /// to the module it draws, not to the compiled program `for_stage` takes).
    pub name: Option<String>,
    pub binding: Binding,
    pub kind: ValueKind,
    /// Components: 1 for a scalar, 2 to 4 for a vector.
    pub size: u32,
    pub interpolation: Option<Interpolation>,
}

/// An input or output value: a scalar or a vector of up to four components, held as f64 (every
/// f32, i32, u32 and bool is exact in an f64).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value {
    kind: ValueKind,
    size: u8,
    components: [f64; 4],
}

impl Value {
    fn new(kind: ValueKind, components: &[f64]) -> Value {
        assert!(
            (1..=4).contains(&components.len()),
            "a value has 1 to 4 components, not {}",
            components.len()
        );
        let mut all = [0.0; 4];
        all[..components.len()].copy_from_slice(components);
        Value { kind, size: components.len() as u8, components: all }
    }
    pub fn float(x: f64) -> Value {
        Value::new(ValueKind::Float, &[x])
    }
    /// A float vector (1 to 4 components).
    pub fn vec(components: &[f64]) -> Value {
        Value::new(ValueKind::Float, components)
    }
    pub fn int(x: i32) -> Value {
        Value::new(ValueKind::Sint, &[f64::from(x)])
    }
    pub fn uint(x: u32) -> Value {
        Value::new(ValueKind::Uint, &[f64::from(x)])
    }
    pub fn bool(x: bool) -> Value {
        Value::new(ValueKind::Bool, &[if x { 1.0 } else { 0.0 }])
    }
    /// A zero of an interface's type.
    pub fn zero(interface: &Interface) -> Value {
        Value::new(interface.kind, &[0.0; 4][..interface.size as usize])
    }
    pub fn kind(&self) -> ValueKind {
        self.kind
    }
    pub fn components(&self) -> &[f64] {
        &self.components[..self.size as usize]
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.components().iter().map(f64::to_string).collect();
        if parts.len() == 1 {
            write!(f, "{}", parts[0])
        } else {
            write!(f, "({})", parts.join(", "))
        }
    }
}

/// The uniform buffers an invocation reads, as std140 bytes by (group, binding).
#[derive(Debug, Clone, Default)]
pub struct Resources<'a> {
    buffers: Vec<(u32, u32, &'a [u8])>,
}

impl<'a> Resources<'a> {
    pub fn new() -> Resources<'a> {
        Resources::default()
    }
    /// Adds (or replaces) the buffer at `group`, `binding`.
    pub fn with_uniform_buffer(mut self, group: u32, binding: u32, bytes: &'a [u8]) -> Self {
        self.buffers.retain(|&(g, b, _)| (g, b) != (group, binding));
        self.buffers.push((group, binding, bytes));
        self
    }
    /// The buffers [`crate::render::pack_uniforms`] made for the GPU (its
    /// [`UniformBuffers::buffers`](crate::render::UniformBuffers::buffers): binding and bytes,
    /// all in group 0), so the CPU reads exactly the bytes the GPU gets. It takes the list, not
    /// the struct, because `exec` comes before `render` in the data flow (ARCHITECTURE.md).
    pub fn from_uniform_buffers(buffers: &'a [(u32, Vec<u8>)]) -> Resources<'a> {
        let mut resources = Resources::new();
        for (binding, bytes) in buffers {
            resources = resources.with_uniform_buffer(0, *binding, bytes);
        }
        resources
    }
    fn get(&self, group: u32, binding: u32) -> Option<&'a [u8]> {
        self.buffers
            .iter()
            .find(|&&(g, b, _)| (g, b) == (group, binding))
            .map(|&(_, _, bytes)| bytes)
    }
}

/// How invocations run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunOptions {
    /// Operations one invocation may spend (see the module docs for what counts).
    pub budget: u64,
}

/// The default budget: large enough for any honest homework shader (100 000 iterations of a
/// simple loop), small enough to stop a loop that does not end in a few milliseconds.
pub const DEFAULT_BUDGET: u64 = 1_000_000;

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { budget: DEFAULT_BUDGET }
    }
}

/// What an invocation produced.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outputs {
    /// One value per [`EntryPoint::outputs`], in that order (zeros when discarded).
    pub values: Vec<(Binding, Value)>,
    /// The fragment was discarded (`discard`): there is no colour.
    pub discarded: bool,
}

impl Outputs {
    pub fn get(&self, binding: Binding) -> Option<&Value> {
        self.values.iter().find(|(b, _)| *b == binding).map(|(_, value)| value)
    }
    /// `gl_Position` of a vertex shader.
    pub fn position(&self) -> Option<&Value> {
        self.get(Binding::BuiltIn(BuiltIn::Position))
    }
    pub fn location(&self, location: u32) -> Option<&Value> {
        self.get(Binding::Location(location))
    }
}

/// An entry point translated for the interpreter: made once, run many times, shareable across
/// threads.
#[derive(Debug, Clone)]
pub struct EntryPoint {
    stage: naga::ShaderStage,
    program: Program,
    inputs: Vec<Interface>,
    outputs: Vec<Interface>,
}

impl EntryPoint {
    /// Translates the `stage` entry point of a validated module. Spans in traces and errors
    /// are naga's own (see [`EntryPoint::for_stage`] for better ones).
    pub fn new(
        module: &naga::Module,
        info: &naga::valid::ModuleInfo,
        stage: naga::ShaderStage,
    ) -> Result<EntryPoint, ExecError> {
        EntryPoint::translate(module, info, stage, None)
    }

    /// Translates a compiled stage of a student's program, with spans widened to whole calls
    /// and selections and limited to the student's own text.
    pub fn for_stage(stage: &CompiledStage) -> Result<EntryPoint, ExecError> {
        let (module, info) = stage.module.as_ref().ok_or(ExecError::NotCompiled)?;
        let naga_stage = match stage.stage {
            Stage::Vertex => naga::ShaderStage::Vertex,
            Stage::Fragment => naga::ShaderStage::Fragment,
        };
        let source = lower::SourceText { text: &stage.adapted.text, map: Some(&stage.adapted.map) };
        EntryPoint::translate(module, info, naga_stage, Some(source))
    }

    fn translate(
        module: &naga::Module,
        info: &naga::valid::ModuleInfo,
        stage: naga::ShaderStage,
        source: Option<lower::SourceText<'_>>,
    ) -> Result<EntryPoint, ExecError> {
        let lowered = lower::lower(module, info, stage, source)?;
        Ok(EntryPoint {
            stage,
            program: lowered.program,
            inputs: lowered.inputs,
            outputs: lowered.outputs,
        })
    }

    pub fn stage(&self) -> naga::ShaderStage {
        self.stage
    }

    /// The arguments an invocation takes, in the order [`Invocation::run`] wants them.
    pub fn inputs(&self) -> &[Interface] {
        &self.inputs
    }

    /// The results, in the order of [`Outputs::values`].
    pub fn outputs(&self) -> &[Interface] {
        &self.outputs
    }

    /// Whether the entry point can `discard` (a fragment shader that has a `discard`).
    pub fn can_discard(&self) -> bool {
        self.program.ops.iter().any(|op| matches!(op, program::Op::Discard))
    }

    /// How many operations the translated program has (a size, not a cost).
    pub fn operation_count(&self) -> usize {
        self.program.ops.len()
    }

    /// How many of those run once, when an invocation is set up, instead of in every
    /// invocation: they compute only from uniforms and constants (see `hoist.rs`).
    pub fn set_up_once_count(&self) -> usize {
        self.program.fast_prologue.len() - self.program.prologue.len()
    }

    /// Binds the uniform buffers and sets up the registers for running invocations in
    /// precision `F`.
    pub fn invocation<F: Float>(
        &self,
        resources: &Resources<'_>,
        options: &RunOptions,
    ) -> Result<Invocation<'_, F>, ExecError> {
        Invocation::new(self, resources, options)
    }

    /// Runs one invocation (convenient; for many, make an [`Invocation`] once).
    pub fn run<F: Float>(
        &self,
        inputs: &[Value],
        resources: &Resources<'_>,
        options: &RunOptions,
    ) -> Result<Outputs, ExecError> {
        let mut invocation = self.invocation::<F>(resources, options)?;
        invocation.run(inputs).cloned()
    }

    /// Runs one invocation in trace mode.
    pub fn trace<F: Float>(
        &self,
        inputs: &[Value],
        resources: &Resources<'_>,
        options: &RunOptions,
    ) -> Result<Trace, ExecError> {
        let mut invocation = self.invocation::<F>(resources, options)?;
        Ok(invocation.trace(inputs))
    }
}

/// An entry point with its uniform buffers bound and its registers allocated: each
/// [`Invocation::run`] reuses them.
#[derive(Debug, Clone)]
pub struct Invocation<'e, F: Float> {
    entry: &'e EntryPoint,
    registers: Vec<u64>,
    buffers: Vec<Vec<u8>>,
    budget: u64,
    outputs: Outputs,
    precision: PhantomData<F>,
}

impl<'e, F: Float> Invocation<'e, F> {
    fn new(
        entry: &'e EntryPoint,
        resources: &Resources<'_>,
        options: &RunOptions,
    ) -> Result<Invocation<'e, F>, ExecError> {
        let program = &entry.program;
        let mut buffers = Vec::with_capacity(program.buffers.len());
        for binding in &program.buffers {
            let bytes =
                resources.get(binding.group, binding.binding).ok_or(ExecError::MissingBuffer {
                    group: binding.group,
                    binding: binding.binding,
                })?;
            buffers.push(bytes.to_vec());
        }
        let mut registers = vec![0u64; program.slot_count as usize];
        for &(slot, literal) in &program.literals {
            registers[slot as usize] = match literal {
                Literal::Float(value) => F::from_f32(value).to_word(),
                Literal::Word(word) => word,
            };
        }
        run::execute::<F, Silent>(
            program,
            &program.fast_prologue,
            &mut registers,
            &buffers,
            u64::MAX,
            &mut Silent,
        )?;
        let outputs = Outputs {
            values: entry
                .outputs
                .iter()
                .map(|output| (output.binding, Value::zero(output)))
                .collect(),
            discarded: false,
        };
        Ok(Invocation {
            entry,
            registers,
            buffers,
            budget: options.budget,
            outputs,
            precision: PhantomData,
        })
    }

    fn set_inputs(&mut self, inputs: &[Value]) -> Result<(), ExecError> {
        let program = &self.entry.program;
        if inputs.len() != program.inputs.len() {
            return Err(ExecError::Inputs {
                message: format!("{} values for {} inputs", inputs.len(), program.inputs.len()),
            });
        }
        for (index, (value, port)) in inputs.iter().zip(&program.inputs).enumerate() {
            if value.size as u32 != port.size {
                return Err(ExecError::Inputs {
                    message: format!(
                        "input {index} has {} components, not {}",
                        value.size, port.size
                    ),
                });
            }
        }
        for (index, value) in inputs.iter().enumerate() {
            self.set_input(index, value.components());
        }
        Ok(())
    }

    fn collect_outputs(&mut self, exit: Exit) {
        self.outputs.discarded = exit == Exit::Discarded;
        for index in 0..self.outputs.values.len() {
            let components = if exit == Exit::Finished { self.output(index) } else { [0.0; 4] };
            let size = self.entry.program.outputs[index].size as u8;
            let kind = self.entry.outputs[index].kind;
            self.outputs.values[index].1 = Value { kind, size, components };
        }
    }

    fn execute<O: Observer>(&mut self, observer: &mut O) -> Result<Exit, ExecError> {
        let program = &self.entry.program;
        // A trace records every operation; otherwise what the prologue did is not done again.
        let ops = if O::ENABLED { &program.ops } else { &program.fast_ops };
        run::execute::<F, O>(
            program,
            ops,
            &mut self.registers,
            &self.buffers,
            self.budget,
            observer,
        )
    }

    /// Runs one invocation with these inputs (one per [`EntryPoint::inputs`]).
    pub fn run(&mut self, inputs: &[Value]) -> Result<&Outputs, ExecError> {
        self.set_inputs(inputs)?;
        let exit = self.execute(&mut Silent)?;
        self.collect_outputs(exit);
        Ok(&self.outputs)
    }

    /// The fast path of a loop over many invocations (the CPU backend's fragments): sets input
    /// `index` (of [`EntryPoint::inputs`]) from its first components, converted to the input's
    /// kind, without the checks or the [`Value`]s of [`Invocation::run`]. Components past the
    /// input's size are ignored; those not given keep the previous invocation's.
    pub fn set_input(&mut self, index: usize, components: &[f64]) {
        write_port::<F>(&mut self.registers, 1, 0, &self.entry.program.inputs[index], components);
    }

    /// Runs one invocation on the inputs [`Invocation::set_input`] set; `Ok(false)` when it
    /// discarded the fragment. Read the results with [`Invocation::output`].
    pub fn run_set(&mut self) -> Result<bool, ExecError> {
        Ok(self.execute(&mut Silent)? == Exit::Finished)
    }

    /// Output `index` (of [`EntryPoint::outputs`]) of the last [`Invocation::run_set`] that
    /// finished, as RGBA-like components: the output's own, then zeros.
    pub fn output(&self, index: usize) -> [f64; 4] {
        read_port::<F>(&self.registers, 1, 0, &self.entry.program.outputs[index])
    }

    /// When the main list only moves values (zeros, copies: a fragment shader that writes its
    /// interpolated colour, as per-vertex shading's does, or a colour computed from uniforms
    /// alone, which the set-up computed), where each output component comes from, so that a caller can skip the interpreter: the results are the same. `None` for
    /// any other program.
    pub fn pass_through(&self) -> Option<PassThrough<F>> {
        let program = &self.entry.program;
        let mut sources: Vec<Source> =
            self.registers.iter().map(|&word| Source::Word(word)).collect();
        for (input, port) in program.inputs.iter().enumerate() {
            for component in 0..port.size as usize {
                sources[port.slot as usize + component] = Source::Input { input, component };
            }
        }
        let mut spent = 0u64;
        // The list without a trace: what the prologue computed is a word in the registers
        // already, and a jump goes over it.
        let mut pc = 0;
        while let Some(op) = program.fast_ops.get(pc) {
            pc += 1;
            match *op {
                program::Op::Jump { target } if target as usize >= pc => pc = target as usize,
                program::Op::Charge { cost, .. } => {
                    spent += u64::from(cost);
                    if spent > self.budget {
                        return None;
                    }
                }
                program::Op::Zero { dst, n } => {
                    sources[dst as usize..(dst + n) as usize].fill(Source::Word(0))
                }
                // As `run::copy` moves words: one by one up to four, else as a memmove.
                program::Op::Copy { dst, src, n } if n <= 4 => {
                    for i in 0..n as usize {
                        sources[dst as usize + i] = sources[src as usize + i];
                    }
                }
                program::Op::Copy { dst, src, n } => {
                    sources.copy_within(src as usize..(src + n) as usize, dst as usize)
                }
                program::Op::Finish => break,
                _ => return None,
            }
        }
        let mut outputs = Vec::with_capacity(program.outputs.len());
        for port in &program.outputs {
            let mut parts = [Part::Constant(0.0); 4];
            for (component, part) in parts.iter_mut().enumerate().take(port.size.min(4) as usize) {
                *part = match sources[port.slot as usize + component] {
                    // A word moved between kinds (never in a valid module) is left to the
                    // interpreter.
                    Source::Input { input, .. } if program.inputs[input].kind != port.kind => {
                        return None;
                    }
                    Source::Input { input, component } => Part::Input { input, component },
                    Source::Word(word) => {
                        let single = program::Port { slot: 0, kind: port.kind, size: 1 };
                        Part::Constant(read_port::<F>(&[word], 1, 0, &single)[0])
                    }
                };
            }
            outputs.push((parts, port.kind));
        }
        Some(PassThrough { outputs, precision: PhantomData })
    }

    /// [`LANES`] invocations side by side, each starting from this one's bound uniforms.
    pub fn lanes(&self) -> Lanes<'e, F> {
        // Slot `s` of lane `k` at `s * LANES + k` (`run::execute_lanes`).
        let registers = self.registers.iter().flat_map(|&word| [word; LANES]).collect();
        Lanes {
            entry: self.entry,
            registers,
            buffers: self.buffers.clone(),
            budget: self.budget,
            exits: [Exit::Finished; LANES],
            precision: PhantomData,
        }
    }

    /// Runs one invocation and records every expression's value and the first NaN or Inf.
    pub fn trace(&mut self, inputs: &[Value]) -> Trace {
        let mut recorder = trace::Recorder::<F>::new();
        if let Err(error) = self.set_inputs(inputs) {
            return Trace { steps: Vec::new(), first_non_finite: None, result: Err(error) };
        }
        for (value, interface) in inputs.iter().zip(&self.entry.inputs) {
            if interface.kind == ValueKind::Float
                && let Some(&bad) =
                    value.components().iter().find(|x| !F::from_f64(**x).is_finite())
                && recorder.first_non_finite.is_none()
            {
                let name =
                    interface.name.clone().unwrap_or_else(|| format!("{:?}", interface.binding));
                recorder.first_non_finite = Some(NonFinite {
                    span: Span::UNDEFINED,
                    operation: format!(
                        "the input `{name}` is {}",
                        if bad.is_nan() { "NaN" } else { "infinite" }
                    ),
                    value: bad,
                    step: None,
                });
            }
        }
        let result = self.execute(&mut recorder).map(|exit| {
            self.collect_outputs(exit);
            self.outputs.clone()
        });
        Trace { steps: recorder.steps, first_non_finite: recorder.first_non_finite, result }
    }
}

/// A place in a student's file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudentLocation {
    pub file: PathBuf,
    /// 1-based.
    pub line: u32,
    /// 1-based, in characters.
    pub column: u32,
    /// The bytes of the file the span covers.
    pub range: Range<usize>,
}

/// Maps a span of a compiled stage (a trace step's, an error's) to the student's file, line and
/// column, through the rewrite's map and intake's; `None` for a span in text the rewrite added.
pub fn locate(
    submission: &Submission,
    stage: &CompiledStage,
    span: Span,
) -> Option<StudentLocation> {
    let range = span.to_range()?;
    let source = submission.shaders.get(stage.shader)?;
    let file_range = crate::glsl::student_range(source, &stage.adapted, range)?;
    let file = submission.file_of(source);
    let position = file.line_column(file_range.start);
    Some(StudentLocation {
        file: file.path.clone(),
        line: position.line,
        column: position.column,
        range: file_range,
    })
}

/// Writes an input's components into its slots of lane `lane` of a register file of `lanes`
/// lanes (slot `s` of lane `k` at `s * lanes + k`), converted to the slots' kind.
fn write_port<F: Float>(
    registers: &mut [u64],
    lanes: usize,
    lane: usize,
    port: &program::Port,
    components: &[f64],
) {
    let slots = (port.slot as usize..).take(port.size as usize);
    for (slot, &component) in slots.zip(components) {
        registers[slot * lanes + lane] = port_word::<F>(port.kind, component);
    }
}

/// An input component as the register word of kind `kind` it is stored as.
#[inline(always)]
fn port_word<F: Float>(kind: WordKind, component: f64) -> u64 {
    match kind {
        WordKind::Float => F::from_f64(component).to_word(),
        WordKind::Sint => u64::from(component as i32 as u32),
        WordKind::Uint => u64::from(component as u32),
        WordKind::Bool => u64::from(component != 0.0),
    }
}

/// An output's components (at most four) in lane `lane` of a register file of `lanes` lanes,
/// then zeros.
fn read_port<F: Float>(
    registers: &[u64],
    lanes: usize,
    lane: usize,
    port: &program::Port,
) -> [f64; 4] {
    let mut components = [0.0; 4];
    let slots = (port.slot as usize..).take(port.size as usize);
    for (component, slot) in components.iter_mut().zip(slots) {
        *component = port_component::<F>(port.kind, registers[slot * lanes + lane]);
    }
    components
}

/// A register word of an output of kind `kind` as the f64 the caller gets.
#[inline(always)]
fn port_component<F: Float>(kind: WordKind, word: u64) -> f64 {
    match kind {
        WordKind::Float => F::from_word(word).to_f64(),
        WordKind::Sint => f64::from(word as u32 as i32),
        WordKind::Uint => f64::from(word as u32),
        WordKind::Bool => f64::from(u8::from(word != 0)),
    }
}

/// How many invocations [`Lanes`] runs side by side.
pub const LANES: usize = 32;

/// Up to [`LANES`] invocations of one entry point run side by side, for the CPU backend's
/// loops over vertices and fragments: set each lane's inputs, run them together, read each
/// lane's outputs. The results are those of as many [`Invocation::run`]s, bit for bit, budget
/// included; the time is far less, because each operation is dispatched once for all lanes
/// while they take the same branches (`run::execute_lanes`).
pub struct Lanes<'e, F: Float> {
    entry: &'e EntryPoint,
    /// The lanes' register files, interleaved: slot `s` of lane `k` at `s * LANES + k`.
    registers: Vec<u64>,
    buffers: Vec<Vec<u8>>,
    budget: u64,
    exits: [Exit; LANES],
    precision: PhantomData<F>,
}

impl<F: Float> Lanes<'_, F> {
    /// Sets input `index` of lane `lane`, as [`Invocation::set_input`] does.
    pub fn set_input(&mut self, lane: usize, index: usize, components: &[f64]) {
        let port = &self.entry.program.inputs[index];
        write_port::<F>(&mut self.registers, LANES, lane, port, components);
    }

    /// Sets component `component` of input `index` in lanes `first..first + count`, lane
    /// `first + j` to `value(j)`, each as [`Lanes::set_input`] sets it: one loop over the
    /// lanes, the port and its kind looked up once. A component past the input's size is
    /// ignored.
    #[inline]
    pub fn set_input_component(
        &mut self,
        index: usize,
        component: usize,
        first: usize,
        count: usize,
        value: impl Fn(usize) -> f64,
    ) {
        let port = &self.entry.program.inputs[index];
        if component >= port.size as usize {
            return;
        }
        let slot = port.slot as usize + component;
        let words = &mut self.registers[slot * LANES..slot * LANES + LANES][first..first + count];
        if port.kind == WordKind::Float {
            for (j, word) in words.iter_mut().enumerate() {
                *word = F::from_f64(value(j)).to_word();
            }
        } else {
            for (j, word) in words.iter_mut().enumerate() {
                *word = port_word::<F>(port.kind, value(j));
            }
        }
    }

    /// Runs lanes `0..count` (at most [`LANES`]) on the inputs set.
    pub fn run(&mut self, count: usize) -> Result<(), ExecError> {
        assert!(count <= LANES, "at most {LANES} lanes, not {count}");
        if count == 0 {
            return Ok(());
        }
        let program = &self.entry.program;
        run::execute_lanes::<F>(
            program,
            &program.fast_ops,
            &mut self.registers,
            count,
            &self.buffers,
            self.budget,
            &mut self.exits,
        )
    }

    /// Whether lane `lane` of the last run finished (`false`: it discarded its fragment).
    pub fn finished(&self, lane: usize) -> bool {
        self.exits[lane] == Exit::Finished
    }

    /// Output `index` of lane `lane` of the last run, as [`Invocation::output`] gives it.
    pub fn output(&self, lane: usize, index: usize) -> [f64; 4] {
        read_port::<F>(&self.registers, LANES, lane, &self.entry.program.outputs[index])
    }

    /// Output `index` of every lane of the last run, each as [`Lanes::output`] gives it: the
    /// port looked up and its kind matched once for all lanes, not once per lane.
    pub fn output_lanes(&self, index: usize) -> [[f64; 4]; LANES] {
        let port = &self.entry.program.outputs[index];
        let mut values = [[0.0; 4]; LANES];
        for (component, slot) in (port.slot as usize..).take(port.size as usize).take(4).enumerate()
        {
            let words = &self.registers[slot * LANES..slot * LANES + LANES];
            for (value, &word) in values.iter_mut().zip(words) {
                value[component] = port_component::<F>(port.kind, word);
            }
        }
        values
    }
}

/// Where an output word of a [`PassThrough`] comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    Input { input: usize, component: usize },
    Word(u64),
}

/// What an output component of a [`PassThrough`] is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Part {
    /// The value the output would hold whatever the inputs (as [`Invocation::output`] gives it).
    Constant(f64),
    /// An input's component, converted to the output's kind and back.
    Input { input: usize, component: usize },
}

/// A program that only moves its inputs to its outputs ([`Invocation::pass_through`]).
#[derive(Debug, Clone)]
pub struct PassThrough<F: Float> {
    outputs: Vec<([Part; 4], WordKind)>,
    precision: PhantomData<F>,
}

impl<F: Float> PassThrough<F> {
    /// Output `index` as [`Invocation::output`] gives it after a run on these inputs
    /// (`input(i)`: input `i`'s components, as [`Invocation::set_input`] takes them).
    #[inline]
    pub fn output(&self, index: usize, input: impl Fn(usize) -> [f64; 4]) -> [f64; 4] {
        let (parts, kind) = &self.outputs[index];
        let mut components = [0.0; 4];
        for (component, part) in components.iter_mut().zip(parts) {
            *component = match *part {
                Part::Constant(value) => value,
                // What `write_port` then `read_port` make of the value.
                Part::Input { input: index, component } => {
                    let value = input(index)[component];
                    match kind {
                        WordKind::Float => F::from_f64(value).to_f64(),
                        WordKind::Sint => f64::from(value as i32),
                        WordKind::Uint => f64::from(value as u32),
                        WordKind::Bool => f64::from(u8::from(value != 0.0)),
                    }
                }
            };
        }
        components
    }

    /// Where float output `index`'s components come from, for a caller that resolves the
    /// inputs once rather than at every fragment; an input's component reaches the output
    /// rounded to `F` ([`PassThrough::round`]). `None` for an output of another kind.
    pub fn float_parts(&self, index: usize) -> Option<[Part; 4]> {
        let (parts, kind) = &self.outputs[index];
        (*kind == WordKind::Float).then_some(*parts)
    }

    /// A float input's value as it reaches an output: rounded to `F`.
    #[inline]
    pub fn round(value: f64) -> f64 {
        F::from_f64(value).to_f64()
    }
}
