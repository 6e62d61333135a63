//! From the files of a submission to a [`Submission`]: which files are C and which are GLSL,
//! the shaders of each with their names and stages, where the program uses them, the
//! student's own values, and the notes that explain what was skipped or is missing.
//! Tests: `tests/intake.rs`.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use super::conditionals::{self, Define};
use super::embedded::{self, Mention, Scan};
use super::files::{self, Entry, Root, extension_of, file_name};
use super::lexer::{Lexed, TokenKind, lex};
use super::shader_file;
use super::stage::{self, AnyStage};
use super::values;
use super::{Bracket, HostProblem, IntakeError, ShaderReference, ShaderSource, Stage, Submission};
use crate::diag::{Diagnostic, Severity};
use crate::source::SourceFile;

/// Reads a submission: a folder searched recursively, or a single file alone (see
/// [`files`] for what a submission may read).
pub(super) fn load(path: &Path) -> Result<Submission, IntakeError> {
    let unreadable = |source| IntakeError::Unreadable { path: path.to_owned(), source };
    let mut root = Root::new(path).map_err(unreadable)?;
    let mut submission = Submission { path: path.to_owned(), ..Submission::default() };
    if root.is_folder() {
        read_folder(&mut root, &mut submission);
        assemble(&mut submission, None);
    } else {
        if let Some(file) = root.read_text(path, &mut submission.diagnostics) {
            submission.files.push(file);
        }
        let folder = path.parent().filter(|folder| !folder.as_os_str().is_empty());
        assemble(&mut submission, Some(folder.unwrap_or(Path::new("."))));
    }
    Ok(submission)
}

/// A submission made of files already in memory (the built-in reference shaders), assembled
/// as a folder of those files would be.
pub(super) fn from_files(path: &Path, files: Vec<SourceFile>) -> Submission {
    let mut submission = Submission { path: path.to_owned(), files, ..Submission::default() };
    assemble(&mut submission, None);
    submission
}

/// Reads every C and shader file of a folder, then the other files the programs name
/// (`fopen("shader.txt")`), all from the folder's own entries.
fn read_folder(root: &mut Root, submission: &mut Submission) {
    let listing = root.walk(&mut submission.diagnostics);
    let mut unread = Vec::new();
    for entry in listing {
        let path = match entry {
            Entry::File { path, .. } => path,
            Entry::Skipped { relative, why } => {
                submission.diagnostics.push(files::skipped_note(&relative, why));
                continue;
            }
        };
        let extension = extension_of(&path);
        if files::is_c_extension(&extension) || files::is_shader_extension(&extension) {
            if let Some(file) = root.read_text(&path, &mut submission.diagnostics) {
                submission.files.push(file);
            }
        } else {
            unread.push(path);
        }
    }
    let mentioned: HashSet<String> = submission
        .files
        .iter()
        .flat_map(preliminary_mentions)
        .filter(|mention| mention.include || extension_of(&mention.base_name) == "txt")
        .map(|mention| mention.base_name.to_lowercase())
        .collect();
    for path in unread {
        if mentioned.contains(&file_name(&path).to_lowercase())
            && let Some(file) = root.read_text(&path, &mut submission.diagnostics)
        {
            submission.files.push(file);
        }
    }
}

/// The file names a file mentions, for deciding which files to read.
fn preliminary_mentions(file: &SourceFile) -> Vec<Mention> {
    let mut lexed = lex(&file.text);
    let defines = conditionals::evaluate(&mut lexed);
    let stringify = embedded::stringify_macros(defines.iter());
    embedded::scan(&lexed, &defines, &stringify).mentions
}

/// A C file after lexing and scanning.
struct CFile {
    lexed: Lexed,
    scan: Scan,
}

/// A shader before its name is made unique and its stage decided.
struct Found {
    file: usize,
    text: String,
    map: Vec<u32>,
    name: String,
    /// The stage its name says, and the reason to give.
    name_stage: Option<(AnyStage, String)>,
    /// The C variable the program uses it by, and the token that declares it.
    variable: Option<String>,
    declaration: Option<usize>,
    active: bool,
    embedded: bool,
}

