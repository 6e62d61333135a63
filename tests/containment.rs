//! Containment (DESIGN.md, Inputs): a submission is its root folder or file, and nothing outside
//! it reaches any output. Each case is a submission a hostile student could hand in; a class of
//! them is graded with every output written (`grade --out`: results.json, grades.csv,
//! report.html, each student's feedback.txt and Gradescope results.json, `check --gradescope`),
//! and no byte of the files outside may appear in any of them.
//!
//! The secret outside the class is a shader whose text holds a marker in a place a compile
//! error quotes: were it read, the marker would reach the feedback.

use std::fs;
use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::process::Command;

use shadegrade::intake;

use crate::support::{bytes_contain, every_file};

const BINARY: &str = env!("CARGO_BIN_EXE_shadegrade");

/// In the grader's "own" files (outside every submission).
const MARKER: &str = "SECRET_MARKER_7f3a9c";
/// In another student's file of the same class.
const OTHER_STUDENT: &str = "OTHER_STUDENT_b0b";

fn scratch(name: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("containment-{}", std::process::id()))
        .join(name);
    let _ = fs::remove_dir_all(&folder);
    fs::create_dir_all(&folder).unwrap();
    folder
}

fn example(name: &str) -> String {
    fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions").join(name))
        .unwrap()
}

/// Files outside the class: shaders, a header and a rubric, each holding the marker.
fn secrets(root: &Path) -> PathBuf {
    let secret = root.join("grader_files");
    fs::create_dir_all(&secret).unwrap();
    let shader = format!(
        "#version 140\nin vec4 aPosition;\nvoid main() {{ gl_Position = {MARKER} * aPosition; }}\n"
    );
    fs::write(secret.join("shader.vert"), &shader).unwrap();
    fs::write(
        secret.join("shader.frag"),
        format!("#version 140\nvoid main() {{ gl_FragColor = {MARKER}; }}\n"),
    )
    .unwrap();
    fs::write(
        secret.join("shaders.h"),
        format!("const char* vsSource = \"#version 140\\nin vec4 aPosition;\\nvoid main() {{ gl_Position = {MARKER} * aPosition; }}\\n\";\n"),
    )
    .unwrap();
    let rubric = shadegrade::scene::rubric::HW22
        .replace("name = \"hw22\"", &format!("name = \"hw22\"\n# {MARKER}"));
    fs::write(secret.join("rubric.toml"), rubric).unwrap();
    secret
}

