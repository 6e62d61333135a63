//! The CPU backend: a student's program drawn with shadegrade's own naga IR interpreter
//! (`exec`) and GL rasterizer (`phong::raster`, the one the f64 reference draws with), under
//! the same GL contract as the GPU backend and into the same [`Frame`]s. It needs no driver,
//! gives the same bits on every machine, and stops a shader that does not finish (the
//! operation budget) with the loop's place.
//!
//! Per scene: the vertex stage runs once per mesh vertex (inputs fed as `attributes` says,
//! GL's defaults for the unfed ones), its `gl_Position` is taken back from the rewrite's
//! [0, w] depth range to GL's [-w, w] for clipping, the triangles are clipped, snapped and
//! covered by the top-left rule, the depth test is LESS, and the fragment stage runs once per
//! fragment that passes it, on perspective-correct varyings (`flat` ones from the triangle's
//! last vertex, GL's provoking vertex; `noperspective` ones linearly in the window). Its colour
//! at location 0 is clamped and rounded to 8 bits; the unclamped copy gives the float image and
//! the NaN/Inf flags; a `discard` leaves the pixel and its depth alone. `gl_FragCoord` has
//! GL's origin, the bottom left (the GPU backend turns Vulkan's into it, `render::window`).
//!
//! Speed: the vertex stage runs `exec::LANES` vertices side by side, and so does the fragment
//! stage when it never discards (fragments wait in lanes after the depth test and are written
//! in the order drawn); a fragment stage that only moves its inputs to its outputs (per-vertex
//! shading's) is not interpreted at all ([`crate::exec::Invocation::pass_through`]). A call
//! drawing several scenes draws them on several threads, and one scene is drawn in bands of
//! rows on the threads it is given (`CpuPipeline::render`). None of it changes a bit of a
//! frame.
//!
//! One sample per pixel: a pipeline asked for 4x multisampling is refused
//! ([`RenderError::Samples`]), and `auto` draws it on the GPU.
//!
//! Tests: `tests/render.rs` (parity with the GPU backend).

use glam::DVec4;

use super::attributes::{AttributeBinding, AttributeScalar, attribute_value, vertex_attributes};
use super::{Bounds, Frame, PipelineOptions, RenderError, RenderInput, pack_uniforms, quad};
use super::{PointRun, Precision};
use crate::exec::{
    Binding, BuiltIn, EntryPoint, ExecError, Float, Interface, Interpolation, LANES, Outputs, Part,
    PassThrough, Resources, RunOptions, Trace, Value, ValueKind,
};
use crate::glsl::Program;
use crate::glsl::adapt::{COLOR_LOCATION, FLOAT_COLOR_LOCATION};
use crate::intake::Stage;
use crate::phong::raster::{
    Corners, FragmentSite, Fragments, Interpolated, raster, raster_batches, raster_rows,
};
use crate::pool::Pool;

/// The most varying components a vertex carries (GL guarantees 60 at least; a homework shader
/// uses a handful).
const MAX_VARYINGS: usize = 64;

/// The CPU renderer: nothing to set up.
#[derive(Debug, Default)]
pub(super) struct CpuRenderer;

/// A program translated for the interpreter.
#[derive(Debug)]
pub(super) struct CpuPipeline {
    program: Program,
    /// The vertex stage's output index of `gl_Position`.
    position: Option<usize>,
    /// Whether fragments are shaded side by side ([`crate::exec::Lanes`]): when the fragment
    /// stage never discards, so that the depth a fragment writes is known before it runs.
    lanes: bool,
    vertex: EntryPoint,
    fragment: EntryPoint,
    attributes: Vec<AttributeBinding>,
    /// Each vertex output at a location: where its components sit in [`CpuVertex::values`].
    varyings: Vec<Varying>,
    budget: u64,
    float_image: bool,
    /// Depth buffers of earlier scenes, to draw the next ones in.
    depth_buffers: Pool<f64>,
    /// Shaded vertices of earlier scenes, to shade the next ones into.
    vertex_buffers: Pool<CpuVertex>,
}

/// Buffers a pipeline keeps for its next scenes: as many as scenes drawn at once on this
/// machine's threads, up to 8 MB each (a megapixel's depth).
fn scene_pool<T: Clone>() -> Pool<T> {
    Pool::new(crate::parallel::cores().max(1), 8 << 20)
}

#[derive(Debug, Clone, Copy)]
struct Varying {
    /// Its index in the vertex stage's outputs.
    output: usize,
    location: u32,
    offset: usize,
    size: usize,
    interpolation: Interpolation,
}

impl CpuRenderer {
    pub(super) fn description(&self) -> String {
        format!("shadegrade's CPU interpreter (version {})", env!("CARGO_PKG_VERSION"))
    }

    pub(super) fn pipeline(
        &self,
        program: &Program,
        options: &PipelineOptions,
        budget: u64,
    ) -> Result<CpuPipeline, RenderError> {
        if options.samples != 1 {
            return Err(RenderError::Samples(options.samples));
        }
        if !program.linked() {
            return Err(RenderError::NotLinked);
        }
        let unsupported =
            |stage: Stage| move |error: ExecError| RenderError::Unsupported { stage, error };
        let vertex = EntryPoint::for_stage(&program.vertex).map_err(unsupported(Stage::Vertex))?;
        let fragment =
            EntryPoint::for_stage(&program.fragment).map_err(unsupported(Stage::Fragment))?;
        let (module, _) = program.vertex.module.as_ref().ok_or(RenderError::NotLinked)?;
        let attributes = vertex_attributes(program, module, options)?;
        let mut varyings = Vec::new();
        let mut offset = 0;
        for (output_index, output) in vertex.outputs().iter().enumerate() {
            if let Binding::Location(location) = output.binding {
                let size = output.size as usize;
                if offset + size > MAX_VARYINGS {
                    return Err(RenderError::Unsupported {
                        stage: Stage::Vertex,
                        error: ExecError::Unsupported {
                            construct: format!("more than {MAX_VARYINGS} varying components"),
                            span: crate::exec::Span::UNDEFINED,
                        },
                    });
                }
                let interpolation = fragment
                    .inputs()
                    .iter()
                    .find(|input| input.binding == output.binding)
                    .and_then(|input| input.interpolation)
                    .or(output.interpolation)
                    .unwrap_or(Interpolation::Perspective);
                let interpolation = if output.kind == ValueKind::Float {
                    interpolation
                } else {
                    Interpolation::Flat
                };
                varyings.push(Varying {
                    output: output_index,
                    location,
                    offset,
                    size,
                    interpolation,
                });
                offset += size;
            }
        }
        let position = vertex
            .outputs()
            .iter()
            .position(|output| output.binding == Binding::BuiltIn(BuiltIn::Position));
        let lanes = !fragment.can_discard();
        Ok(CpuPipeline {
            program: program.clone(),
            position,
            lanes,
            vertex,
            fragment,
            attributes,
            varyings,
            budget,
            float_image: options.float_image,
            depth_buffers: scene_pool(),
            vertex_buffers: scene_pool(),
        })
    }