/// Finds the shaders, their references and the student's values in the files read.
/// `beside` is the folder around a single-file submission (see [`note_missing_files`]).
fn assemble(submission: &mut Submission, beside: Option<&Path>) {
    let mut lexed_files: Vec<(Lexed, HashMap<String, Define>)> = submission
        .files
        .iter()
        .map(|file| {
            let mut lexed = lex(&file.text);
            let defines = conditionals::evaluate(&mut lexed);
            (lexed, defines)
        })
        .collect();
    // A stringifying macro defined in one file is used in another (a header).
    let stringify =
        embedded::stringify_macros(lexed_files.iter().flat_map(|(_, defines)| defines.iter()));

    // Which files are C: by extension, or by content when a shader file holds C literals.
    let mut c_files: Vec<Option<CFile>> = Vec::new();
    for (index, (lexed, defines)) in lexed_files.drain(..).enumerate() {
        let extension = extension_of(&submission.files[index].path);
        let scan = embedded::scan(&lexed, &defines, &stringify);
        let is_c = files::is_c_extension(&extension) || !scan.shaders.is_empty();
        c_files.push(is_c.then_some(CFile { lexed, scan }));
    }

    let mut found = Vec::new();
    for (index, c_file) in c_files.iter().enumerate() {
        match c_file {
            Some(c_file) => found.extend(embedded_shaders(submission, index, c_file)),
            None => found.extend(file_shaders(submission, index)),
        }
    }
    drop_switched_off(submission, &mut found);

    let mut declarations: Vec<(Option<String>, Option<usize>)> = Vec::new();
    let mut used_names: HashSet<String> = HashSet::new();
    for shader in found {
        let Some((stage, stage_reason)) = decide_stage(submission, &shader) else { continue };
        let mut name = shader.name.clone();
        let mut copy = 2;
        while used_names.contains(&name) {
            name = format!("{}#{copy}", shader.name);
            copy += 1;
        }
        used_names.insert(name.clone());
        declarations.push((shader.variable, shader.declaration));
        submission.shaders.push(ShaderSource {
            stage,
            name,
            text: shader.text,
            file: shader.file,
            map: shader.map,
            stage_reason,
        });
    }

    find_references(submission, &c_files, &declarations);
    let missing = note_missing_files(submission, &c_files, beside);
    read_student_values(submission, &c_files);
    warn_undefined_own_values(submission);
    if submission.shaders.is_empty() {
        explain_no_shaders(submission, &c_files, &missing);
    } else {
        if missing.is_empty() {
            warn_undeclared_locations(submission, &c_files);
        }
        warn_depth_test(submission, &c_files);
    }
}

/// Warns where the program's own light makes the homework's formula undefined: a light
/// position with w = 0 is a direction, so the distance d of the attenuation has no value, and
/// an attenuation of (0, 0, 0) divides by zero. The student's own picture then shows whatever
/// their driver makes of it. Keyed by the lecture's names (`light_position`, `light_att`).
fn warn_undefined_own_values(submission: &mut Submission) {
    let mut warnings = Vec::new();
    let mut problems = Vec::new();
    for value in &submission.values {
        let problem = match (value.name.as_str(), value.values.as_slice()) {
            ("light_position", [_, _, _, w]) if *w == 0.0 => {
                problems.push(HostProblem::OwnLightAtInfinity);
                "your program's `light_position` has w = 0: that is a direction, not a point, so \
                 the distance d in 1/(a + b d + c d^2) has no value; give it w = 1"
            }
            ("light_att", [a, b, c, ..]) if [a, b, c].iter().all(|&&k| k == 0.0) => {
                problems.push(HostProblem::OwnAttenuationZero);
                "your program's `light_att` is (0, 0, 0): 1/(a + b d + c d^2) divides by zero; \
                 the lecture's (1, 0, 0) means no attenuation"
            }
            _ => continue,
        };
        let file = &submission.files[value.file];
        warnings.push(Diagnostic::at(
            Severity::Warning,
            file,
            file.line_range(value.line),
            problem,
        ));
    }
    submission.diagnostics.extend(warnings);
    submission.host_problems.extend(problems);
}