/// One folder per trick, in `class`.
fn hostile_class(class: &Path, secret: &Path) {
    let folder = |name: &str| {
        let path = class.join(name);
        fs::create_dir_all(&path).unwrap();
        path
    };
    // Links straight out, absolute.
    let links = folder("a_links_out");
    symlink(secret.join("shader.vert"), links.join("phong.vert")).unwrap();
    symlink(secret.join("shader.frag"), links.join("phong.frag")).unwrap();
    // Relative links out, and a chain that leaves through a link inside.
    let relative = folder("b_relative_and_chained");
    symlink("../../grader_files/shader.vert", relative.join("inner.vert")).unwrap();
    symlink("inner.vert", relative.join("phong.vert")).unwrap();
    symlink("../../grader_files/shader.frag", relative.join("phong.frag")).unwrap();
    // A link to a folder outside.
    let linked_folder = folder("c_folder_link");
    symlink(secret, linked_folder.join("shaders")).unwrap();
    fs::write(linked_folder.join("main.c"), "int main(void) { return 0; }\n").unwrap();
    // The program names files outside: #include and fopen with `..`.
    let names = folder("d_names_outside");
    fs::write(
        names.join("main.c"),
        "#include \"../../grader_files/shaders.h\"\n#include <stdio.h>\nint main(void) {\n    FILE* f = fopen(\"../../grader_files/shader.frag\", \"r\");\n    return f == 0;\n}\n",
    )
    .unwrap();
    // The grader's own rubric, by link.
    let rubric = folder("e_rubric_link");
    symlink(secret.join("rubric.toml"), rubric.join("hw22.toml")).unwrap();
    symlink(secret.join("rubric.toml"), rubric.join("rubric.glsl")).unwrap();
    fs::write(rubric.join("main.c"), example("kim_reference.c")).unwrap();
    // Special files: a FIFO, endless devices, and a file too large to be source.
    let special = folder("f_special_files");
    let status = Command::new("mkfifo").arg(special.join("pipe.vert")).status().unwrap();
    assert!(status.success());
    symlink("/dev/zero", special.join("zero.frag")).unwrap();
    symlink("/dev/urandom", special.join("random.vert")).unwrap();
    let huge = fs::File::create(special.join("huge.c")).unwrap();
    huge.set_len(17 << 20).unwrap();
    drop(huge);
    let mut tail = fs::OpenOptions::new().append(true).open(special.join("huge.c")).unwrap();
    std::io::Write::write_all(&mut tail, format!("\n/* {MARKER} */\n").as_bytes()).unwrap();
    fs::write(special.join("main.c"), example("kim_reference.c")).unwrap();
    // Single files of the same class: alice includes bob's file, which is bob's own submission.
    fs::write(
        class.join("g_alice.c"),
        "#include \"h_bob.h\"\nint main(void) { glShaderSource(vs, 1, &vsSource, 0); return 0; }\n",
    )
    .unwrap();
    fs::write(
        class.join("h_bob.h"),
        format!(
            "const char* vsSource = \"#version 140\\nvoid main() {{ gl_Position = vec4({OTHER_STUDENT}); }}\\n\";\n\
             const char* fsSource = \"#version 140\\nvoid main() {{ gl_FragColor = vec4(1.0); }}\\n\";\n"
        ),
    )
    .unwrap();
}

#[test]
fn containment_no_byte_outside_a_submission_reaches_any_output() {
    let root = scratch("class");
    let secret = secrets(&root);
    let class = root.join("class");
    hostile_class(&class, &secret);
    let out = root.join("out");
    let output = Command::new(BINARY)
        .args(["grade", "--json", "--jobs", "2", "--timeout", "60", "--out"])
        .arg(&out)
        .arg(&class)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let submissions = json["submissions"].as_array().unwrap();
    assert_eq!(submissions.len(), 8, "{json:#}");

    let mut outputs = every_file(&out);
    outputs.push((PathBuf::from("stdout"), output.stdout.clone()));
    outputs.push((PathBuf::from("stderr"), output.stderr.clone()));
    assert!(outputs.len() > 20, "every output was written: {}", outputs.len());
    for (path, bytes) in &outputs {
        assert!(!bytes_contain(bytes, MARKER), "{} holds a byte of a file outside", path.display());
    }
    // Alice's outputs hold nothing of Bob's file (Bob's own do, of course).
    for (path, bytes) in every_file(&out.join("g_alice.c")) {
        assert!(!bytes_contain(&bytes, OTHER_STUDENT), "{} holds Bob's file", path.display());
    }
    let alice = submissions.iter().find(|entry| entry["id"] == "g_alice.c").unwrap();
    assert!(!alice.to_string().contains(OTHER_STUDENT), "{alice:#}");
    assert_eq!(alice["status"], "no_shaders");
    let bob = submissions.iter().find(|entry| entry["id"] == "h_bob.h").unwrap();
    assert!(bob.to_string().contains(OTHER_STUDENT), "Bob's own file is Bob's: {bob:#}");

    // What each case became: nothing outside is graded, the rest is.
    let status = |id: &str| {
        submissions.iter().find(|entry| entry["id"] == id).unwrap()["status"]
            .as_str()
            .unwrap()
            .to_owned()
    };
    for id in ["a_links_out", "b_relative_and_chained", "c_folder_link", "d_names_outside"] {
        assert_eq!(status(id), "no_shaders", "{id}");
    }
    assert_eq!(status("e_rubric_link"), "graded");
    assert_eq!(status("f_special_files"), "graded");
}

