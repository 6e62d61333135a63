//! Rubrics: a TOML file in `rubric/` naming the scenes a submission is rendered under (and, in
//! the grading issue, the checks and their points). `rubric/hw22.toml` is built into the binary.
//! A rubric is data: another course writes its own without touching code.
//!
//! Tests: `tests/scene.rs`.

use std::path::Path;

use serde::Deserialize;

use super::{Scene, SceneError, SceneToml, toml_error, validate};
use crate::result::CheckId;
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

    /// A scene by name.
    pub fn scene(&self, name: &str) -> Option<&Scene> {
        self.scenes.iter().find(|scene| scene.name == name)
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
        let check =
            Check { id, title: written.title, points: written.points, scenes: written.scenes };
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
    Ok(Rubric { name: rubric.name, title: rubric.title, scenes, checks })
}
