//! Rendering a student's program as the course's OpenGL program would show it: the one
//! [`Frame`] type, the scene's input ([`RenderInput`]), the [`Renderer`] and [`Pipeline`] that
//! every caller draws with (the seam between backends: which one runs is known only here), and
//! the backend-independent half of the GL contract: which mesh data feeds which attribute
//! ([`attribute_source`], `attributes`), how uniform values set by name become std140 bytes
//! ([`pack_uniforms`]) and fit the declarations ([`fit_uniforms`]), and the coverage output
//! added to the fragment stage (`coverage`). `gpu` draws with wgpu.
//!
//! The GL contract (DESIGN.md) as this module keeps it:
//! - attributes are bound by name: positions as `vec4(x, y, z, 1)`, normals as `vec4(x, y, z,
//!   0)`, and a shader that declares fewer components gets the first ones; any other attribute
//!   is fed GL's default and listed by [`Pipeline::unbound_attributes`];
//! - uniforms are set by name, in both stages at once (GL uniforms belong to the program); one
//!   the scene does not set is zero, or its GLSL initializer as GL has it (either stage's: GL
//!   links the two declarations into one uniform), and is listed in
//!   [`Frame::unset_uniforms`]; a scene value no stage declares is listed in
//!   [`Frame::unused_values`];
//! - clip-space z in [-1, 1] (the rewrite in `glsl::adapt` remaps it for wgpu), y up, no face
//!   culling, depth test LESS, the scene's clear color, an 8-bit UNORM target without sRGB
//!   encoding, 500 x 500 unless the scene says otherwise;
//! - image row 0 is the top row; colors are linear; `gl_FragCoord` has GL's origin, the
//!   bottom left, so row 0's fragments have y = height - 0.5 (`window`).
//!
//! Tests: `tests/render.rs` (packing and attribute names without a GPU; the rest on one).

mod attributes;
#[cfg(feature = "gpu")]
mod coverage;
mod cpu;
#[cfg(feature = "gpu")]
mod gpu;
/// A build without the `gpu` feature: the GPU backend's types, none of which can be made.
#[cfg(not(feature = "gpu"))]
#[path = "no_gpu.rs"]
mod gpu;
mod quad;
#[cfg(feature = "gpu")]
mod spill;
#[cfg(feature = "gpu")]
mod window;

use std::collections::BTreeMap;

use crate::glsl::{CompiledStage, Program, Uniform};

pub use attributes::{AttributeBinding, AttributeScalar, attribute_value};

/// The resolution of a scene that does not set one, as the course's program opens its window.
pub use crate::scene::DEFAULT_RESOLUTION;

/// What is wrong when a program cannot be rendered. A student's program that renders wrongly is
/// a [`Frame`], not an error; these are the cases where there is no frame to judge.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No wgpu adapter on this machine: nothing can render.
    #[error(
        "no GPU adapter for wgpu ({tried}): install Debian's `mesa-vulkan-drivers` (lavapipe, \
         Vulkan on the CPU) or `libegl-mesa0 libgl1-mesa-dri` (llvmpipe through EGL)"
    )]
    NoAdapter {
        /// What was tried and what each try said.
        tried: String,
    },
    /// This shadegrade was built without the GPU backend (`--no-default-features`).
    #[error(
        "this shadegrade was built without the GPU backend (cargo's `gpu` feature): use \
         --backend cpu or auto, or a build with the default features"
    )]
    NoGpuBackend,
    /// An adapter was found but it gave no device.
    #[error("the GPU adapter {adapter} gave no device: {message}")]
    Device { adapter: String, message: String },
    /// The program has a compile or link error, so there is nothing to run.
    #[error("the shaders did not compile and link, so they cannot be rendered")]
    NotLinked,
    /// wgpu refused the compiled shaders or the pipeline built from them.
    #[error("the GPU refused the shaders: {message}")]
    Shader { message: String },
    /// An attribute of a type no vertex buffer can feed (a matrix, a double).
    #[error(
        "attribute `{name}` has type `{glsl_type}`, which shadegrade cannot feed from the model"
    )]
    UnsupportedAttribute { name: String, glsl_type: String },
    /// A scene value has the wrong number of components for the uniform's type.
    #[error(
        "uniform `{name}` is `{glsl_type}`, which takes {expected} numbers, but the scene gives {given}"
    )]
    UniformLength { name: String, glsl_type: String, expected: usize, given: usize },
    /// The mesh is inconsistent (an index past the last vertex, a normal count that differs).
    #[error("the mesh cannot be drawn: {0}")]
    Mesh(String),
    /// A resolution of zero or above what the adapter can render.
    #[error("cannot render {width} x {height}: each side must be 1 to {max} pixels")]
    Resolution { width: u32, height: u32, max: u32 },
    /// A sample count other than 1 or 4 (what every wgpu adapter supports), or other than 1 on
    /// the CPU backend.
    #[error("{0} samples per pixel: shadegrade renders with 1 or 4, and the CPU backend with 1")]
    Samples(u32),
    /// The CPU backend does not model a construct of the shader (a texture, a derivative).
    #[error("the CPU backend cannot run the {stage} shader: {error}")]
    Unsupported { stage: crate::intake::Stage, error: crate::exec::ExecError },
    /// A shader invocation spent the CPU backend's operation budget: a loop that does not end.
    #[error(
        "the {stage} shader did not finish within {budget} operations on the CPU backend (a loop \
         that does not end?)"
    )]
    Budget { stage: crate::intake::Stage, budget: u64, span: crate::exec::Span },
    /// A uniform buffer larger than [`MAX_UNIFORM_BUFFER`]: the CPU backend refuses it as
    /// lavapipe refuses the GPU backend's bind group.
    #[error(
        "the shaders' uniforms take {size} bytes, more than the {max} a uniform buffer may hold \
         (lavapipe's limit; the course's OpenGL allows less in loose uniforms)"
    )]
    UniformBuffer { size: usize, max: usize },
    /// The GPU reported an error while drawing or reading back.
    #[error("the GPU failed while rendering: {message}")]
    Gpu { message: String },
    /// The GPU did not finish in time (a shader that loops for very long).
    #[error("the GPU did not finish rendering within {seconds} s")]
    Timeout { seconds: u64 },
}

/// Where an attribute's data comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AttributeSource {
    /// The vertex position, `(x, y, z, 1)`.
    Position,
    /// The vertex normal, `(x, y, z, 0)`.
    Normal,
    /// An attribute the course program does not feed: GL's default current value
    /// `(0, 0, 0, 1)`.
    Unfed,
}

