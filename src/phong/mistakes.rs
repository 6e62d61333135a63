//! The catalogue of common HW#22 mistakes (DESIGN.md's ids), each as the reference program with
//! that one mistake switched on: an edit of the lecture's own shaders. Diagnosis renders every
//! variant under the rubric's scenes and names the one that explains a student's images best.
//!
//! `nan_output` has no variant: NaN and Inf are seen directly in the float image.
//! Tests: `tests/grade.rs` (each variant fails the check it targets).

use crate::reference;
use crate::result::MistakeId;

/// One mistake of the catalogue. What it is, in words, is `report::words::mistake_message`;
/// the check it makes fail is [`MistakeId::check`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mistake {
    /// The stable id (DESIGN.md).
    pub id: MistakeId,
    /// Replacements in the reference vertex shader and fragment shader: (from, to).
    vertex_edits: &'static [(&'static str, &'static str)],
    fragment_edits: &'static [(&'static str, &'static str)],
}

impl Mistake {
    /// The reference program with this mistake: (vertex shader, fragment shader).
    pub fn shaders(&self) -> (String, String) {
        let apply = |text: &str, edits: &[(&str, &str)]| {
            edits.iter().fold(text.to_owned(), |text, (from, to)| {
                assert!(text.contains(from), "mistake {}: the reference has no `{from}`", self.id);
                text.replace(from, to)
            })
        };
        (
            apply(reference::VERTEX_SHADER, self.vertex_edits),
            apply(reference::FRAGMENT_SHADER, self.fragment_edits),
        )
    }
}

const COLOR: &str = "vColor = ambient + diffuse;";

/// Every mistake with a variant, in the order diagnosis reports ties.
pub const CATALOGUE: &[Mistake] = &[
    Mistake {
        id: MistakeId::NoDiffuseClamp,
        vertex_edits: &[("max(dot(L, N), 0.0)", "dot(L, N)")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::AttenuationOnAmbient,
        vertex_edits: &[(
            COLOR,
            "vColor = (ambient + max(dot(L, N), 0.0) * light_diffuse * material_diffuse) / denom;",
        )],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::AttenuationMissing,
        vertex_edits: &[(" / denom;", ";")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::AttenuationWrongFormula,
        vertex_edits: &[("light_att.z * d * d", "light_att.z * d")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::NormalNotNormalized,
        vertex_edits: &[("vec3 N = normalize(vNormal.xyz);", "vec3 N = vNormal.xyz;")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::WrongNormalMatrix,
        vertex_edits: &[("transpose(inverse(uscale * utranslate))", "uscale * utranslate")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::LightVectorReversed,
        vertex_edits: &[(
            "normalize(light_position.xyz - vPosition.xyz)",
            "normalize(vPosition.xyz - light_position.xyz)",
        )],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::TransformOrder,
        vertex_edits: &[("uscale * utranslate * aPosition", "utranslate * uscale * aPosition")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::MissingAmbient,
        vertex_edits: &[(COLOR, "vColor = diffuse;")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::MissingDiffuse,
        vertex_edits: &[(COLOR, "vColor = ambient;")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::ConstantColor,
        vertex_edits: &[(COLOR, "vColor = material_diffuse;")],
        fragment_edits: &[],
    },
    Mistake {
        id: MistakeId::FlatShading,
        vertex_edits: &[("out vec4 vColor;", "flat out vec4 vColor;")],
        fragment_edits: &[("in vec4 vColor;", "flat in vec4 vColor;")],
    },
];
