//! Probes of a student's pipeline: correct programs, however written, compute the lecture's
//! formula at every probe; each program of `tests/data/mistakes/` (and of the example class,
//! and each catalogue variant) is named by what it computes, or not named when no formula
//! establishes it; the attenuation law is fitted in the lecture's terms; a NaN that `max()`
//! hides is found on the student's line.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use shadegrade::intake::Submission;
use shadegrade::probe::{self, Judgement, Run};
use shadegrade::result::{CheckId, MistakeId};
use shadegrade::scene::rubric::Rubric;

fn probe_submission(submission: &Submission) -> (Run, Judgement) {
    let rubric = Rubric::builtin();
    let pair = shadegrade::intake::pick_pair(submission, None, None).unwrap();
    let program = shadegrade::glsl::compile_program(submission, pair.vertex, pair.fragment);
    assert!(program.linked(), "{}", submission.path.display());
    let bindings = shadegrade::bind::bind(&rubric, &BTreeMap::new(), &program, submission);
    let pipeline = probe::pipeline(&program, &bindings).unwrap();
    let run =
        probe::run(submission, &program, &bindings, &pipeline, probe::hw22::probes()).unwrap();
    let judgement = probe::judge(&run);
    (run, judgement)
}

fn probed(path: &Path) -> (Run, Judgement) {
    probe_submission(&shadegrade::intake::load(path).unwrap())
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn mistakes() -> PathBuf {
    root().join("tests/data/mistakes")
}

#[test]
fn correct_programs_compute_the_lecture_s_formula_at_every_probe() {
    let correct = [
        root().join("submissions/kim_reference.c"),
        root().join("submissions/park_per_fragment.c"),
        root().join("submissions/jung_core330.c"),
        root().join("submissions/kang_rawstring.cpp"),
        root().join("submissions/han_blown_out.c"),
        mistakes().join("control_per_fragment.cpp"),
        mistakes().join("control_clamp_vec3.c"),
        mistakes().join("control_helper_files"),
    ];
    for path in correct {
        let (run, judgement) = probed(&path);
        for (probe, sample) in run.probes.iter().zip(&run.samples) {
            for (got, name) in [(sample.got, "f32"), (sample.got_f64, "f64")] {
                let got =
                    got.unwrap_or_else(|| panic!("{}: {} discarded", path.display(), probe.id));
                for c in 0..3 {
                    assert!(
                        (got[c] - sample.expected[c]).abs() < 1e-5,
                        "{}: {} in {name}: {got:?}, the lecture's formula {:?}",
                        path.display(),
                        probe.id,
                        sample.expected
                    );
                }
            }
            // However the program is written, nothing it computes leaves the lecture's
            // quantities for good.
            assert_eq!(sample.divergence, None, "{}: {}", path.display(), probe.id);
        }
        assert_eq!(judgement.wrong, Vec::new(), "{}", path.display());
        assert!(!judgement.transform_wrong, "{}", path.display());
        assert_eq!(judgement.mistake, None, "{}", path.display());
        assert_eq!(judgement.non_finite, None, "{}", path.display());
        assert!(judgement.law.is_some_and(|law| law.is_lecture()), "{}", path.display());
    }
}

#[derive(serde::Deserialize)]
struct Expected {
    program: Vec<ExpectedProgram>,
}

#[derive(serde::Deserialize)]
struct ExpectedProgram {
    file: String,
    quantity: String,
    mistake: String,
    line: u32,
    line_file: String,
    #[serde(default)]
    also: Vec<u32>,
    #[serde(default)]
    unstable: bool,
    powers: Option<[f64; 2]>,
    seen: Option<bool>,
}

/// The check whose quantity a program of the set gets wrong (`None`: a position, a NaN, or
/// nothing).
fn check_of(quantity: &str) -> Option<CheckId> {
    match quantity {
        "ambient" => Some(CheckId::Ambient),
        "diffuse" | "light_vector" | "normal" | "color" => Some(CheckId::Diffuse),
        "attenuation" | "distance" => Some(CheckId::Attenuation),
        "transform" | "nan" | "none" => None,
        other => panic!("unknown quantity {other}"),
    }
}

#[test]
fn every_program_of_the_mistake_set_is_named_by_what_it_computes_or_not_at_all() {
    let text = std::fs::read_to_string(mistakes().join("expected.toml")).unwrap();
    let expected: Expected = toml::from_str(&text).unwrap();
    assert!(expected.program.len() >= 25, "{} programs", expected.program.len());
    let (mut named, mut to_name, mut wrong_names, mut lines, mut wrong_lines) = (0, 0, 0, 0, 0);
    let (mut located, mut to_locate) = (0, 0);

    let mut failures = Vec::new();
    for program in &expected.program {
        let (_, judgement) = probed(&mistakes().join(&program.file));
        let found = judgement
            .non_finite
            .as_ref()
            .map(|_| MistakeId::NanOutput)
            .or(judgement.mistake.as_ref().map(|(id, _)| *id));
        let want = MistakeId::from_name(&program.mistake);
        if want.is_some() {
            to_name += 1;
        }
        match (want, found) {
            (Some(want), Some(found)) if want == found => named += 1,
            (_, Some(found)) => {
                wrong_names += 1;
                failures
                    .push(format!("{}: named {found}, expected {}", program.file, program.mistake));
            }
            (Some(want), None) => {
                failures.push(format!("{}: not named, expected {want}", program.file))
            }
            (None, None) => {}
        }
        // The wrong quantity is found under its check, unless it is too small to see.
        if let Some(check) = check_of(&program.quantity)
            && program.seen != Some(false)
            && judgement.wrong_of(check).is_none()
        {
            failures.push(format!("{}: no wrong {check} found", program.file));
        }
        if program.quantity == "transform" && !judgement.transform_wrong {
            failures.push(format!("{}: the position is not found wrong", program.file));
        }
        if program.quantity == "none" && !judgement.wrong.is_empty() {
            failures.push(format!("{}: a correct program found wrong", program.file));
        }
        if let Some([b, c]) = program.powers {
            match judgement.law {
                Some(law) if (law.b.power - b).abs() < 0.01 && (law.c.power - c).abs() < 0.01 => {}
                law => failures
                    .push(format!("{}: law {law:?}, expected powers {b}, {c}", program.file)),
            }
        }
        // Every line given (the first NaN's, a wrong quantity's) must be the student's.
        let given = judgement.non_finite.iter().chain(judgement.wrong.iter().map(|w| &w.evidence));
        if program.quantity != "none" && program.seen != Some(false) {
            to_locate += 1;
            if given.clone().any(|evidence| evidence.line.is_some()) {
                located += 1;
            } else {
                println!(
                    "{}: no line given (the mistake is on line {})",
                    program.file, program.line
                );
            }
        }
        for evidence in given.filter(|evidence| evidence.line.is_some()) {
            lines += 1;
            let what = evidence.expression.as_deref().unwrap_or("NaN");
            let line_file = Path::new(&program.line_file).file_name().unwrap().to_str();
            let right_line = evidence
                .line
                .is_some_and(|line| line == program.line || program.also.contains(&line));
            if evidence.file.as_deref() != line_file || !right_line {
                wrong_lines += 1;
                failures.push(format!(
                    "{}: line for {} at {:?}:{:?} (`{what}`), expected {}:{}",
                    program.file,
                    evidence.probe,
                    evidence.file,
                    evidence.line,
                    program.line_file,
                    program.line
                ));
            } else {
                let line = evidence.line.unwrap_or(0);
                println!("{}: line {line} (`{what}`) at {}", program.file, evidence.probe);
            }
        }
    }
    println!(
        "probes: {named} of {to_name} named right, {wrong_names} named wrongly, {lines} lines \
         given, {wrong_lines} wrong; a line for {located} of {to_locate} mistaken programs; over \
         {} programs",
        expected.program.len()
    );
    assert!(failures.is_empty(), "{failures:#?}");
    assert_eq!((named, wrong_names, wrong_lines), (to_name, 0, 0));
}

#[test]
fn the_example_class_s_mistakes_are_named_by_what_they_compute() {
    for (file, want) in [
        ("lim_no_diffuse_clamp.c", Some(MistakeId::NoDiffuseClamp)),
        ("oh_attenuation_missing.c", Some(MistakeId::AttenuationMissing)),
        ("shin_attenuation_on_ambient.c", Some(MistakeId::AttenuationOnAmbient)),
        ("song_missing_ambient.c", Some(MistakeId::MissingAmbient)),
        ("kwon_normal_not_normalized.c", Some(MistakeId::NormalNotNormalized)),
        ("seo_light_reversed.c", Some(MistakeId::LightVectorReversed)),
        ("baek_transform_order.c", Some(MistakeId::TransformOrder)),
        ("choi_glsl120.c", Some(MistakeId::WrongNormalMatrix)),
        // Flat shading computes the lecture's colour at every vertex: the probes see nothing
        // (the pictures show it), and the too-dark and blown-out programs differ only in
        // their own values.
        ("jang_flat_shading.c", None),
        ("yoon_too_dark.c", None),
        ("han_blown_out.c", None),
    ] {
        let (_, judgement) = probed(&root().join("submissions").join(file));
        assert_eq!(judgement.mistake.as_ref().map(|(id, _)| *id), want, "{file}");
    }
}

/// The lines the example class's mistakes get: the student's, or where a right value is first
/// used without the missing operation (kwon's N, computed on 37, is not normalized where
/// dot(L, N) uses it on 41). Programs whose mistake computes nothing get none.
#[test]
fn the_example_class_s_mistakes_are_given_the_student_s_lines() {
    for (file, want) in [
        ("baek_transform_order.c", Some((44, "utranslate * uscale"))),
        ("choi_glsl120.c", Some((31, "uscale * utranslate * aNormal"))),
        ("kwon_normal_not_normalized.c", Some((41, "dot(L, N)"))),
        ("lim_no_diffuse_clamp.c", Some((41, "cosTheta * light_diffuse"))),
        ("seo_light_reversed.c", Some((37, "vPosition.xyz - light_position.xyz"))),
        ("shin_attenuation_on_ambient.c", Some((42, "(ambient + diffuse) / denom"))),
        ("oh_attenuation_missing.c", None),
        ("song_missing_ambient.c", None),
        ("jang_flat_shading.c", None),
    ] {
        let (_, judgement) = probed(&root().join("submissions").join(file));
        let given: Vec<_> = judgement
            .wrong
            .iter()
            .filter_map(|wrong| Some((wrong.evidence.line?, wrong.evidence.expression.clone()?)))
            .collect();
        match want {
            Some((line, expression)) => {
                assert!(!given.is_empty(), "{file}: no line");
                for (got_line, got_expression) in &given {
                    assert_eq!((*got_line, got_expression.as_str()), (line, expression), "{file}");
                }
            }
            None => assert_eq!(given, Vec::new(), "{file}"),
        }
    }
}

#[test]
fn each_catalogue_variant_is_named_its_own_mistake() {
    for mistake in shadegrade::phong::mistakes::CATALOGUE {
        let (vertex, fragment) = mistake.shaders();
        let submission = shadegrade::reference::from_shaders(
            &format!("mistake/{}", mistake.id),
            &vertex,
            &fragment,
        );
        let (_, judgement) = probe_submission(&submission);
        let found = judgement.mistake.as_ref().map(|(id, _)| *id);
        if mistake.id == MistakeId::FlatShading {
            assert_eq!(found, None, "flat shading is right at every vertex");
            assert!(judgement.wrong.is_empty());
        } else {
            assert_eq!(found, Some(mistake.id), "{:?}", judgement.wrong);
        }
    }
}

#[test]
fn a_named_mistake_carries_the_probe_that_shows_it() {
    let (run, judgement) = probed(&root().join("submissions/lim_no_diffuse_clamp.c"));
    let (id, evidence) = judgement.mistake.clone().unwrap();
    assert_eq!(id, MistakeId::NoDiffuseClamp);
    // The worst probe is on the dark side, where the lecture clamps to the ambient alone.
    assert!(evidence.n_dot_l < 0.0, "{evidence:?}");
    let got = evidence.got.unwrap();
    for (got, expected) in got.iter().zip(evidence.expected) {
        assert!(*got < expected - probe::TOLERANCE, "{evidence:?}");
    }
    assert!(
        evidence.inputs.contains_key("light_position") && evidence.inputs.contains_key("normal")
    );
    let index = run.probes.iter().position(|probe| probe.id == evidence.probe).unwrap();
    assert_eq!(run.samples[index].expected, evidence.expected);
    // The line where the unclamped l.n first enters a computation the lecture does not make.
    assert_eq!(evidence.file.as_deref(), Some("lim_no_diffuse_clamp.c"));
    assert_eq!(evidence.line, Some(41), "{evidence:?}");
    assert!(evidence.expression.as_deref().is_some_and(|e| e.contains("cosTheta")), "{evidence:?}");
    assert_eq!(evidence.operation, None, "not a NaN");
}

#[test]
fn the_attenuation_law_is_fitted_in_the_lecture_s_terms() {
    let (_, judgement) = probed(&mistakes().join("att_linear_c.cpp"));
    let law = judgement.law.unwrap();
    assert!((law.b.power - 1.0).abs() < 1e-3 && (law.c.power - 1.0).abs() < 1e-3, "{law:?}");
    assert!((law.b.factor - 1.0).abs() < 1e-3 && (law.c.factor - 1.0).abs() < 1e-3, "{law:?}");
    assert!(!law.is_lecture());
    // Missing attenuation fits no law of the form a + k d^p + k' d^q: the terms do not add up.
    let (_, judgement) = probed(&root().join("submissions/oh_attenuation_missing.c"));
    assert_eq!(judgement.law, None);
}

/// The stability notes of the program at `path` (`probe::stability`).
fn stability_notes(path: &Path) -> Vec<probe::stability::Unstable> {
    let submission = shadegrade::intake::load(path).unwrap();
    let rubric = Rubric::builtin();
    let pair = shadegrade::intake::pick_pair(&submission, None, None).unwrap();
    let program = shadegrade::glsl::compile_program(&submission, pair.vertex, pair.fragment);
    let bindings = shadegrade::bind::bind(&rubric, &BTreeMap::new(), &program, &submission);
    let pipeline = probe::pipeline(&program, &bindings).unwrap();
    probe::stability::check(&submission, &program, &bindings, &pipeline, &probe::hw22::extremes())
        .unwrap()
}

#[test]
fn stability_notes_come_only_where_the_student_s_way_of_computing_breaks() {
    // The lecture's own program and the example class's correct ones: f32 loses precision at
    // some extremes for them too, which is no note.
    for file in ["kim_reference.c", "park_per_fragment.c", "jung_core330.c", "kang_rawstring.cpp"] {
        let notes = stability_notes(&root().join("submissions").join(file));
        assert_eq!(notes, Vec::new(), "{file}");
    }
    let text = std::fs::read_to_string(mistakes().join("expected.toml")).unwrap();
    let expected: Expected = toml::from_str(&text).unwrap();
    let mut noted = Vec::new();
    for program in &expected.program {
        let notes = stability_notes(&mistakes().join(&program.file));
        if !notes.is_empty() {
            noted.push(program.file.as_str());
        }
        // A program wrong inside the course's inputs may break at the extremes too; the notes
        // are asserted for the correct ones.
        if program.quantity == "none" {
            assert_eq!(!notes.is_empty(), program.unstable, "{}: {notes:#?}", program.file);
        }
        if program.unstable {
            let note = &notes[0];
            assert!(note.probe.starts_with("extreme.d1e-6"), "{note:?}");
            let (got, lecture) = (note.got.unwrap(), note.lecture);
            assert!(got.iter().zip(lecture).all(|(g, l)| *g < l), "{note:?}");
        }
    }
    println!("stability notes: {noted:?}");
}