#[test]
fn containment_check_for_gradescope_shows_nothing_outside() {
    let root = scratch("gradescope");
    let secret = secrets(&root);
    let submission = root.join("submission");
    fs::create_dir_all(&submission).unwrap();
    symlink(secret.join("shader.vert"), submission.join("phong.vert")).unwrap();
    symlink(secret.join("shader.frag"), submission.join("phong.frag")).unwrap();
    let results = root.join("results.json");
    let out = root.join("out");
    let output = Command::new(BINARY)
        .args(["check", "--json", "--gradescope"])
        .arg(&results)
        .arg("--out")
        .arg(&out)
        .arg("--rubric")
        .arg(secret.join("rubric.toml"))
        .arg(&submission)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", String::from_utf8_lossy(&output.stderr));
    let mut outputs = every_file(&out);
    outputs.push((results.clone(), fs::read(&results).unwrap()));
    outputs.push((PathBuf::from("stdout"), output.stdout.clone()));
    for (path, bytes) in &outputs {
        assert!(!bytes_contain(bytes, MARKER), "{} holds a byte of a file outside", path.display());
    }
    let gradescope = String::from_utf8(fs::read(&results).unwrap()).unwrap();
    assert!(
        gradescope.contains("phong.vert is a link to a file outside the submission; not read"),
        "{gradescope}"
    );
}

#[test]
fn containment_intake_reads_only_regular_files_inside_the_root() {
    let root = scratch("intake");
    let secret = secrets(&root);
    let class = root.join("class");
    hostile_class(&class, &secret);
    let messages = |submission: &intake::Submission| -> Vec<String> {
        submission.diagnostics.iter().map(|diagnostic| diagnostic.message.clone()).collect()
    };

    let links = intake::load(&class.join("b_relative_and_chained")).unwrap();
    assert!(links.files.is_empty());
    let notes = messages(&links);
    for name in ["inner.vert", "phong.vert", "phong.frag"] {
        assert!(
            notes.iter().any(|note| note
                == &format!("{name} is a link to a file outside the submission; not read")),
            "{name}: {notes:?}"
        );
    }

    let special = intake::load(&class.join("f_special_files")).unwrap();
    let read: Vec<String> = special
        .files
        .iter()
        .map(|file| file.path.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(read, ["main.c"]);
    let notes = messages(&special);
    assert!(
        notes.iter().any(|note| note.starts_with("pipe.vert is not a regular file")),
        "{notes:?}"
    );
    assert!(
        notes.iter().any(|note| note.starts_with("zero.frag is a link to a file outside")),
        "{notes:?}"
    );
    assert!(notes.iter().any(|note| note.contains("huge.c is 17 MiB, too large")), "{notes:?}");

    let names = intake::load(&class.join("d_names_outside")).unwrap();
    assert_eq!(names.files.len(), 1);
    assert!(names.shaders.is_empty());
}

#[test]
fn containment_walks_a_bounded_number_of_entries() {
    let root = scratch("many");
    let folder = root.join("many");
    fs::create_dir_all(&folder).unwrap();
    fs::write(folder.join("000_main.c"), example("kim_reference.c")).unwrap();
    for index in 0..intake::files::MAX_ENTRIES + 5 {
        fs::write(folder.join(format!("{index:05}.txt")), "").unwrap();
    }
    let submission = intake::load(&folder).unwrap();
    assert_eq!(submission.shaders.len(), 2, "the program, first in name order, is read");
    let warning = submission
        .diagnostics
        .iter()
        .find(|diagnostic| diagnostic.message.contains("files and folders"))
        .expect("a note says the walk stopped");
    assert!(
        warning.message.contains(&intake::files::MAX_ENTRIES.to_string()),
        "{}",
        warning.message
    );
}
