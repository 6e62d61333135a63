//! One submission, graded in this process: intake, compile, render every rubric scene with the
//! student's shaders, run the checks against the reference, name the mistake.
//!
//! A [`Grader`] holds what every submission shares (the renderer, the rubric's scenes ready to
//! draw, the reference compiled once with its images of each scene, the catalogue variants'
//! images once diagnosis first needs them) and is made once per process, so that start-up
//! costs are paid once per worker, not once per student. Its steps are public, for the
//! viewer and the bench: [`Grader::compile`] (a [`Compiled`] program),
//! [`Grader::render_scenes`] and [`Grader::render_scene`] (frames), [`Grader::judge`] (a
//! [`Verdict`]); [`Grader::grade`] does them in order and returns what it made ([`Graded`]).
//! Writing images and sentences is the reports' job.
//!
//! Tests: `tests/grade.rs`.

use std::path::Path;
use std::time::Instant;

use super::options::GradeOptions;
use super::scenes::{self, PrepareError, PreparedScene};
use super::verdict::{Note, Verdict};
use crate::bind::{self, Bindings};
use crate::checks::{
    self, CheckOutcome, Diagnosis, Evidence, Finding, NotGraded, NotGradedStage, Remark,
    SceneEvidence,
};
use crate::diag::{self, Diagnostic};
use crate::intake::{self, PairChoice, Submission};
use crate::phong::mistakes::{self, Mistake};
use crate::render::{self, Frame, Pipeline, PipelineOptions, RenderError, RenderInput, Renderer};
use crate::result::{CheckId, DiagnosticResult, MistakeId, Status};
use crate::{glsl, probe, reference, scene};

/// Why grading cannot start at all (the tool cannot run, not a student's fault).
#[derive(Debug, thiserror::Error)]
pub enum GradeError {
    /// No adapter, or the reference does not render.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A rubric scene cannot be prepared (its model, or it is undefined for the reference).
    #[error(transparent)]
    Scene(#[from] PrepareError),
}

/// Where the time of one graded submission went, in seconds (for `bench`; not part of the
/// result, which stays the same from run to run).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StageTimes {
    pub intake: f64,
    pub compile: f64,
    pub pipeline: f64,
    /// Drawing and reading back every scene (wgpu does both in one submission).
    pub render: f64,
    /// Running the probes of the student's pipeline and judging them (`probe`).
    pub probes: f64,
    /// The checks and diagnosis (image comparisons, and the variants' renders the first time).
    pub checks: f64,
    /// Writing PNGs and FLIP heat maps, when the caller writes them (the reports add it).
    pub images: f64,
}

/// A student's program ready to draw: what intake found, the pair graded, the pipeline.
pub struct Compiled {
    pub submission: Submission,
    pub pair: PairChoice,
    pub pipeline: Pipeline,
    /// What the program's uniforms and attributes mean: how a scene's values reach it.
    pub bindings: Bindings,
    /// Intake's and the compiler's diagnostics, rendered at the student's lines.
    pub diagnostics: Vec<DiagnosticResult>,
}

/// A submission that could not be compiled into something to draw, and why.
pub struct Rejected {
    pub status: Status,
    pub why: NotGraded,
    /// What intake read, when it got that far (the viewer watches its files).
    pub submission: Option<Submission>,
    pub diagnostics: Vec<DiagnosticResult>,
    pub pair: String,
}

/// What [`Grader::grade`] made: the verdict, and the program and images it was made from.
pub struct Graded {
    pub verdict: Verdict,
    /// The student's program, when it compiled (intake's submission is in it).
    pub compiled: Option<Compiled>,
    /// What intake read when the program did not compile.
    pub submission: Option<Submission>,
    /// The student's image of each rubric scene (empty when nothing was rendered).
    pub frames: Vec<Frame>,
    /// The student's image under their own values, when the program sets them.
    pub own_values: Option<Frame>,
    /// See [`Judged::scenes_match`] (empty when nothing was rendered).
    pub scenes_match: Vec<bool>,
    pub times: StageTimes,
}

