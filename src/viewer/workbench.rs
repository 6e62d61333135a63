//! The viewer's GPU side, without a window: a [`Workbench`] owns its own
//! [`Grader`] and grades a submission with it, then keeps the student's
//! compiled program so that a scene can be re-rendered live with the sliders' values, beside
//! the reference and the FLIP difference, and the CPU reference for the probe.
//!
//! [`Worker`] runs a workbench on a thread of its own so that the window never waits for the
//! GPU: the app sends [`Command`]s and gets [`Reply`]s; commands that pile up while the GPU is
//! busy are coalesced (only the newest grade and the newest render are done).
//!
//! Nothing here grades: grading is [`Grader::grade`], images are
//! [`Renderer::render`](crate::render::Renderer::render), FLIP is [`compare::flip_map`], the CPU
//! reference is [`phong::render_reference`].
//!
//! Tests: `tests/viewer.rs` (on a wgpu adapter; lavapipe does).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
use std::thread::JoinHandle;

use super::state::{SceneFrames, SliderValues};
use crate::grade::{GradeError, GradeOptions, Grader, PreparedScene, SubmissionResult};
use crate::phong::{self, Interpolation, Lighting, Transform};
use crate::render::{Frame, Pipeline, PipelineOptions, RenderError, RenderInput};
use crate::scene::rubric::Rubric;
use crate::{compare, glsl, intake, reference};

/// What the viewer shows of one rubric scene before anything is rendered.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneInfo {
    pub name: String,
    pub description: String,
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
}

/// The student's program as the workbench renders it.
struct StudentProgram {
    /// The pipeline, or why there is none (no shaders, a compile error).
    pipeline: Result<Pipeline, String>,
}

/// A grader and the pipelines to re-render scenes with.
pub struct Workbench {
    grader: Grader,
    reference: Pipeline,
    student: Option<StudentProgram>,
}

impl Workbench {
    /// Makes the device and the reference's images (as [`Grader::new`]) and the reference's
    /// pipeline.
    pub fn new(rubric: Rubric) -> Result<Workbench, GradeError> {
        let grader = Grader::new(GradeOptions::new(rubric))?;
        let submission = reference::submission();
        let pair = intake::pick_pair(&submission, None, None)
            .expect("the reference has one vertex and one fragment shader");
        let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
        let reference = grader.renderer().pipeline(&program, &PipelineOptions::default())?;
        Ok(Workbench { grader, reference, student: None })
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
                resolution: prepared.scene.resolution,
                uniforms: prepared.uniforms.clone(),
            })
            .collect()
    }

    /// Grades a submission and compiles its program for [`Workbench::render`].
    pub fn grade(&mut self, id: &str, path: &Path) -> Graded {
        let result = self.grader.grade(id, path);
        let mut files = vec![path.to_owned()];
        let pipeline = match intake::load(path) {
            Err(error) => Err(error.to_string()),
            Ok(submission) => {
                files.extend(submission.files.iter().map(|file| file.path.clone()));
                let options = &self.grader.options;
                match intake::pick_pair(
                    &submission,
                    options.vertex_name.as_deref(),
                    options.fragment_name.as_deref(),
                ) {
                    Err(error) => Err(error.to_string()),
                    Ok(pair) => {
                        let program =
                            glsl::compile_program(&submission, pair.vertex, pair.fragment);
                        self.grader
                            .renderer()
                            .pipeline(&program, &PipelineOptions::default())
                            .map_err(|error| error.to_string())
                    }
                }
            }
        };
        self.student = Some(StudentProgram { pipeline });
        Graded { id: id.to_owned(), path: path.to_owned(), result, files }
    }

    /// Renders scene `scene` with the sliders' values: the reference, the last graded
    /// student's program (if it renders), their FLIP difference, and the CPU reference.
    pub fn render(&self, scene: usize, sliders: &SliderValues) -> Option<SceneFrames> {
        let prepared = self.grader.scenes().get(scene)?;
        let uniforms = sliders.apply(&prepared.uniforms);
        let reference = match self.draw(&self.reference, prepared, &uniforms) {
            Ok(frame) => frame,
            // The reference renders every rubric scene (Grader::new checked); only a slider
            // value can break it, and then nothing of this scene can be shown.
            Err(error) => {
                return Some(SceneFrames {
                    scene,
                    sliders: *sliders,
                    reference: blank(prepared),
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
            Some(StudentProgram { pipeline: Err(error) }) => Err(error.clone()),
            Some(StudentProgram { pipeline: Ok(pipeline) }) => {
                self.draw(pipeline, prepared, &uniforms).map_err(|error| error.to_string())
            }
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
            cpu_reference: cpu_reference(prepared, &uniforms),
            reference,
            student,
            flip,
            heat_map,
            flip_mean,
        })
    }

    /// Draws one scene, giving a uniform the program declares smaller than the scene's value
    /// (`uniform vec3 light_position;`) the first components, as the grader does.
    fn draw(
        &self,
        pipeline: &Pipeline,
        prepared: &PreparedScene,
        uniforms: &BTreeMap<String, Vec<f32>>,
    ) -> Result<Frame, RenderError> {
        let mut uniforms = uniforms.clone();
        loop {
            let input = RenderInput {
                mesh: (&prepared.mesh).into(),
                uniforms: &uniforms,
                resolution: prepared.scene.resolution,
                background: prepared.scene.background.map(|value| value as f32),
            };
            match self.grader.renderer().render(pipeline, &input) {
                Err(RenderError::UniformLength { name, expected, given, .. })
                    if expected < given && uniforms.contains_key(&name) =>
                {
                    if let Some(values) = uniforms.get_mut(&name) {
                        values.truncate(expected);
                    }
                }
                result => return result,
            }
        }
    }
}

/// A frame of the scene's clear colour, for a scene that cannot be drawn.
fn blank(prepared: &PreparedScene) -> Frame {
    let [width, height] = prepared.scene.resolution;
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

/// The CPU reference of a scene with these uniforms (per vertex, as the lecture's program).
fn cpu_reference(
    prepared: &PreparedScene,
    uniforms: &BTreeMap<String, Vec<f32>>,
) -> Result<phong::ReferenceImage, String> {
    let uniforms: BTreeMap<String, Vec<f64>> = uniforms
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
        prepared.scene.resolution,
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
}

/// What the worker answers.
#[derive(Debug)]
pub enum Reply {
    Graded(Box<Graded>),
    Rendered { generation: u64, frames: Box<SceneFrames> },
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
                    let mut take = |command: Command| match command {
                        Command::Grade { id, path } => grade = Some((id, path)),
                        Command::Render { scene, sliders, generation } => {
                            render = Some((scene, sliders, generation));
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
