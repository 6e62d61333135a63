//! Rubrics: a TOML file in `rubric/` naming the scenes a submission is rendered under (and, in
//! the grading issue, the checks and their points). `rubric/hw22.toml` is built into the binary.
//! A rubric is data: another course writes its own without touching code.
//!
//! Tests: `tests/scene.rs`.

use std::path::Path;

use serde::Deserialize;

use super::{Scene, SceneError, SceneToml, toml_error, validate};
use crate::result::{CheckId, Visibility};
use crate::source::SourceFile;

/// The default rubric's text, as shipped in `rubric/hw22.toml`.
pub const HW22: &str = include_str!("../../rubric/hw22.toml");

/// A validated rubric.
#[derive(Debug, Clone, PartialEq)]
pub struct Rubric {
    /// A short id, such as `hw22` (it appears in JSON output).
    pub name: String,
    pub title: String,
    pub scenes: Vec<Scene>,
    pub checks: Vec<Check>,
    /// What the lecture's program takes, by meaning: scenes set roles, and the grader binds
    /// each to what a student declared (`bind`). Every scene's values start from the roles'
    /// defaults.
    pub roles: Vec<Role>,
    /// The course's own names: a student's uniform or attribute name -> the role it is.
    pub bind: std::collections::BTreeMap<String, String>,
}

/// A role of the rubric: one input of the lecture's program, named as the lecture names it
/// (`light_position`), with what it means and how a student's name for it reads.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Role {
    /// The lecture's name, which scenes set.
    pub name: String,
    /// `uniform` or `attribute`.
    #[serde(default = "uniform_kind")]
    pub kind: RoleKind,
    /// The lecture's GLSL type (`vec4`, `mat4`; attributes: `vec4`).
    #[serde(rename = "type")]
    pub glsl_type: String,
    /// What it is, for sentences: "the light's position".
    pub meaning: String,
    /// How a student's name for it reads: each entry is one reading, its words space-separated
    /// with the main word first (`"position light"`: the name must say position, and light
    /// counts for it). See `bind::words`.
    #[serde(default)]
    pub words: Vec<String>,
    /// The value when a scene does not set it (the lecture's own value). Transform roles that
    /// `fit` computes have none.
    #[serde(default)]
    pub default: Option<Vec<f64>>,
    /// A program that has nothing for it is flagged for the instructor's review.
    #[serde(default = "yes")]
    pub required: bool,
    /// For an attribute: what the model feeds it, `position` or `normal`.
    #[serde(default)]
    pub source: Option<String>,
}

/// Whether a role is a uniform or an attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoleKind {
    Uniform,
    Attribute,
}

/// The roles the grader fills from a rubric's own, for programs written another course's way:
/// each is computed from the HW#22 roles it names (`bind::derived`), and a rubric's [bind] or
/// `--bind` may name it. Name, meaning.
pub const DERIVED_ROLES: [(&str, &str); 11] = [
    ("model_matrix", "the model matrix (uscale * utranslate)"),
    ("view_matrix", "the view matrix (identity: the lecture has no camera)"),
    ("projection_matrix", "the projection matrix (identity: the lecture has none)"),
    ("model_view_matrix", "the model-view matrix (uscale * utranslate)"),
    ("mvp_matrix", "the model-view-projection matrix (uscale * utranslate)"),
    ("normal_matrix", "the normal matrix (the inverse transpose of uscale * utranslate)"),
    ("ambient_product", "the ambient product (light_ambient * material_ambient)"),
    ("diffuse_product", "the diffuse product (light_diffuse * material_diffuse)"),
    ("attenuation_constant", "the constant attenuation a"),
    ("attenuation_linear", "the linear attenuation b"),
    ("attenuation_quadratic", "the quadratic attenuation c"),
];

/// Whether `name` is a role of `roles` or a derived one.
pub fn role_exists(roles: &[Role], name: &str) -> bool {
    roles.iter().any(|role| role.name == name) || DERIVED_ROLES.iter().any(|(n, _)| *n == name)
}

/// Every role's name, the rubric's then the derived ones.
pub fn role_names(roles: &[Role]) -> Vec<&str> {
    roles
        .iter()
        .map(|role| role.name.as_str())
        .chain(DERIVED_ROLES.iter().map(|(name, _)| *name))
        .collect()
}

fn uniform_kind() -> RoleKind {
    RoleKind::Uniform
}

fn yes() -> bool {
    true
}

/// A check of the rubric: which scenes it looks at and what it is worth. What a check does is
/// code (`src/checks/`, one file per id); what it is worth and where it looks is data.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// One of [`CheckId::RUBRIC`].
    pub id: CheckId,
    pub title: String,
    pub points: f64,
    /// Names of the rubric's scenes this check looks at.
    pub scenes: Vec<String>,
    /// When Gradescope shows it to a student (default `visible`).
    pub visibility: Visibility,
}

