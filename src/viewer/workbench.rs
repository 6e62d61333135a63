//! The viewer's GPU side, without a window: a [`Workbench`] owns its own [`Grader`] and
//! grades a submission with it ([`batch::grade_one`], as `check` and every worker do), then
//! keeps the student's compiled program so that a scene can be re-rendered live with the
//! sliders' values ([`Grader::render_scene`], at the grader's quality preset), beside the
//! reference (compiled once, by the grader) and the FLIP difference, and the CPU reference for
//! the probe. Each submission is read and compiled once per grade.
//!
//! [`Worker`] runs a workbench on a thread of its own so that the window never waits for the
//! GPU: the app sends [`Command`]s and gets [`Reply`]s; commands that pile up while the GPU is
//! busy are coalesced (only the newest grade and the newest render are done).
//!
//! Nothing here grades: grading is [`Grader::grade`], images are [`Grader::render_scene`],
//! FLIP is [`compare::flip_map`], the CPU reference is [`phong::render_reference`].
//!
//! Tests: `tests/viewer.rs` (on a wgpu adapter; lavapipe does).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
use std::thread::JoinHandle;

use super::state::{SceneFrames, SliderValues};
use crate::grade::debug::{self, PixelDebug, ProbeDebug};
use crate::grade::{Compiled, GradeError, GradeOptions, Grader, PreparedScene, Quality};
use crate::phong::{self, Interpolation, Lighting, Transform};
use crate::render::Frame;
use crate::report::images::ImageWriter;
use crate::result::SubmissionResult;
use crate::scene::rubric::Rubric;
use crate::{batch, compare};

/// What the viewer shows of one rubric scene before anything is rendered.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneInfo {
    pub name: String,
    pub description: String,
    /// The resolution it is rendered at (the scene's, under the grader's quality preset).
    pub resolution: [u32; 2],
    /// The scene's uniforms with `fit` applied, as the renderer takes them.
    pub uniforms: BTreeMap<String, Vec<f32>>,
}

/// One submission, graded.
#[derive(Debug, Clone)]
pub struct Graded {
    pub id: String,
    pub path: PathBuf,
    pub result: SubmissionResult,
    /// The files to watch for live reload: the submission's path and every file intake read.
    pub files: Vec<PathBuf>,
    /// The rubric scene whose image differs most from the reference's (the mean of the
    /// largest channel difference per pixel), where the viewer opens it; `None` when nothing
    /// was drawn.
    pub worst_scene: Option<usize>,
}

/// A grader and the student's program to re-render scenes with.
pub struct Workbench {
    grader: Grader,
    images: ImageWriter,
    /// The last graded student's program, or why there is none (no shaders, a compile error).
    student: Option<Result<Compiled, String>>,
}

impl Workbench {
    /// Makes the device, compiles the reference and renders its images (as [`Grader::new`]),
    /// with the float image the probe shows.
    pub fn new(rubric: Rubric) -> Result<Workbench, GradeError> {
        Workbench::with_quality(rubric, Quality::Standard)
    }

    /// [`Workbench::new`] at another quality preset.
    pub fn with_quality(rubric: Rubric, quality: Quality) -> Result<Workbench, GradeError> {
        // The viewer renders live, as the sliders move: on the GPU (DESIGN.md's Backends).
        Workbench::with_backend(rubric, quality, crate::render::BackendChoice::Gpu)
    }

    /// [`Workbench::with_quality`] drawing (and grading) with another backend (`view
    /// --backend`): `cpu` shows and grades exactly what `check --backend cpu` does, at about
    /// 30 ms a scene for a per-vertex program and 180 ms for a per-fragment one here.
    pub fn with_backend(
        rubric: Rubric,
        quality: Quality,
        backend: crate::render::BackendChoice,
    ) -> Result<Workbench, GradeError> {
        let mut options = GradeOptions::new(rubric);
        options.quality = quality;
        options.float_image = true;
        options.backend = backend;
        let grader = Grader::new(options)?;
        Ok(Workbench { grader, images: ImageWriter::new(), student: None })
    }

    /// The adapter that renders.
    pub fn renderer_description(&self) -> String {
        self.grader.renderer_description()
    }

