//! Binding a student's inputs by what they mean: each role of the rubric (the lecture's
//! `light_position`, `aNormal`, ...) and each derived role (`derived`: a model or MVP matrix,
//! Angel's products) is bound to the uniform, struct member or attribute the student declared
//! for it, so that a scene's values reach the student's program whatever it calls them.
//!
//! The evidence, strongest first (DESIGN.md's Roles):
//! 1. an instructor's decision: `--bind NAME=ROLE`, then the rubric's `[bind]` table (these
//!    are not guesses, so they come before every kind of evidence);
//! 2. the same name as the lecture's;
//! 3. the student's C program: the array or location variable a `glUniform*` call sets it
//!    from says the role (`glUniform4fv(loc, 1, light_pos)`), or the call sets the lecture's
//!    own value for that role and no other; for an attribute, the buffer (or the array uploaded
//!    into it) the `glVertexAttribPointer` feeding it reads;
//! 4. the words of its name (`words`), with a type the role can take (a `vec4` role takes a
//!    `vec3` uniform: it gets the first three numbers, as `glUniform3fv` would);
//! 5. for an attribute, being the only one left for a position or a normal.
//!
//! Each role takes the strongest candidate not taken yet, strongest pairs first. Two
//! candidates with equal evidence are a review reason, as is a required role nothing can be
//! read as (`Review`): the instructor looks, the score is not changed.
//!
//! Tests: `tests/bind.rs`.

pub mod derived;
pub mod words;

use std::collections::BTreeMap;

use crate::glsl::Program;
use crate::intake::{FedAttribute, Submission};
use crate::render::{AttributeSource, UniformLeaf, attribute_source, uniform_leaves};
use crate::scene::rubric::{DERIVED_ROLES, Role, RoleKind, Rubric};

/// Why a role was bound to a name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Evidence {
    /// The lecture's own name.
    SameName,
    /// `--bind NAME=ROLE`.
    CommandLine,
    /// The rubric's `[bind]` table.
    Rubric,
    /// The C program sets it from a variable whose name says the role.
    Variable { variable: String, file: String, line: u32 },
    /// The C program sets it to the lecture's own value for this role and no other.
    LectureValue { file: String, line: u32 },
    /// The C program feeds the attribute from a buffer (or array) whose name says what it holds.
    Buffer { buffer: String, file: String, line: u32 },
    /// The words of its name.
    Words,
    /// The only attribute left for a position or a normal.
    OnlyOneLeft,
}

impl Evidence {
    /// Strength, 0 strongest: the order candidates are taken in.
    fn rank(&self) -> u8 {
        match self {
            Evidence::CommandLine => 0,
            Evidence::Rubric => 1,
            Evidence::SameName => 2,
            Evidence::Variable { .. } | Evidence::LectureValue { .. } | Evidence::Buffer { .. } => {
                3
            }
            Evidence::Words => 4,
            Evidence::OnlyOneLeft => 5,
        }
    }
}

/// One role bound to one of the student's names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Binding {
    pub role: String,
    /// What the role is, for sentences ("the light's position").
    pub meaning: String,
    /// The uniform, member (`light.position`) or attribute, as the student spells it.
    pub name: String,
    pub evidence: Evidence,
}

/// Why a submission needs the instructor's eyes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Review {
    /// A required role that nothing the student declared can be read as.
    Unbound { role: String, meaning: String, attribute: bool },
    /// Two names with equal evidence for one role (or one name for two roles).
    Ambiguous { meaning: String, chosen: String, other: String, other_meaning: String },
    /// The student's C program makes their own picture differ from the graded one.
    Host(crate::intake::HostProblem),
}

/// What a program's inputs mean: every binding, the review reasons, and what to feed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bindings {
    /// Every binding, same-name ones included, uniforms then attributes.
    pub list: Vec<Binding>,
    pub review: Vec<Review>,
    /// Attribute name -> what the model feeds it, for the bound attributes.
    pub attributes: BTreeMap<String, AttributeSource>,
    uniforms: Vec<(UniformLeaf, String)>,
    roles: Vec<String>,
    carriers: derived::Carriers,
}

/// A role as binding sees it: a rubric role or a derived one.
struct Spec {
    name: String,
    meaning: String,
    types: Vec<String>,
    readings: Vec<Vec<String>>,
    required: bool,
    default: Option<Vec<f64>>,
    covers: Vec<String>,
}