/// The data an attribute gets from its name, as the course programs name them: `aPosition`,
/// `vPosition`, `position`, `aPos`, `gl_Vertex` or any name containing `pos` are positions;
/// `aNormal`, `gl_Normal` or any name containing `norm` are normals; then a name containing
/// `vert` (`aVertex`) is a position (checked after `norm`, so `vertexNormal` is a normal).
/// Anything else gets GL's default `(0, 0, 0, 1)`, except that when a shader leaves exactly one
/// float attribute unmatched and has no position (or no normal), that one gets it (a normal
/// named `N`); the pipeline applies that rule, since it needs all the attributes.
pub fn attribute_source(name: &str) -> AttributeSource {
    match name {
        "aPosition" | "vPosition" | "position" | "aPos" | "gl_Vertex" => {
            return AttributeSource::Position;
        }
        "aNormal" | "gl_Normal" => return AttributeSource::Normal,
        _ => {}
    }
    let lower = name.to_ascii_lowercase();
    if lower.contains("pos") {
        AttributeSource::Position
    } else if lower.contains("norm") {
        AttributeSource::Normal
    } else if lower.contains("vert") {
        AttributeSource::Position
    } else {
        AttributeSource::Unfed
    }
}

/// How a program is turned into a pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineOptions {
    /// Samples per pixel for the 8-bit image: 1, or 4 for 4x MSAA (see [`Frame`] for what is
    /// antialiased and what is not).
    pub samples: u32,
    /// Attribute name -> source, overriding [`attribute_source`] (a rubric's mapping).
    pub attributes: BTreeMap<String, AttributeSource>,
    /// Render and read back the unclamped float image ([`Frame::color`]). Grading leaves it
    /// out: it needs only [`Frame::non_finite`], which comes with the coverage at a sixteenth
    /// of the bytes (a 500 x 500 float image is 4 MB to clear, store, copy and convert).
    pub float_image: bool,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions { samples: 1, attributes: BTreeMap::new(), float_image: true }
    }
}

/// A mesh to draw, borrowed: one normal per position, triangles of 0-based indices.
#[derive(Debug, Clone, Copy)]
pub struct MeshRef<'a> {
    pub positions: &'a [[f32; 3]],
    pub normals: &'a [[f32; 3]],
    pub triangles: &'a [[u32; 3]],
}

impl<'a> From<&'a crate::model::Mesh> for MeshRef<'a> {
    fn from(mesh: &'a crate::model::Mesh) -> Self {
        MeshRef { positions: &mesh.positions, normals: &mesh.normals, triangles: &mesh.triangles }
    }
}

/// One scene for one program.
#[derive(Debug, Clone, Copy)]
pub struct RenderInput<'a> {
    pub mesh: MeshRef<'a>,
    /// Uniform values by GLSL name: vec4 = 4 numbers, mat4 = 16 and mat3 = 9 column-major (as
    /// `glUniformMatrix4fv` takes them), float = 1, `float[3]` = 3, a struct its members' numbers
    /// in order; `int`, `uint` and `bool` uniforms take numbers too (`bool`: non-zero is true).
    pub uniforms: &'a BTreeMap<String, Vec<f32>>,
    /// Width and height in pixels ([`DEFAULT_RESOLUTION`] when the scene sets none).
    pub resolution: [u32; 2],
    /// The clear color (`glClearColor`), linear RGBA.
    pub background: [f32; 4],
}

/// One rendered image and what the scene left unset.
///
/// All three images are `width * height` pixels, row 0 at the top, tightly packed.
///
/// - `rgba8` is what GL's 8-bit window shows: the fragment colour clamped and quantized, with
///   4x MSAA when the pipeline asked for it (resolved by the GPU).
/// - `color` is the same colour before clamping and quantizing (NaN and Inf survive), one
///   sample per pixel at the pixel center, whatever the MSAA setting: a float target cannot be
///   resolved on every adapter, so with MSAA the program is drawn a second time without it.
///   Empty when the pipeline was made without [`PipelineOptions::float_image`].
/// - `coverage` says where the model is, independent of its colour: the fragment stage gets
///   one more output that writes 1 wherever a fragment survives the depth test and the
///   student's `discard` (one sample per pixel, from the same draw as `color`).
/// - `non_finite` marks the covered pixels whose unclamped RGB has a NaN or an infinity,
///   tested in the shader by that same output, so it is there with or without `color`.
/// - `bounds` is the smallest rectangle holding every covered pixel (`None`: nothing drawn).
///   Comparisons look only inside it: outside, both images are the background.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
    pub color: Vec<[f32; 4]>,
    pub coverage: Vec<bool>,
    pub non_finite: Vec<bool>,
    pub bounds: Option<Bounds>,
    /// Uniforms the shaders declare that the scene did not set (zero, or their initializer).
    pub unset_uniforms: Vec<String>,
    /// Those of `unset_uniforms` that took their GLSL initializer instead of zero.
    pub initialized_uniforms: Vec<String>,
    /// Scene values that no stage declares, ignored as GL ignores `glUniform` at location -1.
    pub unused_values: Vec<String>,
}

impl Frame {
    fn index(&self, x: u32, y: u32) -> usize {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) is outside {}x{}",
            self.width,
            self.height
        );
        (y * self.width + x) as usize
    }

    /// The 8-bit RGBA of pixel `(x, y)`, `y = 0` at the top.
    pub fn rgba8_at(&self, x: u32, y: u32) -> [u8; 4] {
        let index = self.index(x, y) * 4;
        self.rgba8[index..index + 4].try_into().expect("four bytes")
    }

    /// The unclamped colour of pixel `(x, y)`.
    pub fn color_at(&self, x: u32, y: u32) -> [f32; 4] {
        self.color[self.index(x, y)]
    }

    /// Is the model drawn at pixel `(x, y)`?
    pub fn covered(&self, x: u32, y: u32) -> bool {
        self.coverage[self.index(x, y)]
    }

    /// How many pixels the model covers.
    pub fn n_covered(&self) -> usize {
        self.coverage.iter().filter(|&&covered| covered).count()
    }
}

/// A rectangle of pixels: columns `x0..x1` and rows `y0..y1`, ends excluded, never empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bounds {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

/// Whether any of a run of mask values is set, as one branch-free pass (it vectorizes, where a
/// search that stops at the first `true` goes value by value).
fn any_set(run: &[bool]) -> bool {
    run.iter().fold(false, |any, &set| any | set)
}

/// The index of the first `true` in `row`, found 32 values at a time.
fn first_set(row: &[bool]) -> Option<usize> {
    let start = row.chunks(32).position(any_set)? * 32;
    row[start..].iter().position(|&set| set).map(|offset| start + offset)
}

/// The index of the last `true` in `row`, found 32 values at a time.
fn last_set(row: &[bool]) -> Option<usize> {
    let end = row.len() - row.rchunks(32).position(any_set)? * 32;
    row[..end].iter().rposition(|&set| set)
}

