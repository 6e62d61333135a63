//! The coverage output, added to a student's fragment shader in naga IR: where a fragment was
//! written (whatever its colour: black, NaN, the background's own, and honouring `discard`),
//! and where its unclamped colour is NaN or infinite. Any backend that runs the adapted
//! fragment module gets the coverage and the non-finite flags the same way.
//!
//! Tests: `tests/render.rs` (coverage, discard, NaN and Inf with and without the float image).

use super::RenderError;
use crate::glsl::adapt::FLOAT_COLOR_LOCATION;

/// The location of the coverage output: `vec4(drawn, non-finite, 0, 0)`, between the 8-bit
/// colour and the optional float image (see `glsl::adapt::FLOAT_COLOR_LOCATION` for why).
pub const COVERAGE_LOCATION: u32 = 1;

/// The fragment module with one more output at location [`COVERAGE_LOCATION`]: `vec4(1.0,
/// flag, 0.0, 0.0)`, so the coverage image says where a fragment was written whatever colour
/// the student computed (black, NaN, the background's own colour) and honours `discard`, and
/// `flag` is 1.0 where the unclamped colour's RGB has a NaN or an infinity (GLSL's `isnan`
/// and `isinf`), so grading needs no float image to find them. (A backend may keep the other
/// two channels for itself: the GPU backend masks them off and keeps a nonce there.)
///
/// naga's GLSL front end builds the entry point as a wrapper that calls the shader's `main`,
/// loads the outputs, composes them into a struct and returns it. This adds a member to that
/// struct and a component to the composition.
pub(super) fn with_coverage_output(module: &naga::Module) -> Result<naga::Module, RenderError> {
    use naga::{Expression, Literal, Statement, TypeInner};
    let unexpected = |what: &str| RenderError::Shader {
        message: format!("unexpected fragment entry point: {what}"),
    };
    let mut module = module.clone();
    let index = module
        .entry_points
        .iter()
        .position(|entry| entry.stage == naga::ShaderStage::Fragment)
        .ok_or_else(|| unexpected("none"))?;
    let result_ty = module.entry_points[index]
        .function
        .result
        .as_ref()
        .ok_or_else(|| unexpected("no outputs"))?
        .ty;
    let TypeInner::Struct { mut members, span } = module.types[result_ty].inner.clone() else {
        return Err(unexpected("outputs are not a struct"));
    };
    // The unclamped colour, whose RGB the non-finite flag tests.
    let float_color = members.iter().position(|member| {
        matches!(member.binding, Some(naga::Binding::Location { location, .. }) if location == FLOAT_COLOR_LOCATION)
    });
    if members.iter().any(|member| {
        matches!(member.binding, Some(naga::Binding::Location { location, .. }) if location == COVERAGE_LOCATION)
    }) {
        return Err(unexpected("an output at the coverage's location"));
    }
    let vec4 = module.types.insert(
        naga::Type {
            name: None,
            inner: TypeInner::Vector { size: naga::VectorSize::Quad, scalar: naga::Scalar::F32 },
        },
        naga::Span::UNDEFINED,
    );
    let offset = span.next_multiple_of(16);
    members.push(naga::StructMember {
        name: Some("sg_Coverage".to_owned()),
        ty: vec4,
        binding: Some(naga::Binding::Location {
            location: COVERAGE_LOCATION,
            interpolation: None,
            sampling: None,
            blend_src: None,
            per_primitive: false,
        }),
        offset,
    });
    let outputs = module.types.insert(
        naga::Type { name: None, inner: TypeInner::Struct { members, span: offset + 16 } },
        naga::Span::UNDEFINED,
    );

    let function = &mut module.entry_points[index].function;
    let body = std::mem::take(&mut function.body);
    let mut statements: Vec<(Statement, naga::Span)> = body.span_into_iter().collect();
    let Some((Statement::Return { value: Some(returned) }, return_span)) = statements.pop() else {
        return Err(unexpected("it does not end by returning its outputs"));
    };
    let Expression::Compose { components, .. } = function.expressions[returned].clone() else {
        return Err(unexpected("its outputs are not composed"));
    };
    // Literals are never emitted; the new expressions must be, after the literals they use
    // (naga's validator rejects an expression that uses a later one).
    let expressions = &mut function.expressions;
    let one = expressions.append(Expression::Literal(Literal::F32(1.0)), naga::Span::UNDEFINED);
    let zero = expressions.append(Expression::Literal(Literal::F32(0.0)), naga::Span::UNDEFINED);
    let first_new = expressions.len();
    let mut append = |expression| expressions.append(expression, naga::Span::UNDEFINED);
    // coverage = vec4(1.0, any(isnan(c.rgb)) || any(isinf(c.rgb)) ? 1.0 : 0.0, 0.0, 0.0)
    let flag = match float_color.and_then(|index| components.get(index)) {
        Some(&color) => {
            let rgb = append(Expression::Swizzle {
                size: naga::VectorSize::Tri,
                vector: color,
                pattern: [
                    naga::SwizzleComponent::X,
                    naga::SwizzleComponent::Y,
                    naga::SwizzleComponent::Z,
                    naga::SwizzleComponent::X,
                ],
            });
            let mut any = |fun| {
                let test = append(Expression::Relational { fun, argument: rgb });
                append(Expression::Relational {
                    fun: naga::RelationalFunction::Any,
                    argument: test,
                })
            };
            let nan = any(naga::RelationalFunction::IsNan);
            let inf = any(naga::RelationalFunction::IsInf);
            let condition = append(Expression::Binary {
                op: naga::BinaryOperator::LogicalOr,
                left: nan,
                right: inf,
            });
            append(Expression::Select { condition, accept: one, reject: zero })
        }
        None => zero,
    };
    let coverage =
        append(Expression::Compose { ty: vec4, components: vec![one, flag, zero, zero] });
    let composed = append(Expression::Compose {
        ty: outputs,
        components: components.into_iter().chain([coverage]).collect(),
    });
    statements
        .push((Statement::Emit(function.expressions.range_from(first_new)), naga::Span::UNDEFINED));
    statements.push((Statement::Return { value: Some(composed) }, return_span));
    let mut body = naga::Block::with_capacity(statements.len());
    for (statement, span) in statements {
        body.push(statement, span);
    }
    function.body = body;
    if let Some(result) = function.result.as_mut() {
        result.ty = outputs;
    }
    Ok(module)
}