struct Candidate {
    role: usize,
    target: usize,
    evidence: Evidence,
    score: u32,
}

/// The types a role of GLSL type `glsl_type` can be declared as.
fn accepted_types(glsl_type: &str) -> Vec<String> {
    match glsl_type {
        "vec4" => vec!["vec4".to_owned(), "vec3".to_owned()],
        other => vec![other.to_owned()],
    }
}

fn uniform_specs(rubric: &Rubric) -> Vec<Spec> {
    let mut specs: Vec<Spec> = rubric
        .roles
        .iter()
        .filter(|role| role.kind == RoleKind::Uniform)
        .map(|role| Spec {
            name: role.name.clone(),
            meaning: role.meaning.clone(),
            types: accepted_types(&role.glsl_type),
            readings: role.words.iter().map(|text| words::reading(text)).collect(),
            required: role.required,
            default: role.default.clone(),
            covers: Vec::new(),
        })
        .collect();
    // The derived roles stand for the lecture's inputs, so they exist where the rubric has them.
    let has = |name: &str| rubric.roles.iter().any(|role| role.name == name);
    for derived in &derived::DERIVED {
        if derived.covers.iter().all(|covered| has(covered)) && has("uscale") {
            let meaning = DERIVED_ROLES
                .iter()
                .find(|(name, _)| *name == derived.name)
                .map_or_else(String::new, |(_, meaning)| (*meaning).to_owned());
            specs.push(Spec {
                name: derived.name.to_owned(),
                meaning,
                types: derived.types.iter().map(|ty| (*ty).to_owned()).collect(),
                readings: derived.readings.iter().map(|text| words::reading(text)).collect(),
                required: false,
                default: None,
                covers: derived.covers.iter().map(|name| (*name).to_owned()).collect(),
            });
        }
    }
    specs
}

/// An instructor's bindings: `--bind` (`command_line`) and the rubric's `[bind]`.
fn explicit<'a>(
    rubric: &'a Rubric,
    command_line: &'a BTreeMap<String, String>,
    name: &str,
) -> Option<(&'a str, Evidence)> {
    command_line
        .get(name)
        .map(|role| (role.as_str(), Evidence::CommandLine))
        .or_else(|| rubric.bind.get(name).map(|role| (role.as_str(), Evidence::Rubric)))
}

fn file_name(submission: &Submission, file: usize) -> String {
    submission
        .files
        .get(file)
        .and_then(|file| file.path.file_name())
        .map_or_else(String::new, |name| name.to_string_lossy().into_owned())
}

/// Takes candidates strongest first; returns (role, target, evidence) and the review reasons
/// for ties.
fn assign(
    mut candidates: Vec<Candidate>,
    specs_meaning: &[String],
    target_names: &[String],
) -> (Vec<(usize, usize, Evidence)>, Vec<Review>) {
    candidates.sort_by(|a, b| {
        (a.evidence.rank(), std::cmp::Reverse(a.score), a.role, a.target).cmp(&(
            b.evidence.rank(),
            std::cmp::Reverse(b.score),
            b.role,
            b.target,
        ))
    });
    let mut role_taken = vec![false; specs_meaning.len()];
    let mut target_taken = vec![false; target_names.len()];
    let mut chosen = Vec::new();
    let mut review = Vec::new();
    for (index, candidate) in candidates.iter().enumerate() {
        if role_taken[candidate.role] || target_taken[candidate.target] {
            continue;
        }
        // A guess with a rival of the same strength for the same role or the same name.
        if candidate.evidence.rank() >= 3 {
            let tie = candidates[index + 1..].iter().find(|other| {
                other.evidence.rank() == candidate.evidence.rank()
                    && other.score == candidate.score
                    && ((other.role == candidate.role
                        && other.target != candidate.target
                        && !target_taken[other.target])
                        || (other.target == candidate.target
                            && other.role != candidate.role
                            && !role_taken[other.role]))
            });
            if let Some(other) = tie {
                let (other_name, other_meaning) = if other.role == candidate.role {
                    (target_names[other.target].clone(), specs_meaning[candidate.role].clone())
                } else {
                    (target_names[candidate.target].clone(), specs_meaning[other.role].clone())
                };
                review.push(Review::Ambiguous {
                    meaning: specs_meaning[candidate.role].clone(),
                    chosen: target_names[candidate.target].clone(),
                    other: other_name,
                    other_meaning,
                });
            }
        }
        role_taken[candidate.role] = true;
        target_taken[candidate.target] = true;
        chosen.push((candidate.role, candidate.target, candidate.evidence.clone()));
    }
    (chosen, review)
}

