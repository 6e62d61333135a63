//! Scenes: what one rendered image needs and nothing more — the uniform values by GLSL name,
//! the model, the resolution, the clear colour and the fit — read from a scene file or from a
//! rubric's `[[scene]]` tables, and validated before any rendering starts.
//!
//! The file form is DESIGN.md's:
//!
//! ```toml
//! model = "teapot.obj"               # relative to this file; omitted: the built-in teapot
//! resolution = [500, 500]            # omitted: 500 x 500
//! background = [1.0, 1.0, 1.0, 1.0]  # glClearColor
//! fit = 0.9                          # omitted uscale/utranslate: fit the model into 90% of the view
//! [uniforms]
//! light_position = [2.0, 2.0, -2.0, 1.0]
//! ```
//!
//! Every error names the TOML file, line and column: unknown keys, wrong lengths, non-finite
//! numbers, a model that cannot be read. Rubrics, which list scenes, are in [`rubric`].
//! Tests: `tests/scene.rs`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub mod rubric;

use serde::Deserialize;
use toml::Spanned;

use crate::model::{self, Mesh};
use crate::source::SourceFile;

/// The uniforms `fit` sets: the lecture's `uscale * utranslate * aPosition`.
pub const SCALE_UNIFORM: &str = "uscale";
pub const TRANSLATE_UNIFORM: &str = "utranslate";
/// The fraction of the view the model fills when a scene gives neither `fit` nor the matrices.
pub const DEFAULT_FIT: f64 = 0.9;
pub const DEFAULT_RESOLUTION: [u32; 2] = [500, 500];
/// Larger images cost memory and time without telling a grader more.
pub const MAX_RESOLUTION: u32 = 4096;

/// Which model a scene draws.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelSource {
    /// The project's own teapot, built into the binary.
    Builtin,
    /// A model file (course format or Wavefront OBJ).
    File(PathBuf),
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The scene's name in its rubric, or the file's stem.
    pub name: String,
    /// What the scene is for, in a sentence (rubric scenes).
    pub description: String,
    pub model: ModelSource,
    pub resolution: [u32; 2],
    pub background: [f64; 4],
    /// The fraction of the view the model fills, when the scene sets the transform by fitting.
    pub fit: Option<f64>,
    /// Uniform values by GLSL name: vec4 = 4 numbers, mat4 = 16 column-major, float = 1.
    pub uniforms: BTreeMap<String, Vec<f64>>,
}

/// A scene file or rubric that is not valid, with the place in the TOML file.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file cannot be read.
    #[error("cannot read {path}: {source}")]
    Unreadable { path: PathBuf, source: std::io::Error },
    /// A syntax error, an unknown key, a wrong type or value, at a line of the file.
    #[error("{path}:{line}:{column}: {message}")]
    Invalid { path: PathBuf, line: u32, column: u32, message: String },
}

/// One scene as written in TOML, with spans for the errors found after parsing.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneToml {
    pub name: Option<Spanned<String>>,
    pub description: Option<String>,
    pub model: Option<Spanned<String>>,
    pub resolution: Option<Spanned<Vec<i64>>>,
    pub background: Option<Spanned<Vec<f64>>>,
    pub fit: Option<Spanned<f64>>,
    #[serde(default)]
    pub uniforms: BTreeMap<String, Spanned<Vec<f64>>>,
}

/// Reads and validates a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let bytes = std::fs::read(path)
        .map_err(|source| SceneError::Unreadable { path: path.to_owned(), source })?;
    let file = SourceFile::from_bytes(path, &bytes);
    let scene: SceneToml = toml::from_str(&file.text).map_err(|error| toml_error(&file, &error))?;
    let default_name = path
        .file_stem()
        .map_or_else(|| "scene".to_owned(), |stem| stem.to_string_lossy().into_owned());
    validate(scene, &file, &default_name)
}

/// Parses a scene from text, as if read from `path` (for rubrics built into the binary).
pub fn parse(path: &Path, text: &str) -> Result<Scene, SceneError> {
    let file = SourceFile::from_text(path, text);
    let scene: SceneToml = toml::from_str(text).map_err(|error| toml_error(&file, &error))?;
    validate(scene, &file, "scene")
}

pub(crate) fn toml_error(file: &SourceFile, error: &toml::de::Error) -> SceneError {
    let position = file.line_column(error.span().map_or(0, |span| span.start));
    SceneError::Invalid {
        path: file.path.clone(),
        line: position.line,
        column: position.column,
        message: error.message().trim().to_owned(),
    }
}

