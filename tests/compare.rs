//! The image comparisons the checks and the difference images rest on: the edge mask within a
//! region is the whole image's mask cut to it, and FLIP over the models' bounds is FLIP over
//! the whole image.

use shadegrade::compare;
use shadegrade::phong::mistakes::CATALOGUE;
use shadegrade::render::Bounds;

/// A reproducible pseudo-random mask with blobs (a few rectangles), so that it has edges of
/// every direction, touching the image border too.
fn blob_mask(seed: u64, width: u32, height: u32) -> Vec<bool> {
    let mut state = seed;
    let mut next = |below: u32| {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) % u64::from(below)) as u32
    };
    let mut mask = vec![false; (width * height) as usize];
    for _ in 0..6 {
        let (x0, y0) = (next(width), next(height));
        let (x1, y1) =
            ((x0 + 1 + next(width / 2)).min(width), (y0 + 1 + next(height / 2)).min(height));
        for y in y0..y1 {
            for x in x0..x1 {
                mask[(y * width + x) as usize] ^= true;
            }
        }
    }
    mask
}

/// The edge mask by its definition, pixel by pixel: a pixel is marked when a change of
/// coverage between some (x, y) and its right or lower neighbour lies close enough that the
/// square from (x - r, y - r) to (x + 1 + r, y + 1 + r) holds it.
fn edge_mask_by_definition(masks: &[&[bool]], width: u32, height: u32, r: i64) -> Vec<bool> {
    let (w, h) = (i64::from(width), i64::from(height));
    let at = |mask: &[bool], x: i64, y: i64| mask[(y * w + x) as usize];
    let changes = |x: i64, y: i64| {
        masks.iter().any(|mask| {
            (x + 1 < w && at(mask, x + 1, y) != at(mask, x, y))
                || (y + 1 < h && at(mask, x, y + 1) != at(mask, x, y))
        })
    };
    let mut edge = Vec::new();
    for py in 0..h {
        for px in 0..w {
            let near = (py - r - 1..=py + r).any(|y| {
                (px - r - 1..=px + r).any(|x| x >= 0 && y >= 0 && x < w && y < h && changes(x, y))
            });
            edge.push(near);
        }
    }
    edge
}

#[test]
fn the_edge_mask_is_its_definition_on_wide_rows() {
    // Rows wider than the 32-pixel runs the mask is scanned in, blobs touching every border.
    for (seed, (width, height)) in [(1, (100, 40)), (2, (65, 33)), (3, (33, 70))] {
        let a = blob_mask(seed, width, height);
        let b = blob_mask(seed + 500, width, height);
        for radius in [0, 1, 2] {
            let mask = compare::edge_mask(&[&a, &b], width, height, radius);
            let expected = edge_mask_by_definition(&[&a, &b], width, height, i64::from(radius));
            assert_eq!(mask, expected, "seed {seed}, {width} x {height}, radius {radius}");
            assert!(mask.iter().any(|&edge| edge) && !mask.iter().all(|&edge| edge));
        }
    }
}

#[test]
fn the_edge_mask_within_a_region_is_the_whole_mask_cut_to_it() {
    let (width, height) = (37, 29);
    for seed in 0..40 {
        let a = blob_mask(seed, width, height);
        let b = blob_mask(seed + 1000, width, height);
        for radius in [0, 1, 2] {
            let whole = compare::edge_mask(&[&a, &b], width, height, radius);
            let regions = [
                Bounds { x0: 0, y0: 0, x1: width, y1: height },
                Bounds { x0: 5, y0: 3, x1: 20, y1: 17 },
                Bounds { x0: 30, y0: 20, x1: 37, y1: 29 },
                Bounds { x0: 0, y0: 10, x1: 1, y1: 11 },
            ];
            for region in regions {
                let within = compare::edge_mask_within(&[&a, &b], width, height, radius, region);
                let cut: Vec<bool> =
                    region.rows(width).flat_map(|row| whole[row].to_vec()).collect();
                assert_eq!(within, cut, "seed {seed}, radius {radius}, {region:?}");
            }
        }
    }
}

/// A catalogue mistake graded as a student's program is: its frames, one a rubric scene.
fn graded_mistake(id: shadegrade::grade::MistakeId, name: &str) -> shadegrade::grade::Graded {
    let mistake = CATALOGUE.iter().find(|m| m.id == id).expect("in the catalogue");
    let (vertex, fragment) = mistake.shaders();
    let (result, graded) = crate::grade::grade_shaders_with_frames(name, &vertex, &fragment);
    assert_eq!(result.status, shadegrade::grade::Status::Graded);
    graded
}