    /// Draws each input, on up to `threads` threads (each takes the next scene not yet taken);
    /// the result is the one drawing them in order gives, its first error included.
    pub(super) fn render_all(
        &self,
        pipeline: &CpuPipeline,
        inputs: &[RenderInput<'_>],
        threads: usize,
    ) -> Result<Vec<Frame>, RenderError> {
        // Fewer scenes than threads: each scene drawn in bands on its share of them.
        let per_scene = (threads / inputs.len().max(1)).max(1);
        crate::parallel::map(inputs.len(), threads, |index| {
            pipeline.render(&inputs[index], per_scene)
        })
        .into_iter()
        .collect()
    }
}

/// One vertex as the rasterizer carries it: its GL clip position and varyings (f64).
#[derive(Debug, Clone)]
struct CpuVertex {
    clip: DVec4,
    values: [f64; MAX_VARYINGS],
    /// How many of `values` are used.
    len: usize,
}

impl CpuVertex {
    /// What a vertex is before it is shaded.
    const BLANK: CpuVertex = CpuVertex { clip: DVec4::ZERO, values: [0.0; MAX_VARYINGS], len: 0 };
}

impl Interpolated for CpuVertex {
    fn clip(&self) -> DVec4 {
        self.clip
    }

    fn blend(parts: &[(f64, &Self)]) -> Self {
        let len = parts.first().map_or(0, |(_, vertex)| vertex.len);
        let mut sum = CpuVertex { clip: DVec4::ZERO, values: [0.0; MAX_VARYINGS], len };
        for &(weight, vertex) in parts {
            sum.clip += vertex.clip * weight;
            for (total, value) in sum.values[..len].iter_mut().zip(&vertex.values[..len]) {
                *total += value * weight;
            }
        }
        sum
    }
}

impl CpuPipeline {
    pub(super) fn program(&self) -> &Program {
        &self.program
    }

    pub(super) fn attributes(&self) -> &[AttributeBinding] {
        &self.attributes
    }

    fn run_error(stage: Stage) -> impl Fn(ExecError) -> RenderError {
        move |error| match error {
            ExecError::Budget { budget, span } => RenderError::Budget { stage, budget, span },
            error => RenderError::Unsupported { stage, error },
        }
    }

    /// Draws one scene, on `threads` threads when more than one: each draws a band of the
    /// image's rows (every triangle, only the fragments in its rows), which gives the same
    /// pixels, each pixel's fragments coming in the same order. When a band fails, the scene is
    /// drawn again on one thread, so that the error is the first one in drawing order.
    fn render(&self, input: &RenderInput<'_>, threads: usize) -> Result<Frame, RenderError> {
        let [width, height] = input.resolution;
        if width == 0
            || height == 0
            || width > crate::scene::MAX_RESOLUTION
            || height > crate::scene::MAX_RESOLUTION
        {
            return Err(RenderError::Resolution {
                width,
                height,
                max: crate::scene::MAX_RESOLUTION,
            });
        }
        super::check_mesh(input.mesh)?;
        let packed = pack_uniforms(&self.program, input.uniforms)?;
        let max = super::MAX_UNIFORM_BUFFER;
        if let Some(size) = packed.buffers.iter().map(|(_, bytes)| bytes.len()).find(|&n| n > max) {
            return Err(RenderError::UniformBuffer { size, max });
        }
        let resources = Resources::from_uniform_buffers(&packed.buffers);
        let options = RunOptions { budget: self.budget };
        let mut vertices = self.vertex_buffers.take(input.mesh.positions.len(), CpuVertex::BLANK);
        let shaded =
            self.shade_vertices::<f32>(input, &resources, &options, threads, &mut vertices);
        if let Err(error) = shaded {
            self.vertex_buffers.give(vertices);
            return Err(error);
        }

        let pixels = width as usize * height as usize;
        let background = input.background;
        let clear8 = background.map(|value| unorm8(f64::from(value)));
        // Zeroed (fresh pages, untouched), and cleared by each band on its own thread.
        let mut rgba8 = vec![0u8; pixels * 4];
        // The float image only where the pipeline keeps it (grading does not).
        let mut color = if self.float_image { vec![[0.0; 4]; pixels] } else { Vec::new() };
        let mut coverage = vec![false; pixels];
        let mut non_finite = vec![false; pixels];
        // Each band clears its own rows of it (to 1.0).
        let mut depth = self.depth_buffers.take(pixels, 0.0);

        // Several bands a thread, taken in turn by whichever thread is free: a model covers
        // some rows far more than others (the teapot's lower half has half again the
        // fragments of its upper half, and more overdraw), so one band a thread left one
        // waiting for the other.
        let threads = threads.clamp(1, height as usize);
        let bands = if threads > 1 { (threads * BANDS_PER_THREAD).min(height as usize) } else { 1 };
        let band_rows = (height as usize).div_ceil(bands);
        let band_pixels = band_rows * width as usize;
        let draws: Vec<_> = rgba8
            .chunks_mut(band_pixels * 4)
            .zip(bands_of(&mut color, band_pixels, bands))
            .zip(coverage.chunks_mut(band_pixels))
            .zip(non_finite.chunks_mut(band_pixels))
            .zip(depth.chunks_mut(band_pixels))
            .enumerate()
            .map(|(band, ((((rgba8, color), coverage), non_finite), depth))| {
                let first_row = (band * band_rows) as u32;
                let rows = first_row..(first_row + band_rows as u32).min(height);
                let (vertices, resources, options) = (&vertices, &resources, &options);
                move || {
                    for pixel in rgba8.chunks_exact_mut(4) {
                        pixel.copy_from_slice(&clear8);
                    }
                    color.fill(background);
                    depth.fill(1.0);
                    let mut target =
                        Target { width, first_row, rgba8, color, coverage, non_finite };
                    self.draw(input, vertices, resources, options, rows, &mut target, depth)
                }
            })
            .collect();
        // Each thread draws the next band not yet taken. The bands hold different pixels, so
        // which thread draws which changes nothing in the frame.
        let drawn: Result<(), RenderError> =
            crate::parallel::map_each(draws, threads, |_, draw| draw()).into_iter().collect();
        self.depth_buffers.give(depth);
        self.vertex_buffers.give(vertices);
        if let Err(error) = drawn {
            return if bands > 1 { self.render(input, 1) } else { Err(error) };
        }
        // The 8-bit window shows no NaN: the GPU stores it as 0, and so does unorm8.
        let bounds = Bounds::of(&coverage, width);
        Ok(Frame {
            width,
            height,
            rgba8,
            color,
            coverage,
            non_finite,
            bounds,
            unset_uniforms: packed.unset,
            initialized_uniforms: packed.initialized,
            unused_values: packed.unused,
        })
    }