fn invalid(
    file: &SourceFile,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> SceneError {
    let position = file.line_column(span.start);
    SceneError::Invalid {
        path: file.path.clone(),
        line: position.line,
        column: position.column,
        message: message.into(),
    }
}

/// Checks a parsed scene; paths in it are relative to the file's folder.
pub(crate) fn validate(
    scene: SceneToml,
    file: &SourceFile,
    default_name: &str,
) -> Result<Scene, SceneError> {
    let name =
        scene.name.as_ref().map_or_else(|| default_name.to_owned(), |name| name.get_ref().clone());
    let model = match &scene.model {
        None => ModelSource::Builtin,
        Some(model) => {
            let base = file.path.parent().unwrap_or(Path::new("."));
            let path = base.join(model.get_ref());
            if !path.is_file() {
                return Err(invalid(
                    file,
                    model.span(),
                    format!(
                        "model `{}` not found (looked for {})",
                        model.get_ref(),
                        path.display()
                    ),
                ));
            }
            ModelSource::File(path)
        }
    };
    let resolution = match &scene.resolution {
        None => DEFAULT_RESOLUTION,
        Some(resolution) => {
            let values = resolution.get_ref();
            let valid = values.len() == 2
                && values.iter().all(|&n| (1..=i64::from(MAX_RESOLUTION)).contains(&n));
            if !valid {
                return Err(invalid(
                    file,
                    resolution.span(),
                    format!(
                        "resolution must be two whole numbers from 1 to {MAX_RESOLUTION}, such as [500, 500]"
                    ),
                ));
            }
            [values[0] as u32, values[1] as u32]
        }
    };
    let background = match &scene.background {
        None => [1.0, 1.0, 1.0, 1.0],
        Some(background) => {
            let values = background.get_ref();
            if values.len() != 4
                || values.iter().any(|v| !v.is_finite() || !(0.0..=1.0).contains(v))
            {
                return Err(invalid(
                    file,
                    background.span(),
                    "background must be four numbers from 0 to 1 (RGBA, as glClearColor takes them)",
                ));
            }
            [values[0], values[1], values[2], values[3]]
        }
    };
    let mut uniforms = BTreeMap::new();
    for (uniform, value) in &scene.uniforms {
        let values = value.get_ref();
        if values.is_empty() {
            return Err(invalid(file, value.span(), format!("uniform `{uniform}` has no value")));
        }
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                file,
                value.span(),
                format!("uniform `{uniform}`: value {} is not a finite number", index + 1),
            ));
        }
        if !matches!(values.len(), 1 | 2 | 3 | 4 | 9 | 16) && values.len() % 4 != 0 {
            return Err(invalid(
                file,
                value.span(),
                format!(
                    "uniform `{uniform}` has {} numbers: a float takes 1, vec2-vec4 take 2-4, mat3 9, mat4 16 (column-major)",
                    values.len()
                ),
            ));
        }
        uniforms.insert(uniform.clone(), values.clone());
    }
    let has_transform =
        uniforms.contains_key(SCALE_UNIFORM) || uniforms.contains_key(TRANSLATE_UNIFORM);
    let fit = match &scene.fit {
        Some(fit) => {
            let value = *fit.get_ref();
            if !(value.is_finite() && value > 0.0 && value <= 1.0) {
                return Err(invalid(
                    file,
                    fit.span(),
                    "fit must be a number greater than 0 and at most 1 (the fraction of the view the model fills)",
                ));
            }
            if has_transform {
                return Err(invalid(
                    file,
                    fit.span(),
                    "fit computes uscale and utranslate: give either fit or those uniforms, not both",
                ));
            }
            Some(value)
        }
        None if has_transform => None,
        None => Some(DEFAULT_FIT),
    };
    Ok(Scene {
        name,
        description: scene.description.unwrap_or_default(),
        model,
        resolution,
        background,
        fit,
        uniforms,
    })
}

impl Scene {
    /// Loads the scene's model (the built-in teapot, or its file).
    pub fn load_model(&self) -> Result<Mesh, model::ModelError> {
        match &self.model {
            ModelSource::Builtin => Ok(model::builtin_teapot()),
            ModelSource::File(path) => model::load(path),
        }
    }

    /// The scene's uniforms with `uscale` and `utranslate` computed by `fit` for this mesh,
    /// in the lecture's order `uscale * utranslate * aPosition`: translate the centre of the
    /// model's bounds to the origin, then scale uniformly so its largest half-extent is `fit`.
    /// Uniform scaling keeps every coordinate, z included, inside GL's [-1, 1] clip volume.
    pub fn uniforms_for(&self, mesh: &Mesh) -> BTreeMap<String, Vec<f64>> {
        let mut uniforms = self.uniforms.clone();
        if let Some(fit) = self.fit {
            let (scale, translate) = fit_transform(mesh, fit);
            uniforms.insert(SCALE_UNIFORM.to_owned(), scale.to_vec());
            uniforms.insert(TRANSLATE_UNIFORM.to_owned(), translate.to_vec());
        }
        uniforms
    }
}

impl Scene {
    /// Is the HW#22 model defined everywhere on this mesh under this scene? An attenuation
    /// denominator that is zero or negative at a vertex, a light on a vertex, a transform that
    /// loses the normals: each is an error naming the value, never a NaN image. Scenes that do
    /// not set `light_att` are not HW#22 lighting scenes and are not checked.
    pub fn check_defined(&self, mesh: &Mesh) -> Result<(), crate::phong::UndefinedScene> {
        let uniforms = self.uniforms_for(mesh);
        if !uniforms.contains_key("light_att") {
            return Ok(());
        }
        crate::phong::check_defined(
            &crate::phong::Lighting::from_uniforms(&uniforms),
            &crate::phong::Transform::from_uniforms(&uniforms),
            mesh,
            crate::phong::Interpolation::PerVertex,
        )
    }
}

/// `uscale` and `utranslate` (column-major) that fit a mesh into `fit` of the view.
pub fn fit_transform(mesh: &Mesh, fit: f64) -> ([f64; 16], [f64; 16]) {
    let (min, max) = mesh.bounds();
    let center: Vec<f64> =
        (0..3).map(|axis| (f64::from(min[axis]) + f64::from(max[axis])) / 2.0).collect();
    let half_extent =
        (0..3).map(|axis| (f64::from(max[axis]) - f64::from(min[axis])) / 2.0).fold(0.0, f64::max);
    let scale = if half_extent > 0.0 { fit / half_extent } else { 1.0 };
    let mut scale_matrix = [0.0; 16];
    scale_matrix[0] = scale;
    scale_matrix[5] = scale;
    scale_matrix[10] = scale;
    scale_matrix[15] = 1.0;
    let mut translate_matrix = [0.0; 16];
    for axis in 0..4 {
        translate_matrix[axis * 5] = 1.0;
    }
    translate_matrix[12] = -center[0];
    translate_matrix[13] = -center[1];
    translate_matrix[14] = -center[2];
    (scale_matrix, translate_matrix)
}
