//! The peer to beat: a grader script that draws each scene image with one process of a C
//! program over the machine's real OpenGL (`tests/gl/glrender.c`, Mesa llvmpipe over EGL,
//! surfaceless), built here with gcc. It only draws; shadegrade also compares and diagnoses.
//! The same script is also timed under an X server (Xvfb, a GLX context per process), the way
//! a TA runs the students' own freeglut programs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::{GlxPeerReport, PeerReport, PresetReport, median, to_f32, verdict_seconds};
use crate::grade::{GradeOptions, Grader, Quality};
use crate::render::{
    AttributeSource, Pipeline, PipelineOptions, RenderError, RenderInput, Renderer,
};
use crate::scene::rubric::Rubric;
use crate::{glsl, intake, model};

/// The peer's source, built into the binary so that `bench` runs outside the repository.
const GLRENDER_C: &str = include_str!("../../tests/gl/glrender.c");

/// The submission the peer draws when the class has it: the lecture's own program.
const PREFERRED: &str = "kim_reference.c";

pub(super) struct PeerInput<'a> {
    pub renderer: &'a Renderer,
    pub rubric: &'a Rubric,
    pub entries: &'a [(String, PathBuf)],
    /// The `standard` preset's measurements, when it was measured.
    pub standard: Option<&'a PresetReport>,
    pub startup_standard: Option<f64>,
    pub repetitions: usize,
    pub scratch: &'a Path,
    /// `grade --out` of the class with one worker, per submission, start-up included.
    pub class_per_submission: Option<f64>,
}

/// One scene image the peer draws: its files, and what shadegrade draws it from.
struct Job<'a> {
    scene: &'a crate::scene::Scene,
    mesh: crate::model::Mesh,
    uniforms: BTreeMap<String, Vec<f32>>,
    background: [f32; 4],
    model_path: PathBuf,
    uniforms_path: PathBuf,
}

/// Times the peer on one submission; a report with `available: false` and the reason when it
/// cannot run here.
pub(super) fn measure(input: PeerInput<'_>) -> PeerReport {
    match try_measure(&input) {
        Ok(report) => report,
        Err(reason) => PeerReport { reason: Some(reason), ..PeerReport::default() },
    }
}

