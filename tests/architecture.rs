//! The architecture's rules, checked on the source: data flows one way through the modules in
//! the order ARCHITECTURE.md documents (no module names one above it), and no code outside the
//! reports reads a message's text to decide something.

use std::path::{Path, PathBuf};

/// The modules in the order data flows through them (ARCHITECTURE.md); each may use only those
/// before it. `main.rs` sits on top of all.
const ORDER: [&str; 24] = [
    "parallel",
    "pool",
    "source",
    "diag",
    "result",
    "intake",
    "glsl",
    "exec",
    "reference",
    "model",
    "phong",
    "scene",
    "render",
    "bind",
    "probe",
    "compare",
    "checks",
    "grade",
    "report",
    "batch",
    "gradebook",
    "package",
    "viewer",
    "bench",
];

fn sources(folder: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(folder).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            sources(&path, found);
        } else if path.extension().is_some_and(|extension| extension == "rs") {
            found.push(path);
        }
    }
}

/// The source without comments (doc links name other modules freely).
fn code(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|line| match line.find("//") {
            Some(at) if !line[..at].contains('"') => &line[..at],
            _ => line,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The top-level modules a file names through `crate::`.
fn dependencies(code: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for part in group[..end].split(',') {
                let name: String =
                    part.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                names.push(name);
            }
        } else {
            names.push(rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect());
        }
    }
    names.retain(|name| !name.is_empty());
    names
}

#[test]
fn no_module_uses_one_above_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &mut files);
    files.sort();
    let mut checked = 0;
    let mut wrong = Vec::new();
    for file in &files {
        let relative = file.strip_prefix(&root).unwrap().to_string_lossy().replace('\\', "/");
        let module = relative.split('/').next().unwrap().trim_end_matches(".rs").to_owned();
        if module == "main" || module == "lib" {
            continue;
        }
        let level = ORDER
            .iter()
            .position(|name| *name == module)
            .unwrap_or_else(|| panic!("src/{relative}: module `{module}` is not in ORDER"));
        for dependency in dependencies(&code(file)) {
            let Some(other) = ORDER.iter().position(|name| *name == dependency) else { continue };
            if other > level {
                wrong.push(format!("src/{relative} ({module}) uses {dependency}"));
            }
        }
        checked += 1;
    }
    assert!(checked > 80, "the source was found: {checked} files");
    assert!(wrong.is_empty(), "against the data flow:\n{}", wrong.join("\n"));
}

#[test]
fn the_order_is_the_one_architecture_md_documents() {
    let architecture =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("ARCHITECTURE.md"))
            .unwrap();
    let documented = ORDER.join(" -> ");
    assert!(architecture.contains(&documented), "ARCHITECTURE.md should say: {documented}");
}

#[test]
fn no_decision_reads_a_message() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &mut files);
    // The one exception: naga's own error text is filtered so that a construct the rewrite
    // already reports (a texture, fixed-function state) is not reported twice by naga.
    let allowed = ["glsl/mod.rs"];
    let mut wrong = Vec::new();
    for file in &files {
        let relative = file.strip_prefix(&root).unwrap().to_string_lossy().replace('\\', "/");
        if allowed.contains(&relative.as_str()) {
            continue;
        }
        // A file's unit tests (its `#[cfg(test)] mod tests`, at the end of the file) may assert
        // what a message says: that is their subject, not a decision.
        let code = code(file);
        let decides = code.split("#[cfg(test)]").next().unwrap_or_default();
        for (number, line) in decides.lines().enumerate() {
            let reads =
                ["message.contains(", "message.starts_with(", "message.ends_with(", "message =="];
            if reads.iter().any(|pattern| line.contains(pattern)) {
                wrong.push(format!("src/{relative}:{}: {}", number + 1, line.trim()));
            }
        }
    }
    assert!(wrong.is_empty(), "a decision reads message text:\n{}", wrong.join("\n"));
}

/// `--no-default-features` builds the CPU backend only: no wgpu, no eframe or egui, nothing
/// that loads a driver, in its dependency tree; the default build has them (so this test
/// would notice the features losing their meaning). `.ci/run` builds that variant and grades
/// with it.
#[test]
fn the_cpu_only_build_depends_on_no_gpu_or_window_crate() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let tree = |extra: &[&str]| -> String {
        let output = std::process::Command::new(&cargo)
            .args(["tree", "--locked", "--offline", "-e", "normal", "--prefix", "none"])
            .args(extra)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("cargo runs");
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        String::from_utf8(output.stdout).unwrap()
    };
    let crates = |tree: &str| -> Vec<String> {
        tree.lines().filter_map(|line| line.split(' ').next()).map(str::to_owned).collect()
    };
    let windowing = ["wgpu", "wgpu-hal", "ash", "eframe", "egui", "egui-wgpu", "winit", "glow"];
    let cpu_only = crates(&tree(&["--no-default-features"]));
    for name in windowing {
        assert!(!cpu_only.iter().any(|found| found == name), "{name} in the CPU-only build");
    }
    assert!(cpu_only.iter().any(|found| found == "naga"), "the CPU backend runs naga IR");
    let default = crates(&tree(&[]));
    for name in ["wgpu", "eframe"] {
        assert!(default.iter().any(|found| found == name), "{name} in the default build");
    }
}
