//! The catalogue of common HW#22 mistakes (DESIGN.md's ids), each as the reference program with
//! that one mistake switched on: an edit of the lecture's own shaders. Diagnosis renders every
//! variant under the rubric's scenes and names the one that explains a student's images best.
//!
//! `nan_output` has no variant: NaN and Inf are seen directly in the float image.
//! Tests: `tests/grade.rs` (each variant fails the check it targets).

use crate::reference;

/// One mistake of the catalogue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mistake {
    /// The stable id (DESIGN.md).
    pub id: &'static str,
    /// What is wrong, and where the lecture has the right formula, for a student.
    pub message: &'static str,
    /// The check this mistake makes fail.
    pub check: &'static str,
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
        id: "no_diffuse_clamp",
        message: "the diffuse term uses l.n without clamping it at zero, so the side facing away \
                  from the light gets negative light (darker than ambient alone): use \
                  max(dot(L, N), 0.0), as in the lecture's I_d = k_d L_d max(l.n, 0)",
        check: "diffuse",
        vertex_edits: &[("max(dot(L, N), 0.0)", "dot(L, N)")],
        fragment_edits: &[],
    },
    Mistake {
        id: "attenuation_on_ambient",
        message: "the attenuation 1/(a + b d + c d^2) is applied to the ambient term too; the \
                  lecture divides only the diffuse (and specular) term: I_d = k_d L_d (l.n) / (a + b d + c d^2)",
        check: "attenuation",
        vertex_edits: &[(
            COLOR,
            "vColor = (ambient + max(dot(L, N), 0.0) * light_diffuse * material_diffuse) / denom;",
        )],
        fragment_edits: &[],
    },
    Mistake {
        id: "attenuation_missing",
        message: "the diffuse term is not divided by the attenuation a + b d + c d^2, so the light \
                  does not fade with distance (lecture: Modeling Diffuse Reflection (3))",
        check: "attenuation",
        vertex_edits: &[(" / denom;", ";")],
        fragment_edits: &[],
    },
    Mistake {
        id: "attenuation_wrong_formula",
        message: "the attenuation is not 1/(a + b d + c d^2) with a, b, c = light_att.x, .y, .z and d \
                  the distance from the light to the vertex: check each term, the square on d included",
        check: "attenuation",
        vertex_edits: &[("light_att.z * d * d", "light_att.z * d")],
        fragment_edits: &[],
    },
    Mistake {
        id: "normal_not_normalized",
        message: "the transformed normal is not normalized before l.n, so the diffuse term is scaled \
                  by the normal's length: use N = normalize(vNormal.xyz) (the lecture uses unit l and n)",
        check: "diffuse",
        vertex_edits: &[("vec3 N = normalize(vNormal.xyz);", "vec3 N = vNormal.xyz;")],
        fragment_edits: &[],
    },
    Mistake {
        id: "wrong_normal_matrix",
        message: "normals are transformed by the model matrix itself; under a non-uniform scale they \
                  must be transformed by transpose(inverse(M)) (lecture: Modeling Diffuse Reflection (4))",
        check: "diffuse",
        vertex_edits: &[("transpose(inverse(uscale * utranslate))", "uscale * utranslate")],
        fragment_edits: &[],
    },
    Mistake {
        id: "light_vector_reversed",
        message: "the light vector points from the light to the surface; l must point from the \
                  surface to the light: l = (q - p) / |q - p| (lecture: Phong Reflection Model Vectors)",
        check: "diffuse",
        vertex_edits: &[(
            "normalize(light_position.xyz - vPosition.xyz)",
            "normalize(vPosition.xyz - light_position.xyz)",
        )],
        fragment_edits: &[],
    },
    Mistake {
        id: "transform_order",
        message: "the transforms are applied in the wrong order: the lecture computes \
                  uscale * utranslate * aPosition (translate first, then scale)",
        check: "visibility",
        vertex_edits: &[("uscale * utranslate * aPosition", "utranslate * uscale * aPosition")],
        fragment_edits: &[],
    },
    Mistake {
        id: "missing_ambient",
        message: "the ambient term k_a L_a is missing: the side away from the light is black instead \
                  of ambient (lecture: Modeling Ambient Reflection)",
        check: "ambient",
        vertex_edits: &[(COLOR, "vColor = diffuse;")],
        fragment_edits: &[],
    },
    Mistake {
        id: "missing_diffuse",
        message: "the diffuse term k_d L_d max(l.n, 0) is missing: the model has one flat ambient colour",
        check: "diffuse",
        vertex_edits: &[(COLOR, "vColor = ambient;")],
        fragment_edits: &[],
    },
    Mistake {
        id: "constant_color",
        message: "the colour does not depend on the light: the shader outputs a material colour \
                  instead of k_a L_a + k_d L_d max(l.n, 0) / (a + b d + c d^2)",
        check: "diffuse",
        vertex_edits: &[(COLOR, "vColor = material_diffuse;")],
        fragment_edits: &[],
    },
    Mistake {
        id: "flat_shading",
        message: "each triangle has one colour (flat shading), so the teapot looks faceted: let the \
                  vertex colours be interpolated (no `flat` qualifier), as the lecture's smooth shading does",
        check: "naturalness",
        vertex_edits: &[("out vec4 vColor;", "flat out vec4 vColor;")],
        fragment_edits: &[("in vec4 vColor;", "flat in vec4 vColor;")],
    },
];

/// The catalogue entry with an id, including `nan_output`, which has no variant.
pub fn message_of(id: &str) -> Option<&'static str> {
    if id == "nan_output" {
        return Some(
            "the shader produces NaN or infinite colours (a division by zero or the normalization of a \
             zero vector): check every division and normalize()",
        );
    }
    CATALOGUE.iter().find(|mistake| mistake.id == id).map(|mistake| mistake.message)
}
