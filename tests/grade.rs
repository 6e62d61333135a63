//! Grading one submission: the reference and correct variants get full marks with margin, every
//! catalogue mistake fails the check it targets and is named, broken input is a status.
//! (The example class in `submissions/` is graded in `tests/class.rs`.)

use std::path::Path;
use std::sync::{Mutex, OnceLock};

use shadegrade::grade::{GradeOptions, Grader, MistakeId, Status, SubmissionResult};
use shadegrade::phong::mistakes::CATALOGUE;
use shadegrade::scene::rubric::Rubric;

/// One grader for the whole test binary: the device and the reference images are made once.
pub fn grader() -> &'static Mutex<Grader> {
    static GRADER: OnceLock<Mutex<Grader>> = OnceLock::new();
    GRADER.get_or_init(|| {
        Mutex::new(
            Grader::new(GradeOptions::new(Rubric::builtin()))
                .unwrap_or_else(|error| panic!("cannot grade: {error}")),
        )
    })
}

/// A second shared grader that judges by the pictures alone (no probes): the image thresholds'
/// calibration.
pub fn pictures_grader() -> &'static Mutex<Grader> {
    static GRADER: OnceLock<Mutex<Grader>> = OnceLock::new();
    GRADER.get_or_init(|| {
        let options = GradeOptions { probes: false, ..GradeOptions::new(Rubric::builtin()) };
        Mutex::new(Grader::new(options).unwrap_or_else(|error| panic!("cannot grade: {error}")))
    })
}

/// [`grade_with_frames`] by the pictures alone.
pub fn grade_pictures_with_frames(
    id: &str,
    path: &Path,
) -> (SubmissionResult, shadegrade::grade::Graded) {
    let mut grader = pictures_grader().lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut images = shadegrade::report::images::ImageWriter::new();
    shadegrade::batch::grade_one(&mut grader, &mut images, id, path, None)
}

/// Grades one submission as `check` does, with the shared grader.
pub fn grade(id: &str, path: &Path) -> SubmissionResult {
    grade_with_frames(id, path).0
}

/// [`grade`], with what grading made (the frames, the program).
pub fn grade_with_frames(id: &str, path: &Path) -> (SubmissionResult, shadegrade::grade::Graded) {
    let mut grader = grader().lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut images = shadegrade::report::images::ImageWriter::new();
    shadegrade::batch::grade_one(&mut grader, &mut images, id, path, None)
}

/// Writes shaders as files of a submission folder and grades it.
pub fn grade_shaders(name: &str, vertex: &str, fragment: &str) -> SubmissionResult {
    grade_shaders_with_frames(name, vertex, fragment).0
}

/// [`grade_shaders`], with what grading made.
pub fn grade_shaders_with_frames(
    name: &str,
    vertex: &str,
    fragment: &str,
) -> (SubmissionResult, shadegrade::grade::Graded) {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("grade").join(name);
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("shader.vert"), vertex).unwrap();
    std::fs::write(folder.join("shader.frag"), fragment).unwrap();
    grade_with_frames(name, &folder)
}

fn summary(result: &SubmissionResult) -> String {
    let checks: Vec<String> = result
        .checks
        .iter()
        .map(|check| {
            format!("  {} {}/{} {}", check.id, check.score, check.max_score, check.message)
        })
        .collect();
    let mistakes: Vec<&str> = result.mistakes.iter().map(|mistake| mistake.id.as_str()).collect();
    format!(
        "{} {:?} {}/{} mistakes {mistakes:?}\n{}",
        result.id,
        result.status,
        result.score,
        result.max_score,
        checks.join("\n")
    )
}

#[test]
fn the_reference_in_both_forms_gets_full_marks() {
    let result = grade_shaders(
        "reference",
        shadegrade::reference::VERTEX_SHADER,
        shadegrade::reference::FRAGMENT_SHADER,
    );
    assert_eq!((result.status, result.score), (Status::Graded, 20.0), "{}", summary(&result));
    assert!(result.mistakes.is_empty(), "{}", summary(&result));
    let result = grade_shaders(
        "per_fragment",
        shadegrade::reference::PER_FRAGMENT_VERTEX_SHADER,
        shadegrade::reference::PER_FRAGMENT_FRAGMENT_SHADER,
    );
    assert_eq!((result.status, result.score), (Status::Graded, 20.0), "{}", summary(&result));
}

