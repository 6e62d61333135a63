//! The report writers on a hand-built class: `results.json` (the DESIGN.md contract),
//! `grades.csv` (byte-order mark, RFC 4180, formula defense), Gradescope's `results.json`, the
//! student's `feedback.txt` and `report.html` (escaping, percent-encoded image paths, the
//! class summary's counts and links), and the HTML page as headless Chromium renders it
//! (screenshot, DOM, and the table filtered and sorted by its script).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use shadegrade::diag::Severity;
use shadegrade::report::{csv, feedback, files, gradescope, html, insights, json};
use shadegrade::result::{
    BatchResult, CheckId, CheckResult, DiagnosticResult, DifferenceMetric, MistakeId,
    MistakeResult, SceneImages, Status, SubmissionResult,
};

const HOSTILE: &str = "\"><script>alert(1)</script>";
const HOSTILE_ESCAPED: &str = "&quot;&gt;&lt;script&gt;alert(1)&lt;/script&gt;";
const HOSTILE_ENCODED: &str = "%22%3E%3Cscript%3Ealert%281%29%3C%2Fscript%3E";
/// A student whose id has a space and an apostrophe, and one image file name with a space,
/// `#`, `?` and quotes: it must still resolve (the screenshot test looks for its green).
const ERIN: &str = "erin o'neil";
const ERIN_FILE: &str = "a b#c?\"q\".png";
const FORMULA: &str = "=1+1,\"x\"";

/// The rubric's checks: id and points (20 in all).
const CHECKS: [(&str, f64); 6] = [
    ("compile", 2.0),
    ("visibility", 2.0),
    ("ambient", 4.0),
    ("diffuse", 4.0),
    ("attenuation", 4.0),
    ("naturalness", 4.0),
];

/// All six checks, passed with full points except those in `lost` (id, score, message).
fn checks(lost: &[(&str, f64, &str)]) -> Vec<CheckResult> {
    CHECKS
        .iter()
        .map(|&(id, max_score)| match lost.iter().find(|(lost_id, ..)| *lost_id == id) {
            Some(&(_, score, message)) => CheckResult {
                id: CheckId::from_name(id).unwrap(),
                score,
                max_score,
                passed: false,
                message: message.into(),
                failed_scenes: Vec::new(),
                evidence: None,
                visibility: Default::default(),
            },
            None => CheckResult {
                id: CheckId::from_name(id).unwrap(),
                score: max_score,
                max_score,
                passed: true,
                message: format!("The {id} term matches the reference."),
                failed_scenes: Vec::new(),
                evidence: None,
                visibility: Default::default(),
            },
        })
        .collect()
}

fn scene(name: &str, student: &str, flip_mean: f64) -> SceneImages {
    SceneImages {
        scene: name.into(),
        student: student.into(),
        reference: format!("{name}-reference.png"),
        difference: format!("{name}-difference.png"),
        difference_metric: DifferenceMetric::Flip,
        difference_mean: flip_mean,
    }
}

/// Three scenes as `standard` writes them: the first matches (a plain difference image), the
/// other two got FLIP.
fn scenes(means: [f64; 3]) -> Vec<SceneImages> {
    let mut scenes: Vec<SceneImages> = ["ambient_1", "diffuse", "diffuse_ambient_2"]
        .iter()
        .zip(means)
        .map(|(name, mean)| scene(name, &format!("{name}-student.png"), mean))
        .collect();
    scenes[0].difference_metric = DifferenceMetric::Absolute;
    scenes
}

fn submission(id: &str, status: Status, score: f64) -> SubmissionResult {
    SubmissionResult {
        id: id.into(),
        path: PathBuf::from(format!("submissions/{id}.c")),
        status,
        score,
        max_score: 20.0,
        checks: Vec::new(),
        mistakes: Vec::new(),
        diagnostics: Vec::new(),
        bindings: Vec::new(),
        review: Vec::new(),
        images: Vec::new(),
        curves: Vec::new(),
        pair: String::new(),
        seconds: 1.5,
        provenance: None,
        student: None,
        overridden: None,
    }
}

const CAROL_RENDERED: &str = "\
error: Unknown variable: gl_FragColr
   ┌─ submissions/carol.c:14:5
   │
14 │     gl_FragColr = color;
   │     ^^^^^^^^^^^
";

/// The class: full marks, a mistake, a compile error, a timeout, hostile strings, a formula.
fn class() -> BatchResult {
    let mut alice = submission("alice", Status::Graded, 20.0);
    alice.checks = checks(&[]);
    alice.images = scenes([0.004, 0.011, 0.009]);
    alice.pair = "vsSource and fsSource: the only pair".into();

    let mut erin = submission(ERIN, Status::Graded, 18.0);
    erin.checks =
        checks(&[("naturalness", 2.0, "The shading is faceted: one color per triangle.")]);
    erin.mistakes = vec![MistakeResult {
        id: MistakeId::FlatShading,
        message: "Normals are per face; use the vertex normals (aNormal).".into(),
        evidence: None,
    }];
    erin.checks[5].failed_scenes = vec!["diffuse".into()];
    erin.images = scenes([0.01, 0.02, 0.03]);
    erin.images[1].student = ERIN_FILE.into();
    erin.images[1].difference_mean = 0.4;

    let mut bob = submission("bob", Status::Graded, 16.0);
    bob.checks = checks(&[(
        "attenuation",
        0.0,
        "With a quadratic attenuation term the ambient part darkens too.",
    )]);
    bob.checks[4].failed_scenes = vec!["quadratic".into(), "attenuation_1".into()];
    bob.mistakes = vec![MistakeResult {
        id: MistakeId::AttenuationOnAmbient,
        message: "The attenuation multiplies the ambient term; apply it to the diffuse term only."
            .into(),
        evidence: None,
    }];
    bob.diagnostics = vec![DiagnosticResult {
        severity: Severity::Warning,
        file: "submissions/bob.c".into(),
        line: 12,
        column: 5,
        message: "inverse() needs #version 140".into(),
        rendered: String::new(),
    }];
    bob.images = scenes([0.01, 0.02, 0.25]);
    bob.bindings = vec![shadegrade::result::BindingResult {
        role: "light_position".into(),
        name: "uLightPos".into(),
        evidence: "your `uLightPos` was read as the light's position: your program sets it from \
                   `light_pos` (bob.c line 41)"
            .into(),
    }];
    bob.review = vec!["no uniform of the program could be read as the ambient light".into()];

    let mut carol = submission("carol", Status::CompileError, 0.0);
    carol.checks = vec![CheckResult {
        id: CheckId::Compile,
        score: 0.0,
        max_score: 2.0,
        passed: false,
        message: "The fragment shader does not compile.".into(),
        failed_scenes: Vec::new(),
        evidence: None,
        visibility: Default::default(),
    }];
    carol.diagnostics = vec![DiagnosticResult {
        severity: Severity::Error,
        file: "submissions/carol.c".into(),
        line: 14,
        column: 5,
        message: "Unknown variable: gl_FragColr".into(),
        rendered: CAROL_RENDERED.into(),
    }];

    let dave = submission("dave", Status::Timeout, 0.0);

    let mut hostile = submission(HOSTILE, Status::Graded, 12.0);
    hostile.checks =
        checks(&[("diffuse", 0.0, "</td><script>alert(3)</script>"), ("attenuation", 4.0, "ok")]);
    hostile.checks[4].passed = false;
    hostile.checks[3].failed_scenes = vec!["diffuse".into(), HOSTILE.into()];
    hostile.mistakes = vec![MistakeResult {
        id: MistakeId::NoDiffuseClamp,
        message: "<img src=x onerror=alert(2)>".into(),
        evidence: None,
    }];
    hostile.diagnostics = vec![DiagnosticResult {
        severity: Severity::Error,
        file: format!("{HOSTILE}.c"),
        line: 1,
        column: 1,
        message: "<script>alert(4)</script>".into(),
        rendered: String::new(),
    }];
    hostile.images = vec![scene("ambient_1", &format!("{HOSTILE}.png"), 0.5)];

    let mut formula = submission(FORMULA, Status::InvalidInput, 0.0);
    formula.path = PathBuf::from("-2+3");

    BatchResult {
        tool: "shadegrade".into(),
        version: "0.1.0".into(),
        rubric: "hw22".into(),
        max_score: 20.0,
        renderer: "wgpu Vulkan: llvmpipe (LLVM 15.0.6, 256 bits)".into(),
        rubric_hash: "fnv1a64:0123456789abcdef".into(),
        backend: "gpu".into(),
        submissions: vec![alice, erin, bob, carol, dave, hostile, formula],
        roster: None,
        shard: None,
    }
}

