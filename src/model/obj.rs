//! Wavefront OBJ through tobj, with the line numbers tobj does not give, finite positions, and
//! one mesh vertex per (position, normal) pair. The rules are in the module documentation of
//! `model`. Tests: `tests/model.rs`.

use std::collections::HashMap;
use std::path::Path;

use super::{Mesh, ModelError, normals};

/// Faces as the file gives them (so that computed normals count each polygon once), with
/// separate position and normal indices (so that texture coordinates never split a vertex),
/// without points and lines.
fn options() -> tobj::LoadOptions {
    // tobj's `merging` and `reordering` features add fields; should another crate turn them on,
    // they default to off.
    #[allow(clippy::needless_update)]
    tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    }
}

/// Reads Wavefront OBJ from decoded text.
pub(crate) fn parse(path: &Path, text: &str) -> Result<Mesh, ModelError> {
    let scan = scan(path, text)?;
    let models = match run_tobj(text) {
        Ok(models) => models,
        Err(error) => {
            return Err(ModelError::Obj {
                path: path.to_path_buf(),
                line: error_line(text, error),
                message: error.to_string(),
            });
        }
    };

    let use_file_normals = scan.has_normals
        && !scan.corner_without_normal
        && models.iter().all(|model| model.mesh.normal_indices.len() == model.mesh.indices.len());

    let mut positions = Vec::new();
    let mut given_normals = Vec::new();
    // Each face as mesh vertex indices, flattened, with its number of corners.
    let mut face_vertices: Vec<u32> = Vec::new();
    let mut face_sizes: Vec<usize> = Vec::new();
    for model in &models {
        let mesh = &model.mesh;
        // tobj numbers positions per model; a vertex is a (position, normal) pair within it.
        let mut vertex_of: HashMap<(u32, u32), u32> = HashMap::new();
        for (corner, &position) in mesh.indices.iter().enumerate() {
            let normal = if use_file_normals { mesh.normal_indices[corner] } else { 0 };
            let vertex = *vertex_of.entry((position, normal)).or_insert_with(|| {
                let p = 3 * position as usize;
                positions.push([mesh.positions[p], mesh.positions[p + 1], mesh.positions[p + 2]]);
                if use_file_normals {
                    let n = 3 * normal as usize;
                    given_normals.push([mesh.normals[n], mesh.normals[n + 1], mesh.normals[n + 2]]);
                }
                (positions.len() - 1) as u32
            });
            face_vertices.push(vertex);
        }
        // No arities means every face is a triangle.
        if mesh.face_arities.is_empty() {
            face_sizes.extend(std::iter::repeat_n(3, mesh.indices.len() / 3));
        } else {
            face_sizes.extend(mesh.face_arities.iter().map(|&arity| arity as usize));
        }
    }
    let mut faces: Vec<&[u32]> = Vec::with_capacity(face_sizes.len());
    let mut rest = face_vertices.as_slice();
    for size in face_sizes {
        let (face, tail) = rest.split_at(size.min(rest.len()));
        rest = tail;
        if face.len() >= 3 {
            faces.push(face);
        }
    }
    // Fans, as tobj triangulates.
    let triangles: Vec<[u32; 3]> = faces
        .iter()
        .flat_map(|face| face.windows(2).skip(1).map(|pair| [face[0], pair[0], pair[1]]))
        .collect();
    if triangles.is_empty() {
        return Err(ModelError::NoTriangles { path: path.to_path_buf() });
    }

    let normals = if use_file_normals {
        normals::repair(&positions, &faces, &given_normals)
    } else {
        normals::face_vertex_normals(&positions, &faces)
    };
    Ok(merge_identical_vertices(Mesh { positions, normals, triangles }))
}