#[test]
fn every_catalogue_mistake_fails_its_check_and_is_named() {
    let mut report = String::new();
    let mut wrong = Vec::new();
    for mistake in CATALOGUE {
        let (vertex, fragment) = mistake.shaders();
        let result = grade_shaders(mistake.id.as_str(), &vertex, &fragment);
        report.push_str(&summary(&result));
        report.push('\n');
        let target = result
            .checks
            .iter()
            .find(|check| check.id == mistake.id.check())
            .expect("the check runs");
        let named = result.mistakes.iter().any(|named| named.id == mistake.id);
        if target.passed || !named || result.score >= result.max_score {
            wrong.push(mistake.id);
        }
    }
    eprintln!("{report}");
    assert!(wrong.is_empty(), "mistakes not caught or not named: {wrong:?}\n{report}");
}

#[test]
fn broken_input_is_a_status_not_a_failure() {
    let result = grade("missing", Path::new("no/such/submission.c"));
    assert_eq!(result.status, Status::InvalidInput);
    assert_eq!(result.score, 0.0);
    let result = grade(
        "semicolon",
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions/lee_missing_semicolon.c"),
    );
    assert_eq!(result.status, Status::CompileError);
    let diagnostic = result
        .diagnostics
        .iter()
        .find(|d| d.severity == shadegrade::diag::Severity::Error)
        .unwrap();
    assert_eq!((diagnostic.line, diagnostic.column), (32, 6));
    assert!(diagnostic.rendered.contains("float denom"), "{}", diagnostic.rendered);
}

#[test]
fn grading_is_deterministic_but_for_the_time_taken() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions/lim_no_diffuse_clamp.c");
    let mut first = grade("lim", &path);
    let mut second = grade("lim", &path);
    first.seconds = 0.0;
    second.seconds = 0.0;
    assert_eq!(serde_json::to_string(&first).unwrap(), serde_json::to_string(&second).unwrap());
    // Each failed check names the rubric scenes it failed in (the report's hardest scenes);
    // a passed check names none.
    let diffuse = first.checks.iter().find(|check| check.id.as_str() == "diffuse").unwrap();
    assert!(!diffuse.passed);
    assert!(diffuse.failed_scenes.iter().any(|scene| scene == "diffuse_ambient_1"), "{diffuse:?}");
    let mut unique = diffuse.failed_scenes.clone();
    unique.dedup();
    assert_eq!(unique, diffuse.failed_scenes, "each scene once");
    assert!(first.checks.iter().filter(|check| check.passed).all(|c| c.failed_scenes.is_empty()));
}

#[test]
fn garbage_and_empty_input_are_statuses() {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("grade").join("garbage");
    std::fs::create_dir_all(&folder).unwrap();
    let bytes: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
    std::fs::write(folder.join("main.c"), bytes).unwrap();
    let result = grade("garbage", &folder);
    assert_eq!(result.status, Status::NoShaders, "{}", summary(&result));
    assert_eq!(result.checks.len(), 6);
    assert!(result.checks.iter().all(|check| check.score == 0.0));
    let empty = Path::new(env!("CARGO_TARGET_TMPDIR")).join("grade").join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert_eq!(grade("empty", &empty).status, Status::NoShaders);
}

/// The f64 model of `phong` drawn by its own rasterizer under a rubric scene, as 8-bit RGBA with
/// its coverage: an oracle that shares no code with the GLSL reference or with wgpu.
fn cpu_model(
    prepared: &shadegrade::grade::PreparedScene,
    interpolation: shadegrade::phong::Interpolation,
) -> (Vec<u8>, Vec<bool>) {
    use shadegrade::phong::{Lighting, Transform};
    let uniforms = prepared.scene.uniforms_for(&prepared.mesh);
    let image = shadegrade::phong::render_reference(
        &prepared.mesh.positions,
        &prepared.mesh.normals,
        &prepared.mesh.triangles,
        &Lighting::from_uniforms(&uniforms),
        &Transform::from_uniforms(&uniforms),
        prepared.scene.resolution,
        prepared.scene.background,
        interpolation,
    )
    .expect("a rubric scene is defined");
    (image.to_rgba8(), image.coverage)
}

