//! The wgpu renderer: one [`GpuRenderer`] (instance, adapter, device, queue) per process, one
//! [`GpuPipeline`] per student program reused for all its scenes, and an offscreen draw with
//! readback into a [`Frame`].
//!
//! Backends: Vulkan first (lavapipe where there is no GPU), then GL (llvmpipe through EGL).
//! Mesa warns `XDG_RUNTIME_DIR is invalid or not set` under Vulkan when that variable is unset;
//! the warning is harmless. The library cannot set it (changing the environment is process-wide
//! and `unsafe` in edition 2024, which `[lints]` forbids), so the CLI's callers and CI set it
//! to a private folder.
//!
//! Every wgpu call that can fail runs inside error scopes, so a shader wgpu refuses or a failed
//! draw is a [`RenderError`], never a panic. Every scene's coverage image carries a nonce of
//! its own, checked on every pixel read back, so an image the driver did not clear or copy
//! back is an error too, never another render's pixels in a frame.
//!
//! Tests: `tests/render.rs`.

use std::borrow::Cow;
use std::num::NonZeroU64;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

use wgpu::util::DeviceExt;

use super::attributes::{self, AttributeBinding, AttributeScalar};
use super::coverage::with_coverage_output;
use super::spill::spill_pointer_arguments;
use super::window::{WINDOW_BYTES, with_window_y_up};
use super::{
    Frame, PipelineOptions, RenderError, RenderInput, pack_uniforms, uniform_buffer_sizes,
};
use crate::glsl::Program;

