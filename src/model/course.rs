//! The course's own `teapot.obj` format, read and written: a count header `NV NF`, NV lines of
//! positions, NV lines of unit normals and NF lines of 0-based triangle indices. The rules are
//! in the module documentation of `model`. Tests: `tests/model.rs`.

use std::io::Write;
use std::path::Path;

use super::{Mesh, ModelError, normals};

/// Reads the course format from decoded text.
pub(crate) fn parse(path: &Path, text: &str) -> Result<Mesh, ModelError> {
    let mut lines = Records::new(path, text);
    let (header_line, header) = lines.next().expect("detect_format saw a number");
    let counts: Vec<u64> = header.iter().map_while(|field| field.parse().ok()).collect();
    let (&[n_vertices, n_triangles], 2) = (counts.as_slice(), header.len()) else {
        let message = format!(
            "expected the count header `NV NF` (vertex and triangle counts), found `{}`",
            header.join(" ")
        );
        return Err(lines.syntax(header_line, message));
    };
    let (Ok(n_vertices), Ok(n_triangles)) = (u32::try_from(n_vertices), u32::try_from(n_triangles))
    else {
        return Err(lines.syntax(header_line, "the counts in the header are too large".into()));
    };
    if n_triangles == 0 {
        return Err(ModelError::NoTriangles { path: path.to_path_buf() });
    }

    // The header is not trusted for allocation: a corrupt count must not abort the process.
    let capacity = |count: u32| (count as usize).min(text.len() / 6 + 1);
    let mut positions = Vec::with_capacity(capacity(n_vertices));
    for found in 0..n_vertices {
        let (line, fields) = lines.record("vertex positions", n_vertices, found)?;
        let position = lines.vector(line, &fields, "a position `x y z`")?;
        if let Some(bad) = position.iter().position(|coordinate| !coordinate.is_finite()) {
            let text = fields[bad].to_string();
            return Err(ModelError::NotFinite { path: path.to_path_buf(), line, text });
        }
        positions.push(position);
    }

    let mut given_normals = Vec::with_capacity(capacity(n_vertices));
    for found in 0..n_vertices {
        let (line, fields) = lines.record("vertex normals", n_vertices, found)?;
        given_normals.push(lines.vector(line, &fields, "a normal `x y z`")?);
    }

    let mut triangles = Vec::with_capacity(capacity(n_triangles));
    for found in 0..n_triangles {
        let (line, fields) = lines.record("triangles", n_triangles, found)?;
        if fields.len() != 3 {
            let message = format!(
                "expected a triangle `i j k` of 3 vertex indices, found {} fields",
                fields.len()
            );
            return Err(lines.syntax(line, message));
        }
        let mut triangle = [0; 3];
        for (corner, field) in triangle.iter_mut().zip(&fields) {
            let Ok(index) = field.parse::<i64>() else {
                let message = format!("expected a vertex index, found `{field}`");
                return Err(lines.syntax(line, message));
            };
            if !(0..i64::from(n_vertices)).contains(&index) {
                return Err(ModelError::IndexOutOfRange {
                    path: path.to_path_buf(),
                    line,
                    index,
                    vertex_count: n_vertices,
                });
            }
            *corner = index as u32;
        }
        triangles.push(triangle);
    }

    if let Some((line, _)) = lines.next() {
        return Err(ModelError::TrailingData {
            path: path.to_path_buf(),
            line,
            triangles: n_triangles,
        });
    }

    let faces: Vec<&[u32]> = triangles.iter().map(|triangle| triangle.as_slice()).collect();
    let normals = normals::repair(&positions, &faces, &given_normals);
    Ok(Mesh { positions, normals, triangles })
}

/// Writes `mesh` in the course format, with `\n` line endings and six decimals, as the course
/// program's `fscanf` reads it.
pub fn write_course_format(mesh: &Mesh, mut writer: impl Write) -> std::io::Result<()> {
    writeln!(writer, "{} {}", mesh.positions.len(), mesh.triangles.len())?;
    for vector in mesh.positions.iter().chain(&mesh.normals) {
        writeln!(writer, "{} {} {}", decimal(vector[0]), decimal(vector[1]), decimal(vector[2]))?;
    }
    for [i, j, k] in &mesh.triangles {
        writeln!(writer, "{i} {j} {k}")?;
    }
    writer.flush()
}

/// Six decimals, without the `-0.000000` that a tiny negative value would print as.
fn decimal(value: f32) -> String {
    let text = format!("{value:.6}");
    if text == "-0.000000" { "0.000000".to_string() } else { text }
}

/// The non-blank lines of the text, split into fields, with their 1-based line numbers.
struct Records<'a> {
    path: &'a Path,
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    /// The number of the last line seen, blank or not.
    last_line: u32,
}

impl<'a> Records<'a> {
    fn new(path: &'a Path, text: &'a str) -> Records<'a> {
        Records { path, lines: text.lines().enumerate(), last_line: 0 }
    }

    fn next(&mut self) -> Option<(u32, Vec<&'a str>)> {
        for (index, line) in self.lines.by_ref() {
            self.last_line = u32::try_from(index + 1).unwrap_or(u32::MAX);
            let fields: Vec<&str> = line.split_whitespace().collect();
            if !fields.is_empty() {
                return Some((self.last_line, fields));
            }
        }
        None
    }

    /// The next record, the `found`-th of `expected` `what`.
    fn record(
        &mut self,
        what: &'static str,
        expected: u32,
        found: u32,
    ) -> Result<(u32, Vec<&'a str>), ModelError> {
        self.next().ok_or_else(|| ModelError::Truncated {
            path: self.path.to_path_buf(),
            line: self.last_line.saturating_add(1),
            what,
            expected,
            found,
        })
    }

    /// Three numbers; NaN and infinities are let through for the caller to judge.
    fn vector(&self, line: u32, fields: &[&str], what: &str) -> Result<[f32; 3], ModelError> {
        if fields.len() != 3 {
            let message = format!("expected {what} of 3 numbers, found {} fields", fields.len());
            return Err(self.syntax(line, message));
        }
        let mut vector = [0.0; 3];
        for (coordinate, field) in vector.iter_mut().zip(fields) {
            *coordinate = field.parse().map_err(|_| {
                self.syntax(line, format!("expected {what}, found `{field}` that is not a number"))
            })?;
        }
        Ok(vector)
    }

    fn syntax(&self, line: u32, message: String) -> ModelError {
        ModelError::Syntax { path: self.path.to_path_buf(), line, message }
    }
}