impl Bounds {
    /// The smallest rectangle holding every `true` of a `width`-wide mask.
    pub fn of(mask: &[bool], width: u32) -> Option<Bounds> {
        let width = width as usize;
        let mut bounds: Option<Bounds> = None;
        for (y, row) in mask.chunks_exact(width.max(1)).enumerate() {
            let (Some(first), Some(last)) = (first_set(row), last_set(row)) else {
                continue;
            };
            let (first, last, y) = (first as u32, last as u32 + 1, y as u32);
            bounds = Some(match bounds {
                None => Bounds { x0: first, y0: y, x1: last, y1: y + 1 },
                Some(b) => Bounds { x0: b.x0.min(first), y0: b.y0, x1: b.x1.max(last), y1: y + 1 },
            });
        }
        bounds
    }

    /// The smallest rectangle holding both (either may be missing).
    pub fn union(a: Option<Bounds>, b: Option<Bounds>) -> Option<Bounds> {
        match (a, b) {
            (Some(a), Some(b)) => Some(Bounds {
                x0: a.x0.min(b.x0),
                y0: a.y0.min(b.y0),
                x1: a.x1.max(b.x1),
                y1: a.y1.max(b.y1),
            }),
            (one, None) | (None, one) => one,
        }
    }

    /// The pixels in both (none when either is missing or they do not overlap).
    pub fn intersection(a: Option<Bounds>, b: Option<Bounds>) -> Option<Bounds> {
        let (a, b) = (a?, b?);
        let bounds = Bounds {
            x0: a.x0.max(b.x0),
            y0: a.y0.max(b.y0),
            x1: a.x1.min(b.x1),
            y1: a.y1.min(b.y1),
        };
        (bounds.x0 < bounds.x1 && bounds.y0 < bounds.y1).then_some(bounds)
    }

    /// Grown by `margin` pixels on every side, kept inside a `width` x `height` image.
    pub fn grown(self, margin: u32, width: u32, height: u32) -> Bounds {
        Bounds {
            x0: self.x0.saturating_sub(margin),
            y0: self.y0.saturating_sub(margin),
            x1: (self.x1 + margin).min(width),
            y1: (self.y1 + margin).min(height),
        }
    }

    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Whether every pixel of `inner` lies in these bounds.
    pub fn contains(self, inner: Bounds) -> bool {
        self.x0 <= inner.x0 && self.y0 <= inner.y0 && inner.x1 <= self.x1 && inner.y1 <= self.y1
    }

    /// For each row, the range of pixel indices it covers in a `width`-wide image.
    pub fn rows(self, width: u32) -> impl Iterator<Item = std::ops::Range<usize>> {
        let width = width as usize;
        (self.y0 as usize..self.y1 as usize)
            .map(move |y| y * width + self.x0 as usize..y * width + self.x1 as usize)
    }
}

/// The uniform buffers of a program, filled from a scene's values.
/// The most bytes a uniform buffer may hold on the CPU backend: 64 KiB, lavapipe's (and
/// llvmpipe's) `maxUniformBufferRange`, so that a program the GPU backend cannot bind there is
/// refused on both. Mesa's OpenGL allows 16 KiB of loose uniforms a stage
/// (`GL_MAX_VERTEX_UNIFORM_COMPONENTS`, 4096), which every course program stays far below.
pub const MAX_UNIFORM_BUFFER: usize = 65536;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct UniformBuffers {
    /// Binding -> bytes, for every uniform buffer either stage uses, in binding order.
    pub buffers: Vec<(u32, Vec<u8>)>,
    /// See [`Frame::unset_uniforms`].
    pub unset: Vec<String>,
    /// See [`Frame::initialized_uniforms`].
    pub initialized: Vec<String>,
    /// See [`Frame::unused_values`].
    pub unused: Vec<String>,
}

/// The size of every uniform buffer the program uses, by binding, with the stages that read
/// it (a student's named block can be read by both).
pub(crate) fn uniform_buffer_sizes(program: &Program) -> Vec<(u32, u32, bool, bool)> {
    let mut sizes: BTreeMap<u32, (u32, bool, bool)> = BTreeMap::new();
    for (stage, is_vertex) in [(&program.vertex, true), (&program.fragment, false)] {
        for &(binding, size) in &stage.buffer_sizes {
            let entry = sizes.entry(binding).or_insert((0, false, false));
            entry.0 = entry.0.max(size);
            if is_vertex {
                entry.1 = true;
            } else {
                entry.2 = true;
            }
        }
    }
    // Uniform buffer bindings are read in 16-byte units under std140; a buffer of a block whose
    // last member is a float must still be a multiple of 16 bytes long.
    sizes
        .into_iter()
        .map(|(binding, (size, vertex, fragment))| {
            (binding, size.next_multiple_of(16), vertex, fragment)
        })
        .collect()
}

/// One scalar of a uniform inside its buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Slot {
    offset: u32,
    kind: SlotKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum SlotKind {
    Float,
    Sint,
    Uint,
    /// A GLSL `bool`, which the rewrite stores as `uint` (naga puts no `bool` in a buffer).
    Bool,
}

/// The scalars of a value of type `ty` at `offset`, in the order a scene lists its numbers:
/// vectors component by component, matrices column by column (each column at naga's column
/// stride, 16 bytes for a std140 `mat3`), arrays element by element (at the array's stride,
/// 16 bytes for a std140 `float[3]`), structs member by member.
fn slots(
    module: &naga::Module,
    ty: naga::Handle<naga::Type>,
    offset: u32,
    is_bool: bool,
    out: &mut Vec<Slot>,
) {
    use naga::TypeInner;
    let kind_of = |scalar: naga::Scalar| match scalar.kind {
        _ if is_bool => SlotKind::Bool,
        naga::ScalarKind::Sint => SlotKind::Sint,
        naga::ScalarKind::Uint => SlotKind::Uint,
        naga::ScalarKind::Bool => SlotKind::Bool,
        _ => SlotKind::Float,
    };
    match &module.types[ty].inner {
        TypeInner::Scalar(scalar) => out.push(Slot { offset, kind: kind_of(*scalar) }),
        TypeInner::Vector { size, scalar } => {
            for component in 0..*size as u32 {
                out.push(Slot { offset: offset + 4 * component, kind: kind_of(*scalar) });
            }
        }
        TypeInner::Matrix { columns, rows, scalar } => {
            let size = module.types[ty].inner.size(module.to_ctx());
            let stride = size / *columns as u32;
            for column in 0..*columns as u32 {
                for row in 0..*rows as u32 {
                    out.push(Slot {
                        offset: offset + column * stride + 4 * row,
                        kind: kind_of(*scalar),
                    });
                }
            }
        }
        TypeInner::Array { base, size: naga::ArraySize::Constant(count), stride } => {
            for element in 0..count.get() {
                slots(module, *base, offset + element * stride, is_bool, out);
            }
        }
        TypeInner::Struct { members, .. } => {
            for member in members {
                slots(module, member.ty, offset + member.offset, false, out);
            }
        }
        _ => {}
    }
}