fn by_id<'a>(batch: &'a BatchResult, id: &str) -> &'a SubmissionResult {
    batch.submissions.iter().find(|submission| submission.id == id).unwrap()
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let directory = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report").join(name);
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

// ---------------------------------------------------------------- results.json

#[test]
fn json_round_trips_and_has_the_design_fields() {
    let batch = class();
    let text = json::to_json(&batch);
    assert_eq!(json::from_json(&text).unwrap(), batch);
    assert!(text.contains("\n  \"tool\""), "pretty-printed: {text}");

    let document: serde_json::Value = serde_json::from_str(&text).unwrap();
    for field in ["tool", "version", "rubric", "max_score", "renderer", "submissions"] {
        assert!(document.get(field).is_some(), "missing {field}");
    }
    assert_eq!(document["rubric"], "hw22");
    assert_eq!(document["max_score"], 20.0);
    let submissions = document["submissions"].as_array().unwrap();
    assert_eq!(submissions.len(), 7);
    for submission in submissions {
        for field in
            ["id", "path", "status", "score", "max_score", "checks", "mistakes", "diagnostics"]
        {
            assert!(submission.get(field).is_some(), "missing {field}");
        }
    }
    let statuses: Vec<&str> =
        submissions.iter().map(|submission| submission["status"].as_str().unwrap()).collect();
    assert_eq!(
        statuses,
        ["graded", "graded", "graded", "compile_error", "timeout", "graded", "invalid_input"]
    );
    let check = &submissions[0]["checks"][0];
    for field in ["id", "score", "max_score", "passed", "message"] {
        assert!(check.get(field).is_some(), "missing check field {field}");
    }
    assert_eq!(submissions[2]["mistakes"][0]["id"], "attenuation_on_ambient");
    assert!(submissions[2]["mistakes"][0]["message"].is_string());
    let diagnostic = &submissions[3]["diagnostics"][0];
    assert_eq!(diagnostic["severity"], "error");
    assert_eq!(diagnostic["file"], "submissions/carol.c");
    assert_eq!(diagnostic["line"], 14);
    assert_eq!(diagnostic["column"], 5);
    assert_eq!(diagnostic["message"], "Unknown variable: gl_FragColr");
    assert_eq!(submissions[5]["id"], HOSTILE, "JSON keeps the id as it is");
}

// ---------------------------------------------------------------- grades.csv

/// An RFC 4180 reader, to check what a spreadsheet would see: rows of fields, after the
/// byte-order mark that makes Excel read the file as UTF-8.
fn read_csv(text: &str) -> Vec<Vec<String>> {
    let text = text.strip_prefix('\u{feff}').expect("grades.csv starts with a byte-order mark");
    let mut rows = Vec::new();
    let mut row = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut characters = text.chars().peekable();
    while let Some(character) = characters.next() {
        match (quoted, character) {
            (true, '"') if characters.peek() == Some(&'"') => {
                characters.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, other) => field.push(other),
            (false, '"') if field.is_empty() => quoted = true,
            (false, ',') => row.push(std::mem::take(&mut field)),
            (false, '\r') => {
                assert_eq!(characters.next(), Some('\n'), "CR only before LF");
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
            }
            (false, '\n') => panic!("a bare LF ends a row: {text:?}"),
            (false, other) => field.push(other),
        }
    }
    assert!(field.is_empty() && row.is_empty() && !quoted, "the last row ends in CRLF");
    rows
}

#[test]
fn csv_has_one_row_per_student_and_a_column_per_check() {
    let batch = class();
    let text = csv::grades_csv(&batch);
    let rows = read_csv(&text);
    assert_eq!(
        rows[0],
        [
            "id",
            "status",
            "score",
            "max_score",
            "compile",
            "visibility",
            "ambient",
            "diffuse",
            "attenuation",
            "naturalness",
            "mistakes",
            "review"
        ]
    );
    assert_eq!(rows.len(), 1 + batch.submissions.len());
    assert!(rows.iter().all(|row| row.len() == 12), "{rows:?}");
    assert_eq!(rows[1], ["alice", "graded", "20", "20", "2", "2", "4", "4", "4", "4", "", ""]);
    assert_eq!(
        rows[3],
        [
            "bob",
            "graded",
            "16",
            "20",
            "2",
            "2",
            "4",
            "4",
            "0",
            "4",
            "attenuation_on_ambient",
            "no uniform of the program could be read as the ambient light"
        ]
    );
    // A compile error has only the compile check: the other cells are empty.
    assert_eq!(rows[4], ["carol", "compile_error", "0", "20", "0", "", "", "", "", "", "", ""]);
    assert_eq!(rows[5][..4], ["dave", "timeout", "0", "20"]);
    // The hostile id comes back as it is; a comma and a quote are quoted, quotes doubled.
    assert_eq!(rows[6][0], HOSTILE);
    assert!(text.contains("\r\n\"\"\"><script>alert(1)</script>\",graded,12,"), "{text}");
    assert_eq!(rows[6][10], "no_diffuse_clamp");
    // A field that a spreadsheet would run as a formula is text.
    assert_eq!(rows[7][0], format!("'{FORMULA}"));
    assert!(text.contains("\r\n\"'=1+1,\"\"x\"\"\",invalid_input,"), "{text}");
}

