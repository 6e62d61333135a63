//! Shader files: a file that is GLSL as a whole (`phong.vert`), or one that holds both stages
//! behind section markers, as engines split them: `#shader vertex` / `#shader fragment`
//! (TheCherno's style), `#type vertex` (Hazel's), `--Vertex--` / `--Fragment--`.
//! Tests: `tests/intake.rs`.

/// One shader of a shader file: the whole file, or one section of a combined file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Section {
    /// The marker's stage word, lowercase (`vertex`), for a section of a combined file.
    pub label: Option<String>,
    /// The marker line as written (`#shader vertex`), for `stage_reason`.
    pub marker: Option<String>,
    /// Byte range of the section's GLSL in the file: from the line after its marker to the
    /// next marker line.
    pub range: std::ops::Range<usize>,
}

/// The sections of a shader file; the whole file when it has no markers. Text before the
/// first marker belongs to no section, as the engines that use markers ignore it.
pub(crate) fn sections(text: &str) -> Vec<Section> {
    let mut markers: Vec<(std::ops::Range<usize>, String, String)> = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let line_end = line_start + line.len();
        if let Some(label) = marker_label(line.trim()) {
            markers.push((line_start..line_end, label, line.trim().to_owned()));
        }
        line_start = line_end;
    }
    if markers.is_empty() {
        return vec![Section { label: None, marker: None, range: 0..text.len() }];
    }
    markers
        .iter()
        .enumerate()
        .map(|(index, (line, label, marker))| {
            let end = markers.get(index + 1).map_or(text.len(), |(next, _, _)| next.start);
            Section {
                label: Some(label.clone()),
                marker: Some(marker.clone()),
                range: line.end..end,
            }
        })
        .collect()
}

/// The stage word of a marker line, lowercase: `#shader vertex`, `#type fragment`,
/// `--Vertex--`, `-- Fragment --`.
fn marker_label(line: &str) -> Option<String> {
    let word =
        if let Some(rest) = line.strip_prefix("#shader").or_else(|| line.strip_prefix("#type")) {
            rest.trim()
        } else {
            line.strip_prefix("--")?.strip_suffix("--")?.trim()
        };
    let is_word =
        !word.is_empty() && word.len() <= 20 && word.chars().all(|c| c.is_ascii_alphabetic());
    is_word.then(|| word.to_ascii_lowercase())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_split_a_file() {
        let text = "#shader vertex\nvoid main(){}\n#shader fragment\r\nvoid main(){}\n";
        let found = sections(text);
        assert_eq!(found.len(), 2);
        assert_eq!(found[0].label.as_deref(), Some("vertex"));
        assert_eq!(&text[found[0].range.clone()], "void main(){}\n");
        assert_eq!(&text[found[1].range.clone()], "void main(){}\n");
        assert_eq!(
            sections("--Vertex--\na\n-- Fragment --\nb")[1].label.as_deref(),
            Some("fragment")
        );
        assert_eq!(sections("void main() { x--; }\n// -- note --").len(), 1);
        assert_eq!(sections("a").len(), 1);
    }
}
