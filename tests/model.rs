//! Tests of `shadegrade::model`: the course's count-header format, Wavefront OBJ, vertex
//! normals and the built-in teapot. Inputs are under `tests/data/model/`; the real models of
//! `../shared/corpus/models/` are used where that folder exists.

use std::path::{Path, PathBuf};

use shadegrade::model::{self, Mesh, ModelError};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/model").join(name)
}

fn load(name: &str) -> Mesh {
    model::load(&data(name)).unwrap_or_else(|error| panic!("{name} should load: {error}"))
}

/// Loads a file that must fail, checks the message names the file (and the line, where
/// `line` is given) and returns the error.
fn load_error(name: &str, line: Option<u32>) -> ModelError {
    let error = match model::load(&data(name)) {
        Ok(_) => panic!("{name} should not load"),
        Err(error) => error,
    };
    let message = error.to_string();
    assert!(message.contains(name), "{message:?} does not name {name}");
    assert_eq!(error.line(), line, "{message}");
    if let Some(line) = line {
        assert!(
            message.contains(&format!("{name}:{line}: ")),
            "{message:?} does not name line {line}"
        );
    }
    assert_eq!(error.path(), data(name));
    error
}

fn vec(v: [f32; 3]) -> glam::Vec3 {
    glam::Vec3::from_array(v)
}

fn assert_normal(actual: [f32; 3], expected: [f32; 3]) {
    let expected = vec(expected).normalize();
    assert!(
        vec(actual).distance(expected) < 1e-5,
        "normal {actual:?}, expected {:?}",
        expected.to_array()
    );
}

fn assert_unit_normals(mesh: &Mesh) {
    assert_eq!(mesh.normals.len(), mesh.positions.len());
    for normal in &mesh.normals {
        assert!((vec(*normal).length() - 1.0).abs() < 1e-5, "normal {normal:?} is not unit");
    }
}

/// The angle in degrees between two vectors.
fn angle(a: [f32; 3], b: [f32; 3]) -> f32 {
    vec(a).angle_between(vec(b)).to_degrees()
}

// Course format.

#[test]
fn course_format_with_crlf_blank_lines_and_tabs() {
    let mesh = load("course_good.obj");
    assert_eq!(
        mesh.positions,
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    );
    assert_eq!(mesh.triangles, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]);
    assert_unit_normals(&mesh);
    // Given normals are kept, renormalized.
    assert_normal(mesh.normals[0], [-1.0, -1.0, -1.0]);
    assert_normal(mesh.normals[1], [2.0, -0.5, -0.5]);
    assert_eq!(mesh.bounds(), ([0.0; 3], [1.0; 3]));
}

#[test]
fn course_format_errors_name_file_and_line() {
    let error = load_error("course_truncated.obj", Some(13));
    assert!(
        matches!(error, ModelError::Truncated { what: "triangles", expected: 4, found: 3, .. }),
        "{error:?}"
    );
    let error = load_error("course_bad_index.obj", Some(11));
    assert!(
        matches!(error, ModelError::IndexOutOfRange { index: 4, vertex_count: 4, .. }),
        "{error:?}"
    );
    let error = load_error("course_nan.obj", Some(3));
    assert!(matches!(error, ModelError::NotFinite { .. }), "{error:?}");
    let error = load_error("course_trailing.obj", Some(15));
    assert!(matches!(error, ModelError::TrailingData { triangles: 4, .. }), "{error:?}");
    let error = load_error("course_short_record.obj", Some(4));
    assert!(matches!(error, ModelError::Syntax { .. }), "{error:?}");
    assert!(error.to_string().contains("found 2 fields"), "{error}");
    let error = load_error("course_bad_header.obj", Some(1));
    assert!(error.to_string().contains("count header `NV NF`"), "{error}");
}