/// GL's window: 8-bit UNORM, no sRGB encode (the course program writes linear values).
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The unclamped copy of the colour (the fragment output at `glsl::adapt`'s
/// `FLOAT_COLOR_LOCATION`), where the adapter renders it; else [`HALF_FLOAT_FORMAT`] (wgpu's GL backend on llvmpipe finds no float colour buffer
/// extension in a core context and renders only half floats).
const FLOAT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
const HALF_FLOAT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Where the model is, and where its unclamped colour is not finite (the fragment output at
/// `coverage::COVERAGE_LOCATION`, added by [`with_coverage_output`]: red 1 where drawn, green
/// 1 where NaN or infinite). Blue and alpha are never drawn (the target's write mask): they
/// keep the render's nonce, which the clear writes and [`Readback::read_coverage`] checks on
/// every pixel.
const COVERAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// How long one draw may take before it counts as a hang (llvmpipe draws a teapot in
/// milliseconds; only a shader that loops for very long gets near this).
const RENDER_TIMEOUT: Duration = Duration::from_secs(60);

/// The GPU, once per process: creating an instance and a device costs tens of milliseconds,
/// the first time hundreds (NOTES.md).
///
/// Renders are serialized: the cached targets and each pipeline's uniform buffers are used by
/// one render at a time (llvmpipe already uses every core for one draw).
pub struct GpuRenderer {
    // Held for as long as the device, which was made from it.
    _instance: wgpu::Instance,
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    /// [`FLOAT_FORMAT`] or [`HALF_FLOAT_FORMAT`].
    float_format: wgpu::TextureFormat,
    targets: Mutex<Option<Targets>>,
    /// Errors outside any error scope land here instead of wgpu's default panic.
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// Scenes drawn so far: each scene's nonce ([`nonce`]) comes from it.
    scenes_drawn: AtomicU32,
    /// [`GpuRenderer::lose_next_copies`] was called.
    lose_copies: AtomicBool,
}

impl std::fmt::Debug for GpuRenderer {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("GpuRenderer")
            .field("adapter", &self.description())
            .finish_non_exhaustive()
    }
}

impl GpuRenderer {
    /// The first adapter of Vulkan, else of GL; or of the backends `WGPU_BACKEND` names
    /// (wgpu's convention: `vulkan`, `gl`, comma-separated), to compare them.
    pub fn new() -> Result<GpuRenderer, RenderError> {
        match wgpu::Backends::from_env() {
            Some(backends) => GpuRenderer::with_backends(&[backends]),
            None => GpuRenderer::with_backends(&[wgpu::Backends::VULKAN, wgpu::Backends::GL]),
        }
    }

    /// The first adapter found, trying the backends in this order.
    pub fn with_backends(order: &[wgpu::Backends]) -> Result<GpuRenderer, RenderError> {
        let mut tried = Vec::new();
        for &backends in order {
            let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
            descriptor.backends = backends;
            // No API validation layers even in debug builds: wgpu validates every call itself,
            // and the layers, where installed, make each draw much slower.
            descriptor.flags = wgpu::InstanceFlags::empty().with_env();
            let instance = wgpu::Instance::new(descriptor);
            let adapter = match pollster::block_on(
                instance.request_adapter(&wgpu::RequestAdapterOptions::default()),
            ) {
                Ok(adapter) => adapter,
                Err(error) => {
                    tried.push(format!("{}: {error}", backend_names(backends)));
                    continue;
                }
            };
            let info = adapter.get_info();
            // Clip distances are the one optional feature `glsl` lets a shader use.
            let required_features = adapter.features() & wgpu::Features::CLIP_DISTANCES;
            let renders = |format| {
                adapter
                    .get_texture_format_features(format)
                    .allowed_usages
                    .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
            };
            let float_format = if renders(FLOAT_FORMAT) { FLOAT_FORMAT } else { HALF_FLOAT_FORMAT };
            let descriptor = wgpu::DeviceDescriptor {
                label: Some("shadegrade"),
                required_features,
                // The adapter's own limits, so the largest resolution it can render is allowed.
                required_limits: adapter.limits(),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            };
            let (device, queue) =
                pollster::block_on(adapter.request_device(&descriptor)).map_err(|error| {
                    RenderError::Device { adapter: describe(&info), message: error.to_string() }
                })?;
            let uncaptured = Arc::new(Mutex::new(Vec::new()));
            let sink = Arc::clone(&uncaptured);
            device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
                if let Ok(mut errors) = sink.lock() {
                    errors.push(error.to_string());
                }
            }));
            return Ok(GpuRenderer {
                _instance: instance,
                device,
                queue,
                info,
                float_format,
                targets: Mutex::new(None),
                uncaptured,
                scenes_drawn: AtomicU32::new(0),
                lose_copies: AtomicBool::new(false),
            });
        }
        Err(RenderError::NoAdapter { tried: tried.join("; ") })
    }

    /// The adapter, backend and driver, as reports name the renderer:
    /// `llvmpipe (LLVM 15.0.6, 256 bits) via Vulkan (driver llvmpipe, Mesa 22.3.6 (LLVM 15.0.6))`.
    pub fn description(&self) -> String {
        describe(&self.info)
    }

    /// The bits per channel of [`Frame::color`]'s values as rendered: 32, or 16 where the
    /// adapter cannot render 32-bit floats (wgpu's GL backend on llvmpipe). Half floats keep
    /// NaN and Inf and about 3 decimal digits.
    pub fn float_bits(&self) -> u32 {
        if self.float_format == FLOAT_FORMAT { 32 } else { 16 }
    }

    /// What wgpu says about the adapter.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// Builds the pipeline of a linked program: its shader modules, uniform buffers and the
    /// vertex layout its attributes need.
    pub fn pipeline(
        &self,
        program: &Program,
        options: &PipelineOptions,
    ) -> Result<GpuPipeline, RenderError> {
        if !program.linked() {
            return Err(RenderError::NotLinked);
        }
        if options.samples != 1 && options.samples != 4 {
            return Err(RenderError::Samples(options.samples));
        }
        let (Some((vertex_module, _)), Some((fragment_module, _))) =
            (&program.vertex.module, &program.fragment.module)
        else {
            return Err(RenderError::NotLinked);
        };
        let attributes = attributes::vertex_attributes(program, vertex_module, options)?;
        let mut fragment_module = with_coverage_output(fragment_module)?;
        let mut vertex_module = vertex_module.clone();
        spill_pointer_arguments(&mut vertex_module);
        spill_pointer_arguments(&mut fragment_module);
        // The window's height, for GL's `gl_FragCoord`, one binding past the program's own.
        let mut sizes = uniform_buffer_sizes(program);
        let next_binding = sizes.iter().map(|&(binding, ..)| binding + 1).max().unwrap_or(0).max(2);
        let window_binding =
            with_window_y_up(&mut fragment_module, next_binding).then_some(next_binding);
        if let Some(binding) = window_binding {
            sizes.push((binding, WINDOW_BYTES, false, true));
        }

        let scopes = ErrorScopes::push(&self.device);
        let vertex_shader = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("student vertex shader"),
            source: wgpu::ShaderSource::Naga(Cow::Owned(vertex_module)),
        });
        let fragment_shader = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("student fragment shader"),
            source: wgpu::ShaderSource::Naga(Cow::Owned(fragment_module)),
        });

        // One bind group at set 0: binding 0 the vertex stage's loose uniforms, 1 the fragment
        // stage's, 2 and up the student's named blocks (glsl::adapt), then the window's.
        let layout_entries: Vec<wgpu::BindGroupLayoutEntry> = sizes
            .iter()
            .map(|&(binding, size, vertex, fragment)| {
                let mut visibility = wgpu::ShaderStages::NONE;
                if vertex {
                    visibility |= wgpu::ShaderStages::VERTEX;
                }
                if fragment {
                    visibility |= wgpu::ShaderStages::FRAGMENT;
                }
                wgpu::BindGroupLayoutEntry {
                    binding,
                    visibility,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: NonZeroU64::new(u64::from(size)),
                    },
                    count: None,
                }
            })
            .collect();
        let bind_group_layout =
            self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("uniforms"),
                entries: &layout_entries,
            });
        // Each drawn scene gets its own uniform buffers and bind group (`record`), so that the
        // scenes of one submission can share a GPU submission.
        let uniform_sizes: Vec<(u32, u32)> =
            sizes.iter().map(|&(binding, size, _, _)| (binding, size)).collect();
        let layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("student program"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });

        // One interleaved vertex buffer: the default limit of 8 vertex buffers could be hit by
        // a shader with many attributes, the limit of 16 attributes hardly.
        let mut stride = 0;
        let vertex_attributes: Vec<wgpu::VertexAttribute> = attributes
            .iter()
            .map(|attribute| {
                let offset = stride;
                let format = vertex_format(attribute);
                stride += format.size();
                wgpu::VertexAttribute { format, offset, shader_location: attribute.location }
            })
            .collect();
        let buffer_layouts = [Some(wgpu::VertexBufferLayout {
            array_stride: stride,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &vertex_attributes,
        })];
        let vertex_buffers: &[Option<wgpu::VertexBufferLayout>] =
            if attributes.is_empty() { &[] } else { &buffer_layouts };

        let create = |samples: u32, targets: &[Option<wgpu::ColorTargetState>]| {
            self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("student program"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &vertex_shader,
                    entry_point: Some("main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: vertex_buffers,
                },
                // GL: triangles, both faces drawn (no glEnable(GL_CULL_FACE) in the course).
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    strip_index_format: None,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: None,
                    unclipped_depth: false,
                    polygon_mode: wgpu::PolygonMode::Fill,
                    conservative: false,
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &fragment_shader,
                    entry_point: Some("main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let target = |format| {
            Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })
        };
        // The coverage's blue and alpha keep the nonce the clear writes.
        let coverage_target = Some(wgpu::ColorTargetState {
            format: COVERAGE_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::RED | wgpu::ColorWrites::GREEN,
        });
        // Without the float image, location 2 has no target and its value is dropped.
        let mut single_targets = vec![target(COLOR_FORMAT), coverage_target];
        if options.float_image {
            single_targets.push(target(self.float_format));
        }
        let single = create(1, &single_targets);
        // With MSAA only the 8-bit image is multisampled: Rgba32Float is neither multisampled
        // nor resolvable on every adapter. The outputs at locations 1 and 2 have no target in
        // this pipeline, which wgpu allows (their values are dropped).
        let multisampled =
            (options.samples > 1).then(|| create(options.samples, &[target(COLOR_FORMAT)]));
        if let Some(error) = scopes.pop() {
            return Err(RenderError::Shader { message: error.to_string() });
        }
        Ok(GpuPipeline {
            program: program.clone(),
            single,
            multisampled,
            samples: options.samples,
            float_image: options.float_image,
            bind_group_layout,
            uniform_sizes,
            window_binding,
            attributes,
        })
    }

    /// Draws several scenes with one pipeline in one GPU submission and reads every image
    /// back: one wait instead of one per scene (about 0.4 ms each on lavapipe). The images are
    /// those drawn one by one give. The first scene that cannot be drawn fails
    /// the whole call.
    pub fn render_all(
        &self,
        pipeline: &GpuPipeline,
        inputs: &[RenderInput<'_>],
    ) -> Result<Vec<Frame>, RenderError> {
        let Some(first) = inputs.first() else { return Ok(Vec::new()) };
        if inputs.iter().any(|input| input.resolution != first.resolution) {
            // The shared targets have one size: one submission per size.
            let mut frames = Vec::with_capacity(inputs.len());
            for input in inputs {
                frames.extend(self.render_all(pipeline, std::slice::from_ref(input))?);
            }
            return Ok(frames);
        }
        let [width, height] = first.resolution;
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Resolution { width, height, max });
        }
        let mut packed = Vec::with_capacity(inputs.len());
        for input in inputs {
            super::check_mesh(input.mesh)?;
            packed.push(pack_uniforms(&pipeline.program, input.uniforms)?);
        }

        let mut cache = self.targets.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let key = (width, height, pipeline.samples, pipeline.float_image);
        if cache.as_ref().is_none_or(|targets| targets.key != key) {
            *cache = Some(Targets::new(&self.device, key, self.float_format));
        }
        let targets = cache.as_mut().expect("created above");
        targets.reserve(&self.device, inputs.len());
        let targets = &*targets;

        // A nonce per scene, so that a readback buffer still holding an earlier render's image
        // (a clear or a copy that did not happen) is an error, never a frame.
        let first_scene = self.scenes_drawn.fetch_add(inputs.len() as u32, Ordering::Relaxed);
        let nonces: Vec<u16> =
            (0..inputs.len() as u32).map(|slot| nonce(first_scene.wrapping_add(slot))).collect();
        let copy = !self.lose_copies.swap(false, Ordering::Relaxed);

        let scopes = ErrorScopes::push(&self.device);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frames") });
        for (slot, (input, uniforms)) in inputs.iter().zip(&packed).enumerate() {
            let scene = Scene { slot, nonce: nonces[slot], copy };
            self.record(&mut encoder, pipeline, targets, scene, input, uniforms);
        }
        self.queue.submit([encoder.finish()]);
        let (sender, receiver) = mpsc::channel();
        let mut n_maps = 0;
        for slot in 0..inputs.len() {
            for buffer in targets.buffers(slot) {
                let sender = sender.clone();
                buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| {
                    let _ = sender.send(result);
                });
                n_maps += 1;
            }
        }
        // The first failure empties the cache: its buffers may still be mapped.
        let fail = |cache: &mut Option<Targets>, error: RenderError| {
            *cache = None;
            Err(error)
        };
        if let Some(error) = scopes.pop() {
            return fail(&mut cache, RenderError::Gpu { message: error.to_string() });
        }
        // The limit is per draw, as if each scene were drawn on its own.
        let timeout = RENDER_TIMEOUT * inputs.len() as u32;
        match self
            .device
            .poll(wgpu::PollType::Wait { submission_index: None, timeout: Some(timeout) })
        {
            Ok(_) => {}
            Err(wgpu::PollError::Timeout) => {
                return fail(&mut cache, RenderError::Timeout { seconds: timeout.as_secs() });
            }
            Err(error) => return fail(&mut cache, RenderError::Gpu { message: error.to_string() }),
        }
        for _ in 0..n_maps {
            let message = match receiver.try_recv() {
                Ok(Ok(())) => continue,
                Ok(Err(error)) => format!("reading the image back failed: {error}"),
                Err(_) => "the image was not read back".to_owned(),
            };
            return fail(&mut cache, RenderError::Gpu { message });
        }
        let uncaptured: Vec<String> =
            std::mem::take(&mut *self.uncaptured.lock().unwrap_or_else(|e| e.into_inner()));
        if !uncaptured.is_empty() {
            return fail(&mut cache, RenderError::Gpu { message: uncaptured.join("; ") });
        }

        let targets = cache.as_ref().expect("still cached");
        match self.read_frames(targets, packed, &nonces, width, height) {
            Ok(frames) => Ok(frames),
            // A buffer read later than the one that failed is still mapped.
            Err(error) => fail(&mut cache, error),
        }
    }

    /// Every scene's images from its mapped readback buffers, each checked for its nonce.
    fn read_frames(
        &self,
        targets: &Targets,
        packed: Vec<super::UniformBuffers>,
        nonces: &[u16],
        width: u32,
        height: u32,
    ) -> Result<Vec<Frame>, RenderError> {
        let mut frames = Vec::with_capacity(packed.len());
        for (slot, (uniforms, &nonce)) in packed.into_iter().zip(nonces).enumerate() {
            let (coverage, non_finite, bounds) =
                targets.coverage.read_coverage(slot, width, height, nonce)?;
            let rgba8 = targets.color.read_rows(slot, width, height)?;
            let color = match &targets.float {
                Some(float) => {
                    let rows = float.read_rows(slot, width, height)?;
                    self.float_pixels(&rows)
                }
                None => Vec::new(),
            };
            frames.push(Frame {
                width,
                height,
                rgba8,
                color,
                coverage,
                non_finite,
                bounds,
                unset_uniforms: uniforms.unset,
                initialized_uniforms: uniforms.initialized,
                unused_values: uniforms.unused,
            });
        }
        Ok(frames)
    }

    /// Test hook: the next render draws but does not copy its images into the readback
    /// buffers, as a driver that lost the copies would, so that a test can check that stale
    /// buffers are an error and never a frame.
    #[doc(hidden)]
    pub fn lose_next_copies(&self) {
        self.lose_copies.store(true, Ordering::Relaxed);
    }

    /// The float image's bytes as RGBA values.
    fn float_pixels(&self, rows: &[u8]) -> Vec<[f32; 4]> {
        if self.float_format == FLOAT_FORMAT {
            let (channels, _) = rows.as_chunks::<4>();
            let (pixels, _) = channels.as_chunks::<4>();
            pixels.iter().map(|pixel| pixel.map(f32::from_le_bytes)).collect()
        } else {
            let (channels, _) = rows.as_chunks::<2>();
            let (pixels, _) = channels.as_chunks::<4>();
            pixels
                .iter()
                .map(|pixel| pixel.map(|half| half_to_f32(u16::from_le_bytes(half))))
                .collect()
        }
    }

    /// Records one scene: its uniforms and mesh buffers, the draw (twice with MSAA), and the
    /// copies of the images into its slot's readback buffers. The targets are shared by every
    /// scene of a submission: each scene's copies come before the next scene's clear.
    fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pipeline: &GpuPipeline,
        targets: &Targets,
        scene: Scene,
        input: &RenderInput<'_>,
        uniforms: &super::UniformBuffers,
    ) {
        let [width, height] = input.resolution;
        let uniform_buffers: Vec<(u32, wgpu::Buffer)> = pipeline
            .uniform_sizes
            .iter()
            .map(|&(binding, size)| {
                let mut bytes = if pipeline.window_binding == Some(binding) {
                    (height as f32).to_le_bytes().to_vec()
                } else {
                    uniforms
                        .buffers
                        .iter()
                        .find(|(other, _)| *other == binding)
                        .map_or_else(Vec::new, |(_, bytes)| bytes.clone())
                };
                bytes.resize((size as usize).max(bytes.len()), 0);
                let buffer = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("uniform block"),
                    contents: &bytes,
                    usage: wgpu::BufferUsages::UNIFORM,
                });
                (binding, buffer)
            })
            .collect();
        let bind_entries: Vec<wgpu::BindGroupEntry> = uniform_buffers
            .iter()
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding: *binding,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("uniforms"),
            layout: &pipeline.bind_group_layout,
            entries: &bind_entries,
        });
        let mesh = input.mesh;
        let draw = if mesh.triangles.is_empty() || mesh.positions.is_empty() {
            None
        } else {
            let vertices = (!pipeline.attributes.is_empty()).then(|| {
                self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("vertices"),
                    contents: &vertex_bytes(&pipeline.attributes, mesh.positions, mesh.normals),
                    usage: wgpu::BufferUsages::VERTEX,
                })
            });
            // GL's provoking vertex (the one a `flat` varying comes from) is a triangle's last;
            // Vulkan's is its first. Each triangle goes to the GPU rotated, last vertex first:
            // the same triangle, the same winding, GL's flat colour.
            let index_bytes: Vec<u8> = mesh
                .triangles
                .iter()
                .flat_map(|&[a, b, c]| [c, a, b])
                .flat_map(|index| index.to_le_bytes())
                .collect();
            let indices = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("indices"),
                contents: &index_bytes,
                usage: wgpu::BufferUsages::INDEX,
            });
            Some((vertices, indices, mesh.triangles.len() as u32 * 3))
        };

        let background = input.background.map(f64::from);
        let clear =
            wgpu::Color { r: background[0], g: background[1], b: background[2], a: background[3] };
        let attachment = |view, resolve_target, color| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(color),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let depth_attachment = |view| {
            Some(wgpu::RenderPassDepthStencilAttachment {
                view,
                // GL's glClearDepth(1.0); the depth image itself is never read back.
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            })
        };
        let draw_with = |pass: &mut wgpu::RenderPass<'_>,
                         render_pipeline: &wgpu::RenderPipeline| {
            if let Some((vertices, indices, n_indices)) = &draw {
                pass.set_pipeline(render_pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                if let Some(vertices) = vertices {
                    pass.set_vertex_buffer(0, vertices.slice(..));
                }
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..*n_indices, 0, 0..1);
            }
        };
        {
            // The same order as the pipeline's targets: the optional float image last.
            let [low, high] = scene.nonce.to_le_bytes();
            let coverage_clear = wgpu::Color {
                r: 0.0,
                g: 0.0,
                b: f64::from(low) / 255.0,
                a: f64::from(high) / 255.0,
            };
            let mut color_attachments = vec![
                attachment(&targets.color.view, None, clear),
                attachment(&targets.coverage.view, None, coverage_clear),
            ];
            if let Some(float) = &targets.float {
                color_attachments.push(attachment(&float.view, None, clear));
            }
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("single sample"),
                color_attachments: &color_attachments,
                depth_stencil_attachment: depth_attachment(&targets.depth_view),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            draw_with(&mut pass, &pipeline.single);
        }
        if let (Some(multisampled), Some((color_view, depth_view))) =
            (&pipeline.multisampled, &targets.multisampled)
        {
            // The MSAA draw resolves into the same 8-bit texture, replacing the single-sample
            // colour the first pass left there; float colour and coverage stay single-sample.
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("multisampled"),
                color_attachments: &[attachment(color_view, Some(&targets.color.view), clear)],
                depth_stencil_attachment: depth_attachment(depth_view),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            draw_with(&mut pass, multisampled);
        }
        for readback in targets.readbacks().filter(|_| scene.copy) {
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: &readback.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &readback.buffers[scene.slot],
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(readback.padded_row),
                        rows_per_image: Some(height),
                    },
                },
                wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            );
        }
    }
}

