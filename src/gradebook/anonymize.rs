//! `grade --anonymize KEYFILE`: a copy of the class's reports for sharing (with course staff, in
//! a talk, in a paper) where every submission id, path, student id and name is a pseudonym.
//!
//! A pseudonym is `s-` and the first 10 hex digits of SHA-256(key, id): the same student gets
//! the same pseudonym in every run with the same key, and without the key nobody can compute
//! one from a student number (student numbers are few enough to try them all against a hash
//! without a key). The key file is 32 random bytes in hex, made on first use (mode 0600); it
//! must stay out of what is shared. The table back from pseudonyms to students is written
//! beside the reports that are not shared.
//!
//! What is replaced: each submission's id, path and roster entry, and, in every text of its
//! result (messages, diagnostics with the source lines they quote, bindings), its id, the id
//! without its extension, its roster student id and name, and any run of 4 or more digits of
//! the id (a student number), each only as a whole word. The roster's part is left out (the
//! pseudonym stands for the student id and name; the rows that matched no submission name
//! students), and so is `--compare`'s changes.json.
//!
//! Tests: `tests/gradebook.rs`.

use std::path::Path;

use anyhow::{Context, bail};
use sha2::{Digest, Sha256};

use crate::result::{BatchResult, SubmissionResult};

/// The secret that makes pseudonyms.
#[derive(Clone)]
pub struct Key([u8; 32]);

impl std::fmt::Debug for Key {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str("Key(..)")
    }
}

/// Reads the key file, or makes one with a random key when it does not exist.
pub fn load_or_create(path: &Path) -> anyhow::Result<Key> {
    match std::fs::read_to_string(path) {
        Ok(text) => {
            let hex = text.trim();
            let bytes: Option<Vec<u8>> = (0..hex.len())
                .step_by(2)
                .map(|at| hex.get(at..at + 2).and_then(|pair| u8::from_str_radix(pair, 16).ok()))
                .collect();
            match bytes.and_then(|bytes| <[u8; 32]>::try_from(bytes).ok()) {
                Some(key) => Ok(Key(key)),
                None => bail!(
                    "{}:1: not a shadegrade key (64 hex digits); delete it to make a new one, \
                     which gives every student a new pseudonym",
                    path.display()
                ),
            }
        }
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
            let mut key = [0u8; 32];
            getrandom::fill(&mut key)
                .map_err(|error| anyhow::anyhow!("no random bytes for a key: {error}"))?;
            let hex: String = key.iter().map(|byte| format!("{byte:02x}")).collect();
            write_private(path, format!("{hex}\n").as_bytes())
                .with_context(|| format!("cannot write the key {}", path.display()))?;
            Ok(Key(key))
        }
        Err(error) => Err(error).with_context(|| format!("cannot read {}", path.display())),
    }
}

#[cfg(unix)]
fn write_private(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    use std::os::unix::fs::OpenOptionsExt;
    let mut file =
        std::fs::OpenOptions::new().write(true).create_new(true).mode(0o600).open(path)?;
    file.write_all(bytes)
}

#[cfg(not(unix))]
fn write_private(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    std::fs::write(path, bytes)
}

/// The pseudonym of submission `id` under `key`.
pub fn pseudonym(key: &Key, id: &str) -> String {
    let mut hasher = Sha256::new();
    hasher.update(key.0);
    hasher.update(id.as_bytes());
    let digest = hasher.finalize();
    let hex: String = digest[..5].iter().map(|byte| format!("{byte:02x}")).collect();
    format!("s-{hex}")
}

/// One row of the table back from pseudonyms to students.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pseudonym {
    pub pseudonym: String,
    pub submission: String,
    pub student_id: String,
    pub name: String,
}

/// `batch` with every submission under its pseudonym, and the table back.
pub fn anonymize(batch: &BatchResult, key: &Key) -> anyhow::Result<(BatchResult, Vec<Pseudonym>)> {
    let mut anonymous = batch.clone();
    // The pseudonym replaces the roster's id and name; rows that matched nothing name students.
    anonymous.roster = None;
    let mut table = Vec::new();
    for submission in &mut anonymous.submissions {
        let name = pseudonym(key, &submission.id);
        if let Some(other) = table.iter().find(|row: &&Pseudonym| row.pseudonym == name) {
            bail!(
                "submissions {} and {} have the same pseudonym {name}; use another key",
                other.submission,
                submission.id
            );
        }
        table.push(Pseudonym {
            pseudonym: name.clone(),
            submission: submission.id.clone(),
            student_id: submission
                .student
                .as_ref()
                .map_or_else(String::new, |s| s.student_id.clone()),
            name: submission.student.as_ref().map_or_else(String::new, |s| s.name.clone()),
        });
        *submission = anonymize_one(submission, &name)?;
    }
    Ok((anonymous, table))
}

/// One result with its identifying words replaced by `name`.
fn anonymize_one(submission: &SubmissionResult, name: &str) -> anyhow::Result<SubmissionResult> {
    let id = submission.id.as_str();
    let stem = Path::new(id).file_stem().and_then(|stem| stem.to_str()).unwrap_or(id);
    let mut secrets: Vec<String> = vec![id.to_owned(), stem.to_owned()];
    secrets.extend(
        id.split(|character: char| !character.is_ascii_digit())
            .filter(|digits| digits.len() >= 4)
            .map(str::to_owned),
    );
    if let Some(student) = &submission.student {
        secrets.extend([
            student.student_id.clone(),
            student.name.clone(),
            student.submission.clone(),
        ]);
    }
    secrets.retain(|secret| !secret.trim().is_empty());
    secrets.sort_by_key(|secret| std::cmp::Reverse(secret.len()));
    secrets.dedup();

    let mut value = serde_json::to_value(submission)?;
    replace_strings(&mut value, &secrets, name);
    let mut anonymous: SubmissionResult = serde_json::from_value(value)?;
    anonymous.id = name.to_owned();
    anonymous.path = name.into();
    anonymous.student = None;
    Ok(anonymous)
}

