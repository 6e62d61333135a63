//! Grading one submission: the reference and correct variants get full marks with margin, every
//! catalogue mistake fails the check it targets and is named, broken input is a status.
//! (The example class in `submissions/` is graded in `tests/class.rs`.)

use std::path::Path;
use std::sync::{Mutex, OnceLock};

use shadegrade::grade::{GradeOptions, Grader, Status, SubmissionResult};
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
