//! Borderline submissions: the lecture's program with one small, graded error, so that some
//! land near the checks' thresholds, where a preset's resolution and samples can change a
//! verdict. The example class is right or plainly wrong, far from every threshold, so on it
//! every preset agrees with `exact`; this set measures how often a preset changes a verdict
//! where one can change.
//!
//! Two families, each a one-line edit of `reference/hw22.*`:
//! - `brightness_K`: the fragment colour's RGB times K (a slightly wrong material value);
//!   the checks' mean limit of 4 steps in 255 is crossed near K = 0.97;
//! - `distance_S`: the light distance d times S (d measured in a slightly wrong space); it
//!   moves only the attenuated scenes.

use std::path::{Path, PathBuf};

use crate::reference;

/// The factors of each family; `small` (CI) takes a few of them.
fn factors(small: bool) -> (Vec<f64>, Vec<f64>) {
    if small {
        (vec![0.96, 0.97], vec![0.95])
    } else {
        (
            vec![0.95, 0.955, 0.96, 0.965, 0.97, 0.975, 0.98, 0.985, 0.99],
            vec![0.9, 0.925, 0.95, 0.975, 1.025, 1.05, 1.075, 1.1],
        )
    }
}

/// Writes the set under `folder` (one folder of `shader.vert` and `shader.frag` each) and
/// returns `(id, path)` in a fixed order.
pub(super) fn write(folder: &Path, small: bool) -> std::io::Result<Vec<(String, PathBuf)>> {
    const COLOR: &str = "gl_FragColor = vColor;";
    const DISTANCE: &str = "float d = length(light_position.xyz - vPosition.xyz);";
    assert!(
        reference::FRAGMENT_SHADER.contains(COLOR) && reference::VERTEX_SHADER.contains(DISTANCE),
        "the borderline edits must find their lines in reference/hw22.*"
    );
    let (brightness, distance) = factors(small);
    let mut shaders = Vec::new();
    for k in brightness {
        let fragment = reference::FRAGMENT_SHADER
            .replace(COLOR, &format!("gl_FragColor = vec4(vColor.rgb * {k:.3}, vColor.a);"));
        shaders.push((format!("brightness_{k:.3}"), reference::VERTEX_SHADER.to_owned(), fragment));
    }
    for s in distance {
        let vertex = reference::VERTEX_SHADER.replace(
            DISTANCE,
            &format!("float d = {s:.3} * length(light_position.xyz - vPosition.xyz);"),
        );
        shaders.push((format!("distance_{s:.3}"), vertex, reference::FRAGMENT_SHADER.to_owned()));
    }
    let mut entries = Vec::new();
    for (id, vertex, fragment) in shaders {
        let path = folder.join(&id);
        std::fs::create_dir_all(&path)?;
        std::fs::write(path.join("shader.vert"), vertex)?;
        std::fs::write(path.join("shader.frag"), fragment)?;
        entries.push((id, path));
    }
    Ok(entries)
}