/// A `[[check]]` table as written, before its id is known to be one shadegrade runs.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckToml {
    id: String,
    #[serde(default)]
    title: String,
    points: f64,
    #[serde(default)]
    scenes: Vec<String>,
    #[serde(default)]
    visibility: Visibility,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RubricToml {
    name: String,
    #[serde(default)]
    title: String,
    #[serde(rename = "scene", default)]
    scenes: Vec<SceneToml>,
    #[serde(rename = "check", default)]
    checks: Vec<toml::Spanned<CheckToml>>,
    #[serde(rename = "role", default)]
    roles: Vec<toml::Spanned<Role>>,
    #[serde(default)]
    bind: std::collections::BTreeMap<String, toml::Spanned<String>>,
}

impl Rubric {
    /// The HW#22 rubric built into the binary.
    pub fn builtin() -> Rubric {
        parse(Path::new("rubric/hw22.toml"), HW22)
            .expect("the built-in rubric is valid (tests/scene.rs checks it)")
    }

    /// The total of the checks' points.
    pub fn max_score(&self) -> f64 {
        self.checks.iter().map(|check| check.points).sum()
    }

    /// A check by id (the first, should a rubric list one twice).
    pub fn check(&self, id: CheckId) -> Option<&Check> {
        self.checks.iter().find(|check| check.id == id)
    }

    /// A scene by name.
    pub fn scene(&self, name: &str) -> Option<&Scene> {
        self.scenes.iter().find(|scene| scene.name == name)
    }

    /// The rubric's canonical text: what it says once parsed and validated, one item a line
    /// in a fixed order, so that comments, blank lines, key order, quoting and how a number is
    /// written (`1.0`, `1.`, `1e0`) do not change it and every value does. Strings are
    /// JSON-quoted and numbers are written as Rust writes an `f64` (the shortest text that
    /// reads back as the same number); a scene's model is named by its file name only, since
    /// its folder depends on where the rubric was read (`batch::rubric_hash` adds the model
    /// file's bytes). Form 1: a new field of a rubric adds a line (and changes every hash).
    pub fn canonical_text(&self) -> String {
        fn quoted(text: &str) -> String {
            serde_json::to_string(text).expect("a string serializes")
        }
        fn numbers(values: &[f64]) -> String {
            let items: Vec<String> = values.iter().map(|value| format!("{value:?}")).collect();
            format!("[{}]", items.join(","))
        }
        fn words(values: &[String]) -> String {
            let items: Vec<String> = values.iter().map(|value| quoted(value)).collect();
            format!("[{}]", items.join(","))
        }
        let mut text = String::from("shadegrade rubric, canonical form 1\n");
        text.push_str(&format!("name {}\ntitle {}\n", quoted(&self.name), quoted(&self.title)));
        for scene in &self.scenes {
            let model = match &scene.model {
                super::ModelSource::Builtin => "builtin".to_owned(),
                super::ModelSource::File(path) => format!(
                    "file {}",
                    quoted(&path.file_name().unwrap_or_default().to_string_lossy())
                ),
            };
            text.push_str(&format!(
                "scene {} description {} model {model} resolution [{},{}] background {} fit {}\n",
                quoted(&scene.name),
                quoted(&scene.description),
                scene.resolution[0],
                scene.resolution[1],
                numbers(&scene.background),
                scene.fit.map_or_else(|| "none".to_owned(), |fit| format!("{fit:?}")),
            ));
            for (name, values) in &scene.uniforms {
                text.push_str(&format!("  uniform {} {}\n", quoted(name), numbers(values)));
            }
        }
        for check in &self.checks {
            // Written only when set, so that the hash of a rubric without it is unchanged.
            let visibility = match check.visibility {
                Visibility::Visible => String::new(),
                other => format!(" visibility {}", other.as_str()),
            };
            text.push_str(&format!(
                "check {} title {} points {:?} scenes {}{visibility}\n",
                quoted(check.id.as_str()),
                quoted(&check.title),
                check.points,
                words(&check.scenes),
            ));
        }
        for role in &self.roles {
            let kind = match role.kind {
                RoleKind::Uniform => "uniform",
                RoleKind::Attribute => "attribute",
            };
            text.push_str(&format!(
                "role {} kind {kind} type {} meaning {} words {} default {} required {} source {}\n",
                quoted(&role.name),
                quoted(&role.glsl_type),
                quoted(&role.meaning),
                words(&role.words),
                role.default.as_deref().map_or_else(|| "none".to_owned(), numbers),
                role.required,
                role.source.as_deref().map_or_else(|| "none".to_owned(), quoted),
            ));
        }
        for (name, role) in &self.bind {
            text.push_str(&format!("bind {} {}\n", quoted(name), quoted(role)));
        }
        text
    }
}

