//! Which mesh data feeds which vertex shader input, for every backend: the inputs from the
//! naga entry point (the ground truth for locations and types), named from the rewrite's
//! reflection, each bound to the position, the normal, or GL's default value.
//!
//! Tests: `tests/render.rs` (attribute names without a GPU).

use super::{AttributeSource, PipelineOptions, RenderError, attribute_source};
use crate::glsl::Program;

/// One vertex shader input and the data that feeds it.
#[derive(Debug, Clone, PartialEq)]
pub struct AttributeBinding {
    pub name: String,
    pub glsl_type: String,
    pub location: u32,
    pub source: AttributeSource,
    /// The scalar type and number of components, as declared (`vec3` is float, 3).
    pub scalar: AttributeScalar,
    pub components: u32,
}

/// The scalar type of an attribute: what its vertex data is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttributeScalar {
    Float,
    Sint,
    Uint,
}

/// The vertex shader's inputs, from the naga entry point (the ground truth for locations and
/// types), named from the rewrite's reflection.
pub(super) fn vertex_attributes(
    program: &Program,
    module: &naga::Module,
    options: &PipelineOptions,
) -> Result<Vec<AttributeBinding>, RenderError> {
    let Some(entry) =
        module.entry_points.iter().find(|entry| entry.stage == naga::ShaderStage::Vertex)
    else {
        return Err(RenderError::Shader {
            message: "the vertex shader has no entry point".to_owned(),
        });
    };
    let mut attributes = Vec::new();
    for argument in &entry.function.arguments {
        let Some(naga::Binding::Location { location, .. }) = argument.binding else { continue };
        let declared = program
            .vertex
            .adapted
            .attributes
            .iter()
            .find(|attribute| attribute.location == location);
        let name = declared
            .map_or_else(|| format!("location {location}"), |attribute| attribute.name.clone());
        let glsl_type = declared.map_or_else(
            || crate::glsl::type_name(module, argument.ty),
            |attribute| attribute.glsl_type.clone(),
        );
        let (scalar, components) =
            attribute_type(&module.types[argument.ty].inner).ok_or_else(|| {
                RenderError::UnsupportedAttribute {
                    name: name.clone(),
                    glsl_type: glsl_type.clone(),
                }
            })?;
        let source =
            options.attributes.get(&name).copied().unwrap_or_else(|| attribute_source(&name));
        attributes.push(AttributeBinding { name, glsl_type, location, source, scalar, components });
    }
    attributes.sort_by_key(|attribute| attribute.location);
    // A shader that names its normal `N` (or its position `p`): when exactly one attribute is
    // left unbound and the mesh's normal (or position) is not used yet, that attribute is it.
    for source in [AttributeSource::Position, AttributeSource::Normal] {
        let unbound: Vec<usize> = (0..attributes.len())
            .filter(|&index| {
                attributes[index].source == AttributeSource::Unfed
                    && !options.attributes.contains_key(&attributes[index].name)
                    && attributes[index].scalar == AttributeScalar::Float
                    && attributes[index].components >= 3
            })
            .collect();
        if unbound.len() == 1 && !attributes.iter().any(|attribute| attribute.source == source) {
            attributes[unbound[0]].source = source;
        }
    }
    Ok(attributes)
}

/// The scalar type and components of an attribute type a vertex buffer can feed: 32-bit
/// scalars and vectors.
fn attribute_type(inner: &naga::TypeInner) -> Option<(AttributeScalar, u32)> {
    use naga::{ScalarKind, TypeInner};
    let (size, scalar) = match inner {
        TypeInner::Scalar(scalar) => (1, *scalar),
        TypeInner::Vector { size, scalar } => (*size as u32, *scalar),
        _ => return None,
    };
    if scalar.width != 4 {
        return None;
    }
    let kind = match scalar.kind {
        ScalarKind::Float => AttributeScalar::Float,
        ScalarKind::Sint => AttributeScalar::Sint,
        ScalarKind::Uint => AttributeScalar::Uint,
        _ => return None,
    };
    Some((kind, size))
}

/// One vertex's value of an attribute, as the course program feeds it: positions are
/// `(x, y, z, 1)` and normals `(x, y, z, 0)`; a shader declaring fewer components reads the
/// first ones. Every backend reads its vertex data from here.
pub fn attribute_value(source: AttributeSource, position: [f32; 3], normal: [f32; 3]) -> [f32; 4] {
    match source {
        AttributeSource::Position => [position[0], position[1], position[2], 1.0],
        AttributeSource::Normal => [normal[0], normal[1], normal[2], 0.0],
        // GL's current value of an attribute with no array enabled: (0, 0, 0, 1).
        AttributeSource::Unfed => [0.0, 0.0, 0.0, 1.0],
    }
}