/// Binds the rubric's roles to what `program` declares, reading `submission`'s C program for
/// evidence; `command_line` is `--bind`'s NAME -> ROLE.
pub fn bind(
    rubric: &Rubric,
    command_line: &BTreeMap<String, String>,
    program: &Program,
    submission: &Submission,
) -> Bindings {
    let mut bindings = Bindings::default();
    bind_uniforms(rubric, command_line, program, submission, &mut bindings);
    bind_attributes(rubric, command_line, program, submission, &mut bindings);
    bindings.review.extend(submission.host_problems.iter().cloned().map(Review::Host));
    bindings
}

fn bind_uniforms(
    rubric: &Rubric,
    command_line: &BTreeMap<String, String>,
    program: &Program,
    submission: &Submission,
    bindings: &mut Bindings,
) {
    let specs = uniform_specs(rubric);
    let leaves = uniform_leaves(program);
    let mut candidates = Vec::new();
    for (target, leaf) in leaves.iter().enumerate() {
        let leaf_words = words::words(&leaf.name, leaf.is_matrix);
        let set_by = submission.values.iter().find(|value| value.name == leaf.name);
        for (role, spec) in specs.iter().enumerate() {
            let mut push = |evidence: Evidence, score: u32| {
                candidates.push(Candidate { role, target, evidence, score });
            };
            if let Some((named, evidence)) = explicit(rubric, command_line, &leaf.name) {
                if named == spec.name {
                    push(evidence, 0);
                }
                continue;
            }
            if !spec.types.contains(&leaf.glsl_type) {
                continue;
            }
            if leaf.name == spec.name {
                push(Evidence::SameName, 0);
                continue;
            }
            if let Some(value) = set_by {
                let file = file_name(submission, value.file);
                // A variable named as the uniform says no more than the uniform's name.
                let variable = value
                    .variable
                    .as_ref()
                    .filter(|variable| words::words(variable, leaf.is_matrix) != leaf_words);
                let variable = variable.map(|variable| {
                    let said = words::words(variable, leaf.is_matrix);
                    (words::score(&spec.readings, &said), variable)
                });
                let location = value
                    .location
                    .as_ref()
                    .filter(|location| words::location_words(location) != leaf_words);
                let location = location.map(|location| {
                    (words::score(&spec.readings, &words::location_words(location)), location)
                });
                let said = variable.into_iter().chain(location).max_by_key(|(score, _)| *score);
                if let Some((score, variable)) = said.filter(|(score, _)| *score > 0) {
                    let evidence =
                        Evidence::Variable { variable: variable.clone(), file, line: value.line };
                    push(evidence, score);
                } else if is_lecture_value(&specs, role, &value.values) {
                    push(Evidence::LectureValue { file, line: value.line }, 1);
                }
            }
            let score = words::score(&spec.readings, &leaf_words);
            if score > 0 {
                push(Evidence::Words, score);
            }
        }
    }
    let meanings: Vec<String> = specs.iter().map(|spec| spec.meaning.clone()).collect();
    let names: Vec<String> = leaves.iter().map(|leaf| leaf.name.clone()).collect();
    let (chosen, review) = assign(candidates, &meanings, &names);
    bindings.review.extend(review);
    let mut bound: Vec<bool> = vec![false; specs.len()];
    for (role, target, evidence) in chosen {
        bound[role] = true;
        let spec = &specs[role];
        bindings.list.push(Binding {
            role: spec.name.clone(),
            meaning: spec.meaning.clone(),
            name: leaves[target].name.clone(),
            evidence,
        });
        bindings.uniforms.push((leaves[target].clone(), spec.name.clone()));
    }
    // Order the report as the rubric lists its roles.
    let order = |role: &str| specs.iter().position(|spec| spec.name == role);
    bindings.list.sort_by_key(|binding| order(&binding.role));
    let is_bound = |name: &str| specs.iter().zip(&bound).any(|(spec, &b)| b && spec.name == name);
    bindings.carriers = derived::Carriers {
        lecture: is_bound("uscale") || is_bound("utranslate"),
        model_view: is_bound("model_view_matrix"),
    };
    for (spec, &is) in specs.iter().zip(&bound) {
        let covered = specs
            .iter()
            .zip(&bound)
            .any(|(other, &other_bound)| other_bound && other.covers.contains(&spec.name));
        if spec.required && !is && !covered {
            bindings.review.push(Review::Unbound {
                role: spec.name.clone(),
                meaning: spec.meaning.clone(),
                attribute: false,
            });
        }
    }
    bindings.roles = specs.into_iter().map(|spec| spec.name).collect();
}