/// One scene of a render: its readback slot, the nonce its coverage image carries, and whether
/// its images are copied back ([`GpuRenderer::lose_next_copies`]).
#[derive(Debug, Clone, Copy)]
struct Scene {
    slot: usize,
    nonce: u16,
    copy: bool,
}

/// The nonce of the `scene`th scene drawn: never 0, the content of a fresh readback buffer
/// (wgpu zeroes it), and the same again only after 65,535 scenes, far more than a buffer
/// waits between two uses.
fn nonce(scene: u32) -> u16 {
    (scene % u32::from(u16::MAX)) as u16 + 1
}

/// A mesh the renderer can draw: one normal per position, indices in range.
/// A student program ready to draw, for any number of scenes.
pub struct GpuPipeline {
    program: Program,
    single: wgpu::RenderPipeline,
    multisampled: Option<wgpu::RenderPipeline>,
    samples: u32,
    float_image: bool,
    bind_group_layout: wgpu::BindGroupLayout,
    /// Binding and size in bytes of each uniform buffer.
    uniform_sizes: Vec<(u32, u32)>,
    /// The binding of the window's height (`render::window`), where the fragment stage reads
    /// `gl_FragCoord`.
    window_binding: Option<u32>,
    attributes: Vec<AttributeBinding>,
}