fn try_measure(input: &PeerInput<'_>) -> Result<PeerReport, String> {
    let folder = input.scratch.join("peer");
    std::fs::create_dir_all(&folder)
        .map_err(|error| format!("cannot create {}: {error}", folder.display()))?;
    let glrender = build(&folder)?;

    // The submission: the lecture's program if the class has it, else the first that
    // `standard` graded.
    let graded = |id: &str| {
        input.standard.is_none_or(|standard| {
            standard
                .submissions
                .iter()
                .any(|timing| timing.id == id && timing.status == crate::grade::Status::Graded)
        })
    };
    let (id, path) = input
        .entries
        .iter()
        .find(|(id, _)| id == PREFERRED)
        .or_else(|| input.entries.iter().find(|(id, _)| graded(id)))
        .ok_or("no submission of the class compiles, so there is nothing to draw")?;
    let submission = intake::load(path).map_err(|error| format!("{id}: {error}"))?;
    let pair = intake::pick_pair(&submission, None, None)
        .map_err(|error| format!("{id}: no shader pair: {error}"))?;
    let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
    if !program.linked() {
        return Err(format!("{id} does not compile, so there is nothing to draw"));
    }
    let pipeline = input
        .renderer
        .pipeline(&program, &PipelineOptions::default())
        .map_err(|error| format!("{id}: {error}"))?;

    // Everything the peer's processes read, written before the clock starts (a real script
    // has the files on disk already).
    let write = |path: &Path, bytes: &[u8]| {
        std::fs::write(path, bytes)
            .map_err(|error| format!("cannot write {}: {error}", path.display()))
    };
    let vertex_path = folder.join("shader.vert");
    let fragment_path = folder.join("shader.frag");
    write(&vertex_path, submission.shaders[pair.vertex].text.as_bytes())?;
    write(&fragment_path, submission.shaders[pair.fragment].text.as_bytes())?;
    let mut jobs = Vec::new();
    for (index, scene) in input.rubric.scenes.iter().enumerate() {
        let mesh = scene.load_model().map_err(|error| error.to_string())?;
        let uniforms = to_f32(scene.uniforms_for(&mesh));
        let background = scene.background.map(|value| value as f32);
        let model_path = folder.join(format!("model-{index}.txt"));
        let mut text = Vec::new();
        model::write_course_format(&mesh, &mut text).map_err(|error| error.to_string())?;
        write(&model_path, &text)?;
        let uniforms_path = folder.join(format!("uniforms-{index}.txt"));
        write(
            &uniforms_path,
            uniforms_file(&pipeline, &uniforms, scene.resolution, background).as_bytes(),
        )?;
        jobs.push(Job { scene, mesh, uniforms, background, model_path, uniforms_path });
    }
    let script = Script {
        glrender: &glrender,
        vertex: &vertex_path,
        fragment: &fragment_path,
        folder: &folder,
        jobs: &jobs,
        id,
        repetitions: input.repetitions.max(1),
    };
    // shadegrade's image of each scene, which both peers' images are compared with.
    let mut ours = Vec::with_capacity(jobs.len());
    for job in &jobs {
        let render_input = RenderInput {
            mesh: (&job.mesh).into(),
            uniforms: &job.uniforms,
            resolution: job.scene.resolution,
            background: job.background,
        };
        let frame = render_fitting(input.renderer, &pipeline, render_input)
            .map_err(|error| format!("{id}: scene {}: {error}", job.scene.name))?;
        ours.push(frame.rgba8);
    }
    let compare = |kind: &str| -> Result<f64, String> {
        let mut max_mean_channel_difference: f64 = 0.0;
        for (index, (job, rgba8)) in jobs.iter().zip(&ours).enumerate() {
            let out_path = folder.join(format!("image-{index}-{kind}.rgba"));
            let peer_image = std::fs::read(&out_path)
                .map_err(|error| format!("{}: {error}", out_path.display()))?;
            if peer_image.len() != rgba8.len() {
                let scene = &job.scene.name;
                return Err(format!("the peer's image of scene {scene} has the wrong size"));
            }
            let difference = mean_channel_difference(&peer_image, rgba8);
            max_mean_channel_difference = max_mean_channel_difference.max(difference);
        }
        Ok(max_mean_channel_difference)
    };

    let peer_seconds = script.run("egl", &[])?;
    // Both drew the same thing: compare each peer image with shadegrade's.
    let max_mean_channel_difference = compare("egl")?;
    let glx = match Xvfb::start().and_then(|xvfb| {
        let seconds = script.run("glx", &[("DISPLAY", xvfb.display.as_str())])?;
        Ok((seconds, compare("glx")?))
    }) {
        Ok((seconds, max_mean_channel_difference)) => GlxPeerReport {
            available: true,
            reason: None,
            seconds,
            per_image_seconds: seconds / jobs.len().max(1) as f64,
            class_per_submission_seconds: input.class_per_submission,
            ratio_class_per_submission: input.class_per_submission.map(|class| class / seconds),
            max_mean_channel_difference,
        },
        Err(reason) => GlxPeerReport { reason: Some(reason), ..GlxPeerReport::default() },
    };

    let (shadegrade, startup) = shadegrade_time(input, id, path)?;
    // The class median as the standard preset measured it (this submission alone if not).
    let class = input.standard.map_or(shadegrade, |standard| Seconds {
        with_images: standard.median_seconds,
        verdict: standard.median_verdict_seconds,
    });
    let images = jobs.len();
    Ok(PeerReport {
        available: true,
        reason: None,
        submission: id.clone(),
        images,
        peer_seconds,
        peer_per_image_seconds: peer_seconds / images.max(1) as f64,
        shadegrade_seconds: shadegrade.with_images,
        shadegrade_verdict_seconds: shadegrade.verdict,
        class_median_seconds: class.with_images,
        class_median_verdict_seconds: class.verdict,
        shadegrade_startup_seconds: startup,
        ratio: shadegrade.with_images / peer_seconds,
        ratio_verdict: shadegrade.verdict / peer_seconds,
        ratio_class_median: class.with_images / peer_seconds,
        ratio_class_median_verdict: class.verdict / peer_seconds,
        ratio_with_startup: (startup + shadegrade.with_images) / peer_seconds,
        max_mean_channel_difference,
        glx,
    })
}

