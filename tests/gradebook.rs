//! The gradebook through the binary (`grade --compare`, `--overrides`, `--roster`) on classes of
//! two or three programs copied from `submissions/`, and the provenance every result records:
//! what is expected is read from the runs' own results.json, never written here.

use std::fs;
use std::path::Path;

use serde_json::Value;
use shadegrade::gradebook::{overrides, roster};

use crate::support::{copy_example, path_arg as arg, shadegrade, submission, text};

/// Bytes that are no program (quick to grade: no shaders).
fn garbage(path: &Path) {
    fs::write(path, "this is not a C program, and it has no shaders in it\n").unwrap();
}

/// `grade CLASS --out OUT --jobs 2 EXTRA...`: the exit code, stdout and stderr, after checking
/// that the tool ran (exit code 0 or 1).
fn grade(class: &Path, out: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["grade", arg(class), "--out", arg(out), "--jobs", "2"];
    args.extend_from_slice(extra);
    let output = shadegrade(&args);
    let (stdout, stderr) = (text(&output.stdout), text(&output.stderr));
    let code = output.status.code().unwrap_or(-1);
    assert!(code == 0 || code == 1, "grade {args:?} ran (exit {code}):\n{stdout}\n{stderr}");
    (code, stdout, stderr)
}

fn read_json(path: &Path) -> Value {
    let text =
        fs::read_to_string(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// The checks whose `passed` or `score` differ between two results, as changes.json lists
/// them: `(id, old, new)` with `[passed, score]` or null for a check not run.
fn changed_checks(old: &Value, new: &Value) -> Vec<(String, Value, Value)> {
    let by_id = |result: &Value, id: &str| {
        result["checks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|check| check["id"] == id)
            .map(|check| serde_json::json!([check["passed"], check["score"]]))
            .unwrap_or(Value::Null)
    };
    let mut ids: Vec<String> = Vec::new();
    for result in [new, old] {
        for check in result["checks"].as_array().unwrap() {
            let id = check["id"].as_str().unwrap().to_owned();
            if !ids.contains(&id) {
                ids.push(id);
            }
        }
    }
    ids.into_iter()
        .map(|id| (by_id(old, &id), by_id(new, &id), id))
        .filter(|(old, new, _)| old != new)
        .map(|(old, new, id)| (id, old, new))
        .collect()
}

/// changes.json's checks of one student, in the same form as [`changed_checks`].
fn listed_checks(student: &Value) -> Vec<(String, Value, Value)> {
    let standing = |check: &Value| {
        if check.is_null() {
            Value::Null
        } else {
            serde_json::json!([check["passed"], check["score"]])
        }
    };
    student["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|check| {
            (
                check["id"].as_str().unwrap().to_owned(),
                standing(&check["old"]),
                standing(&check["new"]),
            )
        })
        .collect()
}

#[test]
fn every_result_records_version_rubric_hash_backend_and_renderer() {
    let root = crate::support::scratch("gradebook", "provenance");
    let (class, out) = (root.join("class"), root.join("out"));
    fs::create_dir_all(&class).unwrap();
    copy_example("kim_reference.c", &class.join("alice.c"));
    garbage(&class.join("bora.c"));
    grade(&class, &out, &[]);
    let json = read_json(&out.join("results.json"));
    let hash = shadegrade::batch::rubric_hash(&shadegrade::scene::rubric::Rubric::builtin());
    assert!(hash.starts_with("fnv1a64:") && hash.len() == "fnv1a64:".len() + 16, "{hash}");
    assert_eq!(json["rubric_hash"], hash.as_str());
    assert_eq!(json["backend"], "auto", "the default backend");
    assert_eq!(json["version"], env!("CARGO_PKG_VERSION"));
    let alice = &submission(&json, "alice.c")["provenance"];
    assert_eq!(alice["version"], json["version"]);
    assert_eq!(alice["rubric"], "hw22");
    assert_eq!(alice["rubric_hash"], hash.as_str());
    assert_eq!(alice["backend"], "auto");
    assert_eq!(alice["renderer"], json["renderer"], "one worker's adapter renders it all");
    let bora = &submission(&json, "bora.c")["provenance"];
    assert_eq!(bora["rubric_hash"], hash.as_str());
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains(&hash), "report.html names the rubric hash");
}

#[test]
fn the_rubric_hash_follows_values_not_comments_or_formatting() {
    use shadegrade::scene::rubric::{self, HW22};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("rubric/hw22.toml");
    let hash = |text: &str| shadegrade::batch::rubric_hash(&rubric::parse(&path, text).unwrap());
    let builtin = hash(HW22);
    assert_eq!(builtin, shadegrade::batch::rubric_hash(&rubric::Rubric::builtin()));
    let reformatted: String = HW22
        .lines()
        .filter(|line| !line.trim_start().starts_with('#'))
        .map(|line| format!("{}\n\n", line.replace(" = ", "=")))
        .collect();
    assert_ne!(reformatted, HW22);
    assert_eq!(hash(&reformatted), builtin, "comments, blank lines and spacing do not count");
    let ambient = "default = [0.3, 0.3, 0.3, 1.0]";
    assert!(HW22.contains(ambient));
    let changed = HW22.replacen(ambient, "default = [0.31, 0.3, 0.3, 1.0]", 1);
    assert_ne!(hash(&changed), builtin, "a value counts");
    let written_otherwise = HW22.replacen(ambient, "default = [3e-1, 0.30, 0.3, 1]", 1);
    assert_eq!(hash(&written_otherwise), builtin, "how a number is written does not count");
}

#[test]
fn compare_lists_exactly_the_students_that_changed_with_their_checks() {
    let root = crate::support::scratch("gradebook", "compare");
    let (class, out1, out2) = (root.join("class"), root.join("out1"), root.join("out2"));
    fs::create_dir_all(&class).unwrap();
    copy_example("kim_reference.c", &class.join("alice.c"));
    copy_example("lim_no_diffuse_clamp.c", &class.join("bora.c"));
    garbage(&class.join("dana.c"));
    grade(&class, &out1, &[]);

    // The second run: bora hands in a program that does not compile, dana is gone, erin is new.
    copy_example("lee_missing_semicolon.c", &class.join("bora.c"));
    fs::remove_file(class.join("dana.c")).unwrap();
    garbage(&class.join("erin.c"));
    let (_, stdout, _) = grade(&class, &out2, &["--compare", arg(&out1)]);

    let (old, new) = (read_json(&out1.join("results.json")), read_json(&out2.join("results.json")));
    let changes = read_json(&out2.join("changes.json"));
    assert_eq!(changes["old"], arg(&out1));
    assert_eq!(changes["provenance"], serde_json::json!([]), "the same rubric, version, renderer");
    assert_eq!(changes["unchanged"], 1, "alice: {changes:#}");
    let students = changes["students"].as_array().unwrap();
    let listed: Vec<(&str, &str)> = students
        .iter()
        .map(|student| (student["id"].as_str().unwrap(), student["change"].as_str().unwrap()))
        .collect();
    assert_eq!(listed, [("bora.c", "changed"), ("erin.c", "new"), ("dana.c", "missing")]);

    let bora = &students[0];
    let (old_bora, new_bora) = (submission(&old, "bora.c"), submission(&new, "bora.c"));
    assert_ne!(old_bora["status"], new_bora["status"]);
    assert_eq!(bora["old"]["status"], old_bora["status"]);
    assert_eq!(bora["new"]["status"], new_bora["status"]);
    assert_eq!(bora["old"]["computed_score"], old_bora["score"]);
    assert_eq!(bora["new"]["computed_score"], new_bora["score"]);
    let expected = changed_checks(old_bora, new_bora);
    assert!(!expected.is_empty());
    assert_eq!(listed_checks(bora), expected);
    let removed: Vec<&Value> =
        old_bora["mistakes"].as_array().unwrap().iter().map(|m| &m["id"]).collect();
    assert!(!removed.is_empty(), "lim's named mistake");
    assert_eq!(bora["mistakes_removed"].as_array().unwrap().iter().collect::<Vec<_>>(), removed);

    // Printed after the summary table: bora with each changed check, erin and dana as such.
    let (table, listing) = stdout.split_once("\nChanges since ").expect("a changes section");
    assert!(table.contains("alice.c") && table.contains("submission(s)"), "{stdout}");
    let bora_line = listing.lines().find(|line| line.trim_start().starts_with("bora.c:")).unwrap();
    assert!(bora_line.contains("status graded -> compile error"), "{listing}");
    for (id, _, _) in &expected {
        assert!(
            listing.lines().any(|line| line.trim_start().starts_with(&format!("{id}: "))),
            "{id}: {listing}"
        );
    }
    assert!(listing.contains("erin.c: new in this run"), "{listing}");
    assert!(listing.contains("dana.c: missing from this run"), "{listing}");
    assert!(!listing.contains("alice.c"), "{listing}");
    assert!(!listing.contains("rubric"), "{listing}");
    let html = fs::read_to_string(out2.join("report.html")).unwrap();
    assert!(html.contains("id=\"changes\"") && html.contains("missing from this run"));

    // An earlier run under another rubric (and version) is said once, at the top.
    let mut edited = old.clone();
    edited["rubric_hash"] = Value::from("fnv1a64:0000000000000000");
    edited["version"] = Value::from("0.0.1");
    let out3 = root.join("out3");
    fs::create_dir_all(&out3).unwrap();
    fs::write(out3.join("results.json"), serde_json::to_string(&edited).unwrap()).unwrap();
    let (_, stdout, _) = grade(&class, &out2, &["--compare", arg(&out3), "--resume"]);
    let listing = stdout.split_once("\nChanges since ").unwrap().1;
    assert_eq!(listing.matches("the rubric changed since").count(), 1, "{listing}");
    assert!(listing.contains("fnv1a64:0000000000000000 -> hw22 fnv1a64:"), "{listing}");
    assert_eq!(listing.matches("version changed since").count(), 1, "{listing}");
    let first = listing.lines().nth(1).unwrap();
    assert!(first.contains("the rubric changed since"), "stated first: {listing}");

    // A results.json from before provenance was recorded: the rubric may have changed, and an
    // unrecorded backend is not a change.
    let mut older = old.clone();
    older.as_object_mut().unwrap().remove("rubric_hash");
    older.as_object_mut().unwrap().remove("backend");
    for result in older["submissions"].as_array_mut().unwrap() {
        result.as_object_mut().unwrap().remove("provenance");
    }
    let older = shadegrade::report::json::from_json(&older.to_string()).unwrap();
    let new = shadegrade::report::json::from_json(&new.to_string()).unwrap();
    let changes = shadegrade::gradebook::compare(&older, &new, "old");
    assert_eq!(changes.provenance.len(), 1, "{:?}", changes.provenance);
    assert_eq!(changes.provenance[0].what, shadegrade::result::ProvenanceField::Rubric);
    assert_eq!(changes.provenance[0].old, "");
    let line = shadegrade::report::changes::provenance_line(&changes, &changes.provenance[0]);
    assert!(line.starts_with("the rubric may have changed since old"), "{line}");
    assert_eq!(changes.students.len(), 3, "the same students changed");
}

#[test]
fn compare_with_a_folder_without_results_json_is_an_error_naming_the_path() {
    let root = crate::support::scratch("gradebook", "compare_missing");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    garbage(&class.join("alice.c"));
    let old = root.join("empty");
    fs::create_dir_all(&old).unwrap();
    let output = shadegrade(&["grade", arg(&class), "--compare", arg(&old)]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(arg(&old.join("results.json"))), "{stderr}");
    assert!(output.stdout.is_empty(), "nothing was graded");
}

#[test]
fn overrides_show_in_every_output_keep_the_computed_score_and_survive_a_regrade() {
    let root = crate::support::scratch("gradebook", "overrides");
    let (class, out) = (root.join("class"), root.join("out"));
    fs::create_dir_all(&class).unwrap();
    copy_example("kim_reference.c", &class.join("alice.c"));
    copy_example("lim_no_diffuse_clamp.c", &class.join("bora.c"));
    let file = root.join("overrides.toml");
    fs::write(
        &file,
        "# regrades after the deadline\n\
         [[override]]\nstudent = \"bora.c\"\nadd = 2\nreason = \"regrade: <b>clamp</b> was in a helper\"\nby = \"TA Kim\"\n\n\
         [[override]]\nstudent = \"alice.c\"\nadd = 5\nreason = \"bonus\"\n\n\
         [[override]]\nstudent = \"ghost.c\"\nscore = 10\nreason = \"not in this class\"\n",
    )
    .unwrap();
    let (_, stdout, stderr) = grade(&class, &out, &["--overrides", arg(&file)]);
    assert!(stderr.contains("ghost.c") && stderr.contains("not in the class"), "{stderr}");
    let bora_row = stdout.lines().find(|line| line.starts_with("bora.c")).unwrap();
    assert!(bora_row.contains("/20*"), "the table marks an override: {stdout}");
    let alice_row = stdout.lines().find(|line| line.starts_with("alice.c")).unwrap();
    assert!(alice_row.contains("20/20*"), "clamped, and marked: {stdout}");

    let json = read_json(&out.join("results.json"));
    let bora = submission(&json, "bora.c");
    let computed: f64 = bora["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|check| check["score"].as_f64().unwrap())
        .sum();
    let overridden = &bora["override"];
    assert!((overridden["computed_score"].as_f64().unwrap() - computed).abs() < 1e-9);
    assert!(computed + 2.0 < 20.0, "bora lost more than 2 points");
    assert!((bora["score"].as_f64().unwrap() - (computed + 2.0)).abs() < 1e-9);
    assert_eq!(overridden["score"], bora["score"]);
    assert_eq!(overridden["reason"], "regrade: <b>clamp</b> was in a helper");
    assert_eq!(overridden["by"], "TA Kim");
    let alice = submission(&json, "alice.c");
    assert_eq!(alice["score"], alice["max_score"], "clamped to the maximum");
    assert_eq!(alice["override"]["computed_score"], alice["max_score"]);
    assert_eq!(alice["override"]["by"], Value::Null);

    // grades.csv: the final score, the computed one and the reason.
    let csv = fs::read_to_string(out.join("grades.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(csv.trim_start_matches('\u{feff}').as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(str::to_owned).collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|cell| cell == name)
            .unwrap_or_else(|| panic!("{name} in {header:?}"))
    };
    let row =
        reader.records().map(Result::unwrap).find(|row| &row[0] == "bora.c").expect("bora's row");
    let points = shadegrade::report::labels::points;
    assert_eq!(row[column("score")], points(computed + 2.0));
    assert_eq!(row[column("computed_score")], points(computed));
    assert_eq!(&row[column("override_reason")], "regrade: <b>clamp</b> was in a helper");
    assert_eq!(&row[column("override_by")], "TA Kim");

    // report.html: the override and its reason, escaped; Gradescope: the final score.
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("regrade: &lt;b&gt;clamp&lt;/b&gt; was in a helper"), "the reason");
    assert!(html.contains(&format!("override (computed {})", points(computed))));
    assert!(!html.contains("<b>clamp</b>"));
    let gradescope = read_json(&out.join("bora.c").join("results.json"));
    assert_eq!(gradescope["score"], bora["score"]);
    assert!(gradescope["output"].as_str().unwrap().contains("was in a helper"));
    let feedback = fs::read_to_string(out.join("bora.c").join("feedback.txt")).unwrap();
    assert!(feedback.contains("raised by 2 points by TA Kim"), "{feedback}");

    // A regrade (here with --resume: nothing is graded again) with the same file keeps it.
    let (_, _, _) = grade(&class, &out, &["--overrides", arg(&file), "--resume"]);
    let again = read_json(&out.join("results.json"));
    assert_eq!(submission(&again, "bora.c")["override"], *overridden);
    assert_eq!(submission(&again, "bora.c")["score"], bora["score"]);

    // An override that pins the score does not hide a changed computed score from --compare.
    let pinned = root.join("pinned.csv");
    fs::write(
        &pinned,
        "\u{feff}student,score,reason,by\r\nbora.c,18,\"late, but excused\",Prof. Lee\r\n",
    )
    .unwrap();
    let out1 = root.join("pinned1");
    grade(&class, &out1, &["--overrides", arg(&pinned)]);
    copy_example("lee_missing_semicolon.c", &class.join("bora.c"));
    let out2 = root.join("pinned2");
    let (_, stdout, _) =
        grade(&class, &out2, &["--overrides", arg(&pinned), "--compare", arg(&out1)]);
    let changes = read_json(&out2.join("changes.json"));
    let students = changes["students"].as_array().unwrap();
    assert_eq!(students.len(), 1, "{changes:#}");
    let bora = &students[0];
    assert_eq!(bora["id"], "bora.c");
    assert_eq!(bora["old"]["score"], 18.0);
    assert_eq!(bora["new"]["score"], 18.0);
    assert_ne!(bora["old"]["computed_score"], bora["new"]["computed_score"]);
    assert!(stdout.contains("final score 18 kept by its override"), "{stdout}");
    let new = read_json(&out2.join("results.json"));
    assert_eq!(submission(&new, "bora.c")["status"], "compile_error");
    assert_eq!(submission(&new, "bora.c")["score"], 18.0, "an override applies to any status");
}

#[test]
fn a_malformed_overrides_file_is_an_error_naming_the_file_and_line() {
    let root = crate::support::scratch("gradebook", "overrides_malformed");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    garbage(&class.join("alice.c"));
    let toml = root.join("bad.toml");
    fs::write(&toml, "[[override]]\nstudent = \"alice.c\"\nadd = 1\n\n[[override]]\nstudent = \"bob.c\"\nadd = \"two\"\nreason = \"x\"\n").unwrap();
    let csv = root.join("bad.csv");
    fs::write(&csv, "student,add,reason\nalice.c,1,fine\nbob.c,two,typo\n").unwrap();
    for (file, line) in [(&toml, 7), (&csv, 3)] {
        let output = shadegrade(&["grade", arg(&class), "--overrides", arg(file)]);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(&format!("{}:{line}:", arg(file))), "line {line}: {stderr}");
        assert!(output.stdout.is_empty(), "nothing was graded: {stderr}");
    }

    // The library says which line, for each kind of mistake.
    let path = Path::new("o.toml");
    let line = |text: &str| match overrides::parse_toml(path, text) {
        Err(overrides::OverridesError::Invalid { line, .. }) => line,
        other => panic!("{other:?}"),
    };
    assert_eq!(line("[[override]]\nstudent = \"a\"\nadd = 1\n"), 1, "no reason");
    assert_eq!(
        line("\n[[override]]\nstudent = \"a\"\nadd = 1\nscore = 2\nreason = \"r\"\n"),
        2,
        "both"
    );
    assert_eq!(
        line("[[override]]\nstudent = \"a\"\nreason = \"r\"\nwho = \"b\"\n"),
        4,
        "unknown key"
    );
    let twice = "[[override]]\nstudent = \"a\"\nadd = 1\nreason = \"r\"\n[[override]]\nstudent = \"a\"\nadd = 2\nreason = \"r\"\n";
    assert_eq!(line(twice), 5, "the second of one student's two");
    let csv_line = |text: &str| match overrides::parse_csv(Path::new("o.csv"), text) {
        Err(overrides::OverridesError::Invalid { line, .. }) => line,
        other => panic!("{other:?}"),
    };
    assert_eq!(csv_line("student,add,reason\na,1,r\nb,1\n"), 3, "a short row");
    assert_eq!(csv_line("student,add,reason\na,1,r\nb,,r\n"), 3, "neither add nor score");
    assert_eq!(csv_line("student,points,reason\n"), 1, "an unknown column");
    let parsed =
        overrides::parse_csv(Path::new("o.csv"), "\u{feff}student,add,reason,by\na,-1.5,late,\n")
            .unwrap();
    assert_eq!(parsed[0].adjustment, overrides::Adjustment::Add(-1.5));
    assert_eq!(parsed[0].by, None);
}

#[test]
fn the_roster_names_students_by_id_or_folder_prefix_and_lists_what_did_not_match() {
    let root = crate::support::scratch("gradebook", "roster");
    let (class, out) = (root.join("class"), root.join("out"));
    fs::create_dir_all(class.join("2023123456_hong")).unwrap();
    copy_example("kim_reference.c", &class.join("2023123456_hong").join("main.c"));
    garbage(&class.join("park.c"));
    let file = root.join("roster.csv");
    fs::write(
        &file,
        "\u{feff}submission,student_id,name\r\n2023123456,2023123456,홍길동\r\n2023999999,2023999999,김철수\r\n",
    )
    .unwrap();
    let (_, _, stderr) = grade(&class, &out, &["--roster", arg(&file)]);
    let unmatched_submission = stderr
        .lines()
        .find(|line| line.contains("no row matches"))
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(
        unmatched_submission.contains("park.c") && !unmatched_submission.contains("hong"),
        "{stderr}"
    );
    let unmatched_row = stderr
        .lines()
        .find(|line| line.contains("match no submission"))
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(
        unmatched_row.contains("2023999999") && !unmatched_row.contains("2023123456"),
        "{stderr}"
    );

    let csv = fs::read_to_string(out.join("grades.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(csv.trim_start_matches('\u{feff}').as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(str::to_owned).collect();
    assert_eq!(&header[..4], ["id", "student_id", "name", "status"]);
    let rows: Vec<Vec<String>> =
        reader.records().map(|row| row.unwrap().iter().map(str::to_owned).collect()).collect();
    assert_eq!(rows[0][..3], ["2023123456_hong", "2023123456", "홍길동"]);
    assert_eq!(rows[1][..3], ["park.c", "", ""]);

    let json = read_json(&out.join("results.json"));
    assert_eq!(submission(&json, "2023123456_hong")["student"]["name"], "홍길동");
    assert_eq!(json["roster"]["unmatched_submissions"], serde_json::json!(["park.c"]));
    assert_eq!(json["roster"]["unmatched_rows"][0]["submission"], "2023999999");
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("홍길동"));
    let panel = &html[html.find("id=\"roster\"").expect("a roster panel")..];
    let panel = &panel[..panel.find("</div>").unwrap()];
    assert!(
        panel.contains("park.c") && panel.contains("2023999999 (2023999999 김철수)"),
        "{panel}"
    );

    // The rules, and a roster without a header row.
    assert_eq!(
        roster::keys("2023123456_hong.c"),
        ["2023123456_hong.c", "2023123456_hong", "2023123456"]
    );
    let parsed = roster::parse(Path::new("r.csv"), "kim,1,Kim\n2023_x,2,Lee\n").unwrap();
    assert_eq!(parsed.row_for("kim.c").map(|row| row.name.as_str()), Some("Kim"));
    assert_eq!(
        parsed.row_for("2023_x_final").map(|row| row.name.as_str()),
        None,
        "the prefix is before the first _"
    );
    assert_eq!(parsed.row_for("2023_x").map(|row| row.name.as_str()), Some("Lee"));
    assert!(parsed.row_for("kimberly.c").is_none());
    match roster::parse(Path::new("r.csv"), "submission,student_id,name\na,1,A\na,2,B\n") {
        Err(roster::RosterError::Invalid { line: 3, .. }) => {}
        other => panic!("a repeated submission is an error at its line: {other:?}"),
    }
}

/// `grade --anonymize KEY`: the shared copy names no student anywhere (file names, JSON, CSV,
/// HTML, feedback, the diagnostics that quote a file name), keeps every score, and gives the
/// same pseudonyms with the same key and others with another; the table back is beside it.
#[test]
fn anonymized_reports_name_no_student_and_keep_the_same_pseudonyms() {
    let root = crate::support::scratch("gradebook", "anonymize");
    let class = root.join("class");
    fs::create_dir_all(&class).unwrap();
    copy_example("lee_missing_semicolon.c", &class.join("2023123456_hong.c"));
    copy_example("oh_attenuation_missing.c", &class.join("2023111111_kim.c"));
    // A name that is one of the tool's own words: the check `diffuse` stays `diffuse`.
    copy_example("lim_no_diffuse_clamp.c", &class.join("diffuse.c"));
    let roster = root.join("roster.csv");
    fs::write(
        &roster,
        "submission,student_id,name\n2023123456,2023123456,홍길동\n2023111111,2023111111,Minsu Kim\n",
    )
    .unwrap();
    let (key, out) = (root.join("course.key"), root.join("out"));
    let (_, _, stderr) = grade(&class, &out, &["--roster", arg(&roster), "--anonymize", arg(&key)]);
    assert!(stderr.contains("the reports to share"), "{stderr}");
    let shared = out.join("anonymized");
    let files = crate::support::every_file(&shared);
    assert!(files.len() > 10, "reports, feedback and images: {:?}", files.len());
    for secret in ["2023123456", "2023111111", "hong", "kim", "Kim", "홍길동", arg(&class)] {
        for (path, bytes) in &files {
            let name = path.strip_prefix(&shared).unwrap().to_string_lossy();
            assert!(!name.contains(secret), "{name} names {secret}");
            assert!(!crate::support::bytes_contain(bytes, secret), "{name} contains {secret}");
        }
    }
    let (original, anonymous) =
        (read_json(&out.join("results.json")), read_json(&shared.join("results.json")));
    let scores = |json: &Value| -> Vec<f64> {
        let mut scores: Vec<f64> = json["submissions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|submission| submission["score"].as_f64().unwrap())
            .collect();
        scores.sort_by(f64::total_cmp);
        scores
    };
    assert_eq!(scores(&original), scores(&anonymous));
    let check_ids: Vec<&str> = anonymous["submissions"][0]["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|check| check["id"].as_str().unwrap())
        .collect();
    assert!(check_ids.contains(&"diffuse"), "{check_ids:?}");
    let table = fs::read_to_string(out.join("pseudonyms.csv")).unwrap();
    let hong = table.lines().find(|line| line.contains("2023123456_hong.c")).unwrap();
    let pseudonym = hong.split(',').next().unwrap();
    assert!(pseudonym.starts_with("s-") && hong.ends_with(",2023123456,홍길동"), "{table}");
    let feedback = fs::read_to_string(shared.join(pseudonym).join("feedback.txt")).unwrap();
    assert!(
        feedback.contains(&format!("{pseudonym}:")),
        "diagnostics name the pseudonym: {feedback}"
    );

    // The same key, the same pseudonyms; another key, others.
    let again = root.join("again");
    grade(&class, &again, &["--anonymize", arg(&key)]);
    assert!(again.join("anonymized").join(pseudonym).is_dir());
    let other = root.join("other");
    grade(&class, &other, &["--anonymize", arg(&root.join("other.key"))]);
    assert!(!other.join("anonymized").join(pseudonym).exists());

    // A key inside the shared folder is refused before grading.
    let inside = out.join("anonymized").join("k");
    let output =
        shadegrade(&["grade", arg(&class), "--out", arg(&out), "--anonymize", arg(&inside)]);
    assert_eq!(output.status.code(), Some(2));
    assert!(text(&output.stderr).contains("which is for sharing"), "{}", text(&output.stderr));
    assert!(!inside.exists());
}