/// The scalars of one reflected uniform, found in its stage's naga module by binding and offset.
fn uniform_slots(stage: &CompiledStage, uniform: &Uniform) -> Vec<Slot> {
    let mut out = Vec::new();
    if let (Some((module, _)), Some(ty)) = (&stage.module, uniform_type(stage, uniform)) {
        let is_bool = uniform.glsl_type.starts_with("bool");
        slots(module, ty, uniform.offset, is_bool, &mut out);
    }
    out
}

/// One part of a declared uniform that a value can be set into: the uniform itself, or a
/// member of a struct uniform (`light.position`), or a member of an array of structs' first
/// element (`lights[0].position`), named as `glGetUniformLocation` names it.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformLeaf {
    pub name: String,
    /// The top-level uniform it is part of, and where its numbers start among that uniform's
    /// numbers (in the order [`RenderInput::uniforms`] lists them), and how many.
    pub uniform: String,
    pub start: usize,
    pub count: usize,
    /// The GLSL type of the part (`vec4`, `mat3`, `float`).
    pub glsl_type: String,
    pub is_matrix: bool,
    /// How many numbers the whole uniform takes.
    pub uniform_count: usize,
}

/// Every settable part of the program's uniforms, each uniform once (the vertex stage's first).
pub fn uniform_leaves(program: &Program) -> Vec<UniformLeaf> {
    let mut leaves: Vec<UniformLeaf> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for stage in [&program.vertex, &program.fragment] {
        let Some((module, _)) = &stage.module else { continue };
        for uniform in &stage.uniforms {
            if seen.contains(&uniform.name) {
                continue;
            }
            seen.push(uniform.name.clone());
            let Some(ty) = uniform_type(stage, uniform) else { continue };
            let total = uniform_slots(stage, uniform).len();
            let first = leaves.len();
            add_leaves(module, ty, &uniform.name, &uniform.glsl_type, 0, &mut leaves);
            for leaf in &mut leaves[first..] {
                leaf.uniform = uniform.name.clone();
                leaf.uniform_count = total;
            }
        }
    }
    leaves
}

fn add_leaves(
    module: &naga::Module,
    ty: naga::Handle<naga::Type>,
    name: &str,
    glsl_type: &str,
    start: usize,
    out: &mut Vec<UniformLeaf>,
) {
    use naga::TypeInner;
    let count = |ty| {
        let mut slots_found = Vec::new();
        slots(module, ty, 0, false, &mut slots_found);
        slots_found.len()
    };
    match &module.types[ty].inner {
        TypeInner::Struct { members, .. } => {
            let mut at = start;
            for member in members {
                let member_name = member.name.clone().unwrap_or_default();
                let member_type = crate::glsl::type_name(module, member.ty);
                add_leaves(
                    module,
                    member.ty,
                    &format!("{name}.{member_name}"),
                    &member_type,
                    at,
                    out,
                );
                at += count(member.ty);
            }
        }
        TypeInner::Array { base, size: naga::ArraySize::Constant(_), .. }
            if matches!(module.types[*base].inner, TypeInner::Struct { .. }) =>
        {
            let base_type = crate::glsl::type_name(module, *base);
            add_leaves(module, *base, &format!("{name}[0]"), &base_type, start, out);
        }
        inner => out.push(UniformLeaf {
            name: name.to_owned(),
            uniform: String::new(),
            start,
            count: count(ty),
            glsl_type: glsl_type.to_owned(),
            is_matrix: matches!(inner, TypeInner::Matrix { .. }),
            uniform_count: 0,
        }),
    }
}

/// The naga type of one reflected uniform (a member of its stage's uniform block).
fn uniform_type(stage: &CompiledStage, uniform: &Uniform) -> Option<naga::Handle<naga::Type>> {
    let (module, _) = stage.module.as_ref()?;
    for (_, global) in module.global_variables.iter() {
        if global.space != naga::AddressSpace::Uniform
            || global.binding.as_ref().map_or(0, |binding| binding.binding) != uniform.binding
        {
            continue;
        }
        let naga::TypeInner::Struct { members, .. } = &module.types[global.ty].inner else {
            continue;
        };
        if let Some(member) = members.iter().find(|member| member.offset == uniform.offset) {
            return Some(member.ty);
        }
    }
    None
}

/// A scene value cut to the size the shaders declare (see [`fit_uniforms`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Truncation {
    pub name: String,
    /// The type as the student declared it (`vec3`).
    pub glsl_type: String,
    /// Numbers the declaration takes, and numbers the scene gives.
    pub declared: usize,
    pub given: usize,
}

/// A scene's uniform values as a student's shaders take them: a uniform declared smaller than
/// the scene's value (`uniform vec3 light_position;` for a vec4) gets the first components, as
/// GL's `glUniform3fv` would; each cut is listed, in the order the stages declare them. A value
/// shorter than its declaration is left as it is (the renderer refuses it, naming both).
pub fn fit_uniforms(
    program: &Program,
    uniforms: &BTreeMap<String, Vec<f32>>,
) -> (BTreeMap<String, Vec<f32>>, Vec<Truncation>) {
    let mut fitted = uniforms.clone();
    let mut truncations = Vec::new();
    for stage in [&program.vertex, &program.fragment] {
        for uniform in &stage.uniforms {
            let declared = uniform_slots(stage, uniform).len();
            if let Some(values) = fitted.get_mut(&uniform.name)
                && declared < values.len()
            {
                truncations.push(Truncation {
                    name: uniform.name.clone(),
                    glsl_type: uniform.glsl_type.clone(),
                    declared,
                    given: values.len(),
                });
                values.truncate(declared);
            }
        }
    }
    (fitted, truncations)
}

/// The numbers of a uniform's GLSL initializer made of literals and constructors, as a scene
/// would give them for a value of `expected` numbers: `1.0`, `vec3(0.5)` (copies), `mat3(1.0)`
/// (a diagonal), `vec4(vec2(0.0, 1.0), 0.5, 1.0)` (the arguments in order), arrays
/// (`float[3](...)`, `vec2[](...)`), structs (`S(9, 33.3, vec4[2](...))`), and the stage's
/// object-like macros (`#define FLT_MAX 3.4e38`). `None` for anything else (a name, an
/// operator other than a sign): the uniform is then zero, and listed as unset.
fn initializer_values(
    text: &str,
    defines: &BTreeMap<String, String>,
    expected: usize,
) -> Option<Vec<f32>> {
    let mut parser = InitializerParser { tokens: Vec::new(), at: 0 };
    parser.tokenize(text, defines, 0)?;
    let values = parser.expression()?;
    (parser.at == parser.tokens.len() && values.len() == expected).then_some(values)
}

