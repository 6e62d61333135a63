//! Buffers kept from one use to the next: a fresh buffer at every scene or map is pages the
//! kernel maps, clears and takes back each time (page faults were a quarter of a per-vertex
//! scene's time on one thread, and 30% of a loop of FLIP maps). The CPU backend keeps its
//! depth buffers and shaded vertices in one per pipeline; FLIP keeps its planes in one for the
//! process.
//!
//! Tests: what uses them (`tests/render.rs`, `tests/compare.rs`): the buffers come back with
//! an earlier user's values, which every user overwrites before it reads them.

use std::sync::Mutex;

/// Up to `max_buffers` buffers of at most `max_bytes` each, for whoever takes one next.
#[derive(Debug)]
pub struct Pool<T> {
    buffers: Mutex<Vec<Vec<T>>>,
    max_buffers: usize,
    max_bytes: usize,
}

impl<T: Clone> Pool<T> {
    pub const fn new(max_buffers: usize, max_bytes: usize) -> Pool<T> {
        Pool { buffers: Mutex::new(Vec::new()), max_buffers, max_bytes }
    }

    /// A buffer of `len` elements: whatever an earlier user left in them, `blank` in those
    /// that no earlier user had.
    pub fn take(&self, len: usize, blank: T) -> Vec<T> {
        let kept = self.buffers.lock().ok().and_then(|mut buffers| buffers.pop());
        let mut buffer = kept.unwrap_or_default();
        buffer.resize(len, blank);
        buffer
    }

    /// Keeps `buffer` for a later user, unless the pool is full or the buffer is empty or
    /// over the size limit (a rare large render's is not held on to).
    pub fn give(&self, buffer: Vec<T>) {
        let bytes = buffer.capacity() * size_of::<T>();
        if bytes == 0 || bytes > self.max_bytes {
            return;
        }
        if let Ok(mut buffers) = self.buffers.lock()
            && buffers.len() < self.max_buffers
        {
            buffers.push(buffer);
        }
    }
}