impl std::fmt::Debug for GpuPipeline {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("GpuPipeline")
            .field("samples", &self.samples)
            .field("attributes", &self.attributes)
            .finish_non_exhaustive()
    }
}

impl GpuPipeline {
    /// The program it draws.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Every attribute of the vertex shader and what feeds it.
    pub fn attributes(&self) -> &[AttributeBinding] {
        &self.attributes
    }

    /// Samples per pixel of the 8-bit image.
    pub fn samples(&self) -> u32 {
        self.samples
    }
}

/// The vertex format of an attribute, matching its declared type (`vec3` reads `Float32x3`).
fn vertex_format(attribute: &AttributeBinding) -> wgpu::VertexFormat {
    use wgpu::VertexFormat as F;
    match (attribute.scalar, attribute.components) {
        (AttributeScalar::Float, 1) => F::Float32,
        (AttributeScalar::Float, 2) => F::Float32x2,
        (AttributeScalar::Float, 3) => F::Float32x3,
        (AttributeScalar::Float, _) => F::Float32x4,
        (AttributeScalar::Sint, 1) => F::Sint32,
        (AttributeScalar::Sint, 2) => F::Sint32x2,
        (AttributeScalar::Sint, 3) => F::Sint32x3,
        (AttributeScalar::Sint, _) => F::Sint32x4,
        (AttributeScalar::Uint, 1) => F::Uint32,
        (AttributeScalar::Uint, 2) => F::Uint32x2,
        (AttributeScalar::Uint, 3) => F::Uint32x3,
        (AttributeScalar::Uint, _) => F::Uint32x4,
    }
}