#[test]
fn course_format_zero_and_nan_normals_are_recomputed() {
    let mesh = load("course_bad_normals.obj");
    assert_unit_normals(&mesh);
    // Vertex 0 (zero normal in the file): the faces around it face -z, -y and -x.
    assert_normal(mesh.normals[0], [-1.0, -1.0, -1.0]);
    // Vertex 3 (NaN in the file): faces -y, -x and the slanted face (1, 1, 1) / sqrt(3).
    let slanted = 1.0 / 3f32.sqrt();
    assert_normal(mesh.normals[3], [slanted - 1.0, slanted - 1.0, slanted]);
    // The good ones are kept.
    assert_normal(mesh.normals[1], [2.0, -0.5, -0.5]);
}

// Wavefront OBJ.

#[test]
fn obj_quads_without_normals_get_face_normals() {
    let mesh = load("obj_cube_quads.obj");
    assert_eq!(mesh.positions.len(), 8);
    assert_eq!(mesh.triangles.len(), 12);
    assert_unit_normals(&mesh);
    // Each quad counts once around each corner, so a corner's normal is the diagonal.
    for (position, normal) in mesh.positions.iter().zip(&mesh.normals) {
        assert_normal(*normal, (vec(*position) - glam::Vec3::splat(0.5)).to_array());
    }
}

#[test]
fn obj_clockwise_mesh_gets_outward_normals() {
    let mesh = load("obj_cube_clockwise.obj");
    for (position, normal) in mesh.positions.iter().zip(&mesh.normals) {
        assert_normal(*normal, (vec(*position) - glam::Vec3::splat(0.5)).to_array());
    }
}

#[test]
fn obj_vertex_is_a_position_normal_pair() {
    let mesh = load("obj_vtn.obj");
    // Positions 1, 2 (twice, one per normal), 3 and 4; texture coordinates split nothing.
    assert_eq!(mesh.positions.len(), 5);
    assert_eq!(mesh.triangles.len(), 2);
    assert_unit_normals(&mesh);
    let normal_at = |position: [f32; 3]| -> Vec<[f32; 3]> {
        let at = mesh.positions.iter().zip(&mesh.normals).filter(|(p, _)| **p == position);
        at.map(|(_, n)| *n).collect()
    };
    assert_eq!(normal_at([0.0, 0.0, 0.0]), [[0.0, 0.0, 1.0]]);
    let mut crease = normal_at([1.0, 0.0, 0.0]);
    crease.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(crease, [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
    assert_eq!(normal_at([0.0, 1.0, 0.0]), [[0.0, 0.0, 1.0]]);
    // Each triangle keeps its own corner normals.
    let triangle_normals = |t: [u32; 3]| t.map(|i| mesh.normals[i as usize]);
    assert_eq!(triangle_normals(mesh.triangles[1])[0], [1.0, 0.0, 0.0]);
}

#[test]
fn obj_polygons_are_triangulated() {
    let mesh = load("obj_polygon.obj");
    assert_eq!(mesh.positions.len(), 7);
    assert_eq!(mesh.triangles.len(), 3 + 2);
    for normal in &mesh.normals {
        assert_normal(*normal, [0.0, 0.0, 1.0]);
    }
}

#[test]
fn obj_junk_lines_groups_and_missing_mtllib_are_ignored() {
    let mesh = load("obj_junk.obj");
    assert_eq!(mesh.triangles.len(), 4);
    // The two groups share their vertices, as the file does.
    assert_eq!(mesh.positions.len(), 4);
    assert_unit_normals(&mesh);
    let center = glam::Vec3::splat(0.25);
    for (position, normal) in mesh.positions.iter().zip(&mesh.normals) {
        assert!(vec(*normal).dot(vec(*position) - center) > 0.0, "normal {normal:?} points in");
    }
}

#[test]
fn obj_degenerate_triangle_contributes_nothing() {
    let mesh = load("obj_degenerate.obj");
    assert_unit_normals(&mesh);
    for index in 0..4 {
        assert_normal(mesh.normals[index], [0.0, 0.0, 1.0]);
    }
    // Vertex 5 has only the degenerate face: the direction from the centre of the bounds.
    assert_normal(mesh.normals[4], [1.5, -0.5, 0.0]);
}

#[test]
fn obj_zero_and_nan_normals_are_recomputed() {
    let mesh = load("obj_bad_normals.obj");
    assert_unit_normals(&mesh);
    for normal in &mesh.normals {
        assert_normal(*normal, [0.0, 0.0, 1.0]);
    }
    // Once repaired, the two copies of vertex 2 are the same vertex.
    assert_eq!(mesh.positions.len(), 4);
}

#[test]
fn obj_faces_without_normals_make_all_normals_computed() {
    let mesh = load("obj_mixed_normals.obj");
    for normal in &mesh.normals {
        assert_normal(*normal, [0.0, 0.0, 1.0]);
    }
}

#[test]
fn obj_errors_name_file_and_line() {
    let error = load_error("obj_nan.obj", Some(2));
    assert!(matches!(error, ModelError::NotFinite { .. }), "{error:?}");
    let error = load_error("obj_bad_face.obj", Some(5));
    assert!(matches!(error, ModelError::Obj { .. }), "{error:?}");
    let error = load_error("obj_out_of_bounds.obj", Some(5));
    assert!(error.to_string().contains("out of bounds"), "{error}");
    let error = load_error("obj_no_faces.obj", None);
    assert!(matches!(error, ModelError::NoTriangles { .. }), "{error:?}");
    let error = load_error("does_not_exist.obj", None);
    assert!(matches!(error, ModelError::Read { .. }), "{error:?}");
}

#[test]
fn vertex_normals_are_never_zero_or_nan() {
    // Every face degenerate, and a vertex no face uses.
    let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.0, 0.0], [5.0; 3]];
    let normals = model::vertex_normals(&positions, &[[0, 1, 2], [1, 3, 2], [0, 0, 0], [0, 1, 9]]);
    assert_eq!(normals.len(), positions.len());
    for normal in normals {
        assert!((vec(normal).length() - 1.0).abs() < 1e-5, "{normal:?}");
    }
}

