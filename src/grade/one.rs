//! One submission, graded in this process: intake, compile, render every rubric scene with the
//! student's shaders, run the checks against the reference, name the mistake, write images.
//!
//! A [`Grader`] holds what every submission shares (the wgpu device, the reference's images of
//! each scene, the catalogue variants' images once diagnosis first needs them) and is made once
//! per process, so that start-up costs are paid once per worker, not once per student.
//! Tests: `tests/grade.rs`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::result::{
    CheckResult, DiagnosticResult, DifferenceMetric, MistakeResult, SceneImages, Status,
    SubmissionResult,
};
use crate::checks::{self, Diagnosis, Evidence, SceneEvidence};
use crate::diag::{self, Diagnostic, Severity};
use crate::model::Mesh;
use crate::phong::mistakes::{self, Mistake};
use crate::render::{Frame, PipelineOptions, RenderError, RenderInput, Renderer};
use crate::scene::Scene;
use crate::scene::rubric::Rubric;
use crate::{glsl, intake, reference};

/// What grading needs to know besides the submission.
#[derive(Debug, Clone)]
pub struct GradeOptions {
    pub rubric: Rubric,
    /// Where to write this submission's images (`OUT/<id>/`), if anywhere.
    pub out_dir: Option<PathBuf>,
    /// The vertex and fragment shaders to grade, by name, when a program has several.
    pub vertex_name: Option<String>,
    pub fragment_name: Option<String>,
    pub quality: Quality,
}

impl GradeOptions {
    pub fn new(rubric: Rubric) -> GradeOptions {
        GradeOptions {
            rubric,
            out_dir: None,
            vertex_name: None,
            fragment_name: None,
            quality: Quality::Standard,
        }
    }
}

/// The speed-accuracy presets (`--quality`). What each costs and how often its verdict differs
/// from `exact` is measured by `shadegrade bench` (README).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "snake_case")]
pub enum Quality {
    /// Half the scene's resolution (250 x 250 for HW#22), one sample per pixel, plain
    /// per-pixel difference images.
    Fast,
    /// The scene's resolution, one sample per pixel; FLIP difference images for the scenes that
    /// do not match the reference, plain ones for those that do.
    #[default]
    Standard,
    /// The scene's resolution with 4x multisampling for the 8-bit images, FLIP difference
    /// images for every scene.
    Exact,
}

/// Which difference images a preset writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlipImages {
    /// Plain per-pixel differences everywhere.
    None,
    /// FLIP for the scenes that do not match the reference (where a student needs to see what
    /// looks different), plain for the rest.
    Mismatched,
    /// FLIP for every scene.
    All,
}

impl Quality {
    /// Samples per pixel for the 8-bit images.
    pub fn samples(self) -> u32 {
        if self == Quality::Exact { 4 } else { 1 }
    }

    /// The resolution a scene is rendered at.
    pub fn resolution(self, scene: [u32; 2]) -> [u32; 2] {
        match self {
            Quality::Fast => scene.map(|side| (side / 2).max(16)),
            Quality::Standard | Quality::Exact => scene,
        }
    }

    /// Difference images by FLIP (perceptual; about 0.1 s for a 500 x 500 image, 0.05 s over
    /// the teapot's bounds) or by plain per-pixel difference (under a millisecond).
    pub fn flip_images(self) -> FlipImages {
        match self {
            Quality::Fast => FlipImages::None,
            Quality::Standard => FlipImages::Mismatched,
            Quality::Exact => FlipImages::All,
        }
    }
}

/// Why grading cannot start at all (the tool cannot run, not a student's fault).
#[derive(Debug, thiserror::Error)]
pub enum GradeError {
    /// No adapter, or the reference does not render.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A rubric scene's model cannot be read.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// A rubric scene is undefined for the reference (a zero attenuation denominator, ...).
    #[error("rubric scene {scene}: {error}")]
    Undefined { scene: String, error: crate::phong::UndefinedScene },
}

/// One rubric scene, ready to render: its mesh and its uniform values.
pub struct PreparedScene {
    pub scene: Scene,
    pub mesh: Mesh,
    /// The scene's uniforms with `fit` applied, as the renderer takes them.
    pub uniforms: BTreeMap<String, Vec<f32>>,
}