/// The interleaved vertex data: per vertex, each attribute's components in location order,
/// from [`attributes::attribute_value`].
fn vertex_bytes(
    attributes: &[AttributeBinding],
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
) -> Vec<u8> {
    let stride: u32 = attributes.iter().map(|attribute| 4 * attribute.components).sum();
    let mut bytes = Vec::with_capacity(stride as usize * positions.len());
    for (&position, &normal) in positions.iter().zip(normals) {
        for attribute in attributes {
            let value = attributes::attribute_value(attribute.source, position, normal);
            for &component in &value[..attribute.components as usize] {
                let word = match attribute.scalar {
                    AttributeScalar::Sint => (component as i32).to_le_bytes(),
                    AttributeScalar::Uint => (component.max(0.0) as u32).to_le_bytes(),
                    AttributeScalar::Float => component.to_le_bytes(),
                };
                bytes.extend_from_slice(&word);
            }
        }
    }
    bytes
}

/// The coverage mask, the non-finite mask and the bounds of the coverage.
type CoverageImages = (Vec<bool>, Vec<bool>, Option<super::Bounds>);

/// One image read back: the texture drawn into and, per scene of a submission, a buffer it is
/// copied into.
struct Readback {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    label: &'static str,
    bytes_per_pixel: u32,
    padded_row: u32,
    height: u32,
    buffers: Vec<wgpu::Buffer>,
}