#[test]
fn flip_over_the_bounds_is_flip_over_the_whole_image() {
    // A rubric scene as the reference and as a mistake draw it: they differ all over the
    // teapot, the case the difference images are made for.
    let graded = graded_mistake(shadegrade::grade::MistakeId::LightVectorReversed, "flip_bounds");
    let grader = crate::grade::grader().lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let scene = grader
        .scenes()
        .iter()
        .position(|s| s.scene.name == "diffuse_ambient_1")
        .expect("a rubric scene");
    let (student, reference) = (&graded.frames[scene], &grader.reference_frames()[scene]);
    let (width, height) = (student.width, student.height);
    let region = Bounds::union(student.bounds, reference.bounds).expect("the teapot is drawn");
    assert!(
        u64::from(region.width() + 2 * compare::FLIP_REACH)
            * u64::from(region.height() + 2 * compare::FLIP_REACH)
            < u64::from(width) * u64::from(height),
        "the test must crop something: {region:?} in {width} x {height}"
    );

    let (whole, whole_mean) =
        compare::flip_heat_map(&reference.rgba8, &student.rgba8, width, height);
    let (within, within_mean) = compare::flip_heat_map_within(
        &reference.rgba8,
        &student.rgba8,
        width,
        height,
        Some(region),
        None,
    );
    // The same with the reference filtered once over its own bounds, as --out does for a
    // class: the same bytes and mean.
    let filtered = compare::FlipReference::new(
        &reference.rgba8,
        width,
        height,
        reference.bounds.expect("the reference draws"),
    );
    let (cached, cached_mean) = compare::flip_heat_map_within(
        &reference.rgba8,
        &student.rgba8,
        width,
        height,
        Some(region),
        Some(&filtered),
    );
    assert_eq!((cached, cached_mean), (within.clone(), within_mean));
    assert!(whole_mean > 0.05, "the images differ: FLIP mean {whole_mean}");
    assert!((whole_mean - within_mean).abs() <= 1e-6 * whole_mean, "{whole_mean} vs {within_mean}");
    let differing = whole.iter().zip(&within).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "heat map bytes that differ");

    // The plain difference image over the bounds is the whole image's, bytes and mean.
    let plain = compare::difference_heat_map(&reference.rgba8, &student.rgba8);
    assert!(plain.1 > 0.0, "the images differ");
    let plain_within =
        compare::difference_heat_map_within(&reference.rgba8, &student.rgba8, width, Some(region));
    assert!(plain_within == plain, "the plain difference over the bounds differs");

    // Identical images: no FLIP at all, a black map.
    let (same, mean) = compare::flip_heat_map_within(
        &reference.rgba8,
        &reference.rgba8,
        width,
        height,
        None,
        None,
    );
    assert_eq!(mean, 0.0);
    let black = compare::heat_map(&[0.0], 1, 1);
    assert!(same.chunks_exact(4).all(|pixel| pixel == black.as_slice()));
}

/// A mask drawn as text, `#` for true, one line a row (blank lines and indentation ignored).
fn drawn(rows: &str) -> Vec<bool> {
    rows.lines()
        .map(str::trim)
        .filter(|row| !row.is_empty())
        .flat_map(|row| row.chars().map(|c| c == '#'))
        .collect()
}

/// The edge mask of a 2 x 2 square, drawn by hand from the rule in `compare::edge_mask_within`:
/// a coverage change between a pixel and its right or lower neighbour marks the square of side
/// 2 + 2r whose upper-left corner is r pixels up and left of that pixel (so a change marks one
/// row or column more below and right of it than above and left). Not derived from
/// `edge_mask`: an oracle for both, which would also agree if both marked nothing.
#[test]
fn the_edge_mask_of_a_square_is_the_one_drawn_by_hand() {
    let (width, height) = (8, 7);
    let coverage = drawn(
        "
        ........
        ........
        ..##....
        ..##....
        ........
        ........
        ........",
    );
    let radius_0 = drawn(
        "
        ........
        ..###...
        .####...
        .####...
        .####...
        ........
        ........",
    );
    let radius_1 = drawn(
        "
        .#####..
        ######..
        ######..
        ######..
        ######..
        ######..
        ........",
    );
    let whole = Bounds { x0: 0, y0: 0, x1: width, y1: height };
    assert_eq!(compare::edge_mask_within(&[&coverage], width, height, 0, whole), radius_0);
    assert_eq!(compare::edge_mask_within(&[&coverage], width, height, 1, whole), radius_1);
    assert_eq!(compare::edge_mask(&[&coverage], width, height, 1), radius_1);
    // A region: the rows and columns of the whole mask inside it, row by row.
    let region = Bounds { x0: 4, y0: 0, x1: 7, y1: 2 };
    let cut = drawn("##. \n ##.");
    assert_eq!(compare::edge_mask_within(&[&coverage], width, height, 1, region), cut);
    // Two masks: the union of their edges; no change at all marks nothing.
    let empty = vec![false; (width * height) as usize];
    let full = vec![true; (width * height) as usize];
    assert_eq!(compare::edge_mask_within(&[&empty, &coverage], width, height, 0, whole), radius_0);
    assert_eq!(compare::edge_mask_within(&[&empty, &full], width, height, 1, whole), empty);
}