/// The object-like `#define`s of a stage's text, by name (the initializers' macros).
fn object_defines(text: &str) -> BTreeMap<String, String> {
    text.lines()
        .filter_map(|line| {
            let rest = line.trim_start().strip_prefix('#')?.trim_start().strip_prefix("define")?;
            let rest = rest.trim_start();
            let end =
                rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(rest.len());
            let (name, value) = rest.split_at(end);
            (!name.is_empty() && !value.starts_with('(')).then(|| {
                let value = value.split("//").next().unwrap_or("").trim();
                (name.to_owned(), value.to_owned())
            })
        })
        .collect()
}

/// A recursive-descent reader of initializer text (see [`initializer_values`]).
struct InitializerParser {
    tokens: Vec<String>,
    at: usize,
}

impl InitializerParser {
    /// Splits `text` into numbers, names and punctuation, with macros replaced by their text
    /// (up to a depth that stops a macro naming itself).
    fn tokenize(
        &mut self,
        text: &str,
        defines: &BTreeMap<String, String>,
        depth: usize,
    ) -> Option<()> {
        let bytes = text.as_bytes();
        let mut index = 0;
        while index < bytes.len() {
            let byte = bytes[index];
            if byte.is_ascii_whitespace() {
                index += 1;
            } else if byte.is_ascii_digit() || byte == b'.' {
                let start = index;
                while index < bytes.len()
                    && (bytes[index].is_ascii_alphanumeric()
                        || bytes[index] == b'.'
                        || ((bytes[index] == b'-' || bytes[index] == b'+')
                            && matches!(bytes[index - 1], b'e' | b'E')))
                {
                    index += 1;
                }
                self.tokens.push(text[start..index].to_owned());
            } else if byte.is_ascii_alphabetic() || byte == b'_' {
                let start = index;
                while index < bytes.len()
                    && (bytes[index].is_ascii_alphanumeric() || bytes[index] == b'_')
                {
                    index += 1;
                }
                let name = &text[start..index];
                match defines.get(name) {
                    Some(value) if depth < 8 => self.tokenize(value, defines, depth + 1)?,
                    Some(_) => return None,
                    None => self.tokens.push(name.to_owned()),
                }
            } else if b"()[],-+".contains(&byte) {
                self.tokens.push((byte as char).to_string());
                index += 1;
            } else {
                return None;
            }
        }
        Some(())
    }

    fn peek(&self) -> Option<&str> {
        self.tokens.get(self.at).map(String::as_str)
    }

    fn eat(&mut self, token: &str) -> bool {
        let found = self.peek() == Some(token);
        if found {
            self.at += 1;
        }
        found
    }

    /// One expression: a literal, a signed one, a parenthesised one or a constructor call.
    fn expression(&mut self) -> Option<Vec<f32>> {
        if self.eat("-") {
            return Some(self.expression()?.into_iter().map(|value| -value).collect());
        }
        if self.eat("+") {
            return self.expression();
        }
        if self.eat("(") {
            let values = self.expression()?;
            return self.eat(")").then_some(values);
        }
        let token = self.peek()?.to_owned();
        self.at += 1;
        match token.as_str() {
            "true" => return Some(vec![1.0]),
            "false" => return Some(vec![0.0]),
            _ => {}
        }
        if token.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
            let number = token.trim_end_matches(['f', 'F', 'u', 'U']);
            return Some(vec![number.parse::<f32>().ok()?]);
        }
        // A constructor: `TYPE(...)`, `TYPE[N](...)` or `TYPE[](...)`.
        let is_array = self.eat("[");
        if is_array {
            while !self.eat("]") {
                self.at += 1;
                if self.at > self.tokens.len() {
                    return None;
                }
            }
        }
        if !self.eat("(") {
            return None;
        }
        let mut arguments: Vec<f32> = Vec::new();
        if !self.eat(")") {
            loop {
                arguments.extend(self.expression()?);
                if self.eat(")") {
                    break;
                }
                if !self.eat(",") {
                    return None;
                }
            }
        }
        if is_array {
            return Some(arguments);
        }
        constructed(&token, arguments)
    }
}

/// What GLSL's constructor `name` makes of the flattened `arguments`: a vector or matrix from
/// one number (copies, a diagonal), a scalar conversion, or, for any other name (a struct, a
/// vector or matrix from several values), the values in order.
fn constructed(name: &str, arguments: Vec<f32>) -> Option<Vec<f32>> {
    let integer = name.starts_with('i') || name.starts_with('u');
    let convert = |value: f32| match name {
        _ if name.starts_with('b') => f32::from(u8::from(value != 0.0)),
        _ if integer => value.trunc(),
        _ => value,
    };
    let size = |text: &str| text.parse::<usize>().ok().filter(|size| (2..=4).contains(size));
    let vector = name
        .strip_prefix("vec")
        .or_else(|| name.strip_prefix("ivec"))
        .or_else(|| name.strip_prefix("uvec"))
        .or_else(|| name.strip_prefix("bvec"))
        .and_then(size);
    let matrix = name.strip_prefix("mat").and_then(|rest| match rest.split_once('x') {
        Some((columns, rows)) => Some((size(columns)?, size(rows)?)),
        None => size(rest).map(|size| (size, size)),
    });
    if let Some(count) = vector {
        return match arguments.len() {
            1 => Some(vec![convert(arguments[0]); count]),
            length if length >= count => {
                Some(arguments[..count].iter().copied().map(convert).collect())
            }
            _ => None,
        };
    }
    if let Some((columns, rows)) = matrix {
        return match arguments.len() {
            1 => Some(
                (0..columns * rows)
                    .map(|index| if index / rows == index % rows { arguments[0] } else { 0.0 })
                    .collect(),
            ),
            length if length == columns * rows => Some(arguments),
            _ => None,
        };
    }
    match name {
        "float" | "int" | "uint" | "bool" => Some(vec![convert(*arguments.first()?)]),
        _ => Some(arguments),
    }
}