    /// The rubric's scenes.
    pub fn scenes(&self) -> Vec<SceneInfo> {
        self.grader
            .scenes()
            .iter()
            .map(|prepared| SceneInfo {
                name: prepared.scene.name.clone(),
                description: prepared.scene.description.clone(),
                resolution: self.grader.resolution(prepared),
                uniforms: prepared.uniforms.clone(),
            })
            .collect()
    }

    /// Grades a submission and keeps its program for [`Workbench::render`].
    pub fn grade(&mut self, id: &str, path: &Path) -> Graded {
        let (result, graded) = batch::grade_one(&mut self.grader, &mut self.images, id, path, None);
        let mut files = vec![path.to_owned()];
        let submission = graded.compiled.as_ref().map(|compiled| &compiled.submission);
        if let Some(submission) = submission.or(graded.submission.as_ref()) {
            files.extend(submission.files.iter().map(|file| file.path.clone()));
        }
        // Why nothing can be drawn is what the first failing check says.
        let why = || {
            result.checks.iter().find(|check| !check.passed).map_or_else(
                || "the program cannot be drawn".to_owned(),
                |check| check.message.clone(),
            )
        };
        let worst_scene = worst_scene(&graded.frames, self.grader.reference_frames());
        self.student = Some(graded.compiled.ok_or_else(why));
        Graded { id: id.to_owned(), path: path.to_owned(), result, files, worst_scene }
    }

    /// The debugger at `target`: [`Workbench::debug`] at a pixel, or
    /// [`debug::debug_probe`] at a probe (whose values are its own, not the sliders').
    pub fn trace(&self, target: &DebugTarget, sliders: &SliderValues) -> Result<Traced, String> {
        match target {
            DebugTarget::Pixel { scene, pixel } => {
                self.debug(*scene, sliders, *pixel).map(|debug| Traced::Pixel(Box::new(debug)))
            }
            DebugTarget::Probe(id) => {
                let compiled = self.student()?;
                debug::debug_probe(
                    &compiled.submission,
                    compiled.pipeline.program(),
                    &compiled.bindings,
                    id,
                )
                .map(|debug| Traced::Probe(Box::new(debug)))
                .map_err(|error| error.to_string())
            }
        }
    }

    /// Rubric scene `scene` with the sliders' values in place of its own.
    fn with_sliders(&self, scene: usize, sliders: &SliderValues) -> Option<PreparedScene> {
        let prepared = self.grader.scenes().get(scene)?;
        Some(PreparedScene { uniforms: sliders.apply(&prepared.uniforms), ..prepared.clone() })
    }

    /// The last graded student's program, or why there is none.
    fn student(&self) -> Result<&Compiled, String> {
        match &self.student {
            None => Err("no submission is graded yet".to_owned()),
            Some(Err(error)) => Err(error.clone()),
            Some(Ok(compiled)) => Ok(compiled),
        }
    }

    /// The debugger at `pixel` (of the image as the viewer shows it) of scene `scene` with the
    /// sliders' values: the last graded student's program traced there, and the lecture's
    /// formula at the same pixel (`shadegrade debug --reference`, on the CPU interpreter).
    pub fn debug(
        &self,
        scene: usize,
        sliders: &SliderValues,
        pixel: [u32; 2],
    ) -> Result<PixelDebug, String> {
        let prepared = self.with_sliders(scene, sliders).ok_or("no such scene")?;
        let compiled = self.student()?;
        // The viewer's image may be rendered at another size than the scene's (a preset).
        let shown = self.grader.resolution(&prepared);
        let [width, height] = prepared.scene.resolution;
        let scale = |value: u32, from: u32, to: u32| {
            ((u64::from(value) * u64::from(to)) / u64::from(from.max(1))).min(u64::from(to) - 1)
                as u32
        };
        let pixel = [scale(pixel[0], shown[0], width), scale(pixel[1], shown[1], height)];
        debug::debug_pixel(
            &compiled.submission,
            compiled.pipeline.program(),
            &compiled.bindings,
            &prepared,
            pixel,
        )
        .map_err(|error| error.to_string())
    }