/// Whether `values` are the lecture's default for role `role` and for no other role.
fn is_lecture_value(specs: &[Spec], role: usize, values: &[f64]) -> bool {
    let matches = |spec: &Spec| {
        spec.default.as_ref().is_some_and(|default| {
            values.len() >= 3
                && values.len() <= default.len()
                && values.iter().zip(default).all(|(a, b)| (a - b).abs() < 1e-9)
        })
    };
    matches(&specs[role])
        && specs.iter().enumerate().filter(|(index, spec)| *index != role && matches(spec)).count()
            == 0
}

fn bind_attributes(
    rubric: &Rubric,
    command_line: &BTreeMap<String, String>,
    program: &Program,
    submission: &Submission,
    bindings: &mut Bindings,
) {
    let roles: Vec<&Role> =
        rubric.roles.iter().filter(|role| role.kind == RoleKind::Attribute).collect();
    let source_of = |role: &Role| match role.source.as_deref() {
        Some("normal") => AttributeSource::Normal,
        _ => AttributeSource::Position,
    };
    let attributes = &program.vertex.adapted.attributes;
    let shader_text =
        submission.shaders.get(program.vertex.shader).map_or("", |shader| shader.text.as_str());
    let mut candidates = Vec::new();
    for (target, attribute) in attributes.iter().enumerate() {
        // Where the student placed it with `layout(location = N)`, a numbered feed is evidence.
        let line_start =
            shader_text[..attribute.declared_at.start.min(shader_text.len())].rfind('\n');
        let declaration = &shader_text
            [line_start.map_or(0, |at| at + 1)..attribute.declared_at.end.min(shader_text.len())];
        let placed = declaration.contains("location");
        for (role, spec) in roles.iter().enumerate() {
            let mut push = |evidence: Evidence, score: u32| {
                candidates.push(Candidate { role, target, evidence, score });
            };
            if let Some((named, evidence)) = explicit(rubric, command_line, &attribute.name) {
                if named == spec.name {
                    push(evidence, 0);
                }
                continue;
            }
            let float = attribute.glsl_type.starts_with("vec") || attribute.glsl_type == "float";
            if !float {
                continue;
            }
            let builtin = match attribute.name.as_str() {
                "gl_Vertex" => Some(AttributeSource::Position),
                "gl_Normal" => Some(AttributeSource::Normal),
                _ => None,
            };
            if attribute.name == spec.name || builtin == Some(source_of(spec)) {
                push(Evidence::SameName, 0);
                continue;
            }
            for feed in &submission.attribute_feeds {
                let feeds_it = match &feed.attribute {
                    FedAttribute::Name(name) => *name == attribute.name,
                    FedAttribute::Location(location) => placed && *location == attribute.location,
                };
                if !feeds_it {
                    continue;
                }
                let said = |text: &str| {
                    let said = words::words(text, false);
                    if said.iter().any(|word| word == "normal") {
                        Some(AttributeSource::Normal)
                    } else if said.iter().any(|word| word == "position" || word == "vertex") {
                        Some(AttributeSource::Position)
                    } else {
                        None
                    }
                };
                let holds =
                    said(&feed.buffer).map(|source| (source, feed.buffer.clone())).or_else(|| {
                        feed.data.as_deref().and_then(|data| Some((said(data)?, data.to_owned())))
                    });
                if let Some((source, buffer)) = holds
                    && source == source_of(spec)
                {
                    let file = file_name(submission, feed.file);
                    push(Evidence::Buffer { buffer, file, line: feed.line }, 1);
                }
            }
            if attribute_source(&attribute.name) == source_of(spec) {
                push(Evidence::Words, 1);
            }
        }
    }
    let meanings: Vec<String> = roles.iter().map(|role| role.meaning.clone()).collect();
    let names: Vec<String> = attributes.iter().map(|attribute| attribute.name.clone()).collect();
    let (mut chosen, review) = assign(candidates, &meanings, &names);
    bindings.review.extend(review);
    // A shader that names its normal `N`: the one float attribute of 3 or more components left.
    for (role, spec) in roles.iter().enumerate() {
        if chosen.iter().any(|(bound, _, _)| *bound == role) {
            continue;
        }
        let left: Vec<usize> = (0..attributes.len())
            .filter(|&target| {
                let ty = &attributes[target].glsl_type;
                !chosen.iter().any(|(_, bound, _)| *bound == target)
                    && (ty == "vec3" || ty == "vec4")
                    && explicit(rubric, command_line, &attributes[target].name).is_none()
                    && attribute_source(&attributes[target].name) == AttributeSource::Unfed
            })
            .collect();
        if let [only] = left[..] {
            chosen.push((role, only, Evidence::OnlyOneLeft));
        } else if spec.required {
            bindings.review.push(Review::Unbound {
                role: spec.name.clone(),
                meaning: spec.meaning.clone(),
                attribute: true,
            });
        }
    }
    chosen.sort_by_key(|(role, _, _)| *role);
    for (role, target, evidence) in chosen {
        let spec = roles[role];
        bindings.attributes.insert(attributes[target].name.clone(), source_of(spec));
        bindings.list.push(Binding {
            role: spec.name.clone(),
            meaning: spec.meaning.clone(),
            name: attributes[target].name.clone(),
            evidence,
        });
    }
}