    /// Draws the fragments in image rows `rows` into `target` (those rows of the images) and
    /// `depth` (those rows of the depth buffer).
    #[allow(clippy::too_many_arguments)]
    fn draw(
        &self,
        input: &RenderInput<'_>,
        vertices: &[CpuVertex],
        resources: &Resources<'_>,
        options: &RunOptions,
        rows: std::ops::Range<u32>,
        target: &mut Target<'_>,
        depth: &mut [f64],
    ) -> Result<(), RenderError> {
        let triangles = input.mesh.triangles;
        let resolution = input.resolution;
        let mut fragment = self
            .fragment
            .invocation::<f32>(resources, options)
            .map_err(Self::run_error(Stage::Fragment))?;
        let feeds = self.feeds();
        let outputs = self.fragment.outputs();
        let at_location = |location: u32| {
            outputs.iter().position(|output| output.binding == Binding::Location(location))
        };
        let (shown_at, float_at) = (at_location(COLOR_LOCATION), at_location(FLOAT_COLOR_LOCATION));
        let rgba = |index: Option<usize>, output: &dyn Fn(usize) -> [f64; 4]| {
            index.map(|index| {
                let mut value = output(index);
                if outputs[index].size < 4 {
                    value[3] = 1.0;
                }
                value
            })
        };
        let pass_through = fragment.pass_through();
        let copies = pass_through.as_ref().and_then(|pass_through| {
            ColorCopies::new(pass_through, outputs, &feeds, shown_at, float_at)
        });
        if let Some(copies) = copies {
            // A fragment stage that writes its smooth varyings (per-vertex shading's): each
            // colour three multiply-adds per component from its triangle's corners.
            raster_batches(vertices, triangles, resolution, rows, depth, |fragments| {
                copies.write(fragments, target);
                Ok::<(), RenderError>(())
            })?;
        } else if let Some(pass_through) = pass_through {
            // A fragment stage that only moves its inputs to its outputs: its outputs straight
            // from the inputs, no interpreter.
            let mut values = vec![[0.0; 4]; feeds.len()];
            raster_rows(vertices, triangles, resolution, rows, depth, None, |corners, site| {
                let provoking = &vertices[triangles[site.triangle][2] as usize];
                for (value, feed) in values.iter_mut().zip(&feeds) {
                    *value = feed.components(|range| blend_range(corners, range), site, provoking);
                }
                let output = |index: usize| pass_through.output(index, |input| values[input]);
                let shown = rgba(shown_at, &output).unwrap_or([0.0, 0.0, 0.0, 1.0]);
                target.write(site.pixel, shown, rgba(float_at, &output).unwrap_or(shown));
                Ok(true)
            })?;
        } else if self.lanes {
            // Fragments wait in lanes and are shaded LANES at a time, in the order drawn (a
            // later fragment of a pixel overwrites an earlier one, as it would alone). Their
            // inputs go into the lanes a run of one triangle's fragments at a time.
            let mut lanes = fragment.lanes();
            let mut waiting: Vec<[u32; 2]> = Vec::with_capacity(LANES);
            let shade_waiting = |lanes: &mut crate::exec::Lanes<'_, f32>,
                                 waiting: &mut Vec<[u32; 2]>,
                                 target: &mut Target|
             -> Result<(), RenderError> {
                lanes.run(waiting.len()).map_err(Self::run_error(Stage::Fragment))?;
                // Each colour output of every lane read at once.
                let all_lanes =
                    |at: Option<usize>| at.map(|index| (index, lanes.output_lanes(index)));
                let (shown_lanes, float_lanes) = (all_lanes(shown_at), all_lanes(float_at));
                for (lane, &pixel) in waiting.iter().enumerate() {
                    let colour = |read: &Option<(usize, [[f64; 4]; LANES])>| {
                        read.as_ref().map(|(index, values)| {
                            rgba(Some(*index), &|_| values[lane]).expect("an output")
                        })
                    };
                    let shown = colour(&shown_lanes).unwrap_or([0.0, 0.0, 0.0, 1.0]);
                    target.write(pixel, shown, colour(&float_lanes).unwrap_or(shown));
                }
                waiting.clear();
                Ok(())
            };
            // A stage that never discards: every fragment that passes the depth test is
            // written, so the rasterizer hands them over a batch at a time.
            raster_batches(vertices, triangles, resolution, rows, depth, |fragments| {
                let provoking = &vertices[triangles[fragments.triangle][2] as usize];
                let mut next = 0;
                while next < fragments.len() {
                    let first = waiting.len();
                    let count = (LANES - first).min(fragments.len() - next);
                    let run = next..next + count;
                    for (index, feed) in feeds.iter().enumerate() {
                        feed.set_lanes(&mut lanes, index, fragments, run.clone(), first, provoking);
                    }
                    waiting.extend(run.map(|k| [fragments.columns[k], fragments.rows[k]]));
                    next += count;
                    if waiting.len() == LANES {
                        shade_waiting(&mut lanes, &mut waiting, target)?;
                    }
                }
                Ok(())
            })?;
            shade_waiting(&mut lanes, &mut waiting, target)?;
        } else {
            raster_rows(vertices, triangles, resolution, rows, depth, None, |corners, site| {
                let provoking = &vertices[triangles[site.triangle][2] as usize];
                for (index, feed) in feeds.iter().enumerate() {
                    fragment.set_input(
                        index,
                        &feed.components(|range| blend_range(corners, range), site, provoking),
                    );
                }
                if !fragment.run_set().map_err(Self::run_error(Stage::Fragment))? {
                    return Ok(false);
                }
                let output = |index: usize| fragment.output(index);
                let shown = rgba(shown_at, &output).unwrap_or([0.0, 0.0, 0.0, 1.0]);
                target.write(site.pixel, shown, rgba(float_at, &output).unwrap_or(shown));
                Ok(true)
            })?;
        }
        Ok(())
    }