/// GL's fixed-function matrices as a compatibility-profile shader sees them: the model-view and
/// projection matrices are identity until the program loads others, and the combined and
/// normal matrices are derived from them (`gl_NormalMatrix` is the inverse transpose of the
/// model-view's upper 3x3). Only what the program declares and the scene leaves out is added,
/// so nothing here shows up as an unset or unused value.
pub fn with_fixed_function_state(
    program: &Program,
    values: &BTreeMap<String, Vec<f32>>,
) -> BTreeMap<String, Vec<f32>> {
    use glam::{DMat3, DMat4};
    let declared = |name: &str| {
        [&program.vertex, &program.fragment]
            .iter()
            .any(|stage| stage.uniforms.iter().any(|uniform| uniform.name == name))
    };
    let matrix = |name: &str| {
        values.get(name).filter(|numbers| numbers.len() == 16).map_or(DMat4::IDENTITY, |numbers| {
            DMat4::from_cols_array(&std::array::from_fn(|i| f64::from(numbers[i])))
        })
    };
    let model_view = matrix("gl_ModelViewMatrix");
    let projection = matrix("gl_ProjectionMatrix");
    let derived = [
        ("gl_ModelViewMatrix", model_view.to_cols_array().to_vec()),
        ("gl_ProjectionMatrix", projection.to_cols_array().to_vec()),
        ("gl_ModelViewProjectionMatrix", (projection * model_view).to_cols_array().to_vec()),
        (
            "gl_NormalMatrix",
            DMat3::from_mat4(model_view).inverse().transpose().to_cols_array().to_vec(),
        ),
    ];
    let mut values = values.clone();
    for (name, numbers) in derived {
        if declared(name) && !values.contains_key(name) {
            values
                .insert(name.to_owned(), numbers.into_iter().map(|number| number as f32).collect());
        }
    }
    values
}

/// Fills the program's uniform buffers from a scene's values by GLSL name. A name declared in
/// both stages is written to both. Values of the wrong length are an error naming the uniform.
/// Compatibility matrices the scene leaves out take GL's values ([`with_fixed_function_state`]).
pub fn pack_uniforms(
    program: &Program,
    values: &BTreeMap<String, Vec<f32>>,
) -> Result<UniformBuffers, RenderError> {
    let values = &with_fixed_function_state(program, values);
    let mut packed = UniformBuffers::default();
    let mut buffers: BTreeMap<u32, Vec<u8>> = uniform_buffer_sizes(program)
        .into_iter()
        .map(|(binding, size, _, _)| (binding, vec![0u8; size as usize]))
        .collect();
    let mut declared: Vec<&str> = Vec::new();
    for stage in [&program.vertex, &program.fragment] {
        for uniform in &stage.uniforms {
            let slots = uniform_slots(stage, uniform);
            let first_time = !declared.contains(&uniform.name.as_str());
            if first_time {
                declared.push(&uniform.name);
            }
            let numbers = match values.get(&uniform.name) {
                Some(numbers) if numbers.len() == slots.len() => numbers.clone(),
                Some(numbers) => {
                    return Err(RenderError::UniformLength {
                        name: uniform.name.clone(),
                        glsl_type: uniform.glsl_type.clone(),
                        expected: slots.len(),
                        given: numbers.len(),
                    });
                }
                None => {
                    // The program has one such uniform: a stage that declares it without an
                    // initializer still sees the other stage's (GL links them into one).
                    let initial = [&program.vertex, &program.fragment].iter().find_map(|other| {
                        let declared =
                            other.uniforms.iter().find(|declared| declared.name == uniform.name)?;
                        let text = declared.initializer.as_deref()?;
                        initializer_values(text, &object_defines(&other.adapted.text), slots.len())
                    });
                    if first_time {
                        packed.unset.push(uniform.name.clone());
                        if initial.is_some() {
                            packed.initialized.push(uniform.name.clone());
                        }
                    }
                    match initial {
                        Some(numbers) => numbers,
                        None => continue,
                    }
                }
            };
            let Some(buffer) = buffers.get_mut(&uniform.binding) else { continue };
            for (slot, number) in slots.iter().zip(numbers) {
                let bytes = match slot.kind {
                    SlotKind::Float => number.to_le_bytes(),
                    SlotKind::Sint => (number.round() as i32).to_le_bytes(),
                    SlotKind::Uint => (number.round().max(0.0) as u32).to_le_bytes(),
                    SlotKind::Bool => u32::from(number != 0.0).to_le_bytes(),
                };
                let at = slot.offset as usize;
                if let Some(target) = buffer.get_mut(at..at + 4) {
                    target.copy_from_slice(&bytes);
                }
            }
        }
    }
    packed.unused =
        values.keys().filter(|name| !declared.contains(&name.as_str())).cloned().collect();
    packed.buffers = buffers.into_iter().collect();
    Ok(packed)
}

/// Where one pixel's fragment comes from, on the CPU backend (the debugger's start).
#[derive(Debug, Clone, PartialEq)]
pub struct PixelHit {
    /// The index of the triangle in the mesh, and its three vertices.
    pub triangle: usize,
    pub vertices: [u32; 3],
    /// The perspective-correct weights of those vertices at the pixel's center.
    pub weights: [f64; 3],
    /// The fragment stage's inputs there, one per `exec::EntryPoint::inputs` (interpolated
    /// varyings, `gl_FragCoord`, `gl_FrontFacing`).
    pub fragment_inputs: Vec<crate::exec::Value>,
    /// The window depth.
    pub depth: f64,
}

/// What the debugger needs to trace one pixel: the two entry points, the uniform buffers of
/// the scene, each of the triangle's vertices' inputs, and the fragment's.
#[derive(Debug, Clone)]
pub struct PixelTrace {
    pub vertex: crate::exec::EntryPoint,
    pub fragment: crate::exec::EntryPoint,
    pub buffers: Vec<(u32, Vec<u8>)>,
    /// `Ok`: the fragment written there (and its vertices' inputs); `Err`: none is, with the
    /// nearest pixel the model covers.
    pub hit: Result<(PixelHit, VertexInputs), Option<[u32; 2]>>,
}

/// The vertex stage's inputs at a triangle's three vertices.
pub type VertexInputs = [Vec<crate::exec::Value>; 3];

/// Finds which fragment the CPU backend writes at `pixel` of this scene, with what the
/// debugger needs to trace its vertices and itself (`exec`'s trace mode).
pub fn trace_pixel(
    program: &Program,
    options: &PipelineOptions,
    input: &RenderInput<'_>,
    pixel: [u32; 2],
) -> Result<PixelTrace, RenderError> {
    let options = PipelineOptions { samples: 1, ..options.clone() };
    let pipeline = cpu::CpuRenderer.pipeline(program, &options, crate::exec::DEFAULT_BUDGET)?;
    let located = pipeline.locate(input, pixel)?;
    let (vertex, fragment) = pipeline.entry_points();
    let buffers = pack_uniforms(program, input.uniforms)?.buffers;
    let hit = located.map(|hit| {
        let inputs = hit.vertices.map(|index| pipeline.vertex_inputs(input, index as usize));
        (hit, inputs)
    });
    Ok(PixelTrace { vertex: vertex.clone(), fragment: fragment.clone(), buffers, hit })
}

/// The arithmetic a point probe runs in: `F32` as the GPU computes, `F64` with every float
/// widened (the interpreter's stability mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Precision {
    F32,
    F64,
}

