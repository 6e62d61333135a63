//! The provenance every result records, through the binary on a class of two programs copied
//! from `submissions/`: what is expected is read from the run's own results.json or computed
//! by the library, never written here.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const BINARY: &str = env!("CARGO_BIN_EXE_shadegrade");

/// A fresh folder for one test, under the target folder.
fn scratch(name: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("gradebook-{}", std::process::id()))
        .join(name);
    let _ = fs::remove_dir_all(&folder);
    fs::create_dir_all(&folder).unwrap();
    folder
}

/// Copies an example submission to `to`.
fn copy_example(example: &str, to: &Path) {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions").join(example);
    fs::copy(&from, to).unwrap_or_else(|error| panic!("{}: {error}", from.display()));
}

/// Bytes that are no program (quick to grade: no shaders).
fn garbage(path: &Path) {
    fs::write(path, "this is not a C program, and it has no shaders in it\n").unwrap();
}

fn shadegrade(args: &[&str]) -> Output {
    Command::new(BINARY)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn arg(path: &Path) -> &str {
    path.to_str().expect("test paths are UTF-8")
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

fn submission<'a>(json: &'a Value, id: &str) -> &'a Value {
    json["submissions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|submission| submission["id"] == id)
        .unwrap_or_else(|| panic!("no submission {id} in {json:#}"))
}

#[test]
fn every_result_records_version_rubric_hash_backend_and_renderer() {
    let root = scratch("provenance");
    let (class, out) = (root.join("class"), root.join("out"));
    fs::create_dir_all(&class).unwrap();
    copy_example("kim_reference.c", &class.join("alice.c"));
    garbage(&class.join("bora.c"));
    grade(&class, &out, &[]);
    let json = read_json(&out.join("results.json"));
    let hash = shadegrade::batch::rubric_hash(&shadegrade::scene::rubric::Rubric::builtin());
    assert!(hash.starts_with("fnv1a64:") && hash.len() == "fnv1a64:".len() + 16, "{hash}");
    assert_eq!(json["rubric_hash"], hash.as_str());
    assert_eq!(json["backend"], "gpu");
    assert_eq!(json["version"], env!("CARGO_PKG_VERSION"));
    let alice = &submission(&json, "alice.c")["provenance"];
    assert_eq!(alice["version"], json["version"]);
    assert_eq!(alice["rubric"], "hw22");
    assert_eq!(alice["rubric_hash"], hash.as_str());
    assert_eq!(alice["backend"], "gpu");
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