/// What [`Grader::judge`] decided from a program's images.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// One outcome per rubric check, `compile` (passed) included.
    pub checks: Vec<CheckOutcome>,
    pub mistakes: Vec<MistakeId>,
    /// Whether each scene's image matches the reference's (the model in the same place with
    /// the same colours): the reports choose FLIP or plain difference images by it.
    pub scenes_match: Vec<bool>,
}

/// What every submission graded in one process shares.
pub struct Grader {
    options: GradeOptions,
    renderer: Renderer,
    scenes: Vec<PreparedScene>,
    reference: Compiled,
    reference_frames: Vec<Frame>,
    reference_per_fragment: Vec<Frame>,
    /// The catalogue variants' images per scene, each rendered the first time diagnosis needs
    /// it, in the catalogue's order; `rendered` says which were tried.
    variants: Vec<(&'static Mistake, Vec<Frame>)>,
    rendered: std::collections::BTreeSet<MistakeId>,
    /// Called by [`Grader::grade`] once a submission's shaders have compiled (see
    /// [`Grader::on_compiled`]).
    on_compiled: Option<Box<dyn FnMut() + Send>>,
}

impl Grader {
    /// Creates the renderer, prepares the rubric's scenes, compiles the reference and renders
    /// it under each scene, in both its forms.
    pub fn new(options: GradeOptions) -> Result<Grader, GradeError> {
        let mut renderer = Renderer::with_backend(options.backend)?;
        if let Some(threads) = options.threads {
            renderer.set_threads(threads);
        }
        let scenes = options
            .rubric
            .scenes
            .iter()
            .map(|scene| scenes::prepare(scene, None))
            .collect::<Result<Vec<_>, _>>()?;
        let pipeline_options = pipeline_options(&options);
        let reference = compile_reference(
            &renderer,
            &options.rubric,
            &reference::submission(),
            &pipeline_options,
        )?;
        let per_fragment = compile_reference(
            &renderer,
            &options.rubric,
            &reference::per_fragment_submission(),
            &pipeline_options,
        )?;
        let mut grader = Grader {
            options,
            renderer,
            scenes,
            reference,
            reference_frames: Vec::new(),
            reference_per_fragment: Vec::new(),
            variants: Vec::new(),
            rendered: std::collections::BTreeSet::new(),
            on_compiled: None,
        };
        grader.reference_frames = grader.render_reference(&grader.reference.pipeline)?;
        grader.reference_per_fragment = grader.render_reference(&per_fragment.pipeline)?;
        Ok(grader)
    }

    /// Calls `milestone` each time [`Grader::grade`] has compiled a submission's shaders, before
    /// it renders: `check --deadline` tells a submission that compiled from one that did not
    /// when its time runs out.
    pub fn on_compiled(&mut self, milestone: impl FnMut() + Send + 'static) {
        self.on_compiled = Some(Box::new(milestone));
    }

    pub fn options(&self) -> &GradeOptions {
        &self.options
    }

    /// The adapter or backend that renders, as `llvmpipe (...) via Vulkan (...)`.
    pub fn renderer_description(&self) -> String {
        self.renderer.description()
    }

    pub fn max_score(&self) -> f64 {
        self.options.rubric.max_score()
    }

    /// The rubric's scenes, ready to render, in rubric order.
    pub fn scenes(&self) -> &[PreparedScene] {
        &self.scenes
    }

    /// The lecture's program, compiled as every student's is.
    pub fn reference(&self) -> &Compiled {
        &self.reference
    }

    /// The reference's image of each scene (per vertex, the lecture's program).
    pub fn reference_frames(&self) -> &[Frame] {
        &self.reference_frames
    }

    /// The reference's image of each scene in its per-fragment form (a student is compared with
    /// the closer of the two forms).
    pub fn reference_per_fragment_frames(&self) -> &[Frame] {
        &self.reference_per_fragment
    }

