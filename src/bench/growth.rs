//! How the cost grows: one scene's render against resolution and against mesh size, and the
//! class graded by `grade`'s worker processes against the number of jobs.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::{BenchError, ClassGrowth, ClassPoint, MeshPoint, ResolutionPoint, median, to_f32};
use crate::batch::{self, BatchOptions};
use crate::render::{Frame, Pipeline, PipelineOptions, RenderError, RenderInput, Renderer};
use crate::scene::rubric::Rubric;
use crate::{compare, glsl, intake, model, reference};

/// The reference program's pipeline with this many samples, as the grader makes it (no float
/// image).
fn reference_pipeline(renderer: &Renderer, samples: u32) -> Result<Pipeline, RenderError> {
    let submission = reference::submission();
    let pair = intake::pick_pair(&submission, None, None)
        .expect("the reference has one vertex and one fragment shader");
    let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
    let options = PipelineOptions { samples, float_image: false, ..PipelineOptions::default() };
    renderer.pipeline(&program, &options)
}

/// The median time of `repetitions` calls, after one untimed call (llvmpipe compiles shaders
/// at the first draw, and a new size allocates targets): the steady cost, and the last result.
fn time<T>(
    repetitions: usize,
    mut work: impl FnMut() -> Result<T, BenchError>,
) -> Result<(f64, T), BenchError> {
    let mut last = work()?;
    let mut seconds = Vec::new();
    for _ in 0..repetitions.max(1) {
        let started = Instant::now();
        last = work()?;
        seconds.push(started.elapsed().as_secs_f64());
    }
    Ok((median(&mut seconds), last))
}

/// The rubric's first scene, at each square resolution.
pub(super) fn resolution(
    renderer: &Renderer,
    rubric: &Rubric,
    sides: &[u32],
    repetitions: usize,
) -> Result<Vec<ResolutionPoint>, BenchError> {
    let scene = rubric.scenes.first().expect("a rubric has scenes");
    let mesh = scene.load_model()?;
    let uniforms = to_f32(scene.uniforms_for(&mesh));
    let background = scene.background.map(|value| value as f32);
    let single = reference_pipeline(renderer, 1)?;
    let multisampled = reference_pipeline(renderer, 4)?;
    let mut points = Vec::new();
    for &side in sides {
        let input = RenderInput {
            mesh: (&mesh).into(),
            uniforms: &uniforms,
            resolution: [side, side],
            background,
        };
        let (render_seconds, frame) = time(repetitions, || Ok(renderer.render(&single, &input)?))?;
        let (render_msaa_seconds, frame_msaa): (f64, Frame) =
            time(repetitions, || Ok(renderer.render(&multisampled, &input)?))?;
        // Two different images of one scene, as a student's and the reference's are.
        let (flip_seconds, _) = time(repetitions, || {
            Ok(compare::flip_map(&frame.rgba8, &frame_msaa.rgba8, side, side))
        })?;
        let (agreement_seconds, _) =
            time(repetitions, || Ok(crate::checks::agreement(&frame_msaa, &frame)))?;
        points.push(ResolutionPoint {
            side,
            render_seconds,
            render_msaa_seconds,
            flip_seconds,
            agreement_seconds,
        });
    }
    Ok(points)
}

/// The rubric's first scene with Newell's teapot cut into each number of segments.
pub(super) fn mesh(
    renderer: &Renderer,
    rubric: &Rubric,
    segments: &[u32],
    repetitions: usize,
) -> Result<Vec<MeshPoint>, BenchError> {
    let scene = rubric.scenes.first().expect("a rubric has scenes");
    let background = scene.background.map(|value| value as f32);
    let single = reference_pipeline(renderer, 1)?;
    let mut points = Vec::new();
    for &segments in segments {
        let started = Instant::now();
        let mesh = model::teapot(segments);
        let build_seconds = started.elapsed().as_secs_f64();
        let uniforms = to_f32(scene.uniforms_for(&mesh));
        let input = RenderInput {
            mesh: (&mesh).into(),
            uniforms: &uniforms,
            resolution: scene.resolution,
            background,
        };
        let (render_seconds, _) = time(repetitions, || Ok(renderer.render(&single, &input)?))?;
        points.push(MeshPoint {
            segments,
            triangles: mesh.triangles.len(),
            build_seconds,
            render_seconds,
        });
    }
    Ok(points)
}

/// The class graded by `grade`'s batch with 1 and 2 workers (images written, as `grade --out`
/// does). Skipped, with the reason, when the workers cannot run.
pub(super) fn class(
    entries: &[(String, PathBuf)],
    program: Option<&Path>,
    backend: crate::render::BackendChoice,
    scratch: &Path,
) -> ClassGrowth {
    let program = match program {
        Some(program) => program.to_owned(),
        None => match std::env::current_exe() {
            Ok(exe)
                if exe
                    .file_name()
                    .and_then(|name| name.to_str())
                    .is_some_and(|name| name.starts_with("shadegrade")) =>
            {
                exe
            }
            Ok(exe) => {
                return ClassGrowth {
                    skipped: Some(format!(
                        "the workers run the shadegrade executable, and this one is {} \
                         (name the binary in BenchOptions::worker_program)",
                        exe.display()
                    )),
                    points: Vec::new(),
                };
            }
            Err(error) => {
                return ClassGrowth {
                    skipped: Some(format!("cannot find this executable: {error}")),
                    points: Vec::new(),
                };
            }
        },
    };
    let mut points = Vec::new();
    for jobs in [1, 2] {
        let out = scratch.join(format!("batch-{jobs}"));
        let options = BatchOptions {
            jobs,
            out: Some(out.clone()),
            program: Some(program.clone()),
            worker_log: Some(scratch.join("worker.log")),
            grade: crate::batch::GradeConfig { backend, ..Default::default() },
            ..BatchOptions::default()
        };
        let started = Instant::now();
        let class: Vec<crate::intake::ClassEntry> =
            entries.iter().map(|(id, path)| crate::intake::ClassEntry::new(id, path)).collect();
        let result = batch::run(&class, &options, |_| {});
        let seconds = started.elapsed().as_secs_f64();
        let _ = std::fs::remove_dir_all(&out);
        if let Err(error) = result {
            // The log is in the scratch folder, which goes when the bench ends: keep its end.
            let log = std::fs::read_to_string(scratch.join("worker.log")).unwrap_or_default();
            let last: Vec<&str> = log
                .lines()
                .filter(|line| !line.contains("XDG_RUNTIME_DIR"))
                .rev()
                .take(3)
                .collect();
            let last: Vec<&str> = last.into_iter().rev().collect();
            return ClassGrowth {
                skipped: Some(format!(
                    "the batch with {jobs} job(s) failed: {error}; the workers said: {}",
                    last.join(" / ")
                )),
                points,
            };
        }
        points.push(ClassPoint {
            jobs,
            submissions: entries.len(),
            seconds,
            per_submission_seconds: seconds / entries.len().max(1) as f64,
        });
    }
    ClassGrowth { skipped: None, points }
}
