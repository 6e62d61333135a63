//! The CPU backend (shadegrade's interpreter and rasterizer) against the GPU backend: the same
//! 8-bit images for the lecture's program, the example class and the corpus (a printed parity
//! table), the same verdicts, no driver needed, and a loop that never ends is a timeout at its
//! line.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use shadegrade::grade::scenes;
use shadegrade::render::{BackendChoice, Frame, PipelineOptions, RenderInput, Renderer};
use shadegrade::scene::rubric::Rubric;

/// How two frames of one scene differ.
#[derive(Default)]
struct Parity {
    /// Pixels covered in both, and the sum of their largest channel difference in steps.
    both: usize,
    sum: u64,
    /// Pixels covered in both and off by more than one step: all of them, and those away from
    /// the silhouette (no uncovered pixel among their 8 neighbours in either image).
    off: usize,
    interior_off: usize,
    /// Pixels covered in one only, and those of them away from the silhouette.
    coverage: usize,
    interior_coverage: usize,
}

fn near_edge(frame: &Frame, x: u32, y: u32) -> bool {
    for dy in -1i64..=1 {
        for dx in -1i64..=1 {
            let (nx, ny) = (i64::from(x) + dx, i64::from(y) + dy);
            if nx < 0 || ny < 0 || nx >= i64::from(frame.width) || ny >= i64::from(frame.height) {
                return true;
            }
            if !frame.covered(nx as u32, ny as u32) {
                return true;
            }
        }
    }
    false
}

fn compare(cpu: &Frame, gpu: &Frame, parity: &mut Parity) {
    assert_eq!((cpu.width, cpu.height), (gpu.width, gpu.height));
    for y in 0..cpu.height {
        for x in 0..cpu.width {
            let edge = near_edge(cpu, x, y) || near_edge(gpu, x, y);
            match (cpu.covered(x, y), gpu.covered(x, y)) {
                (true, true) => {
                    let (a, b) = (cpu.rgba8_at(x, y), gpu.rgba8_at(x, y));
                    let step = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
                    parity.both += 1;
                    parity.sum += u64::from(step);
                    if step > 1 {
                        parity.off += 1;
                        parity.interior_off += usize::from(!edge);
                    }
                }
                (false, false) => {}
                _ => {
                    parity.coverage += 1;
                    parity.interior_coverage += usize::from(!edge);
                }
            }
        }
    }
}

/// Every rubric scene of one program on both backends, as grading binds and feeds it.
fn program_parity(path: &Path, cpu: &Renderer, gpu: &Renderer) -> Option<Parity> {
    let rubric = Rubric::builtin();
    let submission = shadegrade::intake::load(path).ok()?;
    let pair = shadegrade::intake::pick_pair(&submission, None, None).ok()?;
    let program = shadegrade::glsl::compile_program(&submission, pair.vertex, pair.fragment);
    if !program.linked() {
        return None;
    }
    let bindings = shadegrade::bind::bind(&rubric, &BTreeMap::new(), &program, &submission);
    let options = PipelineOptions {
        attributes: bindings.attributes.clone(),
        float_image: false,
        ..PipelineOptions::default()
    };
    let cpu_pipeline = cpu.pipeline(&program, &options).ok()?;
    let gpu_pipeline = gpu.pipeline(&program, &options).expect("the GPU backend draws it");
    let mut parity = Parity::default();
    for scene in &rubric.scenes {
        let prepared = scenes::prepare(scene, None).unwrap();
        let (uniforms, _) = bindings.fitted(&program, &prepared.uniforms);
        let input = RenderInput {
            mesh: (&prepared.mesh).into(),
            uniforms: &uniforms,
            resolution: scene.resolution,
            background: scene.background.map(|value| value as f32),
        };
        let cpu_frame = cpu.render(&cpu_pipeline, &input).expect("the CPU backend renders");
        let gpu_frame = gpu.render(&gpu_pipeline, &input).expect("the GPU backend renders");
        compare(&cpu_frame, &gpu_frame, &mut parity);
    }
    Some(parity)
}

