//! Models: the course's count-header `teapot.obj`, Wavefront OBJ, vertex normals and the
//! built-in teapot.
//!
//! Everything ends as one [`Mesh`]: positions, one unit normal per position, and triangles of
//! 0-based indices, which is what the course program feeds to its shaders. [`load`] reads a file
//! and tells the two formats apart by content, not by name (the course file is called
//! `teapot.obj` too):
//!
//! - **Course format** ([`Format::Course`]): the first non-blank line is two unsigned integers
//!   `NV NF`, followed by NV lines `x y z`, NV lines of normals and NF lines `i j k` of
//!   0-based indices. Blank lines, CRLF and extra spaces or tabs are fine; the counts are strict:
//!   a missing record, a record with the wrong number of fields, an index `>= NV` or any line
//!   after the last triangle is an error naming the line.
//! - **Wavefront OBJ** ([`Format::Wavefront`]), anything else, read with tobj. Quads and polygons
//!   are triangulated as fans (as tobj would), `v`, `v/t`, `v//n` and `v/t/n` all work, unknown
//!   statements (`vx`, `vy`, junk such as `tea poth`) are skipped, `mtllib` is never opened,
//!   points and lines are dropped. A vertex is one (position, normal) pair, so a file whose `vn`
//!   indices differ from its `v` indices gets one mesh vertex per distinct pair; texture
//!   coordinates are ignored and never split a vertex, and vertices that groups (`g`, `o`,
//!   `usemtl`) share come out once. Errors from tobj carry the line they were found on (the end
//!   of the shortest prefix of the file that tobj rejects the same way).
//!
//! Positions must be finite: `nan` or `inf` in a position is an error with its line, in both
//! formats.
//!
//! # Normals
//!
//! Normals given in a file are kept and renormalized to unit length. Where a file has no
//! normals, or in OBJ where not every face corner names one, all normals are computed as the
//! lecture says: the normalized sum of the unit normals of the faces around each vertex
//! ([`vertex_normals`]; the sum is not weighted by area). Details, decided here:
//!
//! - Vertices at exactly the same position share one normal, so a file that repeats a vertex
//!   along a seam is still shaded smoothly across it. (Where two surfaces merely touch at a
//!   point, as the course teapot's handle touches its body, that point gets their average.)
//! - A face is the file's face: a quad or polygon counts once around each of its corners, with
//!   its Newell normal, however it is split into triangles.
//! - A face whose area is zero (or so small against its edges that its normal is only rounding
//!   noise) contributes nothing.
//! - Face normals follow OpenGL's counter-clockwise front faces. When the mesh as a whole is
//!   wound clockwise (negative signed volume about the centre of its bounds, as the course's own
//!   teapot is), every computed normal is flipped, so computed normals point outward either way.
//! - Where the unit normals around a vertex cancel out (a knife edge), the area-weighted sum is
//!   used instead; where that is zero too (every face around it degenerate, or no face at all,
//!   so no pixel is ever drawn from it), the vertex gets the direction from the centre of the
//!   bounds to it, or +Y if it sits at the centre. No computed normal is ever zero or NaN.
//! - A normal given in a file that is zero-length, NaN or infinite is replaced by the computed
//!   one for that vertex, oriented to agree with the file's other normals.
//!
//! # The built-in teapot
//!
//! [`teapot`] evaluates Newell's 32 Bézier patches (`newell.rs`, public-domain data) with normals
//! from the surface itself, welds the patch seams and writes it in the course's frame: Y up, the
//! spout towards +X, the same scale and offset as the course's `teapot.obj` (roughly -84..98
//! along X). [`builtin_teapot`] is `reference/teapot.obj`, built into the binary, which
//! [`teapot`]`(`[`BUILTIN_SEGMENTS`]`)` generates. See `teapot.rs` for the choices.
//!
//! Tests: `tests/model.rs` (inputs under `tests/data/model/`, and the corpus under
//! `../shared/corpus/models/` where it exists).

use std::path::{Path, PathBuf};

mod course;
mod newell;
mod normals;
mod obj;
mod teapot;

pub use course::write_course_format;
pub use normals::vertex_normals;
pub use teapot::{BUILTIN_SEGMENTS, builtin_teapot, teapot};