/// Correct programs written differently from the lecture's (`tests/data/correct/`: GLSL 1.10
/// with helper functions and no inverse(), GLSL 3.30 core per fragment, GLSL ES 3.00) get full
/// marks, and their images are checked against oracles the grader does not choose between:
///
/// - the per-vertex reference alone (the lecture's shaders): the per-vertex programs compute
///   the same function in other words, measured mean 0.0001 steps and no pixel over 24; the
///   per-fragment one still matches it on its own, measured mean 2.45 and 1.66% of the pixels
///   over 24 steps, both in nonuniform_scale (margins 1.55 steps and 0.34 points of percent);
/// - `phong`'s f64 model drawn by its own rasterizer in the program's interpolation, away from
///   silhouettes: at most one step, measured one step (f32 rounding), on every rubric scene.
///
/// (The per-fragment program normalizes its normal in both stages, as the f64 model does; one
/// that interpolates the unnormalized normal, as the grader's own per-fragment form does,
/// differs from the model by up to 31 steps under the non-uniform scale, and is graded against
/// that form.)
#[test]
fn correct_programs_written_differently_match_the_lecture_and_the_f64_model() {
    use shadegrade::phong::Interpolation;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/correct");
    for (name, interpolation, max_mean, max_bad) in [
        ("helpers_110", Interpolation::PerVertex, 0.01, 0.0),
        ("per_fragment_330", Interpolation::PerFragment, 2.5, 0.017),
        ("es300", Interpolation::PerVertex, 0.01, 0.0),
    ] {
        let (result, graded) = grade_with_frames(name, &root.join(name));
        assert_eq!((result.status, result.score), (Status::Graded, 20.0), "{}", summary(&result));
        assert!(result.mistakes.is_empty(), "{}", summary(&result));
        let grader = grader().lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        for (index, prepared) in grader.scenes().iter().enumerate() {
            let scene = &prepared.scene.name;
            let student = &graded.frames[index];
            let lecture = shadegrade::checks::agreement(student, &grader.reference_frames()[index]);
            assert!(
                lecture.n_pixels > 10_000
                    && lecture.mean_step <= max_mean
                    && lecture.bad_fraction <= max_bad,
                "{name} in {scene}, against the per-vertex reference: {lecture:?}"
            );
            let (model, coverage) = cpu_model(prepared, interpolation);
            let [width, height] = prepared.scene.resolution;
            let edges =
                shadegrade::compare::edge_mask(&[&student.coverage, &coverage], width, height, 1);
            let difference =
                shadegrade::compare::difference(&model, &student.rgba8, width, height, &edges);
            assert!(
                difference.max_channel_interior <= 1,
                "{name} in {scene}, against the f64 model: {difference:?}"
            );
        }
    }
}

/// Catalogue mistakes written into a program that is not the lecture's (the GLSL ES 3.00 one
/// of `tests/data/correct/`), so that the images diagnosis compares are not the very ones its
/// variants render (distance 0): each is still named. (The example class does the same for
/// the mistakes its students made, in `tests/class.rs`.)
#[test]
fn catalogue_mistakes_in_another_program_are_named() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/correct/es300");
    let vertex = std::fs::read_to_string(root.join("phong.vert")).unwrap();
    let fragment = std::fs::read_to_string(root.join("phong.frag")).unwrap();
    let colour = "vColor = light_ambient.rgb * material_ambient.rgb\n        + kd * light_diffuse.rgb * material_diffuse.rgb;";
    let cases = [
        (MistakeId::NoDiffuseClamp, "max(dot(normal, l), 0.0)", "dot(normal, l)"),
        (MistakeId::AttenuationWrongFormula, "light_att.z * d2", "light_att.z * d"),
        (MistakeId::MissingDiffuse, colour, "vColor = light_ambient.rgb * material_ambient.rgb;"),
        (MistakeId::ConstantColor, colour, "vColor = material_diffuse.rgb;"),
    ];
    for (mistake, from, to) in cases {
        assert!(vertex.contains(from), "{mistake}: the program has no `{from}`");
        let result =
            grade_shaders(&format!("es300_{mistake}"), &vertex.replace(from, to), &fragment);
        let named: Vec<MistakeId> = result.mistakes.iter().map(|named| named.id).collect();
        assert_eq!(named, [mistake], "{}", summary(&result));
    }
}
