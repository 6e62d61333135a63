//! Independent pieces of work spread over threads, their results in order: the CPU backend's
//! scenes, bands of rows and vertex batches, the checks' per-scene agreement, a submission's
//! difference images.
//!
//! Tests: `tests/render.rs` (bands and scenes on 1 to 100 threads draw what one thread draws),
//! and the unit tests below.

use std::sync::atomic::{AtomicUsize, Ordering};

/// One thread per core of this machine.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

/// `[work(0), .., work(count - 1)]`, on up to `threads` threads (this one and the others it
/// starts), each taking the next index not yet taken, so that pieces of unequal cost (a FLIP
/// map beside a scene that matched, a band of rows the model fills beside an empty one) spread
/// evenly. The results are the ones doing the work in order gives; a panic in a piece is the
/// caller's, as it would be on one thread.
pub fn map<T: Send>(count: usize, threads: usize, work: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = threads.clamp(1, count.max(1));
    if threads == 1 {
        return (0..count).map(work).collect();
    }
    let next = AtomicUsize::new(0);
    let take = || {
        let mut done = Vec::new();
        loop {
            let index = next.fetch_add(1, Ordering::Relaxed);
            if index >= count {
                break done;
            }
            done.push((index, work(index)));
        }
    };
    let mut results: Vec<Option<T>> = (0..count).map(|_| None).collect();
    let mut place = |done: Vec<(usize, T)>| {
        for (index, result) in done {
            results[index] = Some(result);
        }
    };
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads).map(|_| scope.spawn(take)).collect();
        place(take());
        for helper in helpers {
            place(helper.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)));
        }
    });
    results.into_iter().map(|result| result.expect("every index is done once")).collect()
}

/// `[work(0, parts[0]), .., work(n - 1, parts[n - 1])]`, as [`map`] spreads them: each part
/// is handed to the one call that takes its index (a band of an image's rows, a run of
/// vertices to shade into).
pub fn map_each<T: Send, R: Send>(
    parts: Vec<T>,
    threads: usize,
    work: impl Fn(usize, T) -> R + Sync,
) -> Vec<R> {
    let parts: Vec<std::sync::Mutex<Option<T>>> =
        parts.into_iter().map(|part| std::sync::Mutex::new(Some(part))).collect();
    map(parts.len(), threads, |index| {
        let part = parts[index]
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take()
            .expect("each part is taken once");
        work(index, part)
    })
}

#[cfg(test)]
mod tests {
    /// Each part goes to the call of its index, the results in order, on any number of threads.
    #[test]
    fn map_each_hands_every_part_to_its_index_once() {
        for threads in [1, 2, 8] {
            let parts: Vec<String> = (0..20).map(|index| format!("part {index}")).collect();
            let got = super::map_each(parts, threads, |index, part| (index, part));
            let expected: Vec<(usize, String)> =
                (0..20).map(|index| (index, format!("part {index}"))).collect();
            assert_eq!(got, expected, "on {threads} threads");
        }
    }

    /// Results come back in index order whatever the threads and the pieces' costs, each index
    /// done once; no work gives nothing.
    #[test]
    fn map_gives_each_result_in_order_once() {
        let calls = std::sync::atomic::AtomicUsize::new(0);
        for threads in [0, 1, 2, 3, 8, 100] {
            for count in [0, 1, 2, 7, 64] {
                calls.store(0, std::sync::atomic::Ordering::Relaxed);
                let squares = super::map(count, threads, |index| {
                    calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    // Uneven costs, so that the threads interleave.
                    std::thread::sleep(std::time::Duration::from_micros((index % 3) as u64 * 50));
                    index * index
                });
                let expected: Vec<usize> = (0..count).map(|index| index * index).collect();
                assert_eq!(squares, expected, "{count} pieces on {threads} threads");
                assert_eq!(calls.load(std::sync::atomic::Ordering::Relaxed), count);
            }
        }
    }
}