#[test]
fn csv_fields_are_quoted_and_defended() {
    assert_eq!(csv::defend("plain"), "plain");
    assert_eq!(csv::defend("=SUM(A1:A9)"), "'=SUM(A1:A9)");
    assert_eq!(csv::defend("+1"), "'+1");
    assert_eq!(csv::defend("-1"), "'-1");
    assert_eq!(csv::defend("@cmd"), "'@cmd");
    assert_eq!(csv::defend("\t=1"), "'\t=1");
    assert_eq!(csv::defend("\r=1"), "'\r=1");
    assert_eq!(csv::defend("a=1"), "a=1");
    // Quoted where RFC 4180 needs it, after the defence; the file's first field as written.
    let first_field = |id: &str| {
        let mut batch = class();
        batch.submissions.truncate(1);
        batch.submissions[0].id = id.into();
        let text = csv::grades_csv(&batch);
        assert_eq!(read_csv(&text)[1][0], csv::defend(id), "{text:?}");
        let row = &text[text.find("\r\n").unwrap() + 2..];
        row[..row.rfind(",graded,").unwrap()].to_owned()
    };
    assert_eq!(first_field("plain"), "plain");
    assert_eq!(first_field("a,b"), "\"a,b\"");
    assert_eq!(first_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    assert_eq!(first_field("two\nlines"), "\"two\nlines\"");
    assert_eq!(first_field("=1,2"), "\"'=1,2\"");
    assert_eq!(first_field("김민수"), "김민수", "UTF-8 as it is");
    let mut mistakes = class();
    mistakes.submissions[0].mistakes = vec![
        MistakeResult { id: MistakeId::MissingAmbient, message: String::new(), evidence: None },
        MistakeResult { id: MistakeId::MissingDiffuse, message: String::new(), evidence: None },
    ];
    let rows = read_csv(&csv::grades_csv(&mistakes));
    assert_eq!(rows[1][10], "missing_ambient;missing_diffuse");
}

#[test]
fn csv_starts_with_a_utf8_byte_order_mark_for_excel() {
    let mut batch = class();
    batch.submissions[0].id = "2023123456_김민수".into();
    let bytes = csv::grades_csv(&batch).into_bytes();
    assert_eq!(bytes[..3], [0xEF, 0xBB, 0xBF], "the UTF-8 byte-order mark");
    assert!(bytes[3..].starts_with(b"id,status,score,max_score,compile,"));
    assert_eq!(bytes.windows(3).filter(|window| *window == [0xEF, 0xBB, 0xBF]).count(), 1);
    let text = String::from_utf8(bytes).unwrap();
    assert!(text.contains("\r\n2023123456_김민수,graded,20,"), "{text}");
}

// ---------------------------------------------------------------- Gradescope

#[test]
fn gradescope_has_the_specs_fields_and_one_test_per_check() {
    let batch = class();
    for submission in &batch.submissions {
        let document: serde_json::Value =
            serde_json::from_str(&gradescope::to_json(submission)).unwrap();
        // Gradescope's documented top-level fields, and nothing it does not document.
        let top = [
            "score",
            "output",
            "output_format",
            "test_output_format",
            "tests",
            "stdout_visibility",
            "extra_data",
        ];
        let object = document.as_object().unwrap();
        assert_eq!(object.len(), top.len(), "{}: {document:#}", submission.id);
        for field in top {
            assert!(object.contains_key(field), "{}: missing {field}", submission.id);
        }
        assert!(document["score"].is_number());
        assert_eq!(document["output_format"], "md");
        assert_eq!(document["test_output_format"], "md");
        assert_eq!(document["stdout_visibility"], "hidden", "stdout repeats hidden checks");
        assert!(document["extra_data"].is_object());
        for test in document["tests"].as_array().unwrap() {
            let fields =
                ["name", "score", "max_score", "status", "output", "output_format", "visibility"];
            assert_eq!(test.as_object().unwrap().len(), fields.len(), "{test}");
            for field in fields {
                assert!(test.get(field).is_some(), "{}: missing test {field}", submission.id);
            }
            let status = test["status"].as_str().unwrap();
            assert!(status == "passed" || status == "failed", "{status}");
            assert_eq!(test["output_format"], "md");
            let visibility = test["visibility"].as_str().unwrap();
            assert!(
                ["visible", "hidden", "after_due_date", "after_published"].contains(&visibility),
                "{visibility}"
            );
            // Nothing a student cannot open: no image of the autograder's results folder.
            assert!(!test["output"].as_str().unwrap().contains(".png"), "{test}");
        }
        assert!(!document["output"].as_str().unwrap().contains(".png"), "{document}");
    }

    let alice = gradescope::results(by_id(&batch, "alice"));
    assert_eq!(alice.score, 20.0);
    assert_eq!(alice.tests.len(), 6);
    assert!(alice.tests.iter().all(|test| test.status == "passed"));
    assert_eq!(alice.tests[0].name, "compile: shaders found, compile and link");
    assert_eq!(alice.tests.iter().map(|test| test.max_score).sum::<f64>(), 20.0);

    let bob = gradescope::results(by_id(&batch, "bob"));
    assert_eq!(bob.score, 16.0);
    let attenuation = bob.tests.iter().find(|test| test.name.starts_with("attenuation: ")).unwrap();
    assert_eq!((attenuation.status.as_str(), attenuation.score), ("failed", 0.0));
    assert!(attenuation.output.starts_with("With a quadratic attenuation term"));
    assert!(attenuation.output.contains("attenuation_on_ambient"), "{}", attenuation.output);
    assert!(attenuation.output.contains("apply it to the diffuse term only"));
    // The hint is under the check it explains, not under every check.
    let diffuse = bob.tests.iter().find(|test| test.name.starts_with("diffuse: ")).unwrap();
    assert!(!diffuse.output.contains("attenuation_on_ambient"));
    assert!(bob.output.contains("16 / 20"), "{}", bob.output);
    assert!(bob.output.contains("inverse() needs #version 140"), "warnings are shown too");
    assert!(bob.output.contains("```text\nwarning: submissions/bob.c:12:5"), "{}", bob.output);
    assert_eq!(bob.extra_data.mistakes, ["attenuation_on_ambient"]);
    assert_eq!(bob.extra_data.bindings[0].name, "uLightPos");
    assert_eq!(bob.extra_data.status, "graded");
}

/// A check the rubric hides until after the due date keeps its verdict in its own test,
/// marked so, and its mistake stays out of the output every student sees at once.
#[test]
fn gradescope_keeps_a_hidden_check_and_its_mistake_out_of_the_visible_output() {
    let batch = class();
    let mut bob = by_id(&batch, "bob").clone();
    let attenuation = bob.checks.iter_mut().find(|check| check.id == CheckId::Attenuation).unwrap();
    attenuation.visibility = shadegrade::result::Visibility::AfterDueDate;
    let results = gradescope::results(&bob);
    let test = results.tests.iter().find(|test| test.name.starts_with("attenuation: ")).unwrap();
    assert_eq!(test.visibility, "after_due_date");
    assert!(test.output.contains("attenuation_on_ambient"), "{}", test.output);
    assert!(!results.output.contains("attenuation_on_ambient"), "{}", results.output);
    let visible = gradescope::results(by_id(&batch, "bob"));
    assert!(visible.output.contains("**Likely mistake** (`attenuation_on_ambient`)"));
    assert!(visible.tests.iter().all(|test| test.visibility == "visible"));
}

/// Markdown output shows a student's text as written: a file name that looks like a link or
/// HTML is escaped, and the probe's numbers come as a table with the student's line.
#[test]
fn gradescope_markdown_escapes_the_students_text_and_tabulates_the_evidence() {
    let batch = class();
    let mut bob = by_id(&batch, "bob").clone();
    let attenuation = bob.checks.iter_mut().find(|check| check.id == CheckId::Attenuation).unwrap();
    attenuation.message = "In [click](http://x) <img src=x> *here*: c*d".into();
    attenuation.evidence = Some(shadegrade::result::EvidenceResult {
        probe: "attenuation_c".into(),
        inputs: [("light_att".to_owned(), vec![0.0, 0.0, 1.0, 0.0])].into(),
        expected: vec![0.2, 0.2, 0.2],
        got: None,
        file: Some("my|shader.vert".into()),
        line: Some(27),
        expression: None,
    });
    let test = gradescope::results(&bob)
        .tests
        .into_iter()
        .find(|test| test.name.starts_with("attenuation: "))
        .unwrap();
    assert!(
        test.output.starts_with("In \\[click\\](http://x) \\<img src=x\\> \\*here\\*: c\\*d"),
        "{}",
        test.output
    );
    assert!(test.output.contains("| `light_att` | (0.000, 0.000, 1.000, 0.000) |"));
    assert!(test.output.contains("| the lecture's colour | (0.200, 0.200, 0.200) |"));
    assert!(test.output.contains("| your program's colour | discarded |"));
    assert!(test.output.contains("| where | my\\|shader.vert line 27 |"), "{}", test.output);
}

#[test]
fn gradescope_scores_an_ungraded_submission_zero_with_its_diagnostics() {
    let batch = class();
    let carol = gradescope::results(by_id(&batch, "carol"));
    assert_eq!(carol.score, 0.0);
    assert!(carol.output.contains("compile error"), "{}", carol.output);
    assert!(carol.output.contains("gl_FragColr = color;"), "rendered diagnostic: {}", carol.output);
    assert!(carol.output.contains("submissions/carol.c:14:5"));
    assert_eq!(carol.tests.len(), 1);
    assert_eq!(carol.tests[0].status, "failed");

    // A timeout has no checks: one failed test says so, worth the whole assignment.
    let dave = gradescope::results(by_id(&batch, "dave"));
    assert_eq!(dave.score, 0.0);
    assert_eq!(dave.tests.len(), 1);
    assert_eq!(dave.tests[0].status, "failed");
    assert_eq!(dave.tests[0].max_score, 20.0);
    assert!(dave.tests[0].name.starts_with("timeout"));
    assert!(dave.output.contains("time limit"), "{}", dave.output);

    // Not graded means 0, whatever score the submission carries.
    let mut crashed = by_id(&batch, "alice").clone();
    crashed.status = Status::Crashed;
    assert_eq!(gradescope::results(&crashed).score, 0.0);
}

// ---------------------------------------------------------------- feedback.txt

#[test]
fn feedback_shows_score_checks_mistake_diagnostics_and_images() {
    let batch = class();
    let alice = feedback::feedback_text(by_id(&batch, "alice"));
    assert!(alice.starts_with("shadegrade feedback for alice\n"), "{alice}");
    assert!(alice.contains("Score: 20 / 20 (graded)"), "{alice}");
    assert!(alice.contains("Full marks"));
    for (id, _) in CHECKS {
        assert!(alice.contains(&format!("PASS  {id}")), "{id}: {alice}");
    }
    assert!(alice.contains("The ambient term matches the reference."));
    assert!(alice.contains("diffuse_ambient_2  (FLIP mean 0.009)"), "{alice}");
    assert!(alice.contains("ambient_1  (difference mean 0.004)"), "{alice}");
    assert!(alice.contains("reference:  ambient_1-reference.png"));
    assert!(alice.contains("yours:      ambient_1-student.png"));
    assert!(alice.contains("difference: ambient_1-difference.png"));
    assert!(alice.contains("vsSource and fsSource"));

    let bob = feedback::feedback_text(by_id(&batch, "bob"));
    assert!(bob.contains("Score: 16 / 20 (graded)"), "{bob}");
    assert!(
        bob.contains("Likely mistake\n  attenuation_on_ambient\n    The attenuation multiplies")
    );
    assert!(bob.contains("FAIL  attenuation"));
    assert!(bob.contains("0 / 4"));
    assert!(bob.contains("-> likely mistake: attenuation_on_ambient"));
    assert!(bob.contains("warning: submissions/bob.c:12:5: inverse() needs #version 140"), "{bob}");
    assert!(bob.lines().all(|line| line.chars().count() <= 88), "wrapped: {bob}");
    assert!(bob.contains("How your program's inputs were read\n  your `uLightPos` was read as"));
    assert!(bob.contains("For your instructor to look at\n  no uniform of the program"), "{bob}");

    let carol = feedback::feedback_text(by_id(&batch, "carol"));
    assert!(carol.contains("Score: 0 / 20 (compile error)"), "{carol}");
    assert!(carol.contains("do not compile or link"));
    assert!(carol.contains("  14 │     gl_FragColr = color;"), "rendered, indented: {carol}");
    assert!(!carol.contains("Images"), "no images, no section");

    let dave = feedback::feedback_text(by_id(&batch, "dave"));
    assert!(dave.contains("(timeout)") && dave.contains("time limit"), "{dave}");
}

// ---------------------------------------------------------------- report.html

/// Every `src="..."` value in `page`.
fn sources(page: &str) -> Vec<&str> {
    page.split("src=\"").skip(1).map(|rest| &rest[..rest.find('"').unwrap()]).collect()
}

#[test]
fn html_escapes_every_student_string() {
    assert_eq!(
        html::escape_html("<a href='x'>\"&\"</a>"),
        "&lt;a href=&#39;x&#39;&gt;&quot;&amp;&quot;&lt;/a&gt;"
    );
    assert_eq!(html::encode_path_segment("a b#c?\"q\".png"), "a%20b%23c%3F%22q%22.png");
    assert_eq!(html::encode_path_segment("javascript:x/y"), "javascript%3Ax%2Fy");
    assert_eq!(html::encode_path_segment("김민수.png"), "%EA%B9%80%EB%AF%BC%EC%88%98.png");
    assert_eq!(html::relative_url("..", "../x.png"), "_/_/x.png", "never out of the folder");
    assert_eq!(html::relative_url("alice", "./a.png"), "alice/_/a.png");
    assert_eq!(
        html::relative_url(HOSTILE, "images/a.png"),
        format!("{HOSTILE_ENCODED}/images/a.png")
    );

    let batch = class();
    let page = html::report_html(&batch);
    // One script, the tool's own; nothing a student wrote becomes one.
    assert_eq!(page.to_lowercase().matches("<script").count(), 1, "unescaped script");
    assert!(page.contains(&format!("<script>{}</script>", html::SCRIPT)));
    assert!(!html::SCRIPT.to_lowercase().contains("</script"));
    assert!(!page.contains("<img src=x"), "unescaped markup from a mistake");
    assert!(page.contains(HOSTILE_ESCAPED), "the hostile id as text");
    assert!(page.contains("&lt;img src=x onerror=alert(2)&gt;"));
    assert!(
        page.contains("&lt;/td&gt;&lt;script&gt;alert(3)&lt;/script&gt;"),
        "check message in the tooltip"
    );
    assert!(page.contains("&lt;script&gt;alert(4)&lt;/script&gt;"), "diagnostic");
    // The hostile file name has a '/': it stays a separator, everything around it is encoded.
    assert!(page.contains(&format!(
        "src=\"{HOSTILE_ENCODED}/%22%3E%3Cscript%3Ealert%281%29%3C/script%3E.png\""
    )));
    assert!(page.contains("src=\"erin%20o%27neil/a%20b%23c%3F%22q%22.png\""), "{page}");
    for source in sources(&page) {
        assert!(
            source.bytes().all(|byte| byte.is_ascii_alphanumeric() || b"%-_.~/".contains(&byte)),
            "an image source outside the safe set: {source}"
        );
    }
}

#[test]
fn html_shows_the_flip_scenes_first_then_by_mean() {
    let mut dana = submission("dana", Status::Graded, 12.0);
    dana.checks = checks(&[]);
    dana.images = vec![
        scene("ambient_1", "ambient_1-student.png", 0.5),
        scene("diffuse", "diffuse-student.png", 0.01),
        scene("quadratic", "quadratic-student.png", 0.2),
    ];
    // A plain difference image of a larger mean still comes after the FLIP ones: under
    // `standard` the FLIP scenes are those that do not match.
    dana.images[0].difference_metric = DifferenceMetric::Absolute;
    let mut batch = class();
    batch.submissions = vec![dana.clone()];
    let first_shown = |batch: &BatchResult| {
        let page = html::report_html(batch);
        let start = page.find("src=\"dana/").expect("a thumbnail") + "src=\"dana/".len();
        page[start..].split('-').next().unwrap_or_default().to_owned()
    };
    assert_eq!(first_shown(&batch), "quadratic", "the largest FLIP mean");
    dana.images.remove(2);
    batch.submissions = vec![dana];
    assert_eq!(first_shown(&batch), "diffuse", "a FLIP scene before a plain one");
}

#[test]
fn html_has_a_header_and_one_row_per_student() {
    let batch = class();
    let page = html::report_html(&batch);
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert_eq!(page.matches("<tr class=\"student").count(), batch.submissions.len());
    assert!(page.contains("<dt>Rubric</dt><dd>hw22</dd>"));
    assert!(page.contains("<dt>Renderer</dt><dd>wgpu Vulkan: llvmpipe"));
    assert!(page.contains("<dt>Class size</dt><dd>7</dd>"));
    // (20 + 18 + 16 + 0 + 0 + 12 + 0) / 7 = 9.43
    assert!(page.contains("<dt>Mean score</dt><dd>9.43 / 20 (47%)</dd>"), "{page}");
    assert!(page.contains("<dt>Full marks</dt><dd>1</dd>"));
    assert!(page.contains("1 compile error, 1 timeout, 1 invalid input"));
    assert!(page.contains("class=\"heat-bar\""), "the FLIP legend");
    let pass = "<td class=\"check pass\" title=\"The compile term matches the reference.\">\
                &#10003; 2/2</td>";
    assert!(page.contains(pass), "{page}");
    let fail = "<td class=\"check fail\" title=\"With a quadratic attenuation term the ambient \
                part darkens too.\nLikely mistake: attenuation_on_ambient\">&#10007; 0/4</td>";
    assert!(page.contains(fail), "{page}");
    assert!(page.contains("class=\"check partial\""), "erin's 2 of 4");
    assert!(page.contains("<summary><code>attenuation_on_ambient</code></summary>"));
    assert!(page.contains("gl_FragColr = color;"), "carol's diagnostic");
    assert_eq!(page.matches("<details class=\"review\">").count(), 1, "bob's review mark");
    assert!(page.contains("<li>no uniform of the program could be read as the ambient light</li>"));
    // Captions name the metric of each difference image.
    assert!(page.contains("FLIP 0.009</span>"), "{page}");
    assert!(
        page.contains("title=\"mean of the largest channel difference per pixel (0 identical, 1 = 255 steps)\">difference 0.004</span>"),
        "{page}"
    );
    // Thumbnails: the scenes that differ most first, then all of them.
    assert!(
        page.contains("src=\"bob/diffuse_ambient_2-student.png\" loading=\"lazy\" width=\"64\"")
    );
    assert!(page.contains("all 3 scenes"));
    assert!(
        page.contains("<tfoot><tr><th colspan=\"3\">Passed by</th><td class=\"tally\">4 / 5</td>"),
        "{page}"
    );
}

// ---------------------------------------------------------------- the class summary

#[test]
fn insights_count_scores_checks_mistakes_scenes_and_review_flags() {
    let batch = class();
    let summary = insights::insights(&batch);
    // Scores 20, 18, 16, 12 graded; carol, dave and the formula not graded (0).
    let bars: Vec<(f64, usize, usize)> =
        summary.histogram.iter().map(|bin| (bin.low, bin.graded, bin.not_graded)).collect();
    assert_eq!(bars.len(), insights::BINS + 1);
    assert_eq!(bars[0], (0.0, 0, 3));
    assert_eq!(bars[6], (12.0, 1, 0));
    assert_eq!(bars[8], (16.0, 1, 0));
    assert_eq!(bars[9], (18.0, 1, 0));
    assert_eq!(bars[10], (20.0, 1, 0));
    assert!(summary.histogram[10].full_marks && !summary.histogram[9].full_marks);
    let total: usize = summary.histogram.iter().map(|bin| bin.graded + bin.not_graded).sum();
    assert_eq!(total, batch.submissions.len());

    let check = |id: CheckId| summary.checks.iter().find(|tally| tally.id == id).unwrap();
    let compile = check(CheckId::Compile);
    assert_eq!((compile.passed, compile.run, compile.failed.clone()), (4, 5, vec![3]));
    let attenuation = check(CheckId::Attenuation);
    assert_eq!(
        (attenuation.passed, attenuation.run, attenuation.failed.clone()),
        (2, 4, vec![2, 5])
    );
    assert_eq!(check(CheckId::Naturalness).failed, [1]);
    assert_eq!(summary.checks.len(), 6, "one per column");

    let mistakes: Vec<(MistakeId, Vec<usize>)> =
        summary.mistakes.iter().map(|tally| (tally.id, tally.students.clone())).collect();
    assert_eq!(
        mistakes,
        [
            (MistakeId::NoDiffuseClamp, vec![5]),
            (MistakeId::AttenuationOnAmbient, vec![2]),
            (MistakeId::FlatShading, vec![1]),
        ],
        "ties in catalogue order"
    );
    let scenes: Vec<(&str, Vec<usize>)> =
        summary.scenes.iter().map(|tally| (tally.scene.as_str(), tally.students.clone())).collect();
    assert_eq!(
        scenes,
        [
            ("diffuse", vec![1, 5]),
            ("quadratic", vec![2]),
            ("attenuation_1", vec![2]),
            (HOSTILE, vec![5]),
        ],
        "most failed first"
    );
    assert_eq!(summary.review, [2]);

    // A mistake named for more students comes first.
    let mut more = class();
    more.submissions[0].mistakes = erin_mistakes(&more);
    more.submissions[3].mistakes = erin_mistakes(&more);
    let summary = insights::insights(&more);
    assert_eq!(summary.mistakes[0].id, MistakeId::FlatShading);
    assert_eq!(summary.mistakes[0].students, [0, 1, 3]);
}

fn erin_mistakes(batch: &BatchResult) -> Vec<MistakeResult> {
    by_id(batch, ERIN).mistakes.clone()
}

/// Every `href="#..."` of `page` names an element's id in it.
fn assert_anchors_resolve(page: &str) {
    let targets: Vec<&str> =
        page.split("href=\"#").skip(1).map(|rest| &rest[..rest.find('"').unwrap()]).collect();
    for target in targets {
        assert!(page.contains(&format!(" id=\"{target}\"")), "#{target} leads nowhere");
    }
}

#[test]
fn html_summary_links_each_count_to_the_students_behind_it() {
    let batch = class();
    let page = html::report_html(&batch);
    let summary = &page[page.find("<section class=\"summary\"").expect("a summary")..];
    let summary = &summary[..summary.find("</section>").unwrap()];
    assert!(page.find("<section class=\"summary\"").unwrap() < page.find("<table").unwrap());

    // Rows are anchors in batch order, with what the filters read.
    assert!(
        page.contains(
            "<tr class=\"student status-graded\" id=\"s2\" data-id=\"erin o&#39;neil\" \
         data-status=\"graded\" data-score=\"18\" data-check=\"naturalness\" \
         data-mistake=\"flat_shading\" data-scene=\"diffuse\">"
        ),
        "{page}"
    );
    assert!(page.contains("id=\"s4\" data-id=\"carol\" data-status=\"compile_error\""));
    assert_eq!(page.matches("href=\"#s").count(), 4, "the students behind the counts");
    // Without scripts the page is what was written: every row shown, in batch order, and the
    // controls (which need the script) hidden.
    let rows: Vec<&str> = page.split("<tr class=\"student").skip(1).collect();
    assert_eq!(rows.len(), batch.submissions.len());
    for (index, row) in rows.iter().enumerate() {
        let tag = &row[..row.find('>').unwrap()];
        assert!(tag.contains(&format!(" id=\"s{}\"", index + 1)) && !tag.contains("hidden"));
    }
    assert_anchors_resolve(&page);

    // Each mistake: its count links to the filtered table, then each student's row.
    assert!(summary.contains(
        "<li><code>flat_shading</code> <a class=\"count\" href=\"?mistake=flat_shading#students\" \
         data-filter=\"mistake\" data-value=\"flat_shading\" title=\"show only these students in \
         the table\">1 student</a> <span class=\"who\"><a href=\"#s2\">erin o&#39;neil</a></span></li>"
    ), "{summary}");
    assert!(summary.contains("<code>attenuation_on_ambient</code>"));
    assert!(summary.contains("<a href=\"#s3\">bob</a>"));
    assert!(summary.contains(&format!("<a href=\"#s6\">{HOSTILE_ESCAPED}</a>")), "{summary}");
    // Checks: passed of run, and the failed ones one click away.
    assert!(summary.contains("<th title=\"shaders found, compile and link\">compile</th>"));
    assert!(summary.contains("4 / 5 <small>(80%)</small>"), "{summary}");
    assert!(summary.contains(
        "href=\"?check=compile#students\" data-filter=\"check\" \
         data-value=\"compile\" title=\"show only these students in the table\">1 failed</a>"
    ));
    assert!(summary.contains("2 / 4 <small>(50%)</small>"), "attenuation: {summary}");
    // Scenes, most failed first; a hostile scene name is text and an encoded query.
    let diffuse = summary.find("<tr><th>diffuse</th>").expect("the diffuse scene");
    let quadratic = summary.find("<tr><th>quadratic</th>").expect("the quadratic scene");
    assert!(diffuse < quadratic);
    assert!(summary.contains(
        "data-value=\"diffuse\" title=\"show only these students in the table\">2 students</a>"
    ));
    assert!(summary.contains(&format!("href=\"?scene={HOSTILE_ENCODED}#students\"")), "{summary}");
    // Review flags, with the reasons.
    assert!(summary.contains(
        "<li><a href=\"#s3\">bob</a>: no uniform of the program could be read as the ambient light</li>"
    ));
    // The histogram: a bar per range, full marks on their own, the not graded in grey.
    assert!(summary.contains("<svg class=\"histogram\""));
    assert!(summary.contains("<title>0 to 2: 3 not graded</title>"), "{summary}");
    assert!(summary.contains("<title>20 (full marks): 1</title>"));
    assert!(summary.contains("<title>12 to 14: 1</title>"));
    assert_eq!(summary.matches("<rect ").count(), 5, "five non-empty bars");
    assert!(summary.contains("not graded (3, scored 0)"));
    // The controls exist for the script, hidden without it; their options are the class's.
    assert!(page.contains("<form class=\"filters\" id=\"filters\" hidden>"));
    assert!(page.contains("<option value=\"flat_shading\">flat_shading</option>"));
    assert!(page.contains("<option value=\"compile_error\">compile error</option>"));
    assert!(!page.contains("<option value=\"crashed\">"), "only statuses the class has");

    // A class with no mistakes, scenes or flags says so.
    let mut good = class();
    good.submissions.truncate(1);
    let page = html::report_html(&good);
    assert_eq!(page.matches("<p class=\"muted\">none").count(), 3, "{page}");
    assert_anchors_resolve(&page);
}

// ---------------------------------------------------------------- files

#[test]
fn write_all_writes_every_report_atomically() {
    let out = scratch("write_all");
    let mut batch = class();
    let error = files::write_all(&out, &batch).unwrap_err();
    assert!(error.to_string().contains("script"), "the hostile id has a '/': {error}");
    for name in ["results.json", "grades.csv", "report.html"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    batch.submissions.retain(|submission| submission.id != HOSTILE);
    files::write_all(&out, &batch).unwrap();
    let results = std::fs::read_to_string(out.join("results.json")).unwrap();
    assert_eq!(json::from_json(&results).unwrap(), batch);
    for id in ["alice", ERIN, "carol", FORMULA] {
        assert!(out.join(id).join("feedback.txt").is_file(), "{id}");
        let gradescope = std::fs::read_to_string(out.join(id).join("results.json")).unwrap();
        assert!(gradescope.contains("\"stdout_visibility\""), "{id}");
    }
    let leftovers: Vec<_> = walk(&out).into_iter().filter(|path| path.ends_with(".tmp")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");

    files::write_atomic(&out.join("x.txt"), b"one").unwrap();
    files::write_atomic(&out.join("x.txt"), b"two").unwrap();
    assert_eq!(std::fs::read(out.join("x.txt")).unwrap(), b"two");
    assert!(files::write_atomic(&out.join("missing/x.txt"), b"x").is_err());
    assert!(!out.join("missing").exists());
}

fn walk(directory: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(directory).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            found.extend(walk(&path));
        } else {
            found.push(path.to_string_lossy().into_owned());
        }
    }
    found
}

// ---------------------------------------------------------------- Chromium

/// Runs headless Chromium on `url` with `arguments` and a fresh profile `name`; its stdout.
fn chromium(directory: &Path, name: &str, arguments: &[String], url: &str) -> String {
    let profile = directory.join(format!("profile-{name}"));
    let _ = std::fs::remove_dir_all(&profile);
    let mut command = Command::new("chromium");
    command
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(arguments)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = match command.spawn() {
        Ok(child) => child,
        Err(error) => panic!(
            "headless Chromium is needed for this test and did not start ({error}): \
             apt-get install chromium"
        ),
    };
    let read = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            String::from_utf8_lossy(&bytes).into_owned()
        })
    };
    let stdout = read(Box::new(child.stdout.take().unwrap()));
    let stderr = read(Box::new(child.stderr.take().unwrap()));
    // Chromium exits within seconds; a stuck one fails the test instead of hanging it.
    let deadline = Instant::now() + Duration::from_secs(90);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium {arguments:?} did not finish in 90 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let (stdout, stderr) = (stdout.join().unwrap(), stderr.join().unwrap());
    assert!(status.success(), "chromium {arguments:?} failed ({status}): {stderr}");
    let _ = std::fs::remove_dir_all(&profile);
    stdout
}

