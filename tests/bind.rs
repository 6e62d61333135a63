//! Binding by role: programs that rename the lecture's inputs (tests/data/bind/, each its own
//! student-style program) get the marks the lecture's names would, with the binding said;
//! the words of names, the C program's evidence, `--bind` and the rubric's `[bind]`, defaults
//! for the roles a scene leaves out, and the review flag.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use shadegrade::bind::{self, Evidence, Review, words};
use shadegrade::scene::rubric::{self, Rubric};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bind").join(name)
}

#[derive(serde::Deserialize)]
struct Expected {
    program: Vec<ExpectedProgram>,
}

#[derive(serde::Deserialize)]
struct ExpectedProgram {
    file: String,
    score: f64,
    review: bool,
    bindings: BTreeMap<String, String>,
}

/// The bindings of a submission under `rubric`, as grading makes them (no rendering).
fn bindings_of(path: &Path, rubric: &Rubric, command_line: &[(&str, &str)]) -> bind::Bindings {
    let submission = shadegrade::intake::load(path).unwrap();
    let pair = shadegrade::intake::pick_pair(&submission, None, None).unwrap();
    let program = shadegrade::glsl::compile_program(&submission, pair.vertex, pair.fragment);
    assert!(program.linked(), "{} compiles", path.display());
    let command_line: BTreeMap<String, String> =
        command_line.iter().map(|(name, role)| ((*name).to_owned(), (*role).to_owned())).collect();
    bind::bind(rubric, &command_line, &program, &submission)
}

fn bound(bindings: &bind::Bindings) -> BTreeMap<String, String> {
    bindings.list.iter().map(|binding| (binding.role.clone(), binding.name.clone())).collect()
}

