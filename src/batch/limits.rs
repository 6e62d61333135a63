//! Resource limits a grading worker puts on itself, so that a submission that makes it allocate
//! or compute without bound ends as `crashed` (the parent sees the signal) instead of taking
//! the machine, while honest submissions never come near them.
//!
//! The worker sets them on itself when it starts (and the CPU limit again before each
//! submission), through `setrlimit`, so nothing runs between `fork` and `exec`:
//! - **data** (`RLIMIT_DATA`: heap and private writable mappings), not the address space:
//!   lavapipe's LLVM JIT reserves far more address space than it uses, and `RLIMIT_AS` breaks
//!   it. Measured on the example class (release, lavapipe, Mesa 22.3.6): a worker's peak
//!   resident memory is 375 MiB, and the smallest data limit it grades the whole class under
//!   lies between 384 and 448 MiB; the default [`DEFAULT_DATA_MIB`] is 2048 MiB, over 4.5
//!   times that. A vertex shader that declares `float big[200000000]` makes lavapipe's
//!   compiler allocate past 7 GiB; under the limit the worker dies in seconds;
//! - **CPU time** (`RLIMIT_CPU`), a backstop behind the parent's wall-clock limit: each
//!   submission may use its time limit times the CPUs of the machine, plus
//!   [`CPU_SLACK_SECONDS`], more than the worker has used so far (the soft limit is moved up
//!   before each request; the kernel then sends `SIGXCPU`);
//! - **open files** (`RLIMIT_NOFILE`): [`OPEN_FILES`]; a worker has 5 open while grading;
//! - **core dumps** (`RLIMIT_CORE`): none, so a crashing student shader leaves no core file.
//!
//! On systems without `setrlimit` nothing is limited. Tests: `tests/batch.rs`
//! (`a_submission_that_allocates_without_bound_is_a_crash_with_a_reason`).

use std::time::Duration;

use serde::{Deserialize, Serialize};

/// The default data limit of a worker, in MiB (`grade --worker-memory`).
pub const DEFAULT_DATA_MIB: u64 = 2048;

/// Open files a worker may have: 50 times what it uses.
pub const OPEN_FILES: u64 = 256;

/// CPU seconds a submission may use beyond its time limit times the CPUs.
pub const CPU_SLACK_SECONDS: u64 = 10;

/// The limits of one worker, as the parent chooses them (sent in the worker's config).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkerLimits {
    /// `RLIMIT_DATA` in bytes; `None` leaves it as it is.
    pub data_bytes: Option<u64>,
    /// CPU seconds per submission (see the module docs); `None` leaves it as it is.
    pub cpu_seconds_per_submission: Option<u64>,
}

impl WorkerLimits {
    /// The limits for a batch with this per-submission time limit and data limit in MiB.
    pub fn for_batch(timeout: Duration, data_mib: u64) -> WorkerLimits {
        let cpus = crate::parallel::cores() as u64;
        WorkerLimits {
            data_bytes: Some(data_mib << 20),
            cpu_seconds_per_submission: Some(
                timeout.as_secs_f64().ceil() as u64 * cpus + CPU_SLACK_SECONDS,
            ),
        }
    }

    /// The message for a worker that died, saying which limit may have ended it.
    pub fn explain(&self, signal_text: &str) -> Option<String> {
        if signal_text.contains("SIGXCPU") {
            let seconds = self.cpu_seconds_per_submission?;
            return Some(format!("it used more than {seconds} s of CPU time"));
        }
        let data = self.data_bytes?;
        let memory = ["SIGSEGV", "SIGABRT", "SIGBUS"].iter().any(|name| signal_text.contains(name));
        memory.then(|| {
            format!(
                "a grading process may use {} MiB of memory, and running out of it ends the \
                 process this way (a shader that declares a very large array does)",
                data >> 20
            )
        })
    }
}

/// Applies the limits that last for the worker's life; call once, first thing.
pub fn apply_for_life(limits: &WorkerLimits) {
    #[cfg(unix)]
    {
        use rustix::process::{Resource, Rlimit, setrlimit};
        if let Some(bytes) = limits.data_bytes {
            let _ =
                setrlimit(Resource::Data, Rlimit { current: Some(bytes), maximum: Some(bytes) });
        }
        lower(Resource::Nofile, OPEN_FILES);
        let _ = setrlimit(Resource::Core, Rlimit { current: Some(0), maximum: Some(0) });
    }
    #[cfg(not(unix))]
    let _ = limits;
}

/// Moves the CPU limit to this submission's allowance beyond what the worker has used.
pub fn apply_for_submission(limits: &WorkerLimits) {
    #[cfg(unix)]
    if let Some(allowance) = limits.cpu_seconds_per_submission {
        use rustix::process::{Resource, Rlimit, getrlimit, setrlimit};
        let used = rustix::time::clock_gettime(rustix::time::ClockId::ProcessCPUTime);
        let current = used.tv_sec.max(0) as u64 + allowance;
        // Only the soft limit moves (up or down); the hard one stays, so it can move again.
        let maximum = getrlimit(Resource::Cpu).maximum;
        let current = maximum.map_or(current, |maximum| current.min(maximum));
        let _ = setrlimit(Resource::Cpu, Rlimit { current: Some(current), maximum });
    }
    #[cfg(not(unix))]
    let _ = limits;
}

/// Lowers a soft limit to `value` when it is higher (never raises one the system set lower).
#[cfg(unix)]
fn lower(resource: rustix::process::Resource, value: u64) {
    use rustix::process::{Rlimit, getrlimit, setrlimit};
    let limit = getrlimit(resource);
    if limit.current.is_none_or(|current| current > value) {
        let _ = setrlimit(resource, Rlimit { current: Some(value), maximum: limit.maximum });
    }
}