/// Reads and validates a rubric file.
pub fn load(path: &Path) -> Result<Rubric, SceneError> {
    let bytes = std::fs::read(path)
        .map_err(|source| SceneError::Unreadable { path: path.to_owned(), source })?;
    let file = SourceFile::from_bytes(path, &bytes);
    parse_file(&file)
}

/// Parses a rubric from text, as if read from `path`.
pub fn parse(path: &Path, text: &str) -> Result<Rubric, SceneError> {
    parse_file(&SourceFile::from_text(path, text))
}

fn parse_file(file: &SourceFile) -> Result<Rubric, SceneError> {
    let rubric: RubricToml =
        toml::from_str(&file.text).map_err(|error| toml_error(file, &error))?;
    let mut scenes: Vec<Scene> = Vec::new();
    for (index, scene) in rubric.scenes.into_iter().enumerate() {
        let name_span = scene.name.as_ref().map(|name| name.span());
        let scene = validate(scene, file, &format!("scene{}", index + 1))?;
        if scenes.iter().any(|other| other.name == scene.name) {
            let position = file.line_column(name_span.map_or(0, |span| span.start));
            return Err(SceneError::Invalid {
                path: file.path.clone(),
                line: position.line,
                column: position.column,
                message: format!("two scenes are named `{}`", scene.name),
            });
        }
        scenes.push(scene);
    }
    let mut checks = Vec::new();
    for spanned in rubric.checks {
        let invalid = |message: String| {
            let position = file.line_column(spanned.span().start);
            SceneError::Invalid {
                path: file.path.clone(),
                line: position.line,
                column: position.column,
                message,
            }
        };
        let written = spanned.get_ref().clone();
        let Some(id) = CheckId::from_name(&written.id) else {
            let names: Vec<&str> = CheckId::RUBRIC.iter().map(|id| id.as_str()).collect();
            return Err(invalid(format!(
                "unknown check `{}`; the checks are: {}",
                written.id,
                names.join(", ")
            )));
        };
        let check = Check {
            id,
            title: written.title,
            points: written.points,
            scenes: written.scenes,
            visibility: written.visibility,
        };
        if !(check.points.is_finite() && check.points >= 0.0) {
            return Err(invalid(format!(
                "check `{}`: points must be a number of 0 or more",
                check.id
            )));
        }
        if let Some(missing) =
            check.scenes.iter().find(|name| !scenes.iter().any(|scene| &scene.name == *name))
        {
            return Err(invalid(format!(
                "check `{}` names scene `{missing}`, which the rubric does not define",
                check.id
            )));
        }
        checks.push(check);
    }
    let mut roles: Vec<Role> = Vec::new();
    for spanned in rubric.roles {
        let invalid = |message: String| {
            let position = file.line_column(spanned.span().start);
            SceneError::Invalid {
                path: file.path.clone(),
                line: position.line,
                column: position.column,
                message,
            }
        };
        let role = spanned.get_ref().clone();
        if roles.iter().any(|other| other.name == role.name) {
            return Err(invalid(format!("two roles are named `{}`", role.name)));
        }
        if let Some(default) = &role.default
            && default.iter().any(|value| !value.is_finite())
        {
            return Err(invalid(format!("role `{}`: its default must be finite", role.name)));
        }
        match (role.kind, role.source.as_deref()) {
            (RoleKind::Attribute, Some("position" | "normal")) | (RoleKind::Uniform, None) => {}
            (RoleKind::Attribute, _) => {
                return Err(invalid(format!(
                    "role `{}`: an attribute role needs source = \"position\" or \"normal\"",
                    role.name
                )));
            }
            (RoleKind::Uniform, Some(_)) => {
                return Err(invalid(format!(
                    "role `{}`: only an attribute role has a source",
                    role.name
                )));
            }
        }
        roles.push(role);
    }
    let mut bind = std::collections::BTreeMap::new();
    for (name, role) in rubric.bind {
        if !role_exists(&roles, role.get_ref()) {
            let position = file.line_column(role.span().start);
            return Err(SceneError::Invalid {
                path: file.path.clone(),
                line: position.line,
                column: position.column,
                message: format!(
                    "[bind] {name}: `{}` is not a role; the roles are: {}",
                    role.get_ref(),
                    role_names(&roles).join(", ")
                ),
            });
        }
        bind.insert(name, role.into_inner());
    }
    // A role a scene does not set takes its default: no scene leaves a value at an invalid zero.
    for scene in &mut scenes {
        for role in &roles {
            if let Some(default) = &role.default {
                scene.uniforms.entry(role.name.clone()).or_insert_with(|| default.clone());
            }
        }
    }
    Ok(Rubric { name: rubric.name, title: rubric.title, scenes, checks, roles, bind })
}