    /// Runs the vertex stage on every mesh vertex into `vertices` (one for each), on `threads`
    /// threads when more than one (each a run of whole batches of lanes: the same values as on
    /// one thread, and the first error in vertex order).
    fn shade_vertices<F: Float>(
        &self,
        input: &RenderInput<'_>,
        resources: &Resources<'_>,
        options: &RunOptions,
        threads: usize,
        vertices: &mut [CpuVertex],
    ) -> Result<(), RenderError> {
        let count = vertices.len();
        let per_chunk = count.div_ceil(LANES).div_ceil(threads.max(1)).max(1) * LANES;
        if count <= per_chunk {
            return self.shade_range::<F>(input, resources, options, 0, vertices);
        }
        let chunks = vertices.chunks_mut(per_chunk).collect();
        crate::parallel::map_each(chunks, threads, |index, chunk| {
            self.shade_range::<F>(input, resources, options, index * per_chunk, chunk)
        })
        .into_iter()
        .collect()
    }

    /// Runs the vertex stage on the mesh vertices from `first` on, one into each of `vertices`,
    /// [`LANES`] at a time.
    fn shade_range<F: Float>(
        &self,
        input: &RenderInput<'_>,
        resources: &Resources<'_>,
        options: &RunOptions,
        first: usize,
        vertices: &mut [CpuVertex],
    ) -> Result<(), RenderError> {
        let invocation = self
            .vertex
            .invocation::<F>(resources, options)
            .map_err(Self::run_error(Stage::Vertex))?;
        let mut lanes = invocation.lanes();
        for (batch_index, batch) in vertices.chunks_mut(LANES).enumerate() {
            let batch_first = first + batch_index * LANES;
            for lane in 0..batch.len() {
                for (index, value) in
                    self.vertex_inputs(input, batch_first + lane).iter().enumerate()
                {
                    lanes.set_input(lane, index, value.components());
                }
            }
            lanes.run(batch.len()).map_err(Self::run_error(Stage::Vertex))?;
            for (lane, vertex) in batch.iter_mut().enumerate() {
                self.carry(&|index| lanes.output(lane, index), vertex);
            }
        }
        Ok(())
    }

    /// A vertex stage's outputs (each by its index, as [`crate::exec::Invocation::output`]
    /// gives it) as the rasterizer carries them, into `vertex` (its values past those the
    /// program has left as they were: nothing reads them).
    fn carry(&self, output: &dyn Fn(usize) -> [f64; 4], vertex: &mut CpuVertex) {
        let len = self.varyings.last().map_or(0, |varying| varying.offset + varying.size);
        let clip = self.position.map_or(DVec4::ZERO, |index| {
            let [x, y, z, w] = output(index);
            // The rewrite maps GL's z in [-w, w] to wgpu's [0, w]; clipping is GL's.
            DVec4::new(x, y, 2.0 * z - w, w)
        });
        (vertex.clip, vertex.len) = (clip, len);
        for varying in &self.varyings {
            let components = output(varying.output);
            vertex.values[varying.offset..varying.offset + varying.size]
                .copy_from_slice(&components[..varying.size]);
        }
        // `noperspective` varyings are blended as value * w, and divided by the
        // fragment's w again, so that the perspective-correct blend leaves them linear in
        // the window.
        for varying in &self.varyings {
            if varying.interpolation == Interpolation::Linear {
                for value in &mut vertex.values[varying.offset..varying.offset + varying.size] {
                    *value *= clip.w;
                }
            }
        }
    }

    /// Where each fragment input comes from (for [`CpuPipeline::render`] and
    /// [`CpuPipeline::fragment_arguments`]).
    fn feeds(&self) -> Vec<Feed> {
        self.fragment
            .inputs()
            .iter()
            .map(|interface| match interface.binding {
                Binding::Location(location) => {
                    match self.varyings.iter().find(|v| v.location == location) {
                        Some(varying) => Feed::Varying {
                            offset: varying.offset,
                            size: varying.size.min(4),
                            interpolation: varying.interpolation,
                        },
                        None => Feed::Zero,
                    }
                }
                Binding::BuiltIn(BuiltIn::Position) => Feed::FragCoord,
                Binding::BuiltIn(BuiltIn::FrontFacing) => Feed::FrontFacing,
                Binding::BuiltIn(_) => Feed::Zero,
            })
            .collect()
    }