impl Readback {
    fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
        label: &'static str,
    ) -> Readback {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let bytes_per_pixel = format.block_copy_size(None).expect("a colour format");
        // A texture-to-buffer copy writes each row at a multiple of 256 bytes
        // (COPY_BYTES_PER_ROW_ALIGNMENT): a 500-pixel RGBA8 row is 2000 bytes but takes 2048
        // in the buffer, so rows are unpadded in `read_rows`.
        let padded_row =
            (width * bytes_per_pixel).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        Readback { texture, view, label, bytes_per_pixel, padded_row, height, buffers: Vec::new() }
    }

    /// At least `slots` buffers.
    fn reserve(&mut self, device: &wgpu::Device, slots: usize) {
        while self.buffers.len() < slots {
            self.buffers.push(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: u64::from(self.padded_row) * u64::from(self.height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            }));
        }
    }

    /// Slot `slot`'s mapped image, rows tightly packed, row 0 at the top; unmaps the buffer.
    fn read_rows(&self, slot: usize, width: u32, height: u32) -> Result<Vec<u8>, RenderError> {
        let buffer = &self.buffers[slot];
        let row = (width * self.bytes_per_pixel) as usize;
        let mut bytes = Vec::with_capacity(row * height as usize);
        {
            let view = buffer.slice(..).get_mapped_range().map_err(|error| RenderError::Gpu {
                message: format!("reading the image back failed: {error}"),
            })?;
            for padded in view.chunks_exact(self.padded_row as usize) {
                bytes.extend_from_slice(&padded[..row]);
            }
        }
        buffer.unmap();
        Ok(bytes)
    }

    /// Slot `slot`'s mapped coverage image (red: drawn, green: non-finite) as the two masks and
    /// the drawn pixels' bounds; unmaps the buffer. An error unless every pixel's blue and
    /// alpha hold `nonce`: else the image is not this render's, or not all of it (a clear or a
    /// copy that did not happen), and its coverage would be another render's.
    fn read_coverage(
        &self,
        slot: usize,
        width: u32,
        height: u32,
        nonce: u16,
    ) -> Result<CoverageImages, RenderError> {
        let buffer = &self.buffers[slot];
        let n_pixels = width as usize * height as usize;
        let (mut coverage, mut non_finite) = (vec![false; n_pixels], vec![false; n_pixels]);
        let nonce = nonce.to_le_bytes();
        let mut n_foreign = 0usize;
        {
            let view = buffer.slice(..).get_mapped_range().map_err(|error| RenderError::Gpu {
                message: format!("reading the image back failed: {error}"),
            })?;
            let rows = view.chunks_exact(self.padded_row as usize).take(height as usize);
            let masks = coverage
                .chunks_exact_mut(width as usize)
                .zip(non_finite.chunks_exact_mut(width as usize));
            for (padded, (drawn, flagged)) in rows.zip(masks) {
                let (pixels, _) = padded[..4 * width as usize].as_chunks::<4>();
                for ((pixel, drawn), flagged) in
                    pixels.iter().zip(drawn.iter_mut()).zip(flagged.iter_mut())
                {
                    *drawn = pixel[0] >= 128;
                    *flagged = pixel[1] >= 128;
                    n_foreign += usize::from(pixel[2..] != nonce);
                }
            }
        }
        buffer.unmap();
        if n_foreign > 0 {
            return Err(RenderError::Gpu {
                message: format!(
                    "{n_foreign} of the {n_pixels} pixels read back are not this render's \
                     (a clear or a copy the driver did not do); no image is used"
                ),
            });
        }
        let bounds = super::Bounds::of(&coverage, width);
        Ok((coverage, non_finite, bounds))
    }
}