/// What a program computed at one point ([`PointPipeline::run`]).
#[derive(Debug, Clone)]
pub struct PointRun {
    /// `gl_Position` in GL's clip space (z in [-w, w]).
    pub clip: [f64; 4],
    /// The colour written at location 0, unclamped (RGBA; a `vec3` output gets alpha 1);
    /// `None` when the fragment was discarded.
    pub color: Option<[f64; 4]>,
    /// The vertex and the fragment invocation traced, when asked for.
    pub traces: Option<[crate::exec::Trace; 2]>,
}

/// A program ready to be run at single points, on the CPU interpreter: the probes of a
/// student's lighting function (`probe`).
#[derive(Debug)]
pub struct PointPipeline {
    cpu: cpu::CpuPipeline,
}

impl PointPipeline {
    pub fn new(program: &Program, options: &PipelineOptions) -> Result<PointPipeline, RenderError> {
        let options = PipelineOptions { samples: 1, ..options.clone() };
        let cpu = cpu::CpuRenderer.pipeline(program, &options, crate::exec::DEFAULT_BUDGET)?;
        Ok(PointPipeline { cpu })
    }

    /// Runs the whole pipeline at one model-space point with normal `normal`: the vertex stage
    /// there, then the fragment stage fed with that vertex's outputs, as a fragment exactly at
    /// the vertex (its window position in a `resolution` window, front-facing) gets them; a
    /// per-vertex and a per-fragment program are probed alike.
    pub fn run(
        &self,
        uniforms: &BTreeMap<String, Vec<f32>>,
        position: [f32; 3],
        normal: [f32; 3],
        resolution: [u32; 2],
        precision: Precision,
        trace: bool,
    ) -> Result<PointRun, RenderError> {
        let positions = [position];
        let normals = [normal];
        let input = RenderInput {
            mesh: MeshRef { positions: &positions, normals: &normals, triangles: &[] },
            uniforms,
            resolution,
            background: [0.0; 4],
        };
        match precision {
            Precision::F32 => self.cpu.point::<f32>(&input, precision, trace),
            Precision::F64 => self.cpu.point::<f64>(&input, precision, trace),
        }
    }
}

/// Refuses a mesh the renderers cannot draw: a normal count that differs from the positions',
/// or a triangle past the last vertex.
pub(crate) fn check_mesh(mesh: MeshRef<'_>) -> Result<(), RenderError> {
    if mesh.normals.len() != mesh.positions.len() {
        return Err(RenderError::Mesh(format!(
            "{} positions but {} normals (one normal per position is needed)",
            mesh.positions.len(),
            mesh.normals.len()
        )));
    }
    if let Some(index) =
        mesh.triangles.iter().flatten().find(|&&index| index as usize >= mesh.positions.len())
    {
        return Err(RenderError::Mesh(format!(
            "a triangle uses vertex {index}, but there are only {} vertices",
            mesh.positions.len()
        )));
    }
    Ok(())
}

/// Which renderer draws a program: `Gpu` is wgpu (a GPU, or lavapipe / llvmpipe without
/// one), `Cpu` shadegrade's own interpreter and rasterizer (`cpu`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Backend {
    Gpu,
    Cpu,
}

impl Backend {
    pub fn as_str(self) -> &'static str {
        match self {
            Backend::Gpu => "gpu",
            Backend::Cpu => "cpu",
        }
    }
}

/// Which backend a renderer uses (`--backend`): `Auto` draws on the CPU backend every program
/// it can run, and on the GPU backend the others (a texture, 4x multisampling), so that a
/// grade is the same on every machine wherever it can be. The default is `Gpu` until the CPU
/// backend is as fast (README: it is about 4x slower per submission today).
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
pub enum BackendChoice {
    /// The CPU backend for every program it can run, the GPU backend for the others: the
    /// default for grading where the GPU backend is built in.
    #[cfg_attr(feature = "gpu", default)]
    Auto,
    /// wgpu: a GPU, or lavapipe / llvmpipe without one (the viewer's default).
    Gpu,
    /// shadegrade's own interpreter and rasterizer: the default where the GPU backend is not
    /// built in (`--no-default-features`).
    #[cfg_attr(not(feature = "gpu"), default)]
    Cpu,
}

/// The renderer of a process: the only type outside this module that draws. Which backend it
/// is stays inside `render`; every backend gives the same [`Frame`]s (8-bit image, coverage,
/// non-finite flags, bounds) under the GL contract.
#[derive(Debug)]
pub struct Renderer {
    inner: RendererInner,
    /// The CPU backend's operation budget per invocation.
    budget: u64,
    /// How many threads the CPU backend draws a [`Renderer::render_all`]'s scenes on.
    threads: usize,
}

#[derive(Debug)]
enum RendererInner {
    Gpu(gpu::GpuRenderer),
    Cpu(cpu::CpuRenderer),
    /// The CPU backend, and the GPU one made the first time a program needs it.
    Auto {
        cpu: cpu::CpuRenderer,
        gpu: std::sync::OnceLock<Result<gpu::GpuRenderer, String>>,
    },
}

/// A program ready to draw on one [`Renderer`], for any number of scenes.
#[derive(Debug)]
pub struct Pipeline {
    inner: PipelineInner,
    /// Under `auto`, why the CPU backend could not draw it.
    fallback: Option<String>,
}

#[derive(Debug)]
enum PipelineInner {
    Gpu(Box<gpu::GpuPipeline>),
    Cpu(Box<cpu::CpuPipeline>),
}

impl Renderer {
    /// The GPU renderer: the first adapter of Vulkan, else of GL, or of the backends
    /// `WGPU_BACKEND` names.
    pub fn new() -> Result<Renderer, RenderError> {
        Renderer::with_backend(BackendChoice::Gpu)
    }

    /// The renderer `--backend` names. `Auto` and `Cpu` need no driver to start.
    pub fn with_backend(choice: BackendChoice) -> Result<Renderer, RenderError> {
        let inner = match choice {
            BackendChoice::Gpu => RendererInner::Gpu(gpu::GpuRenderer::new()?),
            BackendChoice::Cpu => RendererInner::Cpu(cpu::CpuRenderer),
            BackendChoice::Auto => {
                RendererInner::Auto { cpu: cpu::CpuRenderer, gpu: std::sync::OnceLock::new() }
            }
        };
        Ok(Renderer {
            inner,
            budget: crate::exec::DEFAULT_BUDGET,
            threads: crate::parallel::cores(),
        })
    }

    /// A GPU renderer on the first adapter of these wgpu backends, in order.
    #[cfg(feature = "gpu")]
    pub fn with_gpu_backends(order: &[wgpu::Backends]) -> Result<Renderer, RenderError> {
        Ok(Renderer {
            inner: RendererInner::Gpu(gpu::GpuRenderer::with_backends(order)?),
            budget: crate::exec::DEFAULT_BUDGET,
            threads: crate::parallel::cores(),
        })
    }