    /// The fragment stage's inputs at one fragment (`provoking`: the vertex a `flat` varying
    /// comes from), in `precision` (f32 rounds the interpolated values as a GPU delivers them):
    /// what [`Feed::components`] gives at `vertex`, the fragment's blended vertex, as values.
    fn fragment_arguments(
        &self,
        inputs: &[Interface],
        arguments: &mut [Value],
        vertex: &CpuVertex,
        site: &FragmentSite,
        provoking: &CpuVertex,
        precision: Precision,
    ) {
        let blended = |range: std::ops::Range<usize>| {
            let mut components = [0.0; 4];
            components[..range.len()].copy_from_slice(&vertex.values[range]);
            components
        };
        for ((argument, interface), feed) in arguments.iter_mut().zip(inputs).zip(self.feeds()) {
            if matches!(feed, Feed::Zero) {
                *argument = Value::zero(interface);
                continue;
            }
            let components = feed.components(blended, site, provoking);
            let components = &components[..interface.size as usize];
            *argument = match interface.kind {
                ValueKind::Float => Value::vec(&match precision {
                    Precision::F32 => f32_rounded(components),
                    Precision::F64 => components.to_vec(),
                }),
                ValueKind::Sint => Value::int(components[0] as i32),
                ValueKind::Uint => Value::uint(components[0] as u32),
                ValueKind::Bool => Value::bool(components[0] != 0.0),
            };
        }
    }
}

/// A value's components, then zeros.
fn padded(value: &Value) -> [f64; 4] {
    let mut components = [0.0; 4];
    components[..value.components().len()].copy_from_slice(value.components());
    components
}

/// `image` cut into `bands` bands of `band_pixels`; an image not kept (empty) gives as many
/// empty bands.
fn bands_of<T>(image: &mut [T], band_pixels: usize, bands: usize) -> Vec<&mut [T]> {
    if image.is_empty() {
        (0..bands).map(|_| &mut [][..]).collect()
    } else {
        image.chunks_mut(band_pixels).collect()
    }
}

/// How many bands of rows a scene is split into per drawing thread (see `CpuPipeline::render`).
const BANDS_PER_THREAD: usize = 4;

/// The images a frame is drawn into, from row `first_row` on (a band of them, or all).
struct Target<'a> {
    width: u32,
    first_row: u32,
    rgba8: &'a mut [u8],
    /// Empty when the pipeline keeps no float image.
    color: &'a mut [[f32; 4]],
    coverage: &'a mut [bool],
    non_finite: &'a mut [bool],
}

impl Target<'_> {
    /// Stores a fragment's colour (`shown` at location 0, `unclamped` for the float image).
    #[inline(always)]
    fn write(&mut self, pixel: [u32; 2], shown: [f64; 4], unclamped: [f64; 4]) {
        let row = (pixel[1] - self.first_row) as usize;
        let index = row * self.width as usize + pixel[0] as usize;
        let non_finite = unclamped[..3].iter().any(|value| !value.is_finite());
        self.store(index, unorm8x4(shown), non_finite, || unclamped.map(|value| value as f32));
    }

    /// What a fragment leaves at pixel `index` of the band: its 8-bit colour, whether its
    /// colour is NaN or infinite, its coverage, and `unclamped()` where the float image is kept.
    #[inline(always)]
    fn store(
        &mut self,
        index: usize,
        rgba8: [u8; 4],
        non_finite: bool,
        unclamped: impl FnOnce() -> [f32; 4],
    ) {
        self.rgba8[index * 4..index * 4 + 4].copy_from_slice(&rgba8);
        if let Some(color) = self.color.get_mut(index) {
            *color = unclamped();
        }
        self.non_finite[index] = non_finite;
        self.coverage[index] = true;
    }
}

/// The colours of a fragment stage that only moves values ([`PassThrough`]) when each of
/// their components is a constant or a perspective-correct float varying, the varyings in
/// order (`gl_FragColor = vColor;`, a `vec3` colour written out with alpha 1): resolved once
/// per draw, so that a fragment's
/// colour is blended straight from its triangle's corners, four components side by side. The
/// values are those the general path (`Feed::components`, then [`PassThrough::output`]) gives.
struct ColorCopies {
    /// The colour at location 0 (black where the program writes none).
    shown: Copied,
    /// The float image's colour, where the program writes one apart.
    unclamped: Option<Copied>,
}

/// A colour whose component `k` is either the varying value at `first + k` of
/// [`CpuVertex::values`] (`smooth[k]`) or `constant[k]`.
#[derive(Debug, Clone, Copy)]
struct Copied {
    first: usize,
    smooth: [bool; 4],
    constant: [f64; 4],
}