// The built-in teapot.

/// The corpus of real student files, where this checkout has it (see `support`).
fn corpus() -> Option<PathBuf> {
    crate::support::corpus("model")
}

fn course_teapot(corpus: &Path) -> Mesh {
    let path = corpus.join("models/ChangJin-Lee__GLSL_Shader_teapot__teapot.obj");
    model::load(&path).expect("the course's teapot loads")
}

#[test]
fn reference_teapot_is_what_the_generator_writes() {
    let mut generated = Vec::new();
    model::write_course_format(&model::teapot(model::BUILTIN_SEGMENTS), &mut generated).unwrap();
    let generated = String::from_utf8(generated).unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/teapot.obj");
    if std::env::var_os("SHADEGRADE_REGENERATE").is_some_and(|value| value == "1") {
        std::fs::write(&path, &generated).unwrap();
        println!("regenerated {}", path.display());
        return;
    }
    // A checkout that turned the line endings into CRLF is still up to date.
    let on_disk = std::fs::read_to_string(&path).unwrap().replace("\r\n", "\n");
    assert!(
        on_disk == generated,
        "reference/teapot.obj is not what model::teapot() generates; rewrite it with \
         SHADEGRADE_REGENERATE=1 cargo test --test tests model::reference_teapot"
    );
    let built_in = model::builtin_teapot();
    let parsed = model::parse(&path, generated.as_bytes()).unwrap();
    assert_eq!(built_in, parsed, "the binary was built with an older reference/teapot.obj");
}

#[test]
fn builtin_teapot_is_close_to_the_generator() {
    let built_in = model::builtin_teapot();
    let generated = model::teapot(model::BUILTIN_SEGMENTS);
    assert_eq!(built_in.triangles, generated.triangles);
    for (a, b) in built_in.positions.iter().zip(&generated.positions) {
        assert!(vec(*a).distance(vec(*b)) < 1e-4, "{a:?} {b:?}");
    }
    for (a, b) in built_in.normals.iter().zip(&generated.normals) {
        assert!(vec(*a).distance(vec(*b)) < 1e-5, "{a:?} {b:?}");
    }
}