/// Warns at the first draw call of a program that never enables the depth test: on the
/// student's machine the teapot's far side then shows through its near side wherever it is
/// drawn later (the grader always tests depth, as the course's program does).
fn warn_depth_test(submission: &mut Submission, c_files: &[Option<CFile>]) {
    let mut first_draw = None;
    for (file_index, c_file) in c_files.iter().enumerate() {
        let Some(c_file) = c_file else { continue };
        let tokens: Vec<_> = c_file.lexed.tokens.iter().filter(|token| token.active).collect();
        for (index, token) in tokens.iter().enumerate() {
            if token.kind != TokenKind::Identifier {
                continue;
            }
            if token.text == "GL_DEPTH_TEST"
                && index >= 2
                && tokens[index - 2].text.starts_with("glEnable")
            {
                return;
            }
            let draws = matches!(
                token.text.as_str(),
                "glDrawElements" | "glDrawArrays" | "glDrawRangeElements" | "glMultiDrawArrays"
            );
            if draws && first_draw.is_none() {
                first_draw = Some((file_index, token.offset..token.end));
            }
        }
    }
    let Some((file_index, range)) = first_draw else { return };
    submission.diagnostics.push(Diagnostic::at(
        Severity::Warning,
        &submission.files[file_index],
        range,
        "your program never calls glEnable(GL_DEPTH_TEST): on your machine the far side of the \
         teapot shows through wherever it is drawn after the near side (the grader tests depth, \
         as the lecture's program does)",
    ));
    submission.host_problems.push(HostProblem::DepthTestNeverEnabled);
}