    /// Renders scene `scene` with the sliders' values: the reference, the last graded
    /// student's program (if it renders), their FLIP difference, and the CPU reference.
    pub fn render(&self, scene: usize, sliders: &SliderValues) -> Option<SceneFrames> {
        let prepared = self.with_sliders(scene, sliders)?;
        let resolution = self.grader.resolution(&prepared);
        let reference = match self.grader.render_scene(self.grader.reference(), &prepared) {
            Ok((frame, _)) => frame,
            // The reference renders every rubric scene (Grader::new checked); only a slider
            // value can break it, and then nothing of this scene can be shown.
            Err(error) => {
                return Some(SceneFrames {
                    scene,
                    sliders: *sliders,
                    reference: blank(&prepared, resolution),
                    student: Err(format!("the reference does not render: {error}")),
                    flip: Vec::new(),
                    heat_map: Vec::new(),
                    flip_mean: 0.0,
                    cpu_reference: Err(error.to_string()),
                });
            }
        };
        let student = match &self.student {
            None => Err("no submission is graded yet".to_owned()),
            Some(Err(error)) => Err(error.clone()),
            Some(Ok(compiled)) => self
                .grader
                .render_scene(compiled, &prepared)
                .map(|(frame, _)| frame)
                .map_err(|error| error.to_string()),
        };
        let (flip, heat_map, flip_mean) = match &student {
            Ok(frame) => {
                let flip =
                    compare::flip_map(&reference.rgba8, &frame.rgba8, frame.width, frame.height);
                let heat_map = compare::heat_map(&flip, frame.width, frame.height);
                let mean = flip.iter().map(|&value| f64::from(value)).sum::<f64>()
                    / flip.len().max(1) as f64;
                (flip, heat_map, mean)
            }
            Err(_) => (Vec::new(), Vec::new(), 0.0),
        };
        Some(SceneFrames {
            scene,
            sliders: *sliders,
            cpu_reference: cpu_reference(&prepared, resolution),
            reference,
            student,
            flip,
            heat_map,
            flip_mean,
        })
    }
}

/// The index of the frame that differs most from its reference (mean over pixels of the
/// largest RGB difference; the first of equals), or `None` without frames.
fn worst_scene(student: &[Frame], reference: &[Frame]) -> Option<usize> {
    let difference = |(student, reference): (&Frame, &Frame)| -> u64 {
        student
            .rgba8
            .chunks_exact(4)
            .zip(reference.rgba8.chunks_exact(4))
            .map(|(a, b)| (0..3).map(|c| u64::from(a[c].abs_diff(b[c]))).max().unwrap_or(0))
            .sum()
    };
    let differences: Vec<u64> = student.iter().zip(reference).map(difference).collect();
    let worst = *differences.iter().max()?;
    differences.iter().position(|&value| value == worst)
}

/// A frame of the scene's clear colour, for a scene that cannot be drawn.
fn blank(prepared: &PreparedScene, resolution: [u32; 2]) -> Frame {
    let [width, height] = resolution;
    let n_pixels = width as usize * height as usize;
    let background = prepared.scene.background.map(|value| value as f32);
    let rgba8 = background.map(|value| (value.clamp(0.0, 1.0) * 255.0).round() as u8);
    Frame {
        width,
        height,
        rgba8: rgba8.repeat(n_pixels),
        color: vec![background; n_pixels],
        coverage: vec![false; n_pixels],
        non_finite: vec![false; n_pixels],
        bounds: None,
        unset_uniforms: Vec::new(),
        initialized_uniforms: Vec::new(),
        unused_values: Vec::new(),
    }
}

/// The colours of the heat map's legend, for errors `0..=1` in `n` steps.
pub fn legend_colours(n: u32) -> Vec<[u8; 3]> {
    let n = n.max(2);
    let ramp: Vec<f32> = (0..n).map(|index| index as f32 / (n - 1) as f32).collect();
    compare::heat_map(&ramp, n, 1)
        .chunks_exact(4)
        .map(|pixel| [pixel[0], pixel[1], pixel[2]])
        .collect()
}

/// The CPU reference of a scene (per vertex, as the lecture's program).
fn cpu_reference(
    prepared: &PreparedScene,
    resolution: [u32; 2],
) -> Result<phong::ReferenceImage, String> {
    let uniforms: BTreeMap<String, Vec<f64>> = prepared
        .uniforms
        .iter()
        .map(|(name, values)| {
            (name.clone(), values.iter().map(|&value| f64::from(value)).collect())
        })
        .collect();
    phong::render_reference(
        &prepared.mesh.positions,
        &prepared.mesh.normals,
        &prepared.mesh.triangles,
        &Lighting::from_uniforms(&uniforms),
        &Transform::from_uniforms(&uniforms),
        resolution,
        prepared.scene.background,
        Interpolation::PerVertex,
    )
    .map_err(|error| error.to_string())
}