fn reference_folder(name: &str, vertex: &str, fragment: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("backends").join(name);
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("shader.vert"), vertex).unwrap();
    std::fs::write(folder.join("shader.frag"), fragment).unwrap();
    folder
}

#[test]
fn the_cpu_backend_draws_what_the_gpu_backend_draws() {
    let cpu = Renderer::with_backend(BackendChoice::Cpu).unwrap();
    let gpu =
        Renderer::new().unwrap_or_else(|error| panic!("the GPU side needs an adapter: {error}"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut programs = vec![
        reference_folder(
            "reference",
            shadegrade::reference::VERTEX_SHADER,
            shadegrade::reference::FRAGMENT_SHADER,
        ),
        reference_folder(
            "reference_per_fragment",
            shadegrade::reference::PER_FRAGMENT_VERTEX_SHADER,
            shadegrade::reference::PER_FRAGMENT_FRAGMENT_SHADER,
        ),
    ];
    let listed = |folder: &Path| {
        let mut entries: Vec<PathBuf> =
            std::fs::read_dir(folder).unwrap().map(|entry| entry.unwrap().path()).collect();
        entries.sort();
        entries
    };
    programs.extend(listed(&root.join("submissions")));
    programs.extend(
        listed(&root.join("tests/data/bind"))
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "c")),
    );
    if let Some(corpus) = crate::support::corpus_submissions("backend_parity") {
        programs.extend(corpus);
    }
    let mut table = String::from(
        "program | pixels in both | mean step | > 1 step (interior) | coverage differs (interior)\n",
    );
    let mut total = Parity::default();
    let mut drawn = 0;
    let mut refused = Vec::new();
    for path in &programs {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let Some(parity) = program_parity(path, &cpu, &gpu) else {
            refused.push(name);
            continue;
        };
        drawn += 1;
        table.push_str(&format!(
            "{name} | {} | {:.4} | {} ({}) | {} ({})\n",
            parity.both,
            parity.sum as f64 / parity.both.max(1) as f64,
            parity.off,
            parity.interior_off,
            parity.coverage,
            parity.interior_coverage
        ));
        total.both += parity.both;
        total.sum += parity.sum;
        total.off += parity.off;
        total.interior_off += parity.interior_off;
        total.coverage += parity.coverage;
        total.interior_coverage += parity.interior_coverage;
    }
    let mean = total.sum as f64 / total.both.max(1) as f64;
    table.push_str(&format!(
        "all {drawn} | {} | {mean:.4} | {} ({}) | {} ({})\nnot compiled or not run on the CPU: {refused:?}\n",
        total.both, total.off, total.interior_off, total.coverage, total.interior_coverage
    ));
    eprintln!("{table}");
    assert!(
        drawn >= 2 + 15 + 10,
        "the references, the example class and the bind programs: {table}"
    );
    assert!(mean < 0.1, "mean difference {mean} steps:\n{table}");
    assert!(
        (total.interior_off as f64) < 1e-4 * total.both as f64,
        "interior pixels off by more than a step:\n{table}"
    );
    assert_eq!(total.interior_coverage, 0, "coverage differs away from silhouettes:\n{table}");
}

