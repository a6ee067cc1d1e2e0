//! Shared leaves of the command line: exit codes, the output format, argument parsers and
//! output helpers every command uses (nothing here calls a command).

use clap::ValueEnum;

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: not solved (a best-effort planner gave up; solvability unknown).
pub const EXIT_NOT_SOLVED: u8 = 1;
/// Exit code: bad usage or bad input.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code: proven unsolvable.
pub const EXIT_UNSOLVABLE: u8 = 3;

/// Output format of the single-result commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Human-readable text.
    #[default]
    Text,
    /// One JSON object.
    Json,
}

/// Parses `--time-limit SECONDS` (positive, finite, at most a year).
pub fn parse_time_limit(s: &str) -> Result<std::time::Duration, String> {
    let secs: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if !(secs > 0.0 && secs <= 3.2e7) {
        return Err(format!(
            "--time-limit must be in (0, 3.2e7] seconds, got {s}"
        ));
    }
    Ok(std::time::Duration::from_secs_f64(secs))
}

/// Runs `work` and returns its result, or, when `limit` passes first, reports that `what`
/// reached its time limit and returns [`EXIT_NOT_SOLVED`]. The work runs on its own thread
/// (which the process abandons on exit), so a limit holds even inside a factorization.
pub fn with_time_limit(
    limit: Option<std::time::Duration>,
    what: &str,
    work: impl FnOnce() -> anyhow::Result<u8> + Send + 'static,
) -> anyhow::Result<u8> {
    let Some(limit) = limit else {
        return work();
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::Builder::new()
        .name("sbp-work".into())
        .spawn(move || {
            let _ = tx.send(work());
        })?;
    if let Ok(result) = rx.recv_timeout(limit) {
        result
    } else {
        use std::io::Write;
        let _ = std::io::stdout().flush();
        eprintln!(
            "sbp: {what} stopped at the time limit of {} s without a result",
            limit.as_secs_f64()
        );
        Ok(EXIT_NOT_SOLVED)
    }
}

/// Writes `bytes` to `path`: atomically (a temporary file renamed into place) for a regular or
/// new file, in place for a FIFO or a device, through a symlink to its target. Every command's
/// output files go through here or through [`output::Output`].
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> anyhow::Result<()> {
    super::output::write_file(path, bytes)
}

/// Removes every `null` member of the JSON objects in `v` (recursively): absent values are
/// left out of the output rather than printed as `null`.
pub fn strip_nulls(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(map) => {
            map.retain(|_, x| !x.is_null());
            map.values_mut().for_each(strip_nulls);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_nulls),
        _ => {}
    }
}

/// `x` for messages: plain for ordinary magnitudes, in exponent form (`1e300`, `1e-300`)
/// outside `[1e-3, 1e6)`, so that extreme values do not print hundreds of digits.
pub fn short_number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-3..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Parses a count of at most `MAX` (a clap value parser): counts that would allocate or loop
/// without bound (`--count 18446744073709551615`) are usage errors, not hours of work or an
/// allocation failure.
pub fn at_most<const MAX: usize>(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a non-negative integer"))?;
    if n > MAX {
        return Err(format!("{n} is above the limit of {MAX}"));
    }
    Ok(n)
}