/// Render targets for one resolution and sample count, kept between renders (a batch renders
/// every scene at the same size), and readback buffers for as many scenes as one submission
/// has drawn so far.
struct Targets {
    /// Width, height, samples, and whether there is a float image.
    key: (u32, u32, u32, bool),
    color: Readback,
    float: Option<Readback>,
    coverage: Readback,
    depth_view: wgpu::TextureView,
    /// The MSAA colour and depth views, when the pipeline asks for MSAA.
    multisampled: Option<(wgpu::TextureView, wgpu::TextureView)>,
}

impl Targets {
    fn new(
        device: &wgpu::Device,
        key: (u32, u32, u32, bool),
        float_format: wgpu::TextureFormat,
    ) -> Targets {
        let (width, height, samples, float_image) = key;
        let attachment = |format, sample_count, label| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        Targets {
            key,
            color: Readback::new(device, width, height, COLOR_FORMAT, "color"),
            float: float_image
                .then(|| Readback::new(device, width, height, float_format, "float color")),
            coverage: Readback::new(device, width, height, COVERAGE_FORMAT, "coverage"),
            depth_view: attachment(DEPTH_FORMAT, 1, "depth"),
            multisampled: (samples > 1).then(|| {
                (
                    attachment(COLOR_FORMAT, samples, "msaa color"),
                    attachment(DEPTH_FORMAT, samples, "msaa depth"),
                )
            }),
        }
    }