/// A `file://` URL of an absolute path, each segment percent-encoded.
fn file_url(path: &Path) -> String {
    let path = path.to_str().expect("a UTF-8 temporary path");
    let segments: Vec<String> = path.split('/').map(html::encode_path_segment).collect();
    format!("file://{}", segments.join("/"))
}

/// Placeholder renders: a shaded disc on white for reference and student, a magma-dark
/// difference, and solid green for erin's oddly named file (found again in the screenshot).
fn write_placeholders(out: &Path, batch: &BatchResult) {
    for submission in &batch.submissions {
        if submission.id == HOSTILE {
            continue; // Its id holds a '/': it can have no folder, its images stay missing.
        }
        for scene in &submission.images {
            let folder = out.join(&submission.id);
            std::fs::create_dir_all(&folder).unwrap();
            let student = scene.student.clone();
            for (file, kind) in [(&scene.reference, 0), (&student, 1), (&scene.difference, 2)] {
                let image = image::RgbImage::from_fn(48, 48, |x, y| {
                    let (dx, dy) = (x as f32 - 24.0, y as f32 - 24.0);
                    let inside = dx * dx + dy * dy < 18.0 * 18.0;
                    let shade = (200.0 - 2.0 * (dx + dy)).clamp(40.0, 255.0) as u8;
                    match (kind, inside) {
                        (1, _) if file.as_str() == ERIN_FILE => image::Rgb([0, 255, 0]),
                        (2, true) => image::Rgb([120, 28, 109]),
                        (2, false) => image::Rgb([0, 0, 4]),
                        (0, true) => image::Rgb([shade, shade, shade]),
                        (1, true) => image::Rgb([shade, shade / 2, shade / 2]),
                        _ => image::Rgb([255, 255, 255]),
                    }
                });
                image.save(folder.join(file)).unwrap();
            }
        }
    }
}