/// What the app asks of the worker.
#[derive(Debug, Clone)]
pub enum Command {
    /// Grade a submission (and keep its program for renders).
    Grade { id: String, path: PathBuf },
    /// Render a scene with these slider values; `generation` comes back with the frames.
    Render { scene: usize, sliders: SliderValues, generation: u64 },
    /// Trace the student's program (the debugger) at a pixel, with these slider values, or at
    /// a probe.
    Debug { target: DebugTarget, sliders: SliderValues, generation: u64 },
}

/// What the debugger traces: a pixel of a scene (a click), or one of grading's probes (a
/// check's evidence, clicked).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DebugTarget {
    Pixel { scene: usize, pixel: [u32; 2] },
    Probe(String),
}

/// A trace, of either target.
#[derive(Debug, Clone, PartialEq)]
pub enum Traced {
    Pixel(Box<PixelDebug>),
    Probe(Box<ProbeDebug>),
}

/// What the worker answers.
#[derive(Debug)]
pub enum Reply {
    Graded(Box<Graded>),
    Rendered { generation: u64, frames: Box<SceneFrames> },
    Debugged { generation: u64, target: DebugTarget, debug: Box<Result<Traced, String>> },
}

/// A [`Workbench`] on its own thread.
pub struct Worker {
    commands: Option<Sender<Command>>,
    replies: Receiver<Reply>,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread; `wake` is called after each reply (the app asks egui to repaint).
    pub fn spawn(mut workbench: Workbench, wake: impl Fn() + Send + 'static) -> Worker {
        let (commands, received) = mpsc::channel::<Command>();
        let (replies_sender, replies) = mpsc::channel::<Reply>();
        let thread = std::thread::Builder::new()
            .name("shadegrade-viewer-gpu".to_owned())
            .spawn(move || {
                while let Ok(first) = received.recv() {
                    let mut grade = None;
                    let mut render = None;
                    let mut debug = None;
                    let mut take = |command: Command| match command {
                        Command::Grade { id, path } => grade = Some((id, path)),
                        Command::Render { scene, sliders, generation } => {
                            render = Some((scene, sliders, generation));
                        }
                        Command::Debug { target, sliders, generation } => {
                            debug = Some((target, sliders, generation));
                        }
                    };
                    take(first);
                    loop {
                        match received.try_recv() {
                            Ok(command) => take(command),
                            Err(TryRecvError::Empty) => break,
                            Err(TryRecvError::Disconnected) => return,
                        }
                    }
                    if let Some((id, path)) = grade {
                        let graded = workbench.grade(&id, &path);
                        if replies_sender.send(Reply::Graded(Box::new(graded))).is_err() {
                            return;
                        }
                        wake();
                    }
                    if let Some((scene, sliders, generation)) = render
                        && let Some(frames) = workbench.render(scene, &sliders)
                    {
                        let reply = Reply::Rendered { generation, frames: Box::new(frames) };
                        if replies_sender.send(reply).is_err() {
                            return;
                        }
                        wake();
                    }
                    if let Some((target, sliders, generation)) = debug {
                        let traced = workbench.trace(&target, &sliders);
                        let reply = Reply::Debugged { generation, target, debug: Box::new(traced) };
                        if replies_sender.send(reply).is_err() {
                            return;
                        }
                        wake();
                    }
                }
            })
            .expect("the viewer's GPU thread starts");
        Worker { commands: Some(commands), replies, thread: Some(thread) }
    }

    pub fn send(&self, command: Command) {
        if let Some(commands) = &self.commands {
            // A worker that has stopped leaves the viewer showing what it has.
            let _ = commands.send(command);
        }
    }

    /// The replies that have arrived, oldest first.
    pub fn replies(&self) -> Vec<Reply> {
        self.replies.try_iter().collect()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // Closing the channel ends the thread's loop once the current command is done.
        self.commands = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
