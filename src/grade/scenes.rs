//! Scenes ready to render: the one place that turns a [`Scene`] into what the renderer takes
//! (its mesh loaded, `fit` applied, its values checked to be defined for HW#22's model, and
//! its numbers in f32), for grading, `shadegrade render` and the viewer alike; and the scene
//! of the student's own light and material values.
//!
//! Tests: `tests/grade.rs` and `tests/scene.rs`.

use std::collections::BTreeMap;

use crate::bind::Bindings;
use crate::intake::Submission;
use crate::model::Mesh;
use crate::phong::UndefinedScene;
use crate::scene::rubric::Rubric;
use crate::scene::{self, Scene};

/// One scene, ready to render: its mesh and its uniform values.
#[derive(Debug, Clone)]
pub struct PreparedScene {
    pub scene: Scene,
    pub mesh: Mesh,
    /// The scene's uniforms with `fit` applied, as the renderer takes them.
    pub uniforms: BTreeMap<String, Vec<f32>>,
}

/// Why a scene cannot be rendered.
#[derive(Debug, thiserror::Error)]
pub enum PrepareError {
    /// The scene's model cannot be read.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The scene is undefined for the reference (a zero attenuation denominator, ...).
    #[error("scene {scene}: {error}")]
    Undefined { scene: String, error: UndefinedScene },
}

/// Prepares `scene`, drawing `mesh` instead of the scene's own model when given.
pub fn prepare(scene: &Scene, mesh: Option<Mesh>) -> Result<PreparedScene, PrepareError> {
    let mesh = match mesh {
        Some(mesh) => mesh,
        None => scene.load_model()?,
    };
    scene
        .check_defined(&mesh)
        .map_err(|error| PrepareError::Undefined { scene: scene.name.clone(), error })?;
    let uniforms = to_f32(scene.uniforms_for(&mesh));
    Ok(PreparedScene { scene: scene.clone(), mesh, uniforms })
}

/// The roles that hold the lecture's lighting: a program that sets none of them has no own
/// scene.
pub const LIGHTING_UNIFORMS: [&str; 6] = [
    "light_position",
    "light_ambient",
    "light_diffuse",
    "light_att",
    "material_ambient",
    "material_diffuse",
];

/// The scene of the student's own values (the program's `glUniform*` calls), on the built-in
/// teapot, with `template`'s resolution and background, fitted unless the program sets
/// `uscale` or `utranslate` itself. The values are keyed by role where the student's name is
/// bound to one (so a renamed `uLightPos` is the light's position here too), over the
/// rubric's defaults for the roles the program does not set. `None` when the program sets no
/// lighting role. It is not checked for defined-ness: the student's own values may be
/// anything, and what they show is what naturalness judges.
pub fn own_values(
    submission: &Submission,
    bindings: &Bindings,
    rubric: &Rubric,
    template: &Scene,
) -> Option<PreparedScene> {
    let own: BTreeMap<String, Vec<f64>> =
        submission.values.iter().map(|value| (value.name.clone(), value.values.clone())).collect();
    let own = bindings.by_role(&own);
    if !own.keys().any(|name| LIGHTING_UNIFORMS.contains(&name.as_str())) {
        return None;
    }
    let mut scene = template.clone();
    scene.name = "own_values".to_owned();
    scene.description = "your program's own light and material values".to_owned();
    scene.uniforms = rubric
        .roles
        .iter()
        .filter_map(|role| Some((role.name.clone(), role.default.clone()?)))
        .collect();
    scene.uniforms.extend(own);
    let has_transform = scene.uniforms.contains_key(scene::SCALE_UNIFORM)
        || scene.uniforms.contains_key(scene::TRANSLATE_UNIFORM);
    scene.fit = if has_transform { None } else { Some(scene::DEFAULT_FIT) };
    let mesh = crate::model::builtin_teapot();
    let uniforms = to_f32(scene.uniforms_for(&mesh));
    Some(PreparedScene { scene, mesh, uniforms })
}

/// Values as the renderer takes them.
pub fn to_f32(values: BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Vec<f32>> {
    values
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|value| value as f32).collect()))
        .collect()
}
