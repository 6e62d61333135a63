//! What a name says: the words of an identifier, with the abbreviations students use spelled
//! out (`uLightPos` says light and position, `Ka` material and ambient, `uMVP` model, view and
//! projection), and how well those words read as a role.
//!
//! A role's readings are written in the rubric, main word first (`"position light"`). A name
//! reads as a role when it says the main word; each other word of the reading it says counts
//! for it, and each word it says that belongs to another meaning counts against it (`viewPos`
//! says position, but also view: it is the eye, not the light). This vocabulary is language,
//! not a course's policy: it lives here, and the rubric's readings use its words.
//!
//! Tests: `tests/bind.rs`.

/// The words that carry a meaning. A name's word outside this list (`color`, `matrix`,
/// `strength`, a prefix) neither helps nor hurts a reading.
const CONCEPTS: &[&str] = &[
    "light",
    "position",
    "ambient",
    "diffuse",
    "specular",
    "attenuation",
    "material",
    "model",
    "view",
    "projection",
    "normal",
    "scale",
    "translate",
    "shininess",
    "direction",
    "constant",
    "linear",
    "quadratic",
    "product",
    "inverse",
    "texture",
    "time",
    "fog",
];

/// Spellings of one word, and abbreviations of several. Single letters and `mat` are read in
/// [`words`], which knows whether the name is a matrix.
const SPELLINGS: &[(&str, &[&str])] = &[
    ("light", &["light"]),
    ("lights", &["light"]),
    ("lgt", &["light"]),
    ("lamp", &["light"]),
    ("source", &["light"]),
    ("pos", &["position"]),
    ("position", &["position"]),
    ("positions", &["position"]),
    ("location", &["position"]),
    ("amb", &["ambient"]),
    ("ambi", &["ambient"]),
    ("ambient", &["ambient"]),
    ("dif", &["diffuse"]),
    ("diff", &["diffuse"]),
    ("diffuse", &["diffuse"]),
    ("spec", &["specular"]),
    ("specular", &["specular"]),
    ("att", &["attenuation"]),
    ("attn", &["attenuation"]),
    ("atten", &["attenuation"]),
    ("attenuation", &["attenuation"]),
    ("material", &["material"]),
    ("mtl", &["material"]),
    ("object", &["material"]),
    ("obj", &["material"]),
    ("surface", &["material"]),
    ("color", &["color"]),
    ("colour", &["color"]),
    ("col", &["color"]),
    ("intensity", &["color"]),
    ("ka", &["material", "ambient"]),
    ("kd", &["material", "diffuse"]),
    ("ks", &["material", "specular"]),
    ("la", &["light", "ambient"]),
    ("ia", &["light", "ambient"]),
    ("ld", &["light", "diffuse"]),
    ("ls", &["light", "specular"]),
    ("kc", &["constant", "attenuation"]),
    ("kl", &["linear", "attenuation"]),
    ("kq", &["quadratic", "attenuation"]),
    ("model", &["model"]),
    ("modeling", &["model"]),
    ("modelling", &["model"]),
    ("world", &["model"]),
    ("transform", &["model"]),
    ("ctm", &["model"]),
    ("view", &["view"]),
    ("viewing", &["view"]),
    ("camera", &["view"]),
    ("cam", &["view"]),
    ("eye", &["view"]),
    ("lookat", &["view"]),
    ("projection", &["projection"]),
    ("proj", &["projection"]),
    ("persp", &["projection"]),
    ("perspective", &["projection"]),
    ("mvp", &["model", "view", "projection"]),
    ("mv", &["model", "view"]),
    ("matrix", &["matrix"]),
    ("mtx", &["matrix"]),
    ("normal", &["normal"]),
    ("normals", &["normal"]),
    ("norm", &["normal"]),
    ("nrm", &["normal"]),
    ("inv", &["inverse"]),
    ("inverse", &["inverse"]),
    ("scale", &["scale"]),
    ("scaling", &["scale"]),
    ("translate", &["translate"]),
    ("translation", &["translate"]),
    ("shininess", &["shininess"]),
    ("shine", &["shininess"]),
    ("shiny", &["shininess"]),
    ("exponent", &["shininess"]),
    ("direction", &["direction"]),
    ("dir", &["direction"]),
    ("constant", &["constant"]),
    ("const", &["constant"]),
    ("linear", &["linear"]),
    ("lin", &["linear"]),
    ("quadratic", &["quadratic"]),
    ("quad", &["quadratic"]),
    ("product", &["product"]),
    ("prod", &["product"]),
    ("vertex", &["vertex"]),
    ("vertices", &["vertex"]),
    ("vert", &["vertex"]),
    ("verts", &["vertex"]),
    ("texture", &["texture"]),
    ("tex", &["texture"]),
    ("time", &["time"]),
    ("fog", &["fog"]),
];

fn spelling(word: &str) -> Option<&'static [&'static str]> {
    SPELLINGS.iter().find(|(spelled, _)| *spelled == word).map(|(_, meaning)| *meaning)
}