/// A triangle mesh as the course program draws it: one normal per position.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, in the file's own units.
    pub positions: Vec<[f32; 3]>,
    /// One unit normal per position.
    pub normals: Vec<[f32; 3]>,
    /// Triangles of 0-based indices into `positions`, wound as the file gives them (the course's
    /// own file is clockwise seen from outside, the built-in teapot counter-clockwise; the GL
    /// contract draws both, as it does no face culling).
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// The smallest and largest coordinate along each axis, over all positions
    /// (both all zero for a mesh without positions).
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let Some(first) = self.positions.first() else {
            return ([0.0; 3], [0.0; 3]);
        };
        let mut min = *first;
        let mut max = *first;
        for position in &self.positions {
            for axis in 0..3 {
                min[axis] = min[axis].min(position[axis]);
                max[axis] = max[axis].max(position[axis]);
            }
        }
        (min, max)
    }
}

/// The two model formats shadegrade reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The course's count-header format (`NV NF`, positions, normals, triangles).
    Course,
    /// Wavefront OBJ.
    Wavefront,
}

/// Tells the course format from Wavefront OBJ: the course format's first non-blank line starts
/// with an unsigned integer (its count header), which no OBJ statement does. A file that starts
/// with a number but not with a proper `NV NF` header is read as the course format, so that its
/// error says what is wrong with the header.
pub fn detect_format(text: &str) -> Format {
    let first_field = text.split_whitespace().next();
    if first_field.is_some_and(|field| field.parse::<u64>().is_ok()) {
        Format::Course
    } else {
        Format::Wavefront
    }
}

/// Why a model file could not be used. Every variant names the file; those about a place in
/// it name the 1-based line.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{}: cannot read the model: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A line does not have the form its place in the file asks for (a count header, a record
    /// with the wrong number of fields, a field that is not a number).
    #[error("{}:{line}: {message}", path.display())]
    Syntax { path: PathBuf, line: u32, message: String },
    /// A position coordinate is NaN or infinite.
    #[error("{}:{line}: position `{text}` is not finite", path.display())]
    NotFinite { path: PathBuf, line: u32, text: String },
    /// A course-format triangle names a vertex that does not exist.
    #[error(
        "{}:{line}: vertex index {index} is out of range (the file has {vertex_count} vertices, \
         indices are 0-based)",
        path.display()
    )]
    IndexOutOfRange { path: PathBuf, line: u32, index: i64, vertex_count: u32 },
    /// A course-format file ends before the counts of its header are reached; `line` is the
    /// line where the next record was expected.
    #[error(
        "{}:{line}: the file ends after {found} of the {expected} {what} its header announces",
        path.display()
    )]
    Truncated { path: PathBuf, line: u32, what: &'static str, expected: u32, found: u32 },
    /// A course-format file goes on after the last triangle its header announces.
    #[error(
        "{}:{line}: unexpected data after the {triangles} triangles the header announces",
        path.display()
    )]
    TrailingData { path: PathBuf, line: u32, triangles: u32 },
    /// tobj rejected a Wavefront file at this line.
    #[error("{}:{line}: {message}", path.display())]
    Obj { path: PathBuf, line: u32, message: String },
    /// The file has no triangle to draw.
    #[error("{}: the model has no triangles", path.display())]
    NoTriangles { path: PathBuf },
}

impl ModelError {
    /// The model file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            ModelError::Read { path, .. }
            | ModelError::Syntax { path, .. }
            | ModelError::NotFinite { path, .. }
            | ModelError::IndexOutOfRange { path, .. }
            | ModelError::Truncated { path, .. }
            | ModelError::TrailingData { path, .. }
            | ModelError::Obj { path, .. }
            | ModelError::NoTriangles { path } => path,
        }
    }

    /// The 1-based line the error is about, where there is one.
    pub fn line(&self) -> Option<u32> {
        match self {
            ModelError::Syntax { line, .. }
            | ModelError::NotFinite { line, .. }
            | ModelError::IndexOutOfRange { line, .. }
            | ModelError::Truncated { line, .. }
            | ModelError::TrailingData { line, .. }
            | ModelError::Obj { line, .. } => Some(*line),
            ModelError::Read { .. } | ModelError::NoTriangles { .. } => None,
        }
    }
}

/// Reads a model file in either format (see the module documentation).
pub fn load(path: &Path) -> Result<Mesh, ModelError> {
    let bytes = std::fs::read(path)
        .map_err(|source| ModelError::Read { path: path.to_path_buf(), source })?;
    parse(path, &bytes)
}

/// Parses the bytes of a model file; `path` is only used to name the file in errors.
///
/// A UTF-8 byte-order mark is skipped and bytes that are not UTF-8 (comments in a local code
/// page) are decoded lossily; the numbers that matter are ASCII.
pub fn parse(path: &Path, bytes: &[u8]) -> Result<Mesh, ModelError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let text = String::from_utf8_lossy(bytes);
    match detect_format(&text) {
        Format::Course => course::parse(path, &text),
        Format::Wavefront => obj::parse(path, &text),
    }
}