/// The fields whose strings are the tool's own words (check and mistake ids, statuses,
/// severities, metrics, visibilities), never a student's: a submission named `diffuse.c` must
/// not turn the check `diffuse` into its pseudonym.
const OWN_WORDS: [&str; 5] = ["id", "status", "severity", "difference_metric", "visibility"];

fn replace_strings(value: &mut serde_json::Value, secrets: &[String], name: &str) {
    match value {
        serde_json::Value::String(text) => {
            for secret in secrets {
                *text = replace_word(text, secret, name);
            }
        }
        serde_json::Value::Array(items) => {
            items.iter_mut().for_each(|item| replace_strings(item, secrets, name))
        }
        serde_json::Value::Object(fields) => {
            for (key, item) in fields.iter_mut() {
                if !OWN_WORDS.contains(&key.as_str()) {
                    replace_strings(item, secrets, name);
                }
            }
        }
        _ => {}
    }
}

/// `text` with each occurrence of `word` that stands as a whole word (no letter, digit or `_`
/// right before or after it, nor a `.` on the side where `word` has a digit: `01` is not a
/// word of `0.01`) replaced by `by`.
pub fn replace_word(text: &str, word: &str, by: &str) -> String {
    let digit_at = |at: Option<char>| at.is_some_and(|character| character.is_ascii_digit());
    let (digit_first, digit_last) = (digit_at(word.chars().next()), digit_at(word.chars().last()));
    let is_word = |character: Option<char>, digit_side: bool| {
        character.is_some_and(|character| {
            character.is_alphanumeric() || character == '_' || (digit_side && character == '.')
        })
    };
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(word) {
        let before = rest[..at].chars().next_back().or_else(|| out.chars().next_back());
        let after = rest[at + word.len()..].chars().next();
        out.push_str(&rest[..at]);
        if is_word(before, digit_first) || is_word(after, digit_last) {
            out.push_str(word);
        } else {
            out.push_str(by);
        }
        rest = &rest[at + word.len()..];
    }
    out.push_str(rest);
    out
}

/// The table back from pseudonyms to students, as CSV (UTF-8 with a byte-order mark, as
/// grades.csv).
pub fn table_csv(table: &[Pseudonym]) -> String {
    let header = ["pseudonym", "submission", "student_id", "name"].map(str::to_owned).to_vec();
    let rows = table.iter().map(|row| {
        vec![
            row.pseudonym.clone(),
            row.submission.clone(),
            row.student_id.clone(),
            row.name.clone(),
        ]
    });
    crate::report::csv::spreadsheet(&std::iter::once(header).chain(rows).collect::<Vec<_>>())
}

/// The folder of the shared copy inside an output folder.
pub const SHARED_FOLDER: &str = "anonymized";

/// Writes the shared copy of `batch`'s reports into `out/anonymized` (results.json, grades.csv,
/// report.html, and each pseudonym's folder with its feedback, Gradescope file and images,
/// copied from `out`), and the table back into `out/pseudonyms.csv`. Returns the shared folder.
pub fn write_shared(
    out: &Path,
    batch: &BatchResult,
    key: &Key,
) -> anyhow::Result<std::path::PathBuf> {
    let shared = out.join(SHARED_FOLDER);
    let (anonymous, table) = anonymize(batch, key)?;
    crate::report::files::write_all(&shared, &anonymous)
        .with_context(|| format!("cannot write the shared reports in {}", shared.display()))?;
    for (original, copy) in batch.submissions.iter().zip(&anonymous.submissions) {
        for scene in &original.images {
            for file in [&scene.student, &scene.reference, &scene.difference] {
                let from = out.join(&original.id).join(file);
                if from.is_file() {
                    std::fs::copy(&from, shared.join(&copy.id).join(file))
                        .with_context(|| format!("cannot copy {}", from.display()))?;
                }
            }
        }
    }
    crate::report::files::write_atomic(&out.join("pseudonyms.csv"), table_csv(&table).as_bytes())?;
    Ok(shared)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_whole_words_are_replaced() {
        assert_eq!(replace_word("kim.c:3: in kim.c", "kim.c", "s-1"), "s-1:3: in s-1");
        assert_eq!(replace_word("2023 and 20234 and a2023", "2023", "X"), "X and 20234 and a2023");
        assert_eq!(replace_word("0.01 is 01", "01", "X"), "0.01 is X");
    }

    #[test]
    fn pseudonyms_follow_the_key() {
        let (one, two) = (Key([1; 32]), Key([2; 32]));
        assert_eq!(pseudonym(&one, "2023123456_hong"), pseudonym(&one, "2023123456_hong"));
        assert_ne!(pseudonym(&one, "2023123456_hong"), pseudonym(&two, "2023123456_hong"));
        assert_ne!(pseudonym(&one, "a"), pseudonym(&one, "b"));
        assert_eq!(pseudonym(&one, "a").len(), 12);
    }
}