/// Makes vertices with the same position and the same normal one. tobj numbers the vertices of
/// each group (`g`, `o`, `usemtl`) on its own, so a vertex shared by two groups comes out
/// twice; merging them is invisible to rendering and gives back the file's own vertex count.
fn merge_identical_vertices(mesh: Mesh) -> Mesh {
    let mut merged = Mesh::default();
    let mut vertex_of: HashMap<([u32; 3], [u32; 3]), u32> = HashMap::new();
    let new_index: Vec<u32> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(&position, &normal)| {
            let key = (position.map(f32::to_bits), normal.map(f32::to_bits));
            *vertex_of.entry(key).or_insert_with(|| {
                merged.positions.push(position);
                merged.normals.push(normal);
                (merged.positions.len() - 1) as u32
            })
        })
        .collect();
    merged.triangles =
        mesh.triangles.iter().map(|triangle| triangle.map(|i| new_index[i as usize])).collect();
    merged
}

fn run_tobj(text: &str) -> Result<Vec<tobj::Model>, tobj::LoadError> {
    // Materials are never needed, and a missing `mtllib` must not fail the model.
    let (models, _materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options(), |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })?;
    Ok(models)
}

/// The line tobj failed on: the end of the shortest prefix of the file that tobj rejects with
/// the same error. tobj reads line by line and stops at the first error, so that prefix ends
/// at the offending line (for an index out of bounds, at the face that names it).
fn error_line(text: &str, error: tobj::LoadError) -> u32 {
    let line_ends: Vec<usize> = text
        .match_indices('\n')
        .map(|(offset, _)| offset + 1)
        .chain((!text.ends_with('\n')).then_some(text.len()))
        .collect();
    let fails = |n_lines: usize| run_tobj(&text[..line_ends[n_lines - 1]]).err() == Some(error);
    // Invariant: a prefix of `low` lines passes (or `low` is 0), one of `high` lines fails.
    let (mut low, mut high) = (0, line_ends.len());
    while high - low > 1 {
        let middle = low + (high - low) / 2;
        if fails(middle) {
            high = middle;
        } else {
            low = middle;
        }
    }
    u32::try_from(high).unwrap_or(u32::MAX)
}

/// What shadegrade checks itself, before tobj reads the file.
struct Scan {
    /// The file has `vn` statements.
    has_normals: bool,
    /// Some face corner names no normal (`f 1 2 3`, `f 1/1 2/2 3/3`).
    corner_without_normal: bool,
}

/// Finds positions that are not finite (tobj reads `nan` and `inf` as numbers) and whether every
/// face corner names a normal (tobj would quietly reuse the previous corner's normal).
fn scan(path: &Path, text: &str) -> Result<Scan, ModelError> {
    let mut scan = Scan { has_normals: false, corner_without_normal: false };
    for (index, line) in text.lines().enumerate() {
        let mut fields = line.split_whitespace();
        match fields.next() {
            Some("v") => {
                let values: Vec<&str> = fields.collect();
                let numbers: Vec<f32> = values.iter().map_while(|v| v.parse().ok()).collect();
                // tobj divides by a fourth value w; three more values are a color.
                let position = match numbers[..] {
                    [x, y, z, w] if values.len() == 4 => [x / w, y / w, z / w],
                    [x, y, z, ..] => [x, y, z],
                    _ => continue, // tobj reports the malformed line.
                };
                if position.iter().any(|coordinate| !coordinate.is_finite()) {
                    return Err(ModelError::NotFinite {
                        path: path.to_path_buf(),
                        line: u32::try_from(index + 1).unwrap_or(u32::MAX),
                        text: values.join(" "),
                    });
                }
            }
            Some("vn") => scan.has_normals = true,
            Some("f") => {
                let corners: Vec<&str> = fields.collect();
                if corners.len() >= 3
                    && corners
                        .iter()
                        .any(|corner| corner.split('/').nth(2).is_none_or(str::is_empty))
                {
                    scan.corner_without_normal = true;
                }
            }
            _ => {}
        }
    }
    Ok(scan)
}