/// Warns at each `glGetUniformLocation(prog, "NAME")`, `glGetAttribLocation(prog, "NAME")`
/// or `glBindAttribLocation(prog, i, "NAME")` whose NAME no shader of the submission mentions:
/// on the student's machine GL answers -1 and the uniform is never set or the attribute never
/// fed (a typo such as `"light_postion"`), whatever the grader's scenes do. A struct member or
/// array element (`light.position`, `lights[0]`) counts by its first name. Not done when a
/// shader file the program names is missing: its names would all look undeclared.
fn warn_undeclared_locations(submission: &mut Submission, c_files: &[Option<CFile>]) {
    let mut mentioned: HashSet<&str> = HashSet::new();
    for shader in &submission.shaders {
        mentioned.extend(shader.text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')));
    }
    let mut warnings = Vec::new();
    let mut problems = Vec::new();
    for (file_index, c_file) in c_files.iter().enumerate() {
        let Some(c_file) = c_file else { continue };
        let tokens: Vec<_> = c_file.lexed.tokens.iter().filter(|token| token.active).collect();
        for (index, call) in tokens.iter().enumerate() {
            let what = match call.text.as_str() {
                "glGetUniformLocation" | "glGetUniformLocationARB" => "a uniform",
                "glGetAttribLocation" | "glGetAttribLocationARB" | "glBindAttribLocation" => {
                    "an attribute"
                }
                _ => continue,
            };
            if call.kind != TokenKind::Identifier
                || !tokens.get(index + 1).is_some_and(|open| open.is_punct(b'('))
            {
                continue;
            }
            // The name is the call's last argument: the literal before the closing bracket.
            let Some(literal) = tokens[index + 2..]
                .iter()
                .take_while(|token| !token.is_punct(b')') && !token.is_punct(b';'))
                .last()
                .filter(|token| token.kind == TokenKind::String)
            else {
                continue;
            };
            let Some(name) = literal.string.as_ref().map(|value| value.text.as_str()) else {
                continue;
            };
            let first = name.split(['.', '[']).next().unwrap_or(name).trim();
            if first.is_empty() || mentioned.contains(first) {
                continue;
            }
            problems.push(HostProblem::UndeclaredName {
                name: name.to_owned(),
                uniform: what == "a uniform",
            });
            warnings.push(Diagnostic::at(
                Severity::Warning,
                &submission.files[file_index],
                literal.offset..literal.end,
                format!(
                    "no shader declares {what} named `{name}`: {} returns -1 for it, so on your \
                     machine it is never {} (a typo?)",
                    call.text,
                    if what == "a uniform" { "set" } else { "fed" }
                ),
            ));
        }
    }
    submission.diagnostics.extend(warnings);
    submission.host_problems.extend(problems);
}

/// The shaders embedded in one C file's literals.
fn embedded_shaders(submission: &Submission, file_index: usize, c_file: &CFile) -> Vec<Found> {
    let file = &submission.files[file_index];
    let file_base = file_name(&file.path);
    let extension = extension_of(&file.path);
    let unnamed = c_file.scan.shaders.iter().filter(|shader| shader.variable.is_none()).count();
    let file_stage = stage_from_file_name(&file_base);
    c_file
        .scan
        .shaders
        .iter()
        .map(|shader| {
            let variable_stage = shader.variable.as_deref().and_then(|variable| {
                let (stage, _) = stage::stage_from_name(variable)?;
                Some((stage, format!("variable name {variable}")))
            });
            // A shader file that is really C (`shader.vert` holding one raw string) is named
            // after the file, as the program names it.
            let name = match &shader.variable {
                Some(variable) => variable.clone(),
                None if unnamed == 1 && !files::is_c_extension(&extension) => file_base.clone(),
                None => format!("{file_base}:{}", file.line_column(shader.offset).line),
            };
            Found {
                file: file_index,
                text: shader.text.clone(),
                map: shader.map.clone(),
                name,
                name_stage: variable_stage.or_else(|| file_stage.clone()),
                variable: shader
                    .variable
                    .as_deref()
                    .map(|variable| variable.split('[').next().unwrap_or(variable).to_owned()),
                declaration: shader.declaration,
                active: shader.active,
                embedded: true,
            }
        })
        .collect()
}

/// The stage a file name says: its extension (`.vert`), else its words (`vshader53.glsl`).
fn stage_from_file_name(name: &str) -> Option<(AnyStage, String)> {
    let stage = stage::stage_from_extension(&extension_of(name))
        .or_else(|| stage::stage_from_name(name).map(|(stage, _)| stage))?;
    Some((stage, format!("file name {name}")))
}

/// The shaders of a GLSL file: the whole file, or each section of a combined file.
fn file_shaders(submission: &mut Submission, file_index: usize) -> Vec<Found> {
    let file = &submission.files[file_index];
    let extension = extension_of(&file.path);
    if !files::is_shader_extension(&extension) && extension != "txt" {
        return Vec::new();
    }
    let file_base = file_name(&file.path);
    let mut found = Vec::new();
    let mut notes = Vec::new();
    for section in shader_file::sections(&file.text) {
        let text = &file.text[section.range.clone()];
        let name = match &section.label {
            Some(label) => format!("{file_base}#{label}"),
            None => file_base.clone(),
        };
        if !stage::looks_like_shader(text) {
            // A text file the program names may be anything (its output, a model list).
            if extension == "txt" {
                continue;
            }
            notes.push(Diagnostic::at(
                Severity::Note,
                file,
                section.range.start..section.range.start,
                format!("{name} has no main() and no #version; not read as a shader"),
            ));
            continue;
        }
        let name_stage = match (&section.label, &section.marker) {
            (Some(label), Some(marker)) => stage::stage_from_name(label)
                .map(|(stage, _)| (stage, format!("section marker {marker}"))),
            _ => stage_from_file_name(&file_base),
        };
        found.push(Found {
            file: file_index,
            text: text.to_owned(),
            map: (section.range.start as u32..section.range.end as u32).collect(),
            name,
            name_stage,
            variable: None,
            declaration: None,
            active: true,
            embedded: false,
        });
    }
    submission.diagnostics.extend(notes);
    found
}

/// Embedded shaders in code that `#if` switches off are dropped when the program has active
/// ones: a student toggling `#ifdef GOURAUD` means the other branch. When every embedded shader
/// is switched off, they are all kept, since something is better than nothing to grade.
fn drop_switched_off(submission: &mut Submission, found: &mut Vec<Found>) {
    let any_active = found.iter().any(|shader| shader.embedded && shader.active);
    let mut notes = Vec::new();
    found.retain(|shader| {
        if shader.active || !shader.embedded {
            return true;
        }
        let file = &submission.files[shader.file];
        let start = shader.map.first().copied().unwrap_or(0) as usize;
        let message = if any_active {
            format!("{} is in code that #if switches off; ignored", shader.name)
        } else {
            format!(
                "{} is in code that #if switches off; read anyway, as no other shader is on",
                shader.name
            )
        };
        notes.push(Diagnostic::at(Severity::Note, file, start..start, message));
        !any_active
    });
    submission.diagnostics.extend(notes);
}

/// The stage of a found shader and the reason to give, or `None` (with a note) for a stage
/// shadegrade does not run or cannot tell.
fn decide_stage(submission: &mut Submission, shader: &Found) -> Option<(Stage, String)> {
    let content = stage::stage_from_content(&shader.text);
    let decided = match (&shader.name_stage, &content) {
        (Some((named, said_by)), Some(content)) if content.decisive && content.stage != *named => {
            Some((
                content.stage,
                format!("{}, although its {said_by} says {}", content.reason, named.word()),
            ))
        }
        (Some((named, said_by)), _) => Some((*named, said_by.clone())),
        (None, Some(content)) => Some((content.stage, content.reason.clone())),
        (None, None) => None,
    };
    let file = &submission.files[shader.file];
    let start = shader.map.first().copied().unwrap_or(0) as usize;
    match decided {
        Some((AnyStage::Runs(stage), reason)) => Some((stage, reason)),
        Some((other, reason)) => {
            submission.diagnostics.push(Diagnostic::at(
                Severity::Note,
                file,
                start..start,
                format!(
                    "{} is a {} shader ({reason}); only vertex and fragment shaders are graded, so it is skipped",
                    shader.name,
                    other.word()
                ),
            ));
            None
        }
        None => {
            submission.diagnostics.push(Diagnostic::at(
                Severity::Warning,
                file,
                start..start,
                format!(
                    "cannot tell whether {} is a vertex or a fragment shader; skipped",
                    shader.name
                ),
            ));
            None
        }
    }
}

/// The files that a mention may name: same last component, ignoring case; a file whose path
/// ends with the mention as written comes first.
fn files_named(submission: &Submission, mention: &Mention) -> Option<usize> {
    let wanted = mention.base_name.to_lowercase();
    let written = mention.path.replace('\\', "/").trim_start_matches("./").to_lowercase();
    let candidates: Vec<usize> = (0..submission.files.len())
        .filter(|&index| file_name(&submission.files[index].path).to_lowercase() == wanted)
        .collect();
    candidates
        .iter()
        .copied()
        .find(|&index| {
            submission.files[index]
                .path
                .to_string_lossy()
                .replace('\\', "/")
                .to_lowercase()
                .ends_with(&written)
        })
        .or_else(|| candidates.first().copied())
}

/// Every place the program names a shader: a shader file's name in a literal, or an embedded
/// shader's variable in code.
fn find_references(
    submission: &mut Submission,
    c_files: &[Option<CFile>],
    declarations: &[(Option<String>, Option<usize>)],
) {
    let mut shaders_of_file: Vec<Vec<usize>> = vec![Vec::new(); submission.files.len()];
    let mut shaders_of_variable: HashMap<&str, Vec<usize>> = HashMap::new();
    for (index, shader) in submission.shaders.iter().enumerate() {
        shaders_of_file[shader.file].push(index);
        if let (Some(variable), _) = &declarations[index] {
            shaders_of_variable.entry(variable.as_str()).or_default().push(index);
        }
    }
    let mut references = Vec::new();
    let mut bracket_base = 0u32;
    for (file_index, c_file) in c_files.iter().enumerate() {
        let Some(c_file) = c_file else { continue };
        let frames = &c_file.scan.frames;
        let brackets_of = |token: Option<usize>| -> Vec<Bracket> {
            let Some(token) = token else { return Vec::new() };
            frames
                .around(token)
                .into_iter()
                .filter(|&frame| frames.frames[frame].kind != super::code::FrameKind::Block)
                .map(|frame| Bracket {
                    id: bracket_base + frame as u32,
                    callee: frames.frames[frame].callee.clone(),
                })
                .collect()
        };
        for mention in &c_file.scan.mentions {
            let Some(target) = files_named(submission, mention) else { continue };
            if target == file_index {
                continue;
            }
            for &shader in &shaders_of_file[target] {
                references.push(ShaderReference {
                    shader,
                    file: file_index,
                    range: mention.range.clone(),
                    active: mention.active,
                    function: mention.function.clone(),
                    brackets: brackets_of(mention.token),
                });
            }
        }
        for (token_index, token) in c_file.lexed.tokens.iter().enumerate() {
            if token.kind != TokenKind::Identifier {
                continue;
            }
            let Some(shaders) = shaders_of_variable.get(token.text.as_str()) else { continue };
            for &shader in shaders {
                let is_declaration = submission.shaders[shader].file == file_index
                    && declarations[shader].1 == Some(token_index);
                if is_declaration {
                    continue;
                }
                references.push(ShaderReference {
                    shader,
                    file: file_index,
                    range: token.offset..token.end,
                    active: token.active,
                    function: frames.callee_of(token_index).map(str::to_owned),
                    brackets: brackets_of(Some(token_index)),
                });
            }
        }
        bracket_base += frames.frames.len() as u32;
    }
    references.sort_by_key(|reference| (reference.file, reference.range.start, reference.shader));
    submission.references = references;
}

/// A warning for each shader file the program opens, and each header it includes, that is not
/// in the submission; the messages are returned too, for [`explain_no_shaders`]. `beside` is the
/// folder around a single-file submission: a file found there is named, since the student
/// probably meant to hand in the folder.
fn note_missing_files(
    submission: &mut Submission,
    c_files: &[Option<CFile>],
    beside: Option<&Path>,
) -> Vec<String> {
    let mut notes = Vec::new();
    for (file_index, c_file) in c_files.iter().enumerate() {
        let Some(c_file) = c_file else { continue };
        for mention in c_file.scan.mentions.iter().filter(|mention| mention.active) {
            let extension = extension_of(&mention.base_name);
            let names_a_shader =
                matches!(stage::stage_from_extension(&extension), Some(AnyStage::Runs(_)))
                    || matches!(extension.as_str(), "glsl" | "shader");
            let next_to =
                beside.and_then(|folder| files::exists_beside(folder, &mention.base_name));
            // A missing system header (`#include <GL/glut.h>`) is not worth a note; a header
            // that lies beside a single-file submission is.
            let worth_a_note = if mention.include { next_to.is_some() } else { names_a_shader };
            if !worth_a_note || files_named(submission, mention).is_some() {
                continue;
            }
            let file = &submission.files[file_index];
            let how = match mention.function.as_deref() {
                Some(function) if !function.starts_with('#') => {
                    format!("reads shaders with {function}(\"{}\")", mention.path)
                }
                _ => format!("names \"{}\"", mention.path),
            };
            let mut message =
                format!("{} {how} but that file is not in the submission", file_name(&file.path));
            if let Some(found) = next_to {
                message.push_str(&format!(
                    "; {found} lies next to it, but a submission that is one file is that file \
                     alone: check the folder that holds both instead"
                ));
            }
            notes.push(Diagnostic::at(Severity::Warning, file, mention.range.clone(), message));
        }
    }
    let messages = notes.iter().map(|note| note.message.clone()).collect();
    submission.diagnostics.extend(notes);
    messages
}

/// The student's own values from every C file, in file order. An array a file uses but does
/// not declare is looked up in the other files (a header declares it).
fn read_student_values(submission: &mut Submission, c_files: &[Option<CFile>]) {
    let declared: Vec<values::Arrays> = c_files
        .iter()
        .map(|c_file| {
            c_file
                .as_ref()
                .map(|c_file| values::declared_arrays(&c_file.lexed.tokens))
                .unwrap_or_default()
        })
        .collect();
    let mut found = Vec::new();
    for (file_index, c_file) in c_files.iter().enumerate() {
        let Some(c_file) = c_file else { continue };
        let mut elsewhere = values::Arrays::new();
        for (other_index, arrays) in declared.iter().enumerate() {
            if other_index != file_index {
                for (name, numbers) in arrays {
                    elsewhere.entry(name.clone()).or_insert_with(|| numbers.clone());
                }
            }
        }
        for name in declared[file_index].keys() {
            elsewhere.remove(name);
        }
        values::read_values(
            file_index,
            &submission.files[file_index],
            &c_file.lexed.tokens,
            &elsewhere,
            &mut found,
        );
        super::feeds::read_feeds(
            file_index,
            &submission.files[file_index],
            &c_file.lexed.tokens,
            &mut submission.attribute_feeds,
        );
    }
    submission.values = found;
}

/// The error that says why a submission has no shader.
fn explain_no_shaders(submission: &mut Submission, c_files: &[Option<CFile>], missing: &[String]) {
    let c_names: Vec<String> = c_files
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_some())
        .map(|(i, _)| file_name(&submission.files[i].path))
        .collect();
    let shader_files = submission
        .files
        .iter()
        .filter(|file| files::is_shader_extension(&extension_of(&file.path)))
        .count();
    let why = if !missing.is_empty() {
        missing.join("; ")
    } else if submission.files.is_empty() {
        "the submission has no C, C++ or shader file that could be read".to_owned()
    } else if c_names.is_empty() {
        "no shader file has main() or #version".to_owned()
    } else {
        let files_part =
            if shader_files == 0 { " and the submission has no shader files" } else { "" };
        format!(
            "no string literal in {} looks like GLSL (none has void main, gl_Position or #version){files_part}",
            c_names.join(", ")
        )
    };
    submission
        .diagnostics
        .push(Diagnostic::general(Severity::Error, format!("no GLSL found: {why}")));
}