/// NVIDIA's C++ FLIP (through `nv-flip`) on RGBA images: the oracle for `compare::flip`.
fn nvidia_flip(reference: &[u8], test: &[u8], width: u32, height: u32) -> Vec<f32> {
    let rgb = |image: &[u8]| -> Vec<u8> {
        image.chunks_exact(4).flat_map(|pixel| [pixel[0], pixel[1], pixel[2]]).collect()
    };
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let test = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

/// Our FLIP map is NVIDIA's: the same bits where both call glibc's `powf` and `expf`, which
/// is how `compare::flip` is written (the same operations in the same order); within a
/// millionth elsewhere.
fn assert_flip_is_nvidias(case: &str, reference: &[u8], test: &[u8], width: u32, height: u32) {
    let ours = compare::flip_map(reference, test, width, height);
    let theirs = nvidia_flip(reference, test, width, height);
    assert_eq!(ours.len(), theirs.len(), "{case}: map sizes");
    let exact = cfg!(all(target_os = "linux", target_env = "gnu"));
    let mut worst: Option<(usize, f32, f32)> = None;
    let mut differing = 0;
    for (index, (&a, &b)) in ours.iter().zip(&theirs).enumerate() {
        let same = if exact { a.to_bits() == b.to_bits() } else { (a - b).abs() <= 1e-6 };
        if !same {
            differing += 1;
            if worst.is_none_or(|(_, x, y)| (a - b).abs() > (x - y).abs()) {
                worst = Some((index, a, b));
            }
        }
    }
    if let Some((index, a, b)) = worst {
        panic!(
            "{case}: {differing} of {} FLIP values differ from nv-flip's; the largest at pixel \
             ({}, {}): {a} (ours) against {b}",
            ours.len(),
            index % width as usize,
            index / width as usize
        );
    }
}

/// Reproducible pseudo-random RGBA images, alpha 255.
fn noise(seed: u64, width: u32, height: u32, levels: u32) -> Vec<u8> {
    let mut state = seed;
    (0..width * height * 4)
        .map(|index| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            if index % 4 == 3 {
                255
            } else {
                (((state >> 33) % u64::from(levels)) * 255 / u64::from(levels - 1)) as u8
            }
        })
        .collect()
}

#[test]
fn flip_is_nvidias_flip_on_a_graded_scene() {
    // A rubric scene as the reference and as a mistake draw it, at grading's resolution.
    let graded = graded_mistake(shadegrade::grade::MistakeId::AttenuationOnAmbient, "flip_oracle");
    let grader = crate::grade::grader().lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    // The scenes where the mistake shows (attenuation on ambient shows only where the
    // ambient term is lit), three of them: FLIP at 500 x 500 takes a while in a debug build.
    let differing: Vec<_> = grader
        .scenes()
        .iter()
        .zip(graded.frames.iter().zip(grader.reference_frames()))
        .filter(|(_, (student, reference))| student.rgba8 != reference.rgba8)
        .take(3)
        .collect();
    assert_eq!(differing.len(), 3, "scenes where the mistake shows");
    for (scene, (student, reference)) in differing {
        let (width, height) = (student.width, student.height);
        assert_flip_is_nvidias(&scene.scene.name, &reference.rgba8, &student.rgba8, width, height);
        let map = compare::flip_map(&reference.rgba8, &student.rgba8, width, height);
        assert!(map.iter().any(|&value| value > 0.1), "{}: the images differ", scene.scene.name);
    }
}