    fn render_reference(&self, pipeline: &Pipeline) -> Result<Vec<Frame>, RenderError> {
        let inputs: Vec<RenderInput> =
            self.scenes.iter().map(|prepared| self.input(prepared, &prepared.uniforms)).collect();
        self.renderer.render_all(pipeline, &inputs)
    }

    /// The resolution a scene is rendered at under this grader's quality preset.
    pub fn resolution(&self, prepared: &PreparedScene) -> [u32; 2] {
        self.options.quality.resolution(prepared.scene.resolution)
    }

    fn input<'a>(
        &self,
        prepared: &'a PreparedScene,
        uniforms: &'a std::collections::BTreeMap<String, Vec<f32>>,
    ) -> RenderInput<'a> {
        RenderInput {
            mesh: (&prepared.mesh).into(),
            uniforms,
            resolution: self.resolution(prepared),
            background: prepared.scene.background.map(|value| value as f32),
        }
    }

    /// Reads a submission and compiles the pair to grade into a pipeline.
    pub fn compile(&self, path: &Path) -> Result<Compiled, Box<Rejected>> {
        self.compile_timed(path, &mut StageTimes::default())
    }

    /// [`Grader::compile`], adding the time of intake, compiling and the pipeline to `times`.
    fn compile_timed(
        &self,
        path: &Path,
        times: &mut StageTimes,
    ) -> Result<Compiled, Box<Rejected>> {
        let mut clock = Instant::now();
        let mut lap = move || {
            let seconds = clock.elapsed().as_secs_f64();
            clock = Instant::now();
            seconds
        };
        let loaded = intake::load(path);
        times.intake += lap();
        let submission = match loaded {
            Ok(submission) => submission,
            Err(error) => {
                return Err(Box::new(Rejected {
                    status: Status::InvalidInput,
                    why: NotGraded::Unreadable { error: error.to_string() },
                    submission: None,
                    diagnostics: Vec::new(),
                    pair: String::new(),
                }));
            }
        };
        let mut diagnostics = diagnostic_results(&submission.diagnostics, &submission.files);
        let rejected = |status, why, submission, diagnostics, pair| {
            Err(Box::new(Rejected { status, why, submission: Some(submission), diagnostics, pair }))
        };
        let pair = match intake::pick_pair(
            &submission,
            self.options.vertex_name.as_deref(),
            self.options.fragment_name.as_deref(),
        ) {
            Ok(pair) => pair,
            Err(error) => {
                let why = NotGraded::NoPair { error: error.to_string() };
                return rejected(Status::NoShaders, why, submission, diagnostics, String::new());
            }
        };
        let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
        times.compile += lap();
        diagnostics.extend(diagnostic_results(&program.diagnostics, &submission.files));
        let reason = pair.reason.clone();
        if !program.linked() {
            let errors = program.diagnostics.iter().filter(|d| d.is_error()).count();
            let why = NotGraded::DoesNotCompile { errors };
            return rejected(Status::CompileError, why, submission, diagnostics, reason);
        }
        let bindings = bind::bind(&self.options.rubric, &self.options.bind, &program, &submission);
        let mut options = pipeline_options(&self.options);
        options.attributes = bindings.attributes.clone();
        let pipeline = self.renderer.pipeline(&program, &options);
        times.pipeline += lap();
        match pipeline {
            Ok(pipeline) => Ok(Compiled { submission, pair, pipeline, bindings, diagnostics }),
            Err(error) => {
                let why = NotGraded::CannotDraw { error: error.to_string() };
                rejected(Status::CompileError, why, submission, diagnostics, reason)
            }
        }
    }

    /// Renders one scene (a rubric scene, or one the viewer's sliders changed) with a compiled
    /// program, its values fitted to the program's declarations; returns the cuts made.
    pub fn render_scene(
        &self,
        compiled: &Compiled,
        prepared: &PreparedScene,
    ) -> Result<(Frame, Vec<render::Truncation>), RenderError> {
        let (uniforms, truncations) =
            compiled.bindings.fitted(compiled.pipeline.program(), &prepared.uniforms);
        let frame = self.renderer.render(&compiled.pipeline, &self.input(prepared, &uniforms))?;
        Ok((frame, truncations))
    }

    /// Renders every rubric scene with a compiled program in one submission, each scene's
    /// values fitted to the program's declarations. An error names the first scene that
    /// cannot be drawn.
    pub fn render_scenes(
        &self,
        compiled: &Compiled,
    ) -> Result<(Vec<Frame>, Vec<render::Truncation>), (String, RenderError)> {
        let mut truncations: Vec<render::Truncation> = Vec::new();
        let fitted: Vec<_> = self
            .scenes
            .iter()
            .map(|prepared| {
                let (uniforms, cuts) =
                    compiled.bindings.fitted(compiled.pipeline.program(), &prepared.uniforms);
                for cut in cuts {
                    if !truncations.contains(&cut) {
                        truncations.push(cut);
                    }
                }
                uniforms
            })
            .collect();
        let inputs: Vec<RenderInput> = self
            .scenes
            .iter()
            .zip(&fitted)
            .map(|(prepared, uniforms)| self.input(prepared, uniforms))
            .collect();
        match self.renderer.render_all(&compiled.pipeline, &inputs) {
            Ok(frames) => Ok((frames, truncations)),
            // Scene by scene, to name the one that fails.
            Err(_) => self
                .scenes
                .iter()
                .zip(&inputs)
                .map(|(prepared, input)| {
                    self.renderer
                        .render(&compiled.pipeline, input)
                        .map_err(|error| (prepared.scene.name.clone(), error))
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|frames| (frames, truncations)),
        }
    }

    /// The student's image under their own values, when the program sets them.
    pub fn render_own_values(
        &self,
        compiled: &Compiled,
    ) -> Option<(Frame, Vec<render::Truncation>)> {
        let template = &self.scenes.first()?.scene;
        let prepared = scenes::own_values(
            &compiled.submission,
            &compiled.bindings,
            &self.options.rubric,
            template,
        )?;
        self.render_scene(compiled, &prepared).ok()
    }

    /// The evidence the checks read, when there are frames of every scene.
    fn evidence<'a>(
        &'a self,
        frames: &'a [Frame],
        own_values: Option<&'a Frame>,
        probes: Option<&'a probe::Judgement>,
    ) -> Option<Evidence<'a>> {
        (frames.len() == self.scenes.len() && !frames.is_empty()).then(|| Evidence {
            scenes: self
                .scenes
                .iter()
                .enumerate()
                .map(|(index, prepared)| {
                    SceneEvidence::new(
                        &prepared.scene,
                        &frames[index],
                        &self.reference_frames[index],
                        &self.reference_per_fragment[index],
                    )
                })
                .collect(),
            own_values,
            probes,
        })
    }

    /// Whether this grader probes: asked to, and the rubric is HW#22's kind.
    fn probes_apply(&self) -> bool {
        self.options.probes && probe::hw22::applies(&self.options.rubric)
    }

    /// Probes the student's pipeline (`probe`), when the rubric is HW#22's and the CPU
    /// interpreter runs the shaders; `None` otherwise, and grading judges by the pictures.
    pub fn probe(&self, compiled: &Compiled) -> Option<probe::Judgement> {
        if !self.probes_apply() {
            return None;
        }
        let probes = probe::hw22::probes();
        let program = compiled.pipeline.program();
        let bindings = &compiled.bindings;
        let pipeline = probe::pipeline(program, bindings).ok()?;
        let run = probe::run(&compiled.submission, program, bindings, &pipeline, probes).ok()?;
        let mut judgement = probe::judge(&run);
        judgement.curves =
            probe::curves(program, bindings, &pipeline, &probe::hw22::curves()).unwrap_or_default();
        // A program already wrong inside the course's inputs is wrong at the extremes too: the
        // notes are for the programs the course's inputs find right.
        if judgement.wrong.is_empty()
            && !judgement.transform_wrong
            && judgement.non_finite.is_none()
        {
            judgement.unstable = probe::stability::check(
                &compiled.submission,
                program,
                bindings,
                &pipeline,
                &probe::hw22::extremes(),
            )
            .unwrap_or_default();
        }
        Some(judgement)
    }

    /// Judges a compiled program's images and, when it was probed, what it computes: every
    /// check of the rubric, and the mistake that explains them when a check of the formula
    /// fails.
    pub fn judge(
        &mut self,
        frames: &[Frame],
        own_values: Option<&Frame>,
        probes: Option<&probe::Judgement>,
    ) -> Judged {
        let mut outcomes: Vec<CheckOutcome> = self
            .options
            .rubric
            .checks
            .iter()
            .filter(|check| check.id == CheckId::Compile)
            .map(CheckOutcome::passed)
            .collect();
        // A program that does not declare the course's uniforms (another course's homework,
        // or renamed uniforms nothing binds) is judged by its pictures only, and not
        // diagnosed: no catalogue mistake is about names.
        let ignored: Vec<String> =
            frames.first().map_or_else(Vec::new, |frame| frame.unused_values.clone());
        let probes = probes.filter(|_| ignored.is_empty());
        let Some(evidence) = self.evidence(frames, own_values, probes) else {
            return Judged { checks: outcomes, mistakes: Vec::new(), scenes_match: Vec::new() };
        };
        checks::prepare(&evidence);
        let mut judged = checks::run(&self.options.rubric.checks, &evidence);
        let scenes_match: Vec<bool> = evidence.scenes.iter().map(checks::scene_matches).collect();
        drop(evidence);

        // Diagnosis, when a check of the formula fails: any check but naturalness, or
        // naturalness for a reason other than the student's own values.
        let formula_failed = judged.iter().any(|check| {
            !check.passed
                && (check.id != CheckId::Naturalness
                    || check.findings.iter().any(|finding| !finding.is_about_own_values()))
        });
        let non_finite = judged.iter().any(|check| {
            check
                .findings
                .iter()
                .any(|f| matches!(f, Finding::NonFinite { .. } | Finding::ComputedNonFinite { .. }))
        });
        let mut mistakes = Vec::new();
        if non_finite {
            mistakes.push(MistakeId::NanOutput);
        }
        if formula_failed && !ignored.is_empty() {
            if let Some(check) = judged.iter_mut().find(|check| !check.passed) {
                check.remark = Some(Remark::Undeclared(ignored));
            }
        } else if let Some(probes) = probes {
            // What the program computes names the mistake; the pictures only name what the
            // probes cannot see (flat shading shows between vertices, not at them).
            if let Some((id, _)) = &probes.mistake {
                if !mistakes.contains(id) {
                    mistakes.push(*id);
                }
                counted_once(&mut judged, *id);
            } else if formula_failed && probes.wrong.is_empty() && !probes.transform_wrong {
                match self.diagnose(frames, unseen_by_probes) {
                    Diagnosis::Mistake(mistake) => mistakes.push(mistake.id),
                    Diagnosis::Unexplained => unexplained(&mut judged),
                }
            } else if formula_failed && mistakes.is_empty() {
                unexplained(&mut judged);
            }
        } else if formula_failed && mistakes.is_empty() {
            match self.diagnose(frames, |_| true) {
                Diagnosis::Mistake(mistake) => mistakes.push(mistake.id),
                Diagnosis::Unexplained => unexplained(&mut judged),
            }
        }
        outcomes.extend(judged);
        Judged { checks: outcomes, mistakes, scenes_match }
    }

    /// Which catalogue variant's pictures the student's are closest to, among the variants of
    /// the mistakes `named` allows.
    fn diagnose(&mut self, frames: &[Frame], named: fn(MistakeId) -> bool) -> Diagnosis {
        self.variants(named);
        let student: Vec<&Frame> = frames.iter().collect();
        let reference: Vec<&Frame> = self.reference_frames.iter().collect();
        let variants: Vec<(&'static Mistake, Vec<&Frame>)> = self
            .variants
            .iter()
            .filter(|(mistake, _)| named(mistake.id))
            .map(|(mistake, frames)| (*mistake, frames.iter().collect()))
            .collect();
        checks::diagnose(&student, &reference, &variants)
    }

    /// Renders the catalogue variants diagnosis can need now rather than at the first diagnosis
    /// (a worker does this at start-up, so no student's time limit pays for it): with probes,
    /// only those of what probes cannot see (flat shading, the model's placement); the others
    /// wait for a program the probes cannot run.
    pub fn prepare_diagnosis(&mut self) {
        if self.probes_apply() {
            self.variants(unseen_by_probes);
        } else {
            self.variants(|_| true);
        }
    }

    /// Renders the catalogue's variants of the mistakes `named` allows, each once per process.
    fn variants(&mut self, named: fn(MistakeId) -> bool) {
        let options = pipeline_options(&self.options);
        for mistake in mistakes::CATALOGUE {
            if !named(mistake.id) || self.rendered.contains(&mistake.id) {
                continue;
            }
            self.rendered.insert(mistake.id);
            let (vertex, fragment) = mistake.shaders();
            let name = format!("mistake/{}", mistake.id);
            let submission = reference::from_shaders(&name, &vertex, &fragment);
            // A variant that cannot render is left out of diagnosis rather than stopping it.
            let frames =
                compile_reference(&self.renderer, &self.options.rubric, &submission, &options)
                    .and_then(|compiled| self.render_reference(&compiled.pipeline));
            if let Ok(frames) = frames {
                self.variants.push((mistake, frames));
            }
        }
        // The catalogue's order, whatever order they were rendered in (diagnosis reports ties
        // in it).
        let order = |id: MistakeId| mistakes::CATALOGUE.iter().position(|m| m.id == id);
        self.variants.sort_by_key(|(mistake, _)| order(mistake.id));
    }

    /// Grades one submission. Never panics on student input and never fails: a broken
    /// submission is a verdict with a status.
    pub fn grade(&mut self, path: &Path) -> Graded {
        let mut times = StageTimes::default();
        let mut clock = Instant::now();
        let mut lap = move || {
            let seconds = clock.elapsed().as_secs_f64();
            clock = Instant::now();
            seconds
        };
        let compiled = self.compile_timed(path, &mut times);
        lap();
        let compiled = match compiled {
            Ok(compiled) => compiled,
            Err(rejected) => {
                let Rejected { status, why, submission, diagnostics, pair } = *rejected;
                let verdict = self.not_graded(status, why, diagnostics, pair);
                return Graded {
                    verdict,
                    compiled: None,
                    submission,
                    frames: Vec::new(),
                    own_values: None,
                    scenes_match: Vec::new(),
                    times,
                };
            }
        };
        if let Some(milestone) = &mut self.on_compiled {
            milestone();
        }
        let mut notes: Vec<Note> = compiled
            .pipeline
            .unbound_attributes()
            .into_iter()
            .map(|name| Note::UnfedAttribute { name: name.to_owned() })
            .collect();
        if let Some(reason) = compiled.pipeline.fallback() {
            notes.push(Note::DrawnOnGpu { reason: reason.to_owned() });
        }
        let (frames, truncations) = match self.render_scenes(&compiled) {
            Ok(rendered) => rendered,
            Err((scene, error)) => {
                let mut diagnostics = compiled.diagnostics.clone();
                let (status, why) = match error {
                    RenderError::Budget { stage, budget, span } => {
                        let shader = match stage {
                            intake::Stage::Vertex => &compiled.pipeline.program().vertex,
                            intake::Stage::Fragment => &compiled.pipeline.program().fragment,
                        };
                        let place = crate::exec::locate(&compiled.submission, shader, span);
                        let text = format!(
                            "this loop did not end within {budget} operations of the {stage} \
                             shader (scene {scene})"
                        );
                        if let Some(place) = &place
                            && let Some(file) =
                                compiled.submission.files.iter().find(|f| f.path == place.file)
                        {
                            let diagnostic = Diagnostic::at(
                                diag::Severity::Error,
                                file,
                                place.range.clone(),
                                text,
                            );
                            diagnostics.extend(diagnostic_results(
                                std::slice::from_ref(&diagnostic),
                                &compiled.submission.files,
                            ));
                        }
                        let place = place.map(|place| {
                            format!(
                                "{}:{}",
                                crate::intake::files::file_name(&place.file),
                                place.line
                            )
                        });
                        let stage = stage.to_string();
                        (Status::Timeout, NotGraded::LoopDoesNotEnd { scene, stage, budget, place })
                    }
                    error => (
                        Status::CompileError,
                        NotGraded::SceneCannotBeDrawn { scene, error: error.to_string() },
                    ),
                };
                let verdict =
                    self.not_graded(status, why, diagnostics, compiled.pair.reason.clone());
                return Graded {
                    verdict,
                    compiled: Some(compiled),
                    submission: None,
                    frames: Vec::new(),
                    own_values: None,
                    scenes_match: Vec::new(),
                    times,
                };
            }
        };
        push_truncations(&mut notes, truncations);
        // A uniform no scene sets stays zero everywhere: say so (one a scene leaves out on
        // purpose, such as light_position in the ambient scenes, is set by another).
        if let Some(first) = frames.first() {
            for name in &first.unset_uniforms {
                let never_set = frames.iter().all(|frame| frame.unset_uniforms.contains(name));
                let transform = [scene::SCALE_UNIFORM, scene::TRANSLATE_UNIFORM];
                if never_set && !transform.contains(&name.as_str()) {
                    notes.push(Note::UniformNeverSet { name: name.clone() });
                }
            }
        }
        let own_values = self.render_own_values(&compiled).map(|(frame, truncations)| {
            push_truncations(&mut notes, truncations);
            frame
        });
        times.render = lap();
        let probes = self.probe(&compiled);
        times.probes = lap();
        let Judged { checks, mistakes, scenes_match } =
            self.judge(&frames, own_values.as_ref(), probes.as_ref());
        times.checks = lap();
        let verdict = Verdict {
            status: Status::Graded,
            checks,
            mistakes,
            diagnostics: compiled.diagnostics.clone(),
            notes,
            pair: compiled.pair.reason.clone(),
            bindings: compiled.bindings.reported().cloned().collect(),
            review: compiled.bindings.review.clone(),
            probes,
        };
        let compiled = Some(compiled);
        Graded { verdict, compiled, submission: None, frames, own_values, scenes_match, times }
    }

    /// The verdict of a submission with nothing to judge.
    fn not_graded(
        &self,
        status: Status,
        why: NotGraded,
        diagnostics: Vec<DiagnosticResult>,
        pair: String,
    ) -> Verdict {
        let checks = CheckOutcome::not_graded(
            &self.options.rubric.checks,
            why,
            NotGradedStage::NothingRendered,
        );
        Verdict {
            status,
            checks,
            mistakes: Vec::new(),
            diagnostics,
            notes: Vec::new(),
            pair,
            bindings: Vec::new(),
            review: Vec::new(),
            probes: None,
        }
    }
}

