//! `gl_FragCoord` with GL's window origin, the bottom left, on the GPU backend, in naga IR:
//! wgpu (as Vulkan and WebGPU) gives the fragment position from the top left, so the fragment
//! entry point's position becomes `vec4(p.x, height - p.y, p.z, p.w)` before the student's
//! `main` reads it, the height from a uniform the renderer writes per scene ([`WINDOW_BYTES`]
//! at the binding the pipeline picks). The image itself is unchanged (row 0 is the top row in
//! both conventions), and so are rasterization and coverage. A fragment shader that does not
//! read `gl_FragCoord` is left alone. The CPU backend computes GL's position itself
//! (`phong::raster::FragmentSite::window_y`).
//!
//! Tests: `tests/render.rs` (a stripe pattern from `gl_FragCoord.y`, both backends),
//! `tests/piglit.rs` (the derivative tests, with `dFdy`'s sign from the rewrite).

use naga::{
    AddressSpace, BinaryOperator, Binding, BuiltIn, Expression, GlobalVariable, ResourceBinding,
    Scalar, Span, Statement, Type, TypeInner, VectorSize,
};

/// The window uniform's size: `vec4(height, 0, 0, 0)`.
pub const WINDOW_BYTES: u32 = 16;

/// Makes the fragment stage's `gl_FragCoord` GL's, reading the window's height from a `vec4`
/// uniform at `binding` of group 0. Returns whether the stage reads the position at all (and
/// so needs that uniform).
pub(super) fn with_window_y_up(module: &mut naga::Module, binding: u32) -> bool {
    let Some(index) =
        module.entry_points.iter().position(|entry| entry.stage == naga::ShaderStage::Fragment)
    else {
        return false;
    };
    let function = &module.entry_points[index].function;
    let Some(argument) = function.arguments.iter().position(|argument| {
        matches!(argument.binding, Some(Binding::BuiltIn(BuiltIn::Position { .. })))
    }) else {
        return false;
    };
    let Some((position, _)) = function.expressions.iter().find(|(_, expression)| {
        matches!(expression, Expression::FunctionArgument(i) if *i as usize == argument)
    }) else {
        return false;
    };
    // naga's GLSL front end stores each entry point argument into its global (`gl_FragCoord`)
    // at the start of the entry point; those stores are what change.
    let stores: Vec<usize> = function
        .body
        .iter()
        .enumerate()
        .filter(|(_, statement)| {
            matches!(statement, Statement::Store { value, .. } if *value == position)
        })
        .map(|(at, _)| at)
        .collect();
    if stores.is_empty() {
        return false;
    }
    let vec4 = module.types.insert(
        Type {
            name: None,
            inner: TypeInner::Vector { size: VectorSize::Quad, scalar: Scalar::F32 },
        },
        Span::UNDEFINED,
    );
    let window = module.global_variables.append(
        GlobalVariable {
            name: Some("sg_Window".to_owned()),
            space: AddressSpace::Uniform,
            binding: Some(ResourceBinding { group: 0, binding }),
            ty: vec4,
            init: None,
            memory_decorations: naga::MemoryDecorations::empty(),
        },
        Span::UNDEFINED,
    );
    let function = &mut module.entry_points[index].function;
    let expressions = &mut function.expressions;
    // A global's expression is never emitted; the others are, after it.
    let pointer = expressions.append(Expression::GlobalVariable(window), Span::UNDEFINED);
    let first_new = expressions.len();
    let mut append = |expression| expressions.append(expression, Span::UNDEFINED);
    let loaded = append(Expression::Load { pointer });
    let height = append(Expression::AccessIndex { base: loaded, index: 0 });
    let [x, y, z, w] =
        [0, 1, 2, 3].map(|index| append(Expression::AccessIndex { base: position, index }));
    let y_up = append(Expression::Binary { op: BinaryOperator::Subtract, left: height, right: y });
    let gl_position = append(Expression::Compose { ty: vec4, components: vec![x, y_up, z, w] });
    let emit = Statement::Emit(function.expressions.range_from(first_new));

    let body = std::mem::take(&mut function.body);
    let mut new_body = naga::Block::with_capacity(body.len() + 1);
    for (at, (statement, span)) in body.span_into_iter().enumerate() {
        if at == stores[0] {
            new_body.push(emit.clone(), Span::UNDEFINED);
        }
        let statement = match statement {
            Statement::Store { pointer, value } if value == position => {
                Statement::Store { pointer, value: gl_position }
            }
            other => other,
        };
        new_body.push(statement, span);
    }
    function.body = new_body;
    true
}