impl ColorCopies {
    fn new(
        pass_through: &PassThrough<f32>,
        outputs: &[Interface],
        feeds: &[Feed],
        shown_at: Option<usize>,
        float_at: Option<usize>,
    ) -> Option<ColorCopies> {
        let copies = |index: usize| -> Option<Copied> {
            let mut copied = Copied { first: 0, smooth: [false; 4], constant: [0.0; 4] };
            let mut first = None;
            for (k, part) in pass_through.float_parts(index)?.into_iter().enumerate() {
                match part {
                    Part::Constant(value) => copied.constant[k] = value,
                    Part::Input { input, component } => match feeds[input] {
                        Feed::Varying {
                            offset,
                            size,
                            interpolation: Interpolation::Perspective,
                        } if component < size => {
                            let slot = offset + component;
                            // Component k at `first + k`, all four within the values.
                            let start = slot.checked_sub(k)?;
                            if *first.get_or_insert(start) != start || start + 4 > MAX_VARYINGS {
                                return None;
                            }
                            copied.smooth[k] = true;
                        }
                        _ => return None,
                    },
                }
            }
            // The channels side by side hold constants in f32: a program's are (it computes
            // in f32), and any other goes the general way.
            if copied
                .constant
                .iter()
                .any(|&value| f64::from(value as f32) != value && !value.is_nan())
            {
                return None;
            }
            copied.first = first.unwrap_or(0);
            // As `rgba` in `draw`: a colour of fewer than four components has alpha 1.
            if outputs[index].size < 4 {
                (copied.smooth[3], copied.constant[3]) = (false, 1.0);
            }
            Some(copied)
        };
        let black = Copied { first: 0, smooth: [false; 4], constant: [0.0, 0.0, 0.0, 1.0] };
        let shown = shown_at.map_or(Some(black), copies)?;
        let unclamped = match float_at {
            Some(index) => Some(copies(index)?),
            None => None,
        };
        Some(ColorCopies { shown, unclamped })
    }

    /// Colours a batch of fragments, as [`Target::write`] would one at a time (the four
    /// channels of a fragment side by side, [`quad`]).
    #[inline(always)]
    fn write(&self, fragments: &Fragments<'_, CpuVertex>, target: &mut Target<'_>) {
        let shown = self.shown.prepared(fragments.vertices);
        let unclamped = self.unclamped.map(|unclamped| unclamped.prepared(fragments.vertices));
        let [wa, wb, wc] = fragments.weights;
        for (k, &index) in fragments.indices.iter().enumerate() {
            let w = [wa[k], wb[k], wc[k]];
            let colour = shown.colour(w);
            let unclamped = unclamped.as_ref().map_or(colour, |unclamped| unclamped.colour(w));
            let non_finite = quad::rgb_non_finite(unclamped);
            target.store(index, quad::unorm8(colour), non_finite, || quad::to_array(unclamped));
        }
    }
}

impl Copied {
    /// The colour's blend from a triangle's corners.
    #[inline(always)]
    fn prepared(&self, vertices: [&CpuVertex; 3]) -> quad::Prepared {
        let corners = vertices.map(|vertex| {
            let values = &vertex.values[self.first..self.first + 4];
            [values[0], values[1], values[2], values[3]]
        });
        let constant = self.constant.map(|value| value as f32);
        quad::Prepared::new(&quad::Blend { corners, smooth: self.smooth, constant })
    }
}

/// Where a fragment input comes from.
#[derive(Debug, Clone, Copy)]
enum Feed {
    Varying { offset: usize, size: usize, interpolation: Interpolation },
    FragCoord,
    FrontFacing,
    Zero,
}

/// The values in `range` of a fragment's vertex, blended from its triangle's corners in the
/// order `CpuVertex::blend` adds them.
#[inline]
fn blend_range(corners: &Corners<'_, CpuVertex>, range: std::ops::Range<usize>) -> [f64; 4] {
    let [a, b, c] = corners.vertices.map(|vertex| &vertex.values[range.clone()]);
    let [wa, wb, wc] = corners.weights;
    let mut components = [0.0; 4];
    for (i, total) in components.iter_mut().enumerate().take(range.len()) {
        *total = ((0.0 + a[i] * wa) + b[i] * wb) + c[i] * wc;
    }
    components
}

impl Feed {
    /// Sets this input (input `index` of the fragment stage) of lanes `first..` to its
    /// components at fragments `run` of `fragments`, one lane each, as [`Feed::components`]
    /// gives them at each fragment: a loop over the run per component, the corners' values
    /// read once.
    fn set_lanes(
        &self,
        lanes: &mut crate::exec::Lanes<'_, f32>,
        index: usize,
        fragments: &Fragments<'_, CpuVertex>,
        run: std::ops::Range<usize>,
        first: usize,
        provoking: &CpuVertex,
    ) {
        let count = run.len();
        let mut constant = |component: usize, value: f64| {
            lanes.set_input_component(index, component, first, count, |_| value);
        };
        match *self {
            Feed::Varying { offset, size, interpolation: Interpolation::Flat } => {
                for component in 0..4 {
                    let value =
                        if component < size { provoking.values[offset + component] } else { 0.0 };
                    constant(component, value);
                }
            }
            Feed::Varying { offset, size, interpolation } => {
                let [wa, wb, wc] = fragments.weights.map(|weights| &weights[run.clone()]);
                let inverse_w = &fragments.inverse_w[run.clone()];
                for component in 0..4 {
                    if component >= size {
                        lanes.set_input_component(index, component, first, count, |_| 0.0);
                        continue;
                    }
                    let [a, b, c] =
                        fragments.vertices.map(|vertex| vertex.values[offset + component]);
                    // As `blend_range` blends, and `components` divides a linear one by w.
                    let blend = |j: usize| ((0.0 + a * wa[j]) + b * wb[j]) + c * wc[j];
                    if interpolation == Interpolation::Linear {
                        lanes.set_input_component(index, component, first, count, |j| {
                            blend(j) / (1.0 / inverse_w[j])
                        });
                    } else {
                        lanes.set_input_component(index, component, first, count, blend);
                    }
                }
            }
            Feed::FragCoord => {
                for component in 0..4 {
                    lanes.set_input_component(index, component, first, count, |j| {
                        let site = fragments.site(run.start + j);
                        let coordinates = [
                            f64::from(site.pixel[0]) + 0.5,
                            site.window_y,
                            site.depth,
                            site.inverse_w,
                        ];
                        coordinates[component]
                    });
                }
            }
            Feed::FrontFacing => {
                constant(0, f64::from(u8::from(fragments.front_facing)));
                (1..4).for_each(|component| constant(component, 0.0));
            }
            Feed::Zero => (0..4).for_each(|component| constant(component, 0.0)),
        }
    }