/// The peer's script: every scene image drawn by its own glrender process.
struct Script<'a> {
    glrender: &'a Path,
    vertex: &'a Path,
    fragment: &'a Path,
    folder: &'a Path,
    jobs: &'a [Job<'a>],
    id: &'a str,
    repetitions: usize,
}

impl Script<'_> {
    /// Runs the script `repetitions` times, over EGL (`kind` "egl") or GLX ("glx", on the X
    /// display `environment` names), writing `image-N-KIND.rgba`; the median time.
    fn run(&self, kind: &str, environment: &[(&str, &str)]) -> Result<f64, String> {
        let mut totals = Vec::new();
        for _ in 0..self.repetitions {
            let started = Instant::now();
            for (index, job) in self.jobs.iter().enumerate() {
                let mut command = Command::new(self.glrender);
                if kind == "glx" {
                    command.arg("--glx");
                }
                let output = command
                    .arg(self.vertex)
                    .arg(self.fragment)
                    .arg(&job.model_path)
                    .arg(&job.uniforms_path)
                    .arg(self.folder.join(format!("image-{index}-{kind}.rgba")))
                    .env("XDG_RUNTIME_DIR", self.folder)
                    .envs(environment.iter().copied())
                    .output()
                    .map_err(|error| format!("cannot run the peer: {error}"))?;
                if !output.status.success() {
                    return Err(format!(
                        "the peer ({kind}) failed on scene {} of {} (real OpenGL needs Debian's \
                         libegl-mesa0 libgl1-mesa-dri): {}",
                        job.scene.name,
                        self.id,
                        String::from_utf8_lossy(&output.stderr).trim()
                    ));
                }
            }
            totals.push(started.elapsed().as_secs_f64());
        }
        Ok(median(&mut totals))
    }
}

/// An X server of its own for the GLX peer (`Xvfb :N`, the first free N from 90), stopped
/// when dropped.
struct Xvfb {
    child: Child,
    display: String,
    /// Its socket and lock file, which a killed server leaves behind.
    files: [PathBuf; 2],
}