impl Bindings {
    /// The bindings a student is told about: all but the lecture's own names.
    pub fn reported(&self) -> impl Iterator<Item = &Binding> {
        self.list.iter().filter(|binding| binding.evidence != Evidence::SameName)
    }

    /// The role a student's uniform (or member) is bound to.
    pub fn role_of(&self, name: &str) -> Option<&str> {
        self.uniforms.iter().find(|(leaf, _)| leaf.name == name).map(|(_, role)| role.as_str())
    }

    /// A scene's values by role as the student's program takes them, by the student's names:
    /// each bound uniform gets its role's value (a derived role's computed from the scene's), a
    /// struct uniform its bound members' values (the rest zero). A role nothing is bound to
    /// keeps its own name, so that the renderer lists it as a value no stage declares; a value
    /// under a name that is no role (the student's own values in their own scene) is passed on
    /// as it is, after the roles', so it wins.
    pub fn apply(&self, values: &BTreeMap<String, Vec<f32>>) -> BTreeMap<String, Vec<f32>> {
        let mut out: BTreeMap<String, Vec<f32>> = BTreeMap::new();
        for (leaf, role) in &self.uniforms {
            let value = match values.get(role) {
                Some(value) => Some(value.clone()),
                None => derived::value(role, &leaf.glsl_type, self.carriers, values),
            };
            let Some(value) = value else { continue };
            if leaf.name == leaf.uniform {
                out.insert(leaf.name.clone(), value);
                continue;
            }
            let numbers =
                out.entry(leaf.uniform.clone()).or_insert_with(|| vec![0.0; leaf.uniform_count]);
            for (slot, number) in numbers.iter_mut().skip(leaf.start).take(leaf.count).zip(value) {
                *slot = number;
            }
        }
        let bound_role = |name: &str| self.uniforms.iter().any(|(_, role)| role == name);
        for (name, value) in values {
            let is_role = self.roles.iter().any(|role| role == name);
            if is_role && bound_role(name) {
                continue;
            }
            if is_role && out.contains_key(name) {
                continue;
            }
            out.insert(name.clone(), value.clone());
        }
        out
    }

    /// A scene's values by role as `program` takes them ([`Bindings::apply`], then
    /// [`render::fit_uniforms`]), with the cuts made to fit its declarations.
    pub fn fitted(
        &self,
        program: &Program,
        values: &BTreeMap<String, Vec<f32>>,
    ) -> (BTreeMap<String, Vec<f32>>, Vec<crate::render::Truncation>) {
        crate::render::fit_uniforms(program, &self.apply(values))
    }

    /// The student's own values (by their names) keyed by role where the name is bound to a
    /// rubric role; the others keep their names.
    pub fn by_role(&self, values: &BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Vec<f64>> {
        let derived_role = |role: &str| DERIVED_ROLES.iter().any(|(name, _)| *name == role);
        values
            .iter()
            .map(|(name, value)| match self.role_of(name) {
                Some(role) if !derived_role(role) => (role.to_owned(), value.clone()),
                _ => (name.clone(), value.clone()),
            })
            .collect()
    }
}