#[test]
fn renamed_programs_get_full_marks_with_their_bindings_said() {
    let text = std::fs::read_to_string(data("expected.toml")).unwrap();
    let expected: Expected = toml::from_str(&text).unwrap();
    assert!(expected.program.len() >= 10, "the programs are listed");
    let mut wrong = Vec::new();
    for program in &expected.program {
        let result = crate::grade::grade(&program.file, &data(&program.file));
        let bindings = bindings_of(&data(&program.file), &Rubric::builtin(), &[]);
        let got = bound(&bindings);
        if got != program.bindings {
            wrong.push(format!(
                "{}: bound\n    {got:?}\n  expected\n    {:?}",
                program.file, program.bindings
            ));
        }
        if (result.score - program.score).abs() > 1e-9 {
            wrong.push(format!(
                "{}: {} points, expected {}",
                program.file, result.score, program.score
            ));
        }
        if result.review.is_empty() == program.review {
            wrong.push(format!(
                "{}: review {:?}, expected {}",
                program.file, result.review, program.review
            ));
        }
        // Every binding not by the lecture's name is in the result, with its reason.
        let reported: Vec<&str> = result.bindings.iter().map(|b| b.name.as_str()).collect();
        for binding in bindings.reported() {
            if !reported.contains(&binding.name.as_str()) {
                wrong.push(format!("{}: `{}` is not reported", program.file, binding.name));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_lecture_s_names_bind_by_name_and_nothing_is_reported() {
    for file in ["submissions/kim_reference.c", "submissions/jung_core330.c"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let bindings = bindings_of(&path, &Rubric::builtin(), &[]);
        assert_eq!(bindings.reported().count(), 0, "{file}: {:?}", bindings.list);
        assert!(bindings.review.is_empty(), "{file}: {:?}", bindings.review);
        assert_eq!(bindings.list.len(), 10, "{file}: all ten roles by name: {:?}", bindings.list);
        let result = crate::grade::grade(file, &path);
        assert!(result.bindings.is_empty() && result.review.is_empty(), "{file}");
    }
}

#[test]
fn the_c_program_s_arrays_decide_where_the_names_say_nothing() {
    let bindings = bindings_of(&data("c_arrays_say.c"), &Rubric::builtin(), &[]);
    let light = bindings.list.iter().find(|binding| binding.role == "light_position").unwrap();
    match &light.evidence {
        Evidence::Variable { variable, file, line } => {
            assert_eq!(variable, "light_pos");
            assert_eq!(file, "c_arrays_say.c");
            assert!(*line > 0);
        }
        other => panic!("the light is read from the C array, not {other:?}"),
    }
    // Attributes fed by location only: the buffers' names decide.
    let bindings = bindings_of(&data("attrib_by_location.c"), &Rubric::builtin(), &[]);
    for (role, name, buffer) in
        [("aPosition", "inA", "vbo_positions"), ("aNormal", "inB", "vbo_normals")]
    {
        let binding = bindings.list.iter().find(|binding| binding.role == role).unwrap();
        assert_eq!(binding.name, name);
        assert!(
            matches!(&binding.evidence, Evidence::Buffer { buffer: b, .. } if b == buffer),
            "{role}: {:?}",
            binding.evidence
        );
    }
}

#[test]
fn bind_on_the_command_line_and_in_the_rubric_decides_over_every_guess() {
    // ambiguous.c: two ambient colours with equal evidence are flagged...
    let path = data("ambiguous.c");
    let bindings = bindings_of(&path, &Rubric::builtin(), &[]);
    assert!(
        bindings.review.iter().any(|review| matches!(review, Review::Ambiguous { .. })),
        "{:?}",
        bindings.review
    );
    // ...and an instructor's --bind settles it.
    let bindings = bindings_of(&path, &Rubric::builtin(), &[("ambientColor", "material_ambient")]);
    assert!(bindings.review.is_empty(), "{:?}", bindings.review);
    let chosen = bindings.list.iter().find(|binding| binding.name == "ambientColor").unwrap();
    assert_eq!(
        (chosen.role.as_str(), &chosen.evidence),
        ("material_ambient", &Evidence::CommandLine)
    );
    // The rubric's [bind] table reads a course's own names: u0..u5 of c_arrays_say.c taken the
    // other way round are read as the rubric says, against the C program's arrays.
    let text = format!("{}\n[bind]\nu0 = \"light_diffuse\"\n", rubric::HW22);
    let course = rubric::parse(Path::new("course.toml"), &text).unwrap();
    let bindings = bindings_of(&data("c_arrays_say.c"), &course, &[]);
    let u0 = bindings.list.iter().find(|binding| binding.name == "u0").unwrap();
    assert_eq!((u0.role.as_str(), &u0.evidence), ("light_diffuse", &Evidence::Rubric));
    // A [bind] to a role that does not exist names the line.
    let text = format!("{}\n[bind]\nu0 = \"light_colour\"\n", rubric::HW22);
    let error = rubric::parse(Path::new("course.toml"), &text).unwrap_err().to_string();
    assert!(
        error.contains("course.toml:") && error.contains("`light_colour` is not a role"),
        "{error}"
    );
}

#[test]
fn names_read_as_their_words() {
    let said = |name: &str, matrix: bool| words::words(name, matrix).join(" ");
    assert_eq!(said("uLightPos", false), "light position");
    assert_eq!(said("u_light_position", false), "light position");
    assert_eq!(said("light.position", false), "light position");
    assert_eq!(said("Ka", false), "material ambient");
    assert_eq!(said("uMVP", true), "model view projection");
    assert_eq!(said("MVPMatrix", true), "model view projection matrix");
    assert_eq!(said("m_matrix", true), "model matrix");
    assert_eq!(said("projMat", true), "projection matrix");
    assert_eq!(said("matAmb", false), "material ambient");
    assert_eq!(said("utranslate", true), "translate");
    assert_eq!(said("lightpos", false), "light position");
    // A location variable's `loc` says where a uniform is, not a position.
    assert_eq!(words::location_words("light_ambient_loc").join(" "), "light ambient");
    assert_eq!(words::location_words("lightPosLoc").join(" "), "light position");

    let reading = |text: &str| vec![words::reading(text)];
    let score = |role: &str, name: &str| words::score(&reading(role), &words::words(name, false));
    assert!(score("position light", "uLightPos") > score("position light", "position"));
    assert_eq!(score("position light", "viewPos"), 0, "the eye is not the light");
    assert_eq!(score("position light", "u_eyePos"), 0);
    assert!(score("position light", "LightPosition1") > score("position light", "LightPosition2"));
    assert_eq!(score("ambient light", "AmbientProduct"), 0, "a product is not the light");
    let matrix = |role: &str, name: &str| words::score(&reading(role), &words::words(name, true));
    assert!(matrix("model matrix", "model") > matrix("model view matrix", "model"));
    assert!(matrix("model view matrix", "ModelView") > matrix("model matrix", "ModelView"));
    assert!(
        matrix("model view projection matrix", "u_ModelViewProjectionMatrix")
            > matrix("model view matrix", "u_ModelViewProjectionMatrix")
    );
}

#[test]
fn a_role_nothing_reads_as_flags_the_submission_for_review() {
    // The lecture's program without its light: every required role but the light's is bound.
    let vertex = shadegrade::reference::VERTEX_SHADER
        .replace("uniform vec4 light_position;", "")
        .replace("light_position.xyz", "vec3(2.0, 2.0, -2.0)");
    let result = crate::grade::grade_shaders(
        "bind_no_light",
        &vertex,
        shadegrade::reference::FRAGMENT_SHADER,
    );
    assert_eq!(result.review.len(), 1, "{:?}", result.review);
    assert!(result.review[0].contains("the light's position"), "{:?}", result.review);
    // A flag, not a status or a deduction: the hard-coded light is the lecture's, so the
    // lecture's scenes whose light is elsewhere are what costs the points.
    assert_eq!(result.status, shadegrade::grade::Status::Graded);
}

#[test]
fn every_scene_sets_every_role_with_a_default_so_a_light_divided_by_w_is_defined() {
    let rubric = Rubric::builtin();
    for scene in &rubric.scenes {
        for role in &rubric.roles {
            if role.default.is_some() {
                assert!(scene.uniforms.contains_key(&role.name), "{}: {}", scene.name, role.name);
            }
        }
        let w = scene.uniforms["light_position"][3];
        assert!(w != 0.0, "{}: the light has w = {w}", scene.name);
    }
    // A correct shader that reads the light as a homogeneous point.
    let vertex = shadegrade::reference::VERTEX_SHADER.replace(
        "light_position.xyz - vPosition.xyz",
        "light_position.xyz / light_position.w - vPosition.xyz",
    );
    assert_ne!(vertex, shadegrade::reference::VERTEX_SHADER);
    let result = crate::grade::grade_shaders(
        "bind_light_over_w",
        &vertex,
        shadegrade::reference::FRAGMENT_SHADER,
    );
    assert_eq!(result.score, 20.0, "{:?}", result.checks);
    assert!(result.mistakes.is_empty(), "{:?}", result.mistakes);
}

#[test]
fn a_wrong_binding_on_the_command_line_is_a_tool_error_naming_the_roles() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_shadegrade"))
        .args(["check", "submissions/kim_reference.c", "--bind", "uLightPos=light_pos"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("`light_pos` is not a role") && stderr.contains("light_position"),
        "{stderr}"
    );
}

#[test]
fn a_program_that_never_enables_the_depth_test_is_warned_and_flagged() {
    let original = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions/kim_reference.c"),
    )
    .unwrap();
    let without = original.replace("glEnable(GL_DEPTH_TEST);", "");
    assert_ne!(without, original, "the reference program enables the depth test");
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bind_no_depth_test");
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("main.c");
    std::fs::write(&path, &without).unwrap();
    let submission = shadegrade::intake::load(&path).unwrap();
    let warning = submission
        .diagnostics
        .iter()
        .find(|diagnostic| diagnostic.message.contains("GL_DEPTH_TEST"))
        .unwrap_or_else(|| panic!("{:?}", submission.diagnostics));
    let draw_line = without.lines().position(|line| line.contains("glDrawElements")).unwrap() + 1;
    assert_eq!(warning.line as usize, draw_line, "at the first draw call");
    assert_eq!(submission.host_problems, [shadegrade::intake::HostProblem::DepthTestNeverEnabled]);
    let result = crate::grade::grade("bind_no_depth_test", &path);
    assert_eq!(result.score, 20.0, "a warning, never a deduction");
    assert_eq!(result.review.len(), 1, "{:?}", result.review);
    // With the depth test, nothing to say.
    let kim = crate::grade::grade(
        "kim",
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions/kim_reference.c"),
    );
    assert!(kim.review.is_empty(), "{:?}", kim.review);
}