impl Xvfb {
    fn start() -> Result<Xvfb, String> {
        for number in 90..190 {
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
            let lock = PathBuf::from(format!("/tmp/.X{number}-lock"));
            if socket.exists() || lock.exists() {
                continue;
            }
            let display = format!(":{number}");
            let child = Command::new("Xvfb")
                .arg(&display)
                // `-noreset`: by default an X server resets when its last client leaves, and
                // a client that connects during the reset is refused ("cannot open the X
                // display"); the peer's one process per image left it clientless between
                // every two images.
                .args(["-screen", "0", "640x480x24", "-nolisten", "tcp", "-noreset"])
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .map_err(|error| format!("cannot start Xvfb ({error}): install Debian's xvfb"))?;
            let mut xvfb = Xvfb { child, display, files: [socket.clone(), lock] };
            // Ready when its socket takes a connection (the file appears when the server binds
            // it, a moment before it listens); gone when another server took the number first.
            let started = Instant::now();
            while started.elapsed() < Duration::from_secs(10) {
                if accepts(&socket) {
                    return Ok(xvfb);
                }
                if xvfb.child.try_wait().ok().flatten().is_some() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        Err("Xvfb did not start on any display from :90 to :189".to_owned())
    }
}

/// Whether a server listens on the Unix socket `socket`.
fn accepts(socket: &Path) -> bool {
    #[cfg(unix)]
    {
        std::os::unix::net::UnixStream::connect(socket).is_ok()
    }
    #[cfg(not(unix))]
    {
        socket.exists()
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        // Ours: neither was there before it started.
        for file in &self.files {
            let _ = std::fs::remove_file(file);
        }
    }
}

/// Builds glrender with gcc, saying which Debian package is missing when it cannot.
fn build(folder: &Path) -> Result<PathBuf, String> {
    let source = folder.join("glrender.c");
    std::fs::write(&source, GLRENDER_C)
        .map_err(|error| format!("cannot write {}: {error}", source.display()))?;
    let binary = folder.join("glrender");
    let output = Command::new("gcc")
        .args(["-O2", "-o"])
        .arg(&binary)
        .arg(&source)
        .args(["-lEGL", "-lGL", "-lX11"])
        .output()
        .map_err(|error| format!("gcc cannot run ({error}): install Debian's gcc"))?;
    if !output.status.success() {
        let log = String::from_utf8_lossy(&output.stderr);
        let missing = if log.contains("EGL/egl.h") || log.contains("-lEGL") {
            "libegl-dev"
        } else if log.contains("X11/Xlib.h") || log.contains("-lX11") {
            "libx11-dev"
        } else if log.contains("GL/gl.h") || log.contains("-lGL") {
            "libgl-dev"
        } else {
            "libegl-dev libgl-dev libx11-dev"
        };
        let first_lines: Vec<&str> = log.lines().take(3).collect();
        return Err(format!(
            "building glrender.c failed: install Debian's {missing} ({})",
            first_lines.join(" / ")
        ));
    }
    Ok(binary)
}

/// The peer's uniforms file: resolution, clear color, attribute bindings as shadegrade binds
/// them, then one line per uniform.
fn uniforms_file(
    pipeline: &Pipeline,
    uniforms: &BTreeMap<String, Vec<f32>>,
    resolution: [u32; 2],
    background: [f32; 4],
) -> String {
    let mut lines = format!(
        "@resolution {} {}\n@background {} {} {} {}\n",
        resolution[0], resolution[1], background[0], background[1], background[2], background[3]
    );
    for binding in pipeline.attributes() {
        match binding.source {
            AttributeSource::Position => {
                lines.push_str(&format!("@attribute {} position\n", binding.name));
            }
            AttributeSource::Normal => {
                lines.push_str(&format!("@attribute {} normal\n", binding.name));
            }
            AttributeSource::Unfed => {}
        }
    }
    for (name, values) in uniforms {
        let numbers: Vec<String> = values.iter().map(|value| format!("{value:.9}")).collect();
        lines.push_str(&format!("{name} {}\n", numbers.join(" ")));
    }
    lines
}

/// Renders, giving a uniform declared smaller than the scene's value its first components, as
/// the grader (and GL's `glUniform3fv` of the first three numbers) does.
fn render_fitting(
    renderer: &Renderer,
    pipeline: &Pipeline,
    input: RenderInput<'_>,
) -> Result<crate::render::Frame, RenderError> {
    let mut uniforms = input.uniforms.clone();
    loop {
        match renderer.render(pipeline, &RenderInput { uniforms: &uniforms, ..input }) {
            Err(RenderError::UniformLength { name, expected, given, .. }) if expected < given => {
                if let Some(values) = uniforms.get_mut(&name) {
                    values.truncate(expected);
                }
            }
            result => return result,
        }
    }
}

/// The mean absolute RGB difference in 8-bit steps.
fn mean_channel_difference(a: &[u8], b: &[u8]) -> f64 {
    let mut sum = 0u64;
    for (a, b) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        sum += (0..3).map(|channel| u64::from(a[channel].abs_diff(b[channel]))).sum::<u64>();
    }
    sum as f64 / (3 * (a.len() / 4).max(1)) as f64
}

/// One submission's `standard` time, with images written and without.
#[derive(Debug, Clone, Copy)]
struct Seconds {
    with_images: f64,
    verdict: f64,
}

impl Seconds {
    fn of(seconds: f64, stages: &crate::grade::StageTimes) -> Seconds {
        Seconds { with_images: seconds, verdict: verdict_seconds(seconds, stages) }
    }
}

/// shadegrade `standard` on the submission: from the preset's measurements when there are
/// some, else from a grader built here (graded twice, the second timed, as a warm worker).
fn shadegrade_time(input: &PeerInput<'_>, id: &str, path: &Path) -> Result<(Seconds, f64), String> {
    if let (Some(standard), Some(startup)) = (input.standard, input.startup_standard)
        && let Some(timing) = standard.submissions.iter().find(|timing| timing.id == id)
    {
        return Ok((Seconds::of(timing.seconds, &timing.stages), startup));
    }
    let mut options = GradeOptions::new(input.rubric.clone());
    options.quality = Quality::Standard;
    let out = input.scratch.join("peer").join("shadegrade");
    let started = Instant::now();
    let mut grader = Grader::new(options).map_err(|error| error.to_string())?;
    let startup = started.elapsed().as_secs_f64();
    let mut images = crate::report::images::ImageWriter::new();
    crate::batch::grade_one(&mut grader, &mut images, id, path, Some(&out));
    let (result, graded) = crate::batch::grade_one(&mut grader, &mut images, id, path, Some(&out));
    Ok((Seconds::of(result.seconds, &graded.times), startup))
}