/// The mistakes the pictures still name when the probes ran and found every computed quantity
/// right: those of the model's placement and of shading between the vertices.
fn unseen_by_probes(id: MistakeId) -> bool {
    matches!(id.check(), CheckId::Naturalness | CheckId::Visibility)
}

/// The first failing check says that no single mistake explains what failed.
fn unexplained(judged: &mut [CheckOutcome]) {
    if let Some(check) = judged.iter_mut().find(|check| !check.passed) {
        check.remark = Some(Remark::Unexplained);
    }
}

/// One wrong quantity costs one check (DESIGN.md, Scores): with `mistake` established by the
/// probes, the checks of the other computed quantities, and naturalness' lit-side test, whose
/// scenes or probes differ only as its consequence, pass again and say why. Not for a mistake
/// of the model's placement (`transform_order`): where the model is not shown, its colours
/// are not shown right either ("the entire model must be shown"), so those checks keep what
/// their scenes say.
fn counted_once(judged: &mut [CheckOutcome], mistake: MistakeId) {
    let own = mistake.check();
    if own == CheckId::Visibility {
        return;
    }
    for check in judged.iter_mut().filter(|check| check.id != own) {
        match check.id {
            // A constant colour or a missing diffuse term leaves the other terms unseen: they
            // are not shown right, so they are not restored.
            _ if matches!(mistake, MistakeId::ConstantColor | MistakeId::MissingDiffuse) => {}
            CheckId::Ambient | CheckId::Diffuse | CheckId::Attenuation if !check.passed => {
                check.passed = true;
                check.score = check.max_score;
                check.findings.clear();
                check.remark = Some(Remark::CountedUnder(mistake));
            }
            // Passed already because the probes find another quantity wrong: the mistake
            // named says it better.
            CheckId::Ambient | CheckId::Diffuse | CheckId::Attenuation
                if matches!(check.remark, Some(Remark::CountedUnderCheck(_))) =>
            {
                check.remark = Some(Remark::CountedUnder(mistake));
            }
            CheckId::Naturalness => {
                let before = check.findings.len();
                check.findings.retain(|finding| !matches!(finding, Finding::LitSideAway { .. }));
                let restored = (before - check.findings.len()) as f64;
                if restored > 0.0 {
                    // Each of naturalness' four tests is a quarter of its points.
                    check.score =
                        checks::round_points(check.score + restored * check.max_score / 4.0);
                    check.passed = check.findings.is_empty();
                    check.remark = Some(Remark::CountedUnder(mistake));
                }
            }
            _ => {}
        }
    }
}