/// Where the time of the last graded submission went, in seconds (for `bench`; not part of
/// the result, which stays the same from run to run).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StageTimes {
    pub intake: f64,
    pub compile: f64,
    pub pipeline: f64,
    /// Drawing and reading back every scene (wgpu does both in one submission).
    pub render: f64,
    /// The checks and diagnosis (image comparisons, and the variants' renders the first time).
    pub checks: f64,
    /// Writing PNGs and FLIP heat maps, when an output folder is given.
    pub images: f64,
}

/// What every submission graded in one process shares.
pub struct Grader {
    pub options: GradeOptions,
    renderer: Renderer,
    scenes: Vec<PreparedScene>,
    reference: Vec<Frame>,
    reference_per_fragment: Vec<Frame>,
    /// The catalogue variants' images per scene, rendered the first time diagnosis needs them.
    variants: Option<Vec<(&'static Mistake, Vec<Frame>)>>,
    times: StageTimes,
    /// The student's images of the last graded submission, one per scene.
    last_frames: Vec<Frame>,
    /// The reference's image of each scene as PNG, encoded the first time images are written
    /// (every student's folder gets the same bytes).
    reference_pngs: Vec<Vec<u8>>,
}

fn to_f32(values: BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Vec<f32>> {
    values
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|value| value as f32).collect()))
        .collect()
}

impl Grader {
    /// Creates the device, prepares the rubric's scenes and renders the reference under each.
    pub fn new(options: GradeOptions) -> Result<Grader, GradeError> {
        let renderer = Renderer::new()?;
        let mut scenes = Vec::new();
        for scene in &options.rubric.scenes {
            let mesh = scene.load_model()?;
            scene
                .check_defined(&mesh)
                .map_err(|error| GradeError::Undefined { scene: scene.name.clone(), error })?;
            let uniforms = to_f32(scene.uniforms_for(&mesh));
            scenes.push(PreparedScene { scene: scene.clone(), mesh, uniforms });
        }
        let mut grader = Grader {
            options,
            renderer,
            scenes,
            reference: Vec::new(),
            reference_per_fragment: Vec::new(),
            variants: None,
            times: StageTimes::default(),
            last_frames: Vec::new(),
            reference_pngs: Vec::new(),
        };
        grader.reference = grader.render_reference_program(&reference::submission())?;
        grader.reference_per_fragment =
            grader.render_reference_program(&reference::per_fragment_submission())?;
        Ok(grader)
    }

    /// The adapter that renders, as `llvmpipe (...) via Vulkan (...)`.
    pub fn renderer_description(&self) -> String {
        self.renderer.description()
    }

    pub fn max_score(&self) -> f64 {
        self.options.rubric.max_score()
    }

    /// The device everything renders with.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The rubric's scenes, ready to render, in rubric order.
    pub fn scenes(&self) -> &[PreparedScene] {
        &self.scenes
    }

    /// The reference's images of each scene (per vertex, the lecture's program).
    pub fn reference_frames(&self) -> &[Frame] {
        &self.reference
    }

    /// The student's images of each scene from the last [`Grader::grade`] (empty when it did
    /// not get as far as rendering).
    pub fn last_frames(&self) -> &[Frame] {
        &self.last_frames
    }

    /// Where the time of the last [`Grader::grade`] went.
    pub fn last_stage_times(&self) -> StageTimes {
        self.times
    }

    fn render_reference_program(
        &self,
        submission: &intake::Submission,
    ) -> Result<Vec<Frame>, RenderError> {
        let pair = intake::pick_pair(submission, None, None)
            .expect("the reference has one vertex and one fragment shader");
        let program = glsl::compile_program(submission, pair.vertex, pair.fragment);
        let pipeline = self.renderer.pipeline(&program, &self.pipeline_options())?;
        let inputs: Vec<RenderInput> =
            self.scenes.iter().map(|prepared| self.input(prepared, &prepared.uniforms)).collect();
        self.renderer.render_all(&pipeline, &inputs)
    }

    fn pipeline_options(&self) -> PipelineOptions {
        PipelineOptions {
            samples: self.options.quality.samples(),
            // The checks need only the non-finite flags, not the float image.
            float_image: false,
            ..PipelineOptions::default()
        }
    }