#[test]
fn flip_is_nvidias_flip_on_noise_flat_and_tiny_images() {
    // Noise of every kind of contrast, at sizes smaller than the filters (21 and 19 taps, so
    // every tap is an edge pixel repeated) and larger.
    for (seed, (width, height)) in
        [(1, 1), (1, 30), (30, 1), (7, 5), (2, 40), (64, 48), (101, 37)].into_iter().enumerate()
    {
        for levels in [2, 5, 256] {
            let seed = seed as u64 * 10 + u64::from(levels);
            let (a, b) =
                (noise(seed, width, height, levels), noise(seed + 1, width, height, levels));
            assert_flip_is_nvidias(
                &format!("noise {width}x{height}/{levels}"),
                &a,
                &b,
                width,
                height,
            );
            // One image against itself: all 0 (and the shortcut for equal colours is taken).
            assert_flip_is_nvidias(&format!("same {width}x{height}"), &a, &a, width, height);
        }
    }
    // Flat images, black against white and every grey step against its neighbour.
    let flat = |value: u8| -> Vec<u8> { [value, value, value, 255].repeat(16 * 16) };
    assert_flip_is_nvidias("black, white", &flat(0), &flat(255), 16, 16);
    for value in 0..255u8 {
        assert_flip_is_nvidias(&format!("grey {value}"), &flat(value), &flat(value + 1), 16, 16);
    }
    // One pixel that differs on a flat field: an error that fades out with distance.
    let mut dot = flat(128);
    dot[(8 * 16 + 8) * 4] = 255;
    assert_flip_is_nvidias("a dot", &flat(128), &dot, 16, 16);
    let map = compare::flip_map(&flat(128), &dot, 16, 16);
    assert!(map[8 * 16 + 8] > map[8 * 16 + 12] && map[8 * 16 + 12] > 0.0, "{map:?}");
}

#[test]
fn the_heat_map_is_nvidias_magma() {
    // Every value from 0 to 1 in steps finer than the table's, and a little past 1.
    let values: Vec<f32> = (0..=1100).map(|step| step as f32 / 1000.0).collect();
    let width = values.len() as u32;
    let ours = compare::heat_map(&values, width, 1);
    let theirs = nv_flip::FlipImageFloat::with_data(width, 1, &values)
        .apply_color_lut(&nv_flip::magma_lut())
        .to_vec();
    let theirs: Vec<u8> =
        theirs.chunks_exact(3).flat_map(|pixel| [pixel[0], pixel[1], pixel[2], 255]).collect();
    assert_eq!(ours, theirs);
    assert_eq!(&ours[..4], &[0, 0, 4, 255], "0 is (nearly) black");
}

#[test]
fn flip_against_a_reference_filtered_once_is_flip() {
    // The same noise images as one map, and the test image's part against the reference
    // filtered whole (with its Lab computed for every pixel, as a class's reference is):
    // inside, where the crop's repeated edge pixels are what the whole image has, the same
    // values. Here the two images are the same flat grey outside the crop's inner part.
    let (width, height) = (90, 70);
    let flat = [100u8, 120, 140, 255].repeat((width * height) as usize);
    let (mut reference, mut test) = (flat.clone(), flat.clone());
    let inner = Bounds { x0: 30, y0: 20, x1: 61, y1: 45 };
    let (a, b) = (noise(7, width, height, 256), noise(8, width, height, 256));
    for row in inner.rows(width) {
        reference[row.start * 4..row.end * 4].copy_from_slice(&a[row.start * 4..row.end * 4]);
        test[row.start * 4..row.end * 4].copy_from_slice(&b[row.start * 4..row.end * 4]);
    }
    let whole = compare::flip_map(&reference, &test, width, height);
    let ppd = compare::flip::DEFAULT_PIXELS_PER_DEGREE;
    let side = compare::flip::Side::new(&reference, width, height, ppd, true);
    assert_eq!(
        compare::flip::against(
            &side,
            [0, 0],
            &compare::flip::Side::new(&test, width, height, ppd, false)
        ),
        whole
    );
    let crop = inner.grown(compare::FLIP_REACH, width, height);
    let cut: Vec<u8> =
        crop.rows(width).flat_map(|row| test[row.start * 4..row.end * 4].to_vec()).collect();
    let test_side = compare::flip::Side::new(&cut, crop.width(), crop.height(), ppd, false);
    let part = compare::flip::against(&side, [crop.x0, crop.y0], &test_side);
    let expected: Vec<f32> = crop.rows(width).flat_map(|row| whole[row].to_vec()).collect();
    assert_eq!(part, expected);
    assert!(whole.iter().any(|&value| value > 0.5), "the noise differs");
}