/// Adds each cut not noted yet.
fn push_truncations(notes: &mut Vec<Note>, truncations: Vec<render::Truncation>) {
    for cut in truncations {
        let note = Note::UniformTruncated {
            name: cut.name,
            glsl_type: cut.glsl_type,
            declared: cut.declared,
            given: cut.given,
        };
        if !notes.contains(&note) {
            notes.push(note);
        }
    }
}

/// How a grader makes pipelines: its preset's samples, and the float image only when asked.
fn pipeline_options(options: &GradeOptions) -> PipelineOptions {
    PipelineOptions {
        samples: options.quality.samples(),
        float_image: options.float_image,
        ..PipelineOptions::default()
    }
}

/// The reference (or a catalogue variant of it) compiled into a pipeline.
fn compile_reference(
    renderer: &Renderer,
    rubric: &scene::rubric::Rubric,
    submission: &Submission,
    options: &PipelineOptions,
) -> Result<Compiled, RenderError> {
    let pair = intake::pick_pair(submission, None, None)
        .expect("the reference has one vertex and one fragment shader");
    let program = glsl::compile_program(submission, pair.vertex, pair.fragment);
    let bindings = bind::bind(rubric, &Default::default(), &program, submission);
    let pipeline = renderer.pipeline(&program, options)?;
    Ok(Compiled {
        submission: submission.clone(),
        pair,
        pipeline,
        bindings,
        diagnostics: Vec::new(),
    })
}

/// Diagnostics as JSON shows them, each also rendered with the student's source line.
fn diagnostic_results(
    list: &[Diagnostic],
    files: &[crate::source::SourceFile],
) -> Vec<DiagnosticResult> {
    list.iter()
        .map(|diagnostic| DiagnosticResult {
            severity: diagnostic.severity,
            file: diagnostic
                .file
                .as_ref()
                .map_or_else(String::new, |path| path.display().to_string()),
            line: diagnostic.line,
            column: diagnostic.column,
            message: diagnostic.message.clone(),
            rendered: diag::render(std::slice::from_ref(diagnostic), files, false),
        })
        .collect()
}