/// The student rows of a DOM Chromium dumped, in order: (id attribute, hidden).
fn dom_rows(dom: &str) -> Vec<(String, bool)> {
    dom.split("<tr class=\"student")
        .skip(1)
        .map(|rest| {
            let tag = &rest[..rest.find('>').unwrap()];
            let id = tag.split("id=\"").nth(1).unwrap();
            (id[..id.find('"').unwrap()].to_owned(), tag.contains(" hidden"))
        })
        .collect()
}

#[test]
fn chromium_filters_and_sorts_the_table_from_the_url() {
    let out = scratch("chromium_filters");
    let batch = class();
    let report = out.join("report.html");
    files::write_atomic(&report, html::report_html(&batch).as_bytes()).unwrap();
    let url = file_url(&report);
    let dump = |name: &str, query: &str, extra: &[&str]| {
        let mut arguments = vec!["--dump-dom".to_string()];
        arguments.extend(extra.iter().map(|argument| argument.to_string()));
        chromium(&out, name, &arguments, &format!("{url}{query}"))
    };
    let all: Vec<String> = (1..=batch.submissions.len()).map(|n| format!("s{n}")).collect();

    // A mistake's link: only its students show, and the count says so.
    let dom = dump("mistake", "?mistake=attenuation_on_ambient", &[]);
    let rows = dom_rows(&dom);
    assert_eq!(rows.iter().map(|(id, _)| id.clone()).collect::<Vec<_>>(), all);
    let shown: Vec<&str> =
        rows.iter().filter(|(_, hidden)| !hidden).map(|(id, _)| id.as_str()).collect();
    assert_eq!(shown, ["s3"], "bob only: {dom}");
    assert!(dom.contains("<b id=\"shown\">1</b>"), "{dom}");
    assert!(!dom.contains("<form class=\"filters\" id=\"filters\" hidden"), "controls shown");

    // A failed check and a status at once; an unknown value filters nothing.
    let dom = dump("check", "?check=attenuation&status=graded&scene=nowhere", &[]);
    let shown: Vec<String> =
        dom_rows(&dom).into_iter().filter(|(_, hidden)| !hidden).map(|(id, _)| id).collect();
    assert_eq!(shown, ["s3", "s6"], "bob and the hostile id");

    // Sorted by score, highest first; ties keep the batch order.
    let dom = dump("sort", "?sort=-score", &[]);
    let order: Vec<String> = dom_rows(&dom).into_iter().map(|(id, _)| id).collect();
    assert_eq!(order, ["s1", "s2", "s3", "s6", "s4", "s5", "s7"]);
    assert!(dom.contains("aria-sort=\"descending\""), "{dom}");
    let dom = dump("sort_check", "?sort=attenuation", &[]);
    let order: Vec<String> = dom_rows(&dom).into_iter().map(|(id, _)| id).collect();
    // Not run (carol, dave, formula) below 0 points (bob), then the 4 points of the others.
    assert_eq!(order, ["s4", "s5", "s7", "s3", "s1", "s2", "s6"]);

    // As rendered: erin's row, filtered out, does not show her green image (the screenshot
    // test below finds it in the unfiltered page).
    write_placeholders(&out, &batch);
    let screenshot = out.join("filtered.png");
    chromium(
        &out,
        "filtered",
        &[format!("--screenshot={}", screenshot.display()), "--window-size=1400,1400".to_string()],
        &format!("{url}?mistake=attenuation_on_ambient"),
    );
    let image = image::open(&screenshot).expect("a PNG screenshot").to_rgb8();
    let green = image
        .pixels()
        .filter(|pixel| pixel.0[1] > 240 && pixel.0[0] < 20 && pixel.0[2] < 20)
        .count();
    assert_eq!(green, 0, "erin's row is filtered out: see {}", screenshot.display());
}

