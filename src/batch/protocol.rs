//! The JSON-lines protocol between the parent and a worker:
//!
//! - parent to worker (stdin), one [`Request`] per line: `{"id": "alice", "path": "class/alice"}`;
//! - worker to parent (stdout), one [`Reply`] per line: first `{"ready": {"renderer": ".."}}`
//!   once the grader is built, then `{"result": {..SubmissionResult..}}` for each request, in
//!   request order. A stdout line that does not start with `{` is stray output (a driver that
//!   prints) and goes to the worker log; a `{` line that does not parse is a crash.
//!
//! Tests: `tests/batch.rs` (`the_worker_protocol_*`).

use std::fs;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::sync::mpsc;

use serde::{Deserialize, Serialize};

use crate::result::SubmissionResult;

/// One line from the parent to a worker: grade this submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Request {
    pub id: String,
    pub path: PathBuf,
}

/// One line from a worker to the parent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reply {
    /// The grader is built; requests may follow. Sent once, first.
    Ready { renderer: String },
    /// The answer to one request, in request order.
    Result(Box<SubmissionResult>),
}

/// What a worker's stdout brought, as the parent reads it.
pub(super) enum Line {
    Reply(Reply),
    Garbled(String),
    Closed,
}

/// One line, written at once and flushed, so that the parent never waits on a buffer.
pub(super) fn write_reply(output: &mut impl Write, reply: &Reply) -> io::Result<()> {
    let mut line = serde_json::to_vec(reply).unwrap_or_else(|_| {
        // Only a path that is not UTF-8 fails to serialize, and requests come as UTF-8 JSON:
        // send the path lossily rather than no answer at all.
        let Reply::Result(result) = reply else { unreachable!("a ready line always serializes") };
        let mut lossy = result.clone();
        lossy.path = PathBuf::from(lossy.path.to_string_lossy().into_owned());
        serde_json::to_vec(&Reply::Result(lossy)).expect("a result with UTF-8 paths serializes")
    });
    line.push(b'\n');
    output.write_all(&line)?;
    output.flush()
}

/// Reads a worker's stdout line by line until it closes; stray lines go to the log.
pub(super) fn read_lines(
    stdout: impl Read,
    mut log: Option<fs::File>,
    sender: &mpsc::Sender<Line>,
) {
    let mut reader = BufReader::new(stdout);
    loop {
        let mut bytes = Vec::new();
        match reader.read_until(b'\n', &mut bytes) {
            Ok(0) | Err(_) => break,
            Ok(_) => {}
        }
        let text = bytes.trim_ascii();
        let line = if text.is_empty() {
            continue;
        } else if text.starts_with(b"{") {
            match serde_json::from_slice::<Reply>(text) {
                Ok(reply) => Line::Reply(reply),
                Err(error) => Line::Garbled(error.to_string()),
            }
        } else {
            // Output of a library in the worker that prints to stdout: not the protocol.
            let _ = match &mut log {
                Some(file) => file.write_all(&bytes),
                None => io::stderr().write_all(&bytes),
            };
            continue;
        };
        if sender.send(line).is_err() {
            return;
        }
    }
    let _ = sender.send(Line::Closed);
}