/// Each edge and the number of triangles that share it.
fn edge_uses(mesh: &Mesh) -> std::collections::HashMap<(u32, u32), u32> {
    let mut uses = std::collections::HashMap::new();
    for triangle in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (triangle[k], triangle[(k + 1) % 3]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    uses
}

#[test]
fn teapot_is_watertight_where_the_real_one_is() {
    for segments in [3, 4, model::BUILTIN_SEGMENTS, 9] {
        let mesh = model::teapot(segments);
        assert_unit_normals(&mesh);
        let uses = edge_uses(&mesh);
        assert!(uses.values().all(|&n| n <= 2), "an edge is shared by more than 2 triangles");
        // The openings: the lid's edge and the rim's inner edge (4 patches each), both ends of
        // the handle and of the spout (2 patches each).
        let boundary = uses.values().filter(|&&n| n == 1).count();
        assert_eq!(boundary as u32, 16 * segments, "boundary edges at {segments} segments");
        // No degenerate triangle, and every triangle is counter-clockwise around its normals.
        for triangle in &mesh.triangles {
            let [a, b, c] = triangle.map(|i| vec(mesh.positions[i as usize]));
            let face = (b - a).cross(c - a);
            assert!(face.length() > 1e-6, "degenerate triangle {triangle:?}");
            let normals: glam::Vec3 = triangle.iter().map(|&i| vec(mesh.normals[i as usize])).sum();
            assert!(face.dot(normals) > 0.0, "triangle {triangle:?} is clockwise");
        }
    }
    let mesh = model::teapot(model::BUILTIN_SEGMENTS);
    println!(
        "teapot({}): {} vertices, {} triangles",
        model::BUILTIN_SEGMENTS,
        mesh.positions.len(),
        mesh.triangles.len()
    );
}

/// The index of the vertex of `mesh` nearest to `point`.
fn nearest(mesh: &Mesh, point: glam::Vec3) -> usize {
    let distance = |i: usize| vec(mesh.positions[i]).distance_squared(point);
    (0..mesh.positions.len()).min_by(|&a, &b| distance(a).total_cmp(&distance(b))).unwrap()
}

/// The value below which `fraction` of `values` lie.
fn percentile(values: &mut [f32], fraction: f32) -> f32 {
    values.sort_by(f32::total_cmp);
    values[((values.len() - 1) as f32 * fraction).round() as usize]
}

fn mean(values: &[f32]) -> f32 {
    values.iter().sum::<f32>() / values.len() as f32
}

#[test]
fn teapot_reproduces_the_course_teapot() {
    let Some(corpus) = corpus() else { return };
    let course = course_teapot(&corpus);
    // At the course's own tessellation (4 x 4 quads per patch) the vertices are the same.
    let ours = model::teapot(4);
    assert_eq!(ours.positions.len(), course.positions.len());
    let mut distances = Vec::new();
    let mut angles = Vec::new();
    for (position, normal) in course.positions.iter().zip(&course.normals) {
        let nearest = nearest(&ours, vec(*position));
        let distance = vec(ours.positions[nearest]).distance(vec(*position));
        distances.push(distance);
        if distance < 0.01 {
            angles.push(angle(ours.normals[nearest], *normal));
        }
    }
    // All but the 12 vertices around the course data's slip in Newell's control point 17.
    let off = distances.iter().filter(|&&d| d > 0.001).count();
    let worst = percentile(&mut distances, 1.0);
    println!("teapot(4) against the course: {off} vertices off by more than 0.001, worst {worst}");
    assert_eq!(off, 12);
    assert!(worst < 1.1, "{worst}");
    // The course's normals come from its faces (weighted by corner angle), ours from the
    // surface; they differ most at the lid's edge, a boundary where the face average is
    // one-sided, and on the coarse knob.
    let (median, mean) = (percentile(&mut angles, 0.5), mean(&angles));
    println!("normal angle at matching vertices: median {median:.2}, mean {mean:.2} degrees");
    assert!(median < 6.0 && mean < 10.0, "median {median}, mean {mean}");
}

#[test]
fn builtin_teapot_matches_the_course_teapot() {
    let Some(corpus) = corpus() else { return };
    let course = course_teapot(&corpus);
    let ours = model::builtin_teapot();

    // The same frame: the same bounds, measured within 0.025% (0.1% allowed).
    let extent = |mesh: &Mesh| {
        let (min, max) = mesh.bounds();
        vec(max) - vec(min)
    };
    let ratios = extent(&ours) / extent(&course);
    println!("extent ratios (built-in / course): {ratios}");
    assert!((ratios - glam::Vec3::ONE).abs().max_element() < 0.001, "{ratios}");
    let (course_min, _) = course.bounds();
    let (ours_min, _) = ours.bounds();
    let corners = vec(course_min).distance(vec(ours_min));
    println!("lowest corners {corners:.6} apart");
    // Measured under 0.0001 (printed 0.0000 at four places), on a teapot about 3 across.
    assert!(corners < 0.001, "{corners}");

    // Y up, the spout towards +X, in both.
    for mesh in [&course, &ours] {
        let (min, max) = mesh.bounds();
        let center = (vec(min) + vec(max)) / 2.0;
        let extreme = |axis: usize, sign: f32| {
            let key = |i: usize| sign * mesh.positions[i][axis];
            (0..mesh.positions.len()).max_by(|&a, &b| key(a).total_cmp(&key(b))).unwrap()
        };
        let (top, bottom, spout) = (extreme(1, 1.0), extreme(1, -1.0), extreme(0, 1.0));
        assert!(mesh.normals[top][1] > 0.99, "the top of the lid faces up");
        assert!(mesh.normals[bottom][1] < -0.99, "the bottom faces down");
        assert!(mesh.positions[spout][1] > center[1], "the spout's tip is high, at +X");
        assert!(max[0] - center[0] > 0.0 && (max[0] - 0.831) > (0.831 - min[0]));
    }

    // Normals point the same way: outward from the centroid about as often, and like those
    // of the nearest course vertex.
    let outward = |mesh: &Mesh| {
        let centroid: glam::Vec3 = mesh.positions.iter().map(|p| vec(*p)).sum::<glam::Vec3>()
            / mesh.positions.len() as f32;
        let out = mesh.positions.iter().zip(&mesh.normals);
        out.filter(|(p, n)| vec(**n).dot(vec(**p) - centroid) > 0.0).count() as f32
            / mesh.positions.len() as f32
    };
    let (ours_out, course_out) = (outward(&ours), outward(&course));
    println!(
        "normals pointing away from the centroid: built-in {ours_out:.3}, course {course_out:.3}"
    );
    // Measured 0.775 and 0.783.
    assert!((ours_out - course_out).abs() < 0.015, "{ours_out} {course_out}");
    let mut angles: Vec<f32> = ours
        .positions
        .iter()
        .zip(&ours.normals)
        .map(|(position, normal)| angle(*normal, course.normals[nearest(&course, vec(*position))]))
        .collect();
    let mean = mean(&angles);
    let (median, p90) = (percentile(&mut angles, 0.5), percentile(&mut angles, 0.9));
    println!(
        "normal angle to the nearest course vertex: mean {mean:.1}, median {median:.1}, \
         90th percentile {p90:.1} degrees"
    );
    assert!(median < 15.0 && p90 < 45.0, "median {median}, 90th percentile {p90}");
}

#[test]
fn computed_normals_match_the_course_teapot_normals() {
    let Some(corpus) = corpus() else { return };
    let course = course_teapot(&corpus);
    let computed = model::vertex_normals(&course.positions, &course.triangles);
    assert_unit_normals(&Mesh { normals: computed.clone(), ..course.clone() });
    // The course's file is wound clockwise; the computed normals still point outward.
    let mut angles: Vec<f32> =
        computed.iter().zip(&course.normals).map(|(a, b)| angle(*a, *b)).collect();
    let mean = mean(&angles);
    let (median, p90) = (percentile(&mut angles, 0.5), percentile(&mut angles, 0.9));
    println!(
        "computed against the course's own normals: mean {mean:.2}, median {median:.2}, \
         90th percentile {p90:.2} degrees"
    );
    // The course's are weighted by corner angle, the lecture's are not, hence a few degrees.
    assert!(mean < 3.5 && median < 1.5 && p90 < 8.0, "{mean} {median} {p90}");
}

/// The triangles a MANIFEST row announces, from its face count and face type.
fn manifest_triangles(face_count: usize, face_type: &str) -> usize {
    if face_type.starts_with("triangles") {
        face_count
    } else if face_type.starts_with("quads") {
        2 * face_count
    } else {
        // "mixed: 7676 quads + 352 triangles"
        let numbers: Vec<usize> =
            face_type.split_whitespace().filter_map(|word| word.parse().ok()).collect();
        let [quads, triangles] = numbers[..] else { panic!("face type {face_type:?}") };
        assert_eq!(quads + triangles, face_count);
        2 * quads + triangles
    }
}

/// The distinct positions of the `v` lines of a Wavefront file.
fn distinct_obj_positions(path: &Path) -> (usize, usize) {
    let text = String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned();
    let positions: Vec<[u32; 3]> = text
        .lines()
        .filter_map(|line| line.strip_prefix("v "))
        .map(|rest| {
            let numbers: Vec<f32> = rest.split_whitespace().map(|f| f.parse().unwrap()).collect();
            [numbers[0], numbers[1], numbers[2]].map(f32::to_bits)
        })
        .collect();
    let distinct: std::collections::HashSet<_> = positions.iter().collect();
    (positions.len(), distinct.len())
}

#[test]
fn every_corpus_model_loads_or_names_file_and_line() {
    let Some(corpus) = corpus() else { return };
    let manifest = std::fs::read_to_string(corpus.join("MANIFEST.tsv")).unwrap();
    let mut n_models = 0;
    for row in manifest.lines().skip(1) {
        let fields: Vec<&str> = row.split('\t').collect();
        if !fields[0].starts_with("models/") {
            continue;
        }
        n_models += 1;
        let path = corpus.join(fields[0]);
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let mesh = match model::load(&path) {
            Ok(mesh) => mesh,
            Err(error) => {
                println!("{name}: {error}");
                assert!(error.line().is_some(), "{error}");
                assert!(error.to_string().contains(&name), "{error}");
                continue;
            }
        };
        let vertex_count: usize = fields[6].parse().unwrap();
        let face_count: usize = fields[7].parse().unwrap();
        assert_eq!(mesh.triangles.len(), manifest_triangles(face_count, fields[10]), "{name}");
        let distinct: std::collections::HashSet<[u32; 3]> =
            mesh.positions.iter().map(|p| p.map(f32::to_bits)).collect();
        if model::detect_format(&String::from_utf8_lossy(&std::fs::read(&path).unwrap()))
            == model::Format::Course
        {
            assert_eq!(mesh.positions.len(), vertex_count, "{name}");
        } else {
            // No position is lost or invented (files repeat some positions at seams).
            let (v_lines, distinct_in_file) = distinct_obj_positions(&path);
            assert_eq!(v_lines, vertex_count, "{name}: the MANIFEST counts `v` lines");
            assert_eq!(distinct.len(), distinct_in_file, "{name}");
        }
        assert_unit_normals(&mesh);
        println!(
            "{name}: {} vertices ({} distinct positions), {} triangles",
            mesh.positions.len(),
            distinct.len(),
            mesh.triangles.len()
        );
    }
    let in_folder = std::fs::read_dir(corpus.join("models")).unwrap().count();
    assert_eq!(n_models, in_folder, "every model file has a MANIFEST row");
}