#[test]
fn chromium_renders_the_report_and_runs_no_student_script() {
    let out = scratch("chromium");
    let batch = class();
    let report = out.join("report.html");
    files::write_atomic(&report, html::report_html(&batch).as_bytes()).unwrap();
    write_placeholders(&out, &batch);
    let url = file_url(&report);

    let dom = chromium(&out, "dom", &["--dump-dom".to_string()], &url);
    assert_eq!(dom.matches("<tr class=\"student").count(), batch.submissions.len(), "{dom}");
    assert_eq!(
        dom.to_lowercase().matches("<script").count(),
        1,
        "a student's script became an element: {dom}"
    );
    // The hostile id is text in the page (a DOM serializer escapes < and > in text).
    assert!(dom.contains("\"&gt;&lt;script&gt;alert(1)&lt;/script&gt;"), "{dom}");
    assert!(dom.contains("&lt;img src=x onerror=alert(2)&gt;"));

    let screenshot = out.join("report.png");
    // The virtual time budget lets the page's images load before the shot. On a loaded
    // machine (the whole suite on two cores) a shot still came before erin's thumbnail now and
    // then, so a shot without it is taken again, up to three times, each with a longer budget:
    // an image that does not resolve is missing from all three.
    let mut greens = Vec::new();
    for budget in [10_000, 30_000, 60_000] {
        chromium(
            &out,
            "screenshot",
            &[
                format!("--screenshot={}", screenshot.display()),
                "--window-size=1400,900".to_string(),
                format!("--virtual-time-budget={budget}"),
            ],
            &url,
        );
        let image = image::open(&screenshot).expect("a PNG screenshot").to_rgb8();
        assert_eq!(image.dimensions(), (1400, 900));
        let not_white = image.pixels().filter(|pixel| pixel.0 != [255, 255, 255]).count();
        assert!(not_white > 10_000, "the screenshot is blank ({not_white} non-white pixels)");
        // Erin's image (space, '#', '?' and quotes in its name, in a folder with a space and
        // an apostrophe) is solid green: finding it means its percent-encoded URL resolved.
        let green = image
            .pixels()
            .filter(|pixel| pixel.0[1] > 240 && pixel.0[0] < 20 && pixel.0[2] < 20)
            .count();
        greens.push(green);
        if green > 40 * 40 {
            return;
        }
    }
    panic!(
        "erin's image did not load ({greens:?} green pixels in three shots): see {}",
        screenshot.display()
    );
}