    fn input<'a>(
        &self,
        prepared: &'a PreparedScene,
        uniforms: &'a BTreeMap<String, Vec<f32>>,
    ) -> RenderInput<'a> {
        RenderInput {
            mesh: (&prepared.mesh).into(),
            uniforms,
            resolution: self.options.quality.resolution(prepared.scene.resolution),
            background: prepared.scene.background.map(|value| value as f32),
        }
    }

    /// Renders every rubric scene with a student's pipeline in one submission, with the
    /// scene's values fitted to the student's declarations ([`fit_uniforms`]). An error names
    /// the first scene that cannot be drawn.
    fn render_student_scenes(
        &self,
        pipeline: &crate::render::Pipeline,
        notes: &mut Vec<String>,
    ) -> Result<Vec<Frame>, (String, RenderError)> {
        let fitted: Vec<BTreeMap<String, Vec<f32>>> = self
            .scenes
            .iter()
            .map(|prepared| fit_uniforms(pipeline.program(), &prepared.uniforms, notes))
            .collect();
        let inputs: Vec<RenderInput> = self
            .scenes
            .iter()
            .zip(&fitted)
            .map(|(prepared, uniforms)| self.input(prepared, uniforms))
            .collect();
        match self.renderer.render_all(pipeline, &inputs) {
            Ok(frames) => Ok(frames),
            // Scene by scene, to name the one that fails.
            Err(_) => self
                .scenes
                .iter()
                .zip(&inputs)
                .map(|(prepared, input)| {
                    self.renderer
                        .render(pipeline, input)
                        .map_err(|error| (prepared.scene.name.clone(), error))
                })
                .collect(),
        }
    }

    /// Renders the catalogue's variants now rather than at the first diagnosis (a worker does
    /// this at start-up, so no student's time limit pays for it).
    pub fn prepare_diagnosis(&mut self) {
        self.variants();
    }

    /// Renders the catalogue's variants, once per process.
    fn variants(&mut self) {
        if self.variants.is_none() {
            let mut variants = Vec::new();
            for mistake in mistakes::CATALOGUE {
                let (vertex, fragment) = mistake.shaders();
                let submission =
                    reference::from_shaders(&format!("mistake/{}", mistake.id), &vertex, &fragment);
                // A variant that cannot render is left out of diagnosis rather than stopping it.
                if let Ok(frames) = self.render_reference_program(&submission) {
                    variants.push((mistake, frames));
                }
            }
            self.variants = Some(variants);
        }
    }

    /// Grades one submission. Never panics on student input and never fails: a broken
    /// submission is a result with a status.
    pub fn grade(&mut self, id: &str, path: &Path) -> SubmissionResult {
        let started = Instant::now();
        let mut result = SubmissionResult {
            id: id.to_owned(),
            path: path.to_owned(),
            status: Status::Graded,
            score: 0.0,
            max_score: self.max_score(),
            checks: Vec::new(),
            mistakes: Vec::new(),
            diagnostics: Vec::new(),
            images: Vec::new(),
            pair: String::new(),
            seconds: 0.0,
        };
        self.grade_into(path, &mut result);
        result.score = checks::round_points(result.checks.iter().map(|check| check.score).sum());
        result.seconds = started.elapsed().as_secs_f64();
        result
    }

    fn zero_checks(&self, result: &mut SubmissionResult, message: &str) {
        for check in &self.options.rubric.checks {
            let message = if check.id == "compile" {
                message.to_owned()
            } else {
                "not checked: nothing could be rendered".to_owned()
            };
            result.checks.push(CheckResult {
                id: check.id.clone(),
                score: 0.0,
                max_score: check.points,
                passed: false,
                message,
            });
        }
    }

    fn grade_into(&mut self, path: &Path, result: &mut SubmissionResult) {
        self.times = StageTimes::default();
        self.last_frames.clear();
        let mut clock = Instant::now();
        let mut lap = move || {
            let seconds = clock.elapsed().as_secs_f64();
            clock = Instant::now();
            seconds
        };
        let loaded = intake::load(path);
        self.times.intake = lap();
        let submission = match loaded {
            Ok(submission) => submission,
            Err(error) => {
                result.status = Status::InvalidInput;
                self.zero_checks(result, &error.to_string());
                return;
            }
        };
        result.diagnostics = diagnostics(&submission.diagnostics, &submission.files);
        let pair = match intake::pick_pair(
            &submission,
            self.options.vertex_name.as_deref(),
            self.options.fragment_name.as_deref(),
        ) {
            Ok(pair) => pair,
            Err(error) => {
                result.status = Status::NoShaders;
                self.zero_checks(
                    result,
                    &format!("no vertex and fragment shader pair was found: {error}"),
                );
                return;
            }
        };
        result.pair = pair.reason.clone();
        let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
        self.times.compile = lap();
        result.diagnostics.extend(diagnostics(&program.diagnostics, &submission.files));
        if !program.linked() {
            result.status = Status::CompileError;
            let errors = program.diagnostics.iter().filter(|d| d.is_error()).count();
            self.zero_checks(
                result,
                &format!("the shaders do not compile and link: {errors} error(s), each shown below at its line"),
            );
            return;
        }
        let pipeline = self.renderer.pipeline(&program, &self.pipeline_options());
        self.times.pipeline = lap();
        let pipeline = match pipeline {
            Ok(pipeline) => pipeline,
            Err(error) => {
                result.status = Status::CompileError;
                self.zero_checks(
                    result,
                    &format!("the shaders compile but cannot be drawn: {error}"),
                );
                return;
            }
        };
        let mut notes = Vec::new();
        for name in pipeline.unbound_attributes() {
            notes.push(format!(
                "attribute `{name}` is neither a position nor a normal, so it reads (0, 0, 0, 1)"
            ));
        }
        let frames = match self.render_student_scenes(&pipeline, &mut notes) {
            Ok(frames) => frames,
            Err((scene, error)) => {
                result.status = Status::CompileError;
                self.zero_checks(
                    result,
                    &format!("scene {scene} cannot be drawn with these shaders: {error}"),
                );
                return;
            }
        };
        // A uniform no scene sets stays zero everywhere: say so (one a scene leaves out on
        // purpose, such as light_position in the ambient scenes, is set by another).
        if let Some(first) = frames.first() {
            for name in &first.unset_uniforms {
                let never_set = frames.iter().all(|frame| frame.unset_uniforms.contains(name));
                if never_set && !["uscale", "utranslate"].contains(&name.as_str()) {
                    notes.push(format!("uniform `{name}` is not set by any of the rubric's scenes, so it is zero (or its initializer)"));
                }
            }
        }
        let own_values = self.render_own_values(&submission, &pipeline, &mut notes);
        self.times.render = lap();

        let compile = self.options.rubric.checks.iter().find(|check| check.id == "compile");
        if let Some(check) = compile {
            result.checks.push(CheckResult {
                id: check.id.clone(),
                score: check.points,
                max_score: check.points,
                passed: true,
                message: "both shaders were found, compile and link".to_owned(),
            });
        }
        let evidence = Evidence {
            scenes: self
                .scenes
                .iter()
                .enumerate()
                .map(|(index, prepared)| {
                    SceneEvidence::new(
                        &prepared.scene,
                        &frames[index],
                        &self.reference[index],
                        &self.reference_per_fragment[index],
                    )
                })
                .collect(),
            own_values: own_values.as_ref(),
        };
        checks::prepare(&evidence);
        let mut checks = checks::run(&self.options.rubric.checks, &evidence);
        let scenes_match: Vec<bool> = evidence.scenes.iter().map(checks::scene_matches).collect();
        drop(evidence);

        // Diagnosis, when a check of the formula fails.
        let formula_failed = checks.iter().any(|check| !check.passed && check.id != "naturalness")
            || checks.iter().any(|check| {
                !check.passed
                    && check.id == "naturalness"
                    && !check.message.contains("your own light")
            });
        // A program that does not declare the course's uniforms (another course's homework,
        // or renamed uniforms) is not diagnosed: no catalogue mistake is about names.
        let ignored: Vec<String> =
            frames.first().map_or_else(Vec::new, |frame| frame.unused_values.clone());
        let non_finite = checks.iter().any(|check| check.message.contains("NaN or infinite"));
        if non_finite {
            result.mistakes.push(MistakeResult {
                id: "nan_output".to_owned(),
                message: mistakes::message_of("nan_output").unwrap_or_default().to_owned(),
            });
        } else if formula_failed && !ignored.is_empty() {
            let names: Vec<String> = ignored.iter().map(|name| format!("`{name}`")).collect();
            if let Some(check) = checks.iter_mut().find(|check| !check.passed) {
                check.message.push_str(&format!(
                    "; your shaders do not declare {}, which the course program sets, so those values never reach them",
                    names.join(", ")
                ));
            }
        } else if formula_failed {
            self.variants();
            let student: Vec<&Frame> = frames.iter().collect();
            let reference: Vec<&Frame> = self.reference.iter().collect();
            let variants: Vec<(&'static Mistake, Vec<&Frame>)> = self
                .variants
                .iter()
                .flatten()
                .map(|(mistake, frames)| (*mistake, frames.iter().collect()))
                .collect();
            match checks::diagnose(&student, &reference, &variants) {
                Diagnosis::Mistake(mistake) => result.mistakes.push(MistakeResult {
                    id: mistake.id.to_owned(),
                    message: mistake.message.to_owned(),
                }),
                Diagnosis::Unexplained => {
                    if let Some(check) = checks.iter_mut().find(|check| !check.passed) {
                        check.message.push_str(
                            "; no single common mistake explains your images: compare them with the reference's",
                        );
                    }
                }
            }
        }
        result.checks.extend(checks);
        self.times.checks = lap();
        for note in notes {
            result.diagnostics.push(DiagnosticResult {
                severity: Severity::Note,
                file: String::new(),
                line: 0,
                column: 0,
                message: note,
                rendered: String::new(),
            });
        }
        if let Some(out) = self.options.out_dir.clone() {
            result.images = self.write_images(
                &out,
                &frames,
                &scenes_match,
                own_values.as_ref(),
                &mut result.diagnostics,
            );
        }
        self.times.images = lap();
        self.last_frames = frames;
    }

    /// The student's shaders under the student's own light and material values (the program's
    /// `glUniform*` calls), on the built-in teapot, fitted unless the program sets uscale and
    /// utranslate itself. `None` when the program sets no lighting value.
    fn render_own_values(
        &self,
        submission: &intake::Submission,
        pipeline: &crate::render::Pipeline,
        notes: &mut Vec<String>,
    ) -> Option<Frame> {
        let lighting_names = [
            "light_position",
            "light_ambient",
            "light_diffuse",
            "light_att",
            "material_ambient",
            "material_diffuse",
        ];
        if !submission.values.iter().any(|value| lighting_names.contains(&value.name.as_str())) {
            return None;
        }
        let template = self.scenes.first()?;
        let mut scene = template.scene.clone();
        scene.name = "own_values".to_owned();
        scene.description = "your program's own light and material values".to_owned();
        scene.uniforms = submission
            .values
            .iter()
            .map(|value| (value.name.clone(), value.values.clone()))
            .collect();
        let has_transform =
            scene.uniforms.contains_key("uscale") || scene.uniforms.contains_key("utranslate");
        scene.fit = if has_transform { None } else { Some(crate::scene::DEFAULT_FIT) };
        let mesh = crate::model::builtin_teapot();
        let uniforms = to_f32(scene.uniforms_for(&mesh));
        let prepared = PreparedScene { scene, mesh, uniforms };
        let uniforms = fit_uniforms(pipeline.program(), &prepared.uniforms, notes);
        self.renderer.render(pipeline, &self.input(&prepared, &uniforms)).ok()
    }

    /// Writes each scene's student, reference and difference images into `out`.
    fn write_images(
        &mut self,
        out: &Path,
        frames: &[Frame],
        scenes_match: &[bool],
        own_values: Option<&Frame>,
        diagnostics: &mut Vec<DiagnosticResult>,
    ) -> Vec<SceneImages> {
        let mut images = Vec::new();
        if let Err(error) = std::fs::create_dir_all(out) {
            diagnostics.push(note(format!(
                "images were not written: cannot create {}: {error}",
                out.display()
            )));
            return images;
        }
        if self.reference_pngs.is_empty() {
            self.reference_pngs = self
                .reference
                .iter()
                .map(|frame| png(&frame.rgba8, frame.width, frame.height))
                .collect();
        }
        let save = |name: &str, bytes: &[u8]| -> Result<(), String> {
            let path = out.join(name);
            let temporary = out.join(format!(".{name}.tmp"));
            std::fs::write(&temporary, bytes)
                .and_then(|()| std::fs::rename(&temporary, &path))
                .map_err(|error| format!("cannot write {}: {error}", path.display()))
        };
        let flip_images = self.options.quality.flip_images();
        for (index, (prepared, student)) in self.scenes.iter().zip(frames).enumerate() {
            let reference = &self.reference[index];
            let name = &prepared.scene.name;
            let flip = match flip_images {
                FlipImages::None => false,
                FlipImages::Mismatched => !scenes_match.get(index).copied().unwrap_or(false),
                FlipImages::All => true,
            };
            let (heat_map, difference_mean) = if flip {
                crate::compare::flip_heat_map_within(
                    &reference.rgba8,
                    &student.rgba8,
                    student.width,
                    student.height,
                    crate::render::Bounds::union(reference.bounds, student.bounds),
                )
            } else {
                crate::compare::difference_heat_map(&reference.rgba8, &student.rgba8)
            };
            let (student_png, difference_png) = (
                png(&student.rgba8, student.width, student.height),
                png(&heat_map, student.width, student.height),
            );
            let files = [
                (format!("{name}-student.png"), student_png.as_slice()),
                (format!("{name}-reference.png"), self.reference_pngs[index].as_slice()),
                (format!("{name}-difference.png"), difference_png.as_slice()),
            ];
            let mut written = true;
            for (file, bytes) in &files {
                if let Err(message) = save(file, bytes) {
                    diagnostics.push(note(message));
                    written = false;
                }
            }
            if written {
                images.push(SceneImages {
                    scene: name.clone(),
                    student: files[0].0.clone(),
                    reference: files[1].0.clone(),
                    difference: files[2].0.clone(),
                    difference_metric: if flip {
                        DifferenceMetric::Flip
                    } else {
                        DifferenceMetric::Absolute
                    },
                    difference_mean,
                });
            }
        }
        if let Some(frame) = own_values
            && let Err(message) =
                save("own_values-student.png", &png(&frame.rgba8, frame.width, frame.height))
        {
            diagnostics.push(note(message));
        }
        images
    }
}

