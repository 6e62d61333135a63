//! The derived roles (`scene::rubric::DERIVED_ROLES`): what a program written another course's
//! way takes instead of the lecture's inputs, computed from the lecture's. A model, model-view
//! or MVP matrix gets `uscale * utranslate`, the matrix the lecture's program applies; view and
//! projection get identity (the lecture has neither, so the picture is the one the course's
//! program shows); a normal matrix gets the inverse transpose of `uscale * utranslate`; Angel's
//! ambient and diffuse products get the light's colour times the material's, per channel; the
//! three attenuation floats get the components of `light_att`.
//!
//! Tests: `tests/bind.rs`.

use std::collections::BTreeMap;

use glam::{DMat3, DMat4};

/// A derived role: its name, the GLSL types it may be declared as, how its name reads, and the
/// rubric roles it stands for (a program that binds it has those covered).
pub struct Derived {
    pub name: &'static str,
    pub types: &'static [&'static str],
    pub readings: &'static [&'static str],
    pub covers: &'static [&'static str],
}

pub const DERIVED: [Derived; 11] = [
    Derived {
        name: "model_matrix",
        types: &["mat4"],
        readings: &["model matrix"],
        covers: &["uscale", "utranslate"],
    },
    Derived { name: "view_matrix", types: &["mat4"], readings: &["view matrix"], covers: &[] },
    Derived {
        name: "projection_matrix",
        types: &["mat4"],
        readings: &["projection matrix"],
        covers: &[],
    },
    Derived {
        name: "model_view_matrix",
        types: &["mat4"],
        readings: &["model view matrix"],
        covers: &["uscale", "utranslate"],
    },
    Derived {
        name: "mvp_matrix",
        types: &["mat4"],
        readings: &["model view projection matrix"],
        covers: &["uscale", "utranslate"],
    },
    Derived {
        name: "normal_matrix",
        types: &["mat3", "mat4"],
        readings: &["normal matrix", "inverse model view matrix"],
        covers: &[],
    },
    Derived {
        name: "ambient_product",
        types: &["vec4", "vec3"],
        readings: &["product ambient light material"],
        covers: &["light_ambient", "material_ambient"],
    },
    Derived {
        name: "diffuse_product",
        types: &["vec4", "vec3"],
        readings: &["product diffuse light material"],
        covers: &["light_diffuse", "material_diffuse"],
    },
    Derived {
        name: "attenuation_constant",
        types: &["float"],
        readings: &["constant attenuation light"],
        covers: &["light_att"],
    },
    Derived {
        name: "attenuation_linear",
        types: &["float"],
        readings: &["linear attenuation light"],
        covers: &["light_att"],
    },
    Derived {
        name: "attenuation_quadratic",
        types: &["float"],
        readings: &["quadratic attenuation light"],
        covers: &["light_att"],
    },
];

/// Which of the student's matrices carry the lecture's `uscale * utranslate`: an MVP matrix
/// always; a model-view matrix unless the program also has the lecture's two; a model matrix
/// unless it has those or a model-view matrix. The others get identity, so the product the
/// shader forms is the lecture's whatever subset of them it declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Carriers {
    pub lecture: bool,
    pub model_view: bool,
}

fn matrix(values: &BTreeMap<String, Vec<f32>>, name: &str) -> DMat4 {
    values.get(name).filter(|numbers| numbers.len() == 16).map_or(DMat4::IDENTITY, |numbers| {
        DMat4::from_cols_array(&std::array::from_fn(|i| f64::from(numbers[i])))
    })
}

fn vector(values: &BTreeMap<String, Vec<f32>>, name: &str) -> Option<Vec<f32>> {
    values.get(name).cloned()
}

/// The value of derived role `name` under the scene's values by role, declared as `glsl_type`.
pub fn value(
    name: &str,
    glsl_type: &str,
    carriers: Carriers,
    values: &BTreeMap<String, Vec<f32>>,
) -> Option<Vec<f32>> {
    let model = matrix(values, "uscale") * matrix(values, "utranslate");
    let as_f32 = |numbers: &[f64]| numbers.iter().map(|&number| number as f32).collect();
    let carried = |carries: bool| {
        let matrix = if carries { model } else { DMat4::IDENTITY };
        as_f32(&matrix.to_cols_array())
    };
    let product = |light: &str, material: &str| -> Option<Vec<f32>> {
        let (light, material) = (vector(values, light)?, vector(values, material)?);
        let mut product: Vec<f32> = light.iter().zip(&material).map(|(l, m)| l * m).collect();
        // The alpha of a product is the material's, as Angel's programs leave it.
        if let (Some(last), Some(alpha)) = (product.last_mut(), material.get(3)) {
            *last = *alpha;
        }
        Some(product)
    };
    let component = |index: usize| Some(vec![*vector(values, "light_att")?.get(index)?]);
    match name {
        "model_matrix" => Some(carried(!carriers.lecture && !carriers.model_view)),
        "model_view_matrix" => Some(carried(!carriers.lecture)),
        "mvp_matrix" => Some(carried(true)),
        "view_matrix" | "projection_matrix" => Some(as_f32(&DMat4::IDENTITY.to_cols_array())),
        "normal_matrix" => {
            let normal = if glsl_type == "mat4" {
                as_f32(&model.inverse().transpose().to_cols_array())
            } else {
                as_f32(&DMat3::from_mat4(model).inverse().transpose().to_cols_array())
            };
            Some(normal)
        }
        "ambient_product" => product("light_ambient", "material_ambient"),
        "diffuse_product" => product("light_diffuse", "material_diffuse"),
        "attenuation_constant" => component(0),
        "attenuation_linear" => component(1),
        "attenuation_quadratic" => component(2),
        _ => None,
    }
}