/// The SVG elements a parser reads in `text`: (name, attributes).
fn svg_elements(text: &str) -> Vec<(String, Vec<(String, String)>)> {
    use xml::reader::{EventReader, XmlEvent};
    let mut elements = Vec::new();
    for event in EventReader::new(text.as_bytes()) {
        if let XmlEvent::StartElement { name, attributes, .. } = event.expect("well-formed SVG") {
            let attributes = attributes.into_iter().map(|a| (a.name.local_name, a.value)).collect();
            elements.push((name.local_name, attributes));
        }
    }
    elements
}

#[test]
fn measured_curves_are_written_beside_feedback_and_folded_in_the_report() {
    let mut batch = class();
    let points: Vec<(f64, f64, Option<f64>)> = (0..=10)
        .map(|step| {
            let x = -1.0 + f64::from(step) * 0.2;
            // The student's is missing at one point: the curve breaks there.
            (x, x.max(0.0), (step != 3).then_some(x))
        })
        .collect();
    batch.submissions[0].curves = vec![shadegrade::result::CurveResult {
        quantity: "diffuse".into(),
        input: "l.n".into(),
        formula: "max(l.n, 0) <with markup>".into(),
        points,
    }];
    let out = scratch("curves");
    let _ = files::write_all(&out, &batch);
    let svg = std::fs::read_to_string(out.join("alice/curve-diffuse.svg")).unwrap();
    let elements = svg_elements(&svg);
    assert_eq!(elements[0].0, "svg");
    let paths: Vec<_> = elements.iter().filter(|(name, _)| name == "path").collect();
    // The lecture's dashed, the student's in two runs either side of the missing point.
    assert_eq!(paths.len(), 3, "{svg}");
    assert!(paths[0].1.iter().any(|(key, _)| key == "stroke-dasharray"));
    assert!(svg.contains("&lt;with markup&gt;"), "escaped: {svg}");
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(page.contains(r#"src="alice/curve-diffuse.svg""#), "the report shows it");
    assert!(
        page.contains("curves: yours leave the lecture&#39;s")
            || page.contains("curves: yours leave the lecture's")
    );
    // Only a submission with curves gets the fold.
    assert_eq!(page.matches("<details class=\"curves\">").count(), 1);
    // And the JSON has them as [x, lecture, student].
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let curve = &json["submissions"][0]["curves"][0];
    assert_eq!(curve["points"][3][1], 0.0);
    assert!((curve["points"][3][0].as_f64().unwrap() + 0.4).abs() < 1e-12);
    assert!(curve["points"][3][2].is_null(), "{curve}");
}

#[test]
fn a_linked_file_is_the_original_or_is_written() {
    let out = scratch("link_atomic");
    let original = out.join("first.png");
    files::write_atomic(&original, b"reference").unwrap();
    // A second name for the same file: the same bytes, no second copy where links exist.
    let second = out.join("second.png");
    files::link_atomic(&original, &second, b"reference").unwrap();
    assert_eq!(std::fs::read(&second).unwrap(), b"reference");
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let inode = |path: &Path| std::fs::metadata(path).unwrap().ino();
        assert_eq!(inode(&second), inode(&original), "a link, not a copy");
    }
    // Linked again over itself (a second pass): still the file, and no `.tmp` left.
    files::link_atomic(&original, &second, b"reference").unwrap();
    files::link_atomic(&original, &original, b"reference").unwrap();
    assert_eq!(std::fs::read(&original).unwrap(), b"reference");
    // The original gone: the bytes are written instead.
    std::fs::remove_file(&original).unwrap();
    let third = out.join("third.png");
    files::link_atomic(&original, &third, b"reference").unwrap();
    assert_eq!(std::fs::read(&third).unwrap(), b"reference");
    let leftovers: Vec<_> = walk(&out).into_iter().filter(|path| path.ends_with(".tmp")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // Nowhere to write: an error, as write_atomic's.
    assert!(files::link_atomic(&third, &out.join("missing/x.png"), b"x").is_err());
}