    /// How many threads the CPU backend draws the scenes of one [`Renderer::render_all`] on, at
    /// least 1 (default: the CPUs; `grade` gives each worker its share). The images do not
    /// depend on it.
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
    }

    /// The CPU backend's operation budget per shader invocation (see `exec`).
    pub fn set_budget(&mut self, budget: u64) {
        self.budget = budget;
    }

    /// Which backend this renderer starts with (`Cpu` for `auto`).
    pub fn backend(&self) -> Backend {
        match &self.inner {
            RendererInner::Gpu(_) => Backend::Gpu,
            RendererInner::Cpu(_) | RendererInner::Auto { .. } => Backend::Cpu,
        }
    }

    /// The adapter or backend, as reports name the renderer.
    pub fn description(&self) -> String {
        match &self.inner {
            RendererInner::Gpu(gpu) => gpu.description(),
            RendererInner::Cpu(cpu) => cpu.description(),
            RendererInner::Auto { cpu, .. } => {
                format!("{}, and the GPU backend for the shaders it cannot run", cpu.description())
            }
        }
    }

    /// The bits per channel of [`Frame::color`]'s values as rendered: 32, or 16 where the
    /// adapter cannot render 32-bit floats (wgpu's GL backend on llvmpipe).
    pub fn float_bits(&self) -> u32 {
        match &self.inner {
            RendererInner::Gpu(gpu) => gpu.float_bits(),
            RendererInner::Cpu(_) | RendererInner::Auto { .. } => 32,
        }
    }

    /// The wgpu adapter, when the GPU backend renders.
    #[cfg(feature = "gpu")]
    pub fn adapter_info(&self) -> Option<&wgpu::AdapterInfo> {
        match &self.inner {
            RendererInner::Gpu(gpu) => Some(gpu.adapter_info()),
            RendererInner::Cpu(_) | RendererInner::Auto { .. } => None,
        }
    }

    /// Test hook: the next render draws but does not copy its images back, as a driver that
    /// lost the copies would, so that a test can check that stale readback buffers are an
    /// error and never a frame.
    #[doc(hidden)]
    pub fn lose_next_copies(&self) {
        if let RendererInner::Gpu(gpu) = &self.inner {
            gpu.lose_next_copies();
        }
    }

    fn gpu(&self) -> Result<&gpu::GpuRenderer, RenderError> {
        match &self.inner {
            RendererInner::Gpu(gpu) => Ok(gpu),
            RendererInner::Auto { gpu, .. } => gpu
                .get_or_init(|| gpu::GpuRenderer::new().map_err(|error| error.to_string()))
                .as_ref()
                .map_err(|tried| match cfg!(feature = "gpu") {
                    true => RenderError::NoAdapter { tried: tried.clone() },
                    false => RenderError::NoGpuBackend,
                }),
            RendererInner::Cpu(_) => {
                Err(RenderError::NoAdapter { tried: "--backend cpu uses no GPU".to_owned() })
            }
        }
    }

    /// Builds the pipeline of a linked program. Under `auto`, a program the CPU backend cannot
    /// run goes to the GPU backend ([`Pipeline::fallback`] says why).
    pub fn pipeline(
        &self,
        program: &Program,
        options: &PipelineOptions,
    ) -> Result<Pipeline, RenderError> {
        let gpu_pipeline = |fallback: Option<String>| -> Result<Pipeline, RenderError> {
            Ok(Pipeline {
                inner: PipelineInner::Gpu(Box::new(self.gpu()?.pipeline(program, options)?)),
                fallback,
            })
        };
        match &self.inner {
            RendererInner::Gpu(_) => gpu_pipeline(None),
            RendererInner::Cpu(cpu) => Ok(Pipeline {
                inner: PipelineInner::Cpu(Box::new(cpu.pipeline(program, options, self.budget)?)),
                fallback: None,
            }),
            RendererInner::Auto { cpu, .. } => match cpu.pipeline(program, options, self.budget) {
                Ok(pipeline) => {
                    Ok(Pipeline { inner: PipelineInner::Cpu(Box::new(pipeline)), fallback: None })
                }
                Err(error @ (RenderError::Unsupported { .. } | RenderError::Samples(_))) => {
                    gpu_pipeline(Some(error.to_string()))
                }
                Err(error) => Err(error),
            },
        }
    }

    /// Draws one scene and reads the images back.
    pub fn render(
        &self,
        pipeline: &Pipeline,
        input: &RenderInput<'_>,
    ) -> Result<Frame, RenderError> {
        let mut frames = self.render_all(pipeline, std::slice::from_ref(input))?;
        Ok(frames.pop().expect("one frame per input"))
    }

    /// Draws several scenes with one pipeline at once (one GPU submission); the images are
    /// those [`Renderer::render`] gives one by one. The first scene that cannot be drawn fails
    /// the whole call.
    pub fn render_all(
        &self,
        pipeline: &Pipeline,
        inputs: &[RenderInput<'_>],
    ) -> Result<Vec<Frame>, RenderError> {
        match &pipeline.inner {
            PipelineInner::Gpu(gpu_pipeline) => self.gpu()?.render_all(gpu_pipeline, inputs),
            PipelineInner::Cpu(cpu_pipeline) => {
                cpu::CpuRenderer.render_all(cpu_pipeline, inputs, self.threads)
            }
        }
    }
}

impl Pipeline {
    /// The program it draws.
    pub fn program(&self) -> &Program {
        match &self.inner {
            PipelineInner::Gpu(pipeline) => pipeline.program(),
            PipelineInner::Cpu(pipeline) => pipeline.program(),
        }
    }

    /// The backend that draws it.
    pub fn backend(&self) -> Backend {
        match &self.inner {
            PipelineInner::Gpu(_) => Backend::Gpu,
            PipelineInner::Cpu(_) => Backend::Cpu,
        }
    }

    /// Under `auto`, why the CPU backend could not draw this program (the GPU backend does).
    pub fn fallback(&self) -> Option<&str> {
        self.fallback.as_deref()
    }

    /// Every attribute of the vertex shader and what feeds it.
    pub fn attributes(&self) -> &[AttributeBinding] {
        match &self.inner {
            PipelineInner::Gpu(pipeline) => pipeline.attributes(),
            PipelineInner::Cpu(pipeline) => pipeline.attributes(),
        }
    }

    /// The attributes fed GL's default: their names say neither position nor normal.
    pub fn unbound_attributes(&self) -> Vec<&str> {
        self.attributes()
            .iter()
            .filter(|attribute| attribute.source == AttributeSource::Unfed)
            .map(|attribute| attribute.name.as_str())
            .collect()
    }

    /// Samples per pixel of the 8-bit image.
    pub fn samples(&self) -> u32 {
        match &self.inner {
            PipelineInner::Gpu(pipeline) => pipeline.samples(),
            PipelineInner::Cpu(_) => 1,
        }
    }
}