/// The pieces of an identifier: split at `_`, `.`, brackets and digits, and where case changes
/// (`uLightPos` -> u, light, pos; `MVPMatrix` -> mvp, matrix), lower case. Digits are pieces.
fn pieces(name: &str) -> Vec<String> {
    let chars: Vec<char> = name.chars().collect();
    let mut pieces: Vec<String> = Vec::new();
    let mut current = String::new();
    for (index, &c) in chars.iter().enumerate() {
        if !c.is_ascii_alphanumeric() {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            continue;
        }
        if let Some(&previous) = current.chars().last().as_ref() {
            let next = chars.get(index + 1).copied();
            let boundary = (previous.is_ascii_digit() != c.is_ascii_digit())
                || (previous.is_ascii_lowercase() && c.is_ascii_uppercase())
                || (previous.is_ascii_uppercase()
                    && c.is_ascii_uppercase()
                    && next.is_some_and(|next| next.is_ascii_lowercase()));
            if boundary {
                pieces.push(std::mem::take(&mut current));
            }
        }
        current.push(c);
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces.into_iter().map(|piece| piece.to_ascii_lowercase()).collect()
}

/// A lower-case piece read as known words: itself, or a run of known spellings
/// (`lightpos`, `modelview`, `utranslate` after a one-letter prefix).
fn read_piece(piece: &str, matrix: bool, out: &mut Vec<String>) {
    fn known(piece: &str, matrix: bool) -> Option<Vec<&'static str>> {
        if piece == "mat" {
            return Some(vec![if matrix { "matrix" } else { "material" }]);
        }
        spelling(piece).map(<[&str]>::to_vec)
    }
    // A split into known spellings, the longest first piece first.
    fn split(piece: &str, matrix: bool) -> Option<Vec<&'static str>> {
        if piece.is_empty() {
            return Some(Vec::new());
        }
        for end in (2..=piece.len()).rev() {
            if let Some(first) = known(&piece[..end], matrix)
                && let Some(rest) = split(&piece[end..], matrix)
            {
                return Some(first.into_iter().chain(rest).collect());
            }
        }
        None
    }
    if piece.chars().all(|c| c.is_ascii_digit()) {
        out.push(piece.to_owned());
        return;
    }
    if let Some(words) = split(piece, matrix) {
        out.extend(words.into_iter().map(str::to_owned));
        return;
    }
    // `ulightpos`, `vnormal`: a one-letter prefix before known words.
    if piece.len() > 3
        && let Some(words) = split(&piece[1..], matrix)
    {
        out.extend(words.into_iter().map(str::to_owned));
        return;
    }
    out.push(piece.to_owned());
}

/// The words of a C variable that holds a location (`loc_light_pos`, `lightAmbientLocation`):
/// its name's words without the ones that only say it is a location.
pub fn location_words(name: &str) -> Vec<String> {
    let kept: Vec<String> = pieces(name)
        .into_iter()
        .filter(|piece| !matches!(piece.as_str(), "loc" | "location" | "locs" | "uniform"))
        .collect();
    words(&kept.join("_"), false)
}

/// The words a name says, in order. `matrix` says whether the name's type is a matrix: then
/// `m`, `v` and `p` (`m_matrix`, `v_matrix`) and `mat` (`projMat`) are read as model, view,
/// projection and matrix, where elsewhere `mat` is material and single letters are prefixes.
pub fn words(name: &str, matrix: bool) -> Vec<String> {
    let pieces = pieces(name);
    let mut out = Vec::new();
    for piece in &pieces {
        match piece.as_str() {
            "m" if matrix => out.push("model".to_owned()),
            "v" if matrix => out.push("view".to_owned()),
            "p" if matrix => out.push("projection".to_owned()),
            one if one.len() == 1 && !one.chars().all(|c| c.is_ascii_digit()) => {}
            _ => read_piece(piece, matrix, &mut out),
        }
    }
    out
}

/// How well a name's words read as a role with these readings: 0 when not at all, more the
/// better. For each reading whose main word the name says: 2 for each of the reading's words
/// it says, 1 off for each of the reading's concepts it does not say (`model` is more the
/// model matrix than the model-view matrix), 3 off for each concept it says that none of the
/// role's readings has (`viewPos` is not the light's position), and 1 off for a number above
/// 1 (`LightPosition2` is a second light).
pub fn score(readings: &[Vec<String>], name_words: &[String]) -> u32 {
    let role_words: Vec<&String> = readings.iter().flatten().collect();
    let conflicts = name_words
        .iter()
        .filter(|word| CONCEPTS.contains(&word.as_str()) && !role_words.contains(word))
        .count() as i64;
    let later =
        name_words.iter().any(|word| word.parse::<u32>().is_ok_and(|number| number > 1)) as i64;
    readings
        .iter()
        .filter(|reading| reading.first().is_some_and(|main| name_words.contains(main)))
        .map(|reading| {
            let said = reading.iter().filter(|word| name_words.contains(word)).count() as i64;
            let unsaid = reading
                .iter()
                .filter(|word| CONCEPTS.contains(&word.as_str()) && !name_words.contains(word))
                .count() as i64;
            2 * said - unsaid - 3 * conflicts - later
        })
        .max()
        .map_or(0, |best| best.max(0) as u32)
}

/// A rubric reading (`"position light"`) as words.
pub fn reading(text: &str) -> Vec<String> {
    text.split_whitespace().map(str::to_owned).collect()
}