    /// The input's components at a fragment (at most four; the rest zero). `blended(range)`:
    /// those of the fragment's blended vertex in `range` of [`CpuVertex::values`].
    fn components(
        &self,
        blended: impl Fn(std::ops::Range<usize>) -> [f64; 4],
        site: &FragmentSite,
        provoking: &CpuVertex,
    ) -> [f64; 4] {
        let mut components = [0.0; 4];
        match *self {
            Feed::Varying { offset, size, interpolation } => {
                let range = offset..offset + size;
                if interpolation == Interpolation::Flat {
                    components[..size].copy_from_slice(&provoking.values[range]);
                    return components;
                }
                components = blended(range);
                if interpolation == Interpolation::Linear {
                    let w = 1.0 / site.inverse_w;
                    for value in &mut components[..size] {
                        *value /= w;
                    }
                }
            }
            Feed::FragCoord => {
                let x = f64::from(site.pixel[0]) + 0.5;
                components = [x, site.window_y, site.depth, site.inverse_w];
            }
            Feed::FrontFacing => components[0] = f64::from(u8::from(site.front_facing)),
            Feed::Zero => {}
        }
        components
    }
}

/// One channel as the GPU's 8-bit UNORM target stores an f32 colour: clamped to [0, 1], times
/// 255 in f32 (so 0.3f * 255 is exactly 76.5), rounded to nearest, ties to even (76), and NaN
/// as 0. (The f64 reference's `phong::raster::unorm8` rounds the exact product instead.)
fn unorm8(value: f64) -> u8 {
    unorm8x4([value; 4])[0]
}

/// [`unorm8`] of four channels, side by side (the values rounded to f32, then
/// [`quad::unorm8_channels`]).
#[inline(always)]
fn unorm8x4(values: [f64; 4]) -> [u8; 4] {
    quad::unorm8_channels(values.map(|value| value as f32))
}

/// f64 values rounded to f32, as the GPU's interpolators deliver them.
fn f32_rounded(values: &[f64]) -> Vec<f64> {
    values.iter().map(|&value| f64::from(value as f32)).collect()
}

/// The colour a fragment writes at location 0 (what the 8-bit window stores) and its unclamped
/// copy (the float image), as RGBA; black where the program writes none.
fn colors(outputs: &Outputs) -> ([f64; 4], [f64; 4]) {
    let shown = outputs.location(COLOR_LOCATION).map_or([0.0, 0.0, 0.0, 1.0], rgba);
    (shown, outputs.location(FLOAT_COLOR_LOCATION).map_or(shown, rgba))
}

/// An output's components as RGBA (a vec3 colour gets alpha 1).
fn rgba(value: &Value) -> [f64; 4] {
    let c = value.components();
    [0, 1, 2, 3].map(|i| c.get(i).copied().unwrap_or(if i == 3 { 1.0 } else { 0.0 }))
}

/// A CPU vertex with the weights of its triangle's corners (one-hot at the corners), for
/// finding which triangle and where in it a pixel's fragment comes from.
#[derive(Debug, Clone)]
struct WeightedVertex {
    vertex: CpuVertex,
    weights: [f64; 3],
}

impl Interpolated for WeightedVertex {
    fn clip(&self) -> DVec4 {
        self.vertex.clip
    }

    fn blend(parts: &[(f64, &Self)]) -> Self {
        let inner: Vec<(f64, &CpuVertex)> =
            parts.iter().map(|&(weight, vertex)| (weight, &vertex.vertex)).collect();
        let mut weights = [0.0; 3];
        for &(weight, vertex) in parts {
            for (total, corner) in weights.iter_mut().zip(vertex.weights) {
                *total += weight * corner;
            }
        }
        WeightedVertex { vertex: CpuVertex::blend(&inner), weights }
    }
}

