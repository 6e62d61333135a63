//! A call argument that points into a variable (`func(v[u])`, `func(m[1])`: an `out` or
//! `inout` argument that naga's GLSL front end passes as a pointer into the caller's local)
//! spilled to a local of its own for the call and written back after it, in naga IR, for the
//! GPU backend. SPIR-V passes only a whole variable to a function, and naga's SPIR-V writer
//! panics ("Expression [N] is not cached") on such an argument: piglit's out-parameter-indexing
//! tests. GLSL's `out` and `inout` are copy-in copy-out, so the spill computes the same: the
//! pointer is the one evaluated before the call, written back once the callee returns. The
//! CPU backend runs the module as naga built it.
//!
//! Tests: `tests/piglit.rs` (the backends agree on the out-parameter-indexing tests),
//! `tests/render.rs` (an `inout` argument indexed by a uniform, on both backends).

use naga::{Block, Expression, Function, Handle, LocalVariable, Span, Statement, Type, TypeInner};

/// Spills every pointer-chain argument of every call in the module.
pub(super) fn spill_pointer_arguments(module: &mut naga::Module) {
    // What each function's pointer parameters point to, by parameter.
    let pointees: Vec<Vec<Option<Handle<Type>>>> = module
        .functions
        .iter()
        .map(|(_, function)| {
            function
                .arguments
                .iter()
                .map(|argument| match module.types[argument.ty].inner {
                    TypeInner::Pointer { base, space: naga::AddressSpace::Function } => Some(base),
                    _ => None,
                })
                .collect()
        })
        .collect();
    let functions = module.functions.iter_mut().map(|(_, function)| function);
    for function in functions.chain(module.entry_points.iter_mut().map(|entry| &mut entry.function))
    {
        let body = std::mem::take(&mut function.body);
        function.body = spill_block(body, function, &pointees);
    }
}

fn spill_block(
    block: Block,
    function: &mut Function,
    pointees: &[Vec<Option<Handle<Type>>>],
) -> Block {
    let mut out = Block::with_capacity(block.len());
    for (statement, span) in block.span_into_iter() {
        let statement = match statement {
            Statement::Call { function: callee, mut arguments, result } => {
                let mut write_backs = Vec::new();
                for (index, argument) in arguments.iter_mut().enumerate() {
                    let Some(Some(pointee)) = pointees[callee.index()].get(index).copied() else {
                        continue;
                    };
                    if !matches!(
                        function.expressions[*argument],
                        Expression::Access { .. } | Expression::AccessIndex { .. }
                    ) {
                        continue;
                    }
                    let local = function
                        .local_variables
                        .append(LocalVariable { name: None, ty: pointee, init: None }, span);
                    let spill = function.expressions.append(Expression::LocalVariable(local), span);
                    // Copy in (an `out` argument's value is undefined in the callee, so the
                    // variable's own serves), call with the spill, copy out.
                    let value = load(function, &mut out, *argument, span);
                    out.push(Statement::Store { pointer: spill, value }, span);
                    write_backs.push((*argument, spill));
                    *argument = spill;
                }
                out.push(Statement::Call { function: callee, arguments, result }, span);
                for (target, spill) in write_backs {
                    let value = load(function, &mut out, spill, span);
                    out.push(Statement::Store { pointer: target, value }, span);
                }
                continue;
            }
            Statement::Block(inner) => Statement::Block(spill_block(inner, function, pointees)),
            Statement::If { condition, accept, reject } => Statement::If {
                condition,
                accept: spill_block(accept, function, pointees),
                reject: spill_block(reject, function, pointees),
            },
            Statement::Switch { selector, cases } => Statement::Switch {
                selector,
                cases: cases
                    .into_iter()
                    .map(|case| naga::SwitchCase {
                        body: spill_block(case.body, function, pointees),
                        ..case
                    })
                    .collect(),
            },
            Statement::Loop { body, continuing, break_if } => Statement::Loop {
                body: spill_block(body, function, pointees),
                continuing: spill_block(continuing, function, pointees),
                break_if,
            },
            other => other,
        };
        out.push(statement, span);
    }
    out
}

/// A load of `pointer`, emitted into `block`.
fn load(
    function: &mut Function,
    block: &mut Block,
    pointer: Handle<Expression>,
    span: Span,
) -> Handle<Expression> {
    let value = function.expressions.append(Expression::Load { pointer }, span);
    block.push(Statement::Emit(naga::Range::new_from_bounds(value, value)), span);
    value
}