/// An image as the PNG a person opens: RGB, since a GL window without blending never shows
/// alpha, with the fastest compression (a tenth of the default's time, files about a third
/// larger).
fn png(rgba: &[u8], width: u32, height: u32) -> Vec<u8> {
    use image::ImageEncoder;
    let rgb: Vec<u8> =
        rgba.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2]]).collect();
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new_with_quality(
        &mut bytes,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Adaptive,
    )
    .write_image(&rgb, width, height, image::ExtendedColorType::Rgb8)
    .expect("an image of its own size encodes into memory");
    bytes
}

/// A scene's uniform values as a student's shaders take them: a uniform declared smaller than
/// the scene's value (`uniform vec3 light_position;`) gets the first components, as GL's
/// `glUniform3fv` would, and a note says so.
fn fit_uniforms(
    program: &glsl::Program,
    uniforms: &BTreeMap<String, Vec<f32>>,
    notes: &mut Vec<String>,
) -> BTreeMap<String, Vec<f32>> {
    let mut uniforms = uniforms.clone();
    loop {
        match crate::render::pack_uniforms(program, &uniforms) {
            Err(RenderError::UniformLength { name, glsl_type, expected, given })
                if expected < given =>
            {
                let note = format!(
                    "uniform `{name}` is `{glsl_type}` in your shader, so it gets the first {expected} of the scene's {given} numbers"
                );
                if !notes.contains(&note) {
                    notes.push(note);
                }
                match uniforms.get_mut(&name) {
                    Some(values) => values.truncate(expected),
                    None => return uniforms,
                }
            }
            _ => return uniforms,
        }
    }
}

fn note(message: String) -> DiagnosticResult {
    DiagnosticResult {
        severity: Severity::Note,
        file: String::new(),
        line: 0,
        column: 0,
        message,
        rendered: String::new(),
    }
}

/// Diagnostics as JSON shows them, each also rendered with the student's source line.
fn diagnostics(list: &[Diagnostic], files: &[crate::source::SourceFile]) -> Vec<DiagnosticResult> {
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