    /// Readback buffers for at least `slots` scenes.
    fn reserve(&mut self, device: &wgpu::Device, slots: usize) {
        self.color.reserve(device, slots);
        if let Some(float) = &mut self.float {
            float.reserve(device, slots);
        }
        self.coverage.reserve(device, slots);
    }

    /// The images to read back: 8-bit colour, float colour if any, coverage.
    fn readbacks(&self) -> impl Iterator<Item = &Readback> {
        [Some(&self.color), self.float.as_ref(), Some(&self.coverage)].into_iter().flatten()
    }

    /// Slot `slot`'s buffers, in the order of [`Targets::readbacks`].
    fn buffers(&self, slot: usize) -> impl Iterator<Item = &wgpu::Buffer> {
        self.readbacks().map(move |readback| &readback.buffers[slot])
    }
}

/// Error scopes for every filter, so that a refused shader or a failed draw is returned as a
/// value instead of reaching the uncaptured-error handler. Scopes are per thread: they are
/// pushed and popped by the same call.
struct ErrorScopes(Vec<wgpu::ErrorScopeGuard>);

impl ErrorScopes {
    fn push(device: &wgpu::Device) -> ErrorScopes {
        ErrorScopes(
            [
                wgpu::ErrorFilter::OutOfMemory,
                wgpu::ErrorFilter::Internal,
                wgpu::ErrorFilter::Validation,
            ]
            .into_iter()
            .map(|filter| device.push_error_scope(filter))
            .collect(),
        )
    }

    /// Pops the scopes, innermost first (as wgpu requires), and returns the first error.
    fn pop(mut self) -> Option<wgpu::Error> {
        let mut first = None;
        while let Some(guard) = self.0.pop() {
            let error = pollster::block_on(guard.pop());
            first = first.or(error);
        }
        first
    }
}

/// An IEEE 754 half float as f32 (exact: every half is an f32), NaN and Inf included.
fn half_to_f32(half: u16) -> f32 {
    let sign = if half & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exponent = i32::from((half >> 10) & 0x1f);
    let mantissa = f32::from(half & 0x3ff);
    match exponent {
        0 => sign * mantissa * 2f32.powi(-24),
        31 if mantissa == 0.0 => sign * f32::INFINITY,
        31 => f32::NAN,
        _ => sign * (1.0 + mantissa / 1024.0) * 2f32.powi(exponent - 15),
    }
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    let backend = match info.backend {
        wgpu::Backend::Vulkan => "Vulkan",
        wgpu::Backend::Gl => "GL",
        wgpu::Backend::Metal => "Metal",
        wgpu::Backend::Dx12 => "DX12",
        other => other.to_str(),
    };
    let mut description = format!("{} via {backend}", info.name);
    let driver: Vec<&str> = [info.driver.as_str(), info.driver_info.as_str()]
        .into_iter()
        .filter(|part| !part.is_empty())
        .collect();
    if !driver.is_empty() {
        description.push_str(&format!(" (driver {})", driver.join(", ")));
    }
    description
}

fn backend_names(backends: wgpu::Backends) -> String {
    let mut names = Vec::new();
    if backends.contains(wgpu::Backends::VULKAN) {
        names.push("Vulkan");
    }
    if backends.contains(wgpu::Backends::GL) {
        names.push("GL");
    }
    if names.is_empty() { format!("{backends:?}") } else { names.join("+") }
}