impl CpuPipeline {
    /// The fragment that wins pixel `pixel` (`[column, row from the top]`) of this scene, as
    /// [`super::PixelTrace`] describes it; `Err(nearest)` when no fragment is written there,
    /// with the nearest pixel the model covers (ignoring `discard` elsewhere), if any.
    pub(super) fn locate(
        &self,
        input: &RenderInput<'_>,
        pixel: [u32; 2],
    ) -> Result<Result<super::PixelHit, Option<[u32; 2]>>, RenderError> {
        let [width, height] = input.resolution;
        super::check_mesh(input.mesh)?;
        let packed = pack_uniforms(&self.program, input.uniforms)?;
        let resources = Resources::from_uniform_buffers(&packed.buffers);
        let options = RunOptions { budget: self.budget };
        let mut shared = vec![CpuVertex::BLANK; input.mesh.positions.len()];
        self.shade_vertices::<f32>(input, &resources, &options, 1, &mut shared)?;
        let triangles = input.mesh.triangles;
        // Each triangle its own three corners, so the blended weights say where in it a
        // fragment lies (the drawing is the same: the same positions in the same order).
        let mut corners = Vec::with_capacity(triangles.len() * 3);
        for triangle in triangles {
            for (corner, &index) in triangle.iter().enumerate() {
                let mut weights = [0.0; 3];
                weights[corner] = 1.0;
                corners.push(WeightedVertex { vertex: shared[index as usize].clone(), weights });
            }
        }
        let unshared: Vec<[u32; 3]> =
            (0..triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
        let pixels = width as usize * height as usize;
        let mut depth = vec![1.0; pixels];
        let mut covered = vec![false; pixels];
        let mut fragment = self
            .fragment
            .invocation::<f32>(&resources, &options)
            .map_err(Self::run_error(Stage::Fragment))?;
        let inputs: Vec<Interface> = self.fragment.inputs().to_vec();
        let mut arguments: Vec<Value> = inputs.iter().map(Value::zero).collect();
        let mut hit: Option<super::PixelHit> = None;
        raster(
            &corners,
            &unshared,
            input.resolution,
            &mut depth,
            None,
            |fragment_corners, site| {
                let index = site.pixel[1] as usize * width as usize + site.pixel[0] as usize;
                covered[index] = true;
                if site.pixel != pixel {
                    return Ok(true);
                }
                let vertex = &fragment_corners.blend();
                self.fragment_arguments(
                    &inputs,
                    &mut arguments,
                    &vertex.vertex,
                    site,
                    &shared[triangles[site.triangle][2] as usize],
                    Precision::F32,
                );
                let outputs = fragment.run(&arguments).map_err(Self::run_error(Stage::Fragment))?;
                if outputs.discarded {
                    return Ok(false);
                }
                hit = Some(super::PixelHit {
                    triangle: site.triangle,
                    vertices: triangles[site.triangle],
                    weights: vertex.weights,
                    fragment_inputs: arguments.clone(),
                    depth: site.depth,
                });
                Ok(true)
            },
        )?;
        if let Some(hit) = hit {
            return Ok(Ok(hit));
        }
        let nearest = (0..pixels)
            .filter(|&index| covered[index])
            .map(|index| [(index % width as usize) as u32, (index / width as usize) as u32])
            .min_by_key(|[x, y]| {
                let (dx, dy) =
                    (i64::from(*x) - i64::from(pixel[0]), i64::from(*y) - i64::from(pixel[1]));
                dx * dx + dy * dy
            });
        let _ = height;
        Ok(Err(nearest))
    }

    /// The vertex stage's inputs for mesh vertex `index`, as the pipeline feeds them.
    pub(super) fn vertex_inputs(&self, input: &RenderInput<'_>, index: usize) -> Vec<Value> {
        let position = input.mesh.positions[index];
        let normal = input.mesh.normals[index];
        self.vertex
            .inputs()
            .iter()
            .map(|interface| match interface.binding {
                Binding::Location(location) => {
                    match self.attributes.iter().find(|a| a.location == location) {
                        Some(attribute) if attribute.scalar == AttributeScalar::Float => {
                            let value = attribute_value(attribute.source, position, normal);
                            let components: Vec<f64> = value[..interface.size as usize]
                                .iter()
                                .map(|&component| f64::from(component))
                                .collect();
                            Value::vec(&components)
                        }
                        _ => Value::zero(interface),
                    }
                }
                Binding::BuiltIn(BuiltIn::VertexIndex) if interface.kind == ValueKind::Sint => {
                    Value::int(index as i32)
                }
                Binding::BuiltIn(BuiltIn::VertexIndex) => Value::uint(index as u32),
                Binding::BuiltIn(_) => Value::zero(interface),
            })
            .collect()
    }

    /// Runs the whole pipeline at one point: the vertex stage on mesh vertex 0 of `input`, then
    /// the fragment stage fed with that vertex's own outputs, as a fragment exactly at the
    /// vertex would get them (at its window position, front-facing), in `F` (`precision` names
    /// it, for how the varyings are delivered). With `trace`, both invocations are traced.
    pub(super) fn point<F: Float>(
        &self,
        input: &RenderInput<'_>,
        precision: Precision,
        trace: bool,
    ) -> Result<PointRun, RenderError> {
        let packed = pack_uniforms(&self.program, input.uniforms)?;
        let resources = Resources::from_uniform_buffers(&packed.buffers);
        let options = RunOptions { budget: self.budget };
        let mut traces = trace.then(Vec::new);
        let arguments = self.vertex_inputs(input, 0);
        let outputs = Self::invoke::<F>(
            &self.vertex,
            Stage::Vertex,
            &arguments,
            &resources,
            &options,
            traces.as_mut(),
        )?;
        let mut vertex = CpuVertex::BLANK;
        self.carry(&|index| padded(&outputs.values[index].1), &mut vertex);
        let clip = vertex.clip;
        let [width, height] = input.resolution.map(f64::from);
        let ndc = clip.truncate() / clip.w;
        let window = [(ndc.x + 1.0) * width / 2.0, (1.0 - ndc.y) * height / 2.0];
        let pixel = window.map(|value| value.floor().clamp(0.0, f64::from(u32::MAX)) as u32);
        let site = FragmentSite {
            pixel,
            window_y: height - (f64::from(pixel[1]) + 0.5),
            depth: (ndc.z + 1.0) / 2.0,
            inverse_w: 1.0 / clip.w,
            front_facing: true,
            triangle: 0,
        };
        let inputs: Vec<Interface> = self.fragment.inputs().to_vec();
        let mut fragment_arguments: Vec<Value> = inputs.iter().map(Value::zero).collect();
        self.fragment_arguments(
            &inputs,
            &mut fragment_arguments,
            &vertex,
            &site,
            &vertex,
            precision,
        );
        let outputs = Self::invoke::<F>(
            &self.fragment,
            Stage::Fragment,
            &fragment_arguments,
            &resources,
            &options,
            traces.as_mut(),
        )?;
        let color = (!outputs.discarded).then(|| colors(&outputs).1);
        let traces = traces.and_then(|traces| <[Trace; 2]>::try_from(traces).ok());
        Ok(PointRun { clip: clip.to_array(), color, traces })
    }

    /// One invocation of `entry` on `arguments`, traced into `traces` when given.
    fn invoke<F: Float>(
        entry: &EntryPoint,
        stage: Stage,
        arguments: &[Value],
        resources: &Resources<'_>,
        options: &RunOptions,
        traces: Option<&mut Vec<Trace>>,
    ) -> Result<Outputs, RenderError> {
        match traces {
            Some(traces) => {
                let traced = entry
                    .trace::<F>(arguments, resources, options)
                    .map_err(Self::run_error(stage))?;
                let outputs = traced.result.clone().map_err(Self::run_error(stage));
                traces.push(traced);
                outputs
            }
            None => {
                let mut invocation =
                    entry.invocation::<F>(resources, options).map_err(Self::run_error(stage))?;
                Ok(invocation.run(arguments).map_err(Self::run_error(stage))?.clone())
            }
        }
    }

    pub(super) fn entry_points(&self) -> (&EntryPoint, &EntryPoint) {
        (&self.vertex, &self.fragment)
    }
}