fn shadegrade(args: &[&str], hide_drivers: bool) -> (i32, String, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadegrade"));
    command.args(args).current_dir(env!("CARGO_MANIFEST_DIR")).env("NO_COLOR", "1");
    if hide_drivers {
        command
            .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
            .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl.json")
            .env("LIBGL_DRIVERS_PATH", "/nonexistent");
    }
    let output = command.output().expect("the binary runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn with_every_driver_hidden_the_cpu_backend_grades_the_class_as_the_gpu_does() {
    // Hidden drivers: the GPU backend has nothing to start.
    let (code, _, stderr) =
        shadegrade(&["check", "submissions/kim_reference.c", "--backend", "gpu"], true);
    assert_eq!(code, 2, "no adapter is a tool error: {stderr}");
    assert!(stderr.contains("no GPU adapter"), "{stderr}");

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let expected: BTreeMap<String, crate::class::Expected> = toml::from_str(
        &std::fs::read_to_string(root.join("tests/data/class_expected.toml")).unwrap(),
    )
    .unwrap();
    for backend in ["cpu", "auto"] {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("backends_{backend}"));
        let _ = std::fs::remove_dir_all(&out);
        let out_text = out.to_string_lossy().into_owned();
        let (code, _, stderr) = shadegrade(
            &["grade", "submissions", "--backend", backend, "--jobs", "2", "--out", &out_text],
            true,
        );
        assert_eq!(code, 1, "some submissions lose points: {stderr}");
        let batch: shadegrade::result::BatchResult =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        assert!(batch.renderer.contains("CPU interpreter"), "{}", batch.renderer);
        assert_eq!(batch.submissions.len(), expected.len());
        let mut wrong = Vec::new();
        for result in &batch.submissions {
            let stem = Path::new(&result.id).file_stem().unwrap().to_string_lossy().into_owned();
            let problems = crate::class::verdict_problems(result, &expected[&stem]);
            if !problems.is_empty() {
                wrong.push(format!("{stem}: {}", problems.join("; ")));
            }
        }
        assert!(wrong.is_empty(), "--backend {backend}:\n{}", wrong.join("\n"));
    }
}

/// A Phong vertex shader with a loop before its lighting, written as a student might.
fn looping_vertex(condition_line: &str) -> String {
    shadegrade::reference::VERTEX_SHADER.replace(
        "    vColor = ambient + diffuse;",
        &format!(
            "    float steps = 0.0;\n    float i = 16777216.0;\n{condition_line}\n        steps += 1.0;\n    }}\n    vColor = ambient + diffuse + vec4(steps * 0.0);"
        ),
    )
}

#[test]
fn a_loop_that_never_ends_is_a_timeout_at_its_line_on_the_cpu_backend() {
    use shadegrade::grade::{GradeOptions, Grader, Status};
    let mut options = GradeOptions::new(Rubric::builtin());
    options.backend = BackendChoice::Cpu;
    let mut grader = Grader::new(options).unwrap();
    let mut images = shadegrade::report::images::ImageWriter::new();

    // 2^24 + 1 is 2^24 in f32: the counter sticks and the loop never ends.
    let stuck = looping_vertex("    while (i < 16777220.0) {\n        i += 1.0;");
    let folder = reference_folder("loop_stuck", &stuck, shadegrade::reference::FRAGMENT_SHADER);
    let (result, _) =
        shadegrade::batch::grade_one(&mut grader, &mut images, "stuck", &folder, None);
    assert_eq!(result.status, Status::Timeout, "{:?}", result.checks);
    let loop_line = stuck.lines().position(|line| line.contains("while (i <")).unwrap() as u32 + 1;
    let at_loop =
        result.diagnostics.iter().find(|diagnostic| diagnostic.line == loop_line).unwrap_or_else(
            || panic!("a diagnostic at line {loop_line}: {:?}", result.diagnostics),
        );
    assert!(at_loop.message.contains("did not end"), "{}", at_loop.message);
    assert!(
        result
            .checks
            .iter()
            .any(|check| check.message.contains(&format!("shader.vert:{loop_line}"))),
        "{:?}",
        result.checks
    );

    // 100 000 honest iterations end, and the program gets the lecture's marks.
    let honest = looping_vertex("    for (int k = 0; k < 100000; k++) {\n        i += 0.0;");
    let folder = reference_folder("loop_honest", &honest, shadegrade::reference::FRAGMENT_SHADER);
    let (result, _) =
        shadegrade::batch::grade_one(&mut grader, &mut images, "honest", &folder, None);
    assert_eq!((result.status, result.score), (Status::Graded, 20.0), "{:?}", result.checks);
}
