//! The journal of a batch (`sbp batch` and `sbp batch mapf`): finished records stream to
//! `FILE.partial.jsonl` while the batch runs, so an interrupted run keeps everything it
//! completed and `--resume` runs only the rest.
//!
//! The journal's first line records the arguments that decide which runs the batch makes and
//! what they compute, `{"sbp_journal": 1, "args": {...}}`; `--resume` refuses a journal whose
//! arguments differ from the command's, naming the differences. The other lines are records,
//! one JSON object each. SIGINT and SIGTERM finish the line being written and exit with 128 +
//! the signal, leaving the journal behind.

use std::fs::File;
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::{Context, bail};
use serde::de::DeserializeOwned;
use serde_json::{Value, json};

use super::{EXIT_BAD_INPUT, EXIT_OK};

/// The key of the journal's first line.
const HEADER_KEY: &str = "sbp_journal";

/// Where the records of a running batch go: the journal, standard output or nowhere, behind a
/// lock that the signal handler takes too (so a line is never cut short by SIGINT/SIGTERM).
pub type Sink = Arc<Mutex<Box<dyn Write + Send>>>;

/// A sink that discards everything (until [`open_sink`] points it elsewhere).
pub fn null_sink() -> Sink {
    Arc::new(Mutex::new(Box::new(std::io::sink())))
}

/// The journal of `--out FILE`: `FILE.partial.jsonl`.
pub fn journal_path(out: &Path) -> PathBuf {
    PathBuf::from(format!("{}.partial.jsonl", out.display()))
}

/// True when `line` is a journal's argument line rather than a record.
fn is_header(line: &str) -> bool {
    line.trim_start()
        .starts_with(&format!("{{\"{HEADER_KEY}\""))
}

/// A journal's contents: its recorded arguments (absent in journals of older versions), its
/// complete records, and the byte length they span.
struct Contents<T> {
    args: Option<Value>,
    records: Vec<T>,
    valid_len: u64,
}

/// Reads a journal or a `jsonl` record file: the argument line (if any) and every complete
/// record. A last line without its newline, cut short by a kill, is dropped with a warning; any
/// other bad line is an error naming file, line and column.
fn read_contents<T: DeserializeOwned>(path: &Path, what: &str) -> anyhow::Result<Contents<T>> {
    let bytes = read_limited(path)?;
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let text = std::str::from_utf8(&bytes[..complete])
        .with_context(|| format!("{}: not UTF-8 text", path.display()))?;
    let mut args = None;
    let mut records = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        if is_header(line) {
            let v: Value = serde_json::from_str(line).map_err(|e| {
                anyhow::anyhow!(
                    "{}:{}:{}: not a journal header: {e}",
                    path.display(),
                    i + 1,
                    e.column()
                )
            })?;
            args = Some(v["args"].clone());
            continue;
        }
        match serde_json::from_str::<T>(line) {
            Ok(r) => records.push(r),
            Err(e) => bail!(
                "{}:{}:{}: not a {what}: {e}",
                path.display(),
                i + 1,
                e.column()
            ),
        }
    }
    if complete < bytes.len() {
        eprintln!(
            "sbp: {}: dropping a record cut short by an interruption",
            path.display()
        );
    }
    Ok(Contents {
        args,
        records,
        valid_len: complete as u64,
    })
}

/// Reads the whole file, refusing one above [`sbp::text::MAX_INPUT_BYTES`].
fn read_limited(path: &Path) -> anyhow::Result<Vec<u8>> {
    Ok(sbp::text::read_bytes(path, sbp::text::MAX_INPUT_BYTES)?)
}

/// The records of a `jsonl` file (a journal or a finished batch's output), `what` naming a
/// record in messages.
///
/// # Errors
/// An unreadable file, a bad line (named by line and column).
pub fn read_records<T: DeserializeOwned>(path: &Path, what: &str) -> anyhow::Result<Vec<T>> {
    Ok(read_contents(path, what)?.records)
}

/// The differences between two argument objects, as `key: journal X, now Y` items.
fn differences(old: &Value, new: &Value) -> Vec<String> {
    let empty = serde_json::Map::new();
    let (o, n) = (
        old.as_object().unwrap_or(&empty),
        new.as_object().unwrap_or(&empty),
    );
    let mut keys: Vec<&String> = o.keys().chain(n.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| o.get(*k) != n.get(*k))
        .map(|k| {
            let show = |v: Option<&Value>| v.map_or_else(|| "absent".to_string(), Value::to_string);
            format!("{k}: {} there, {} now", show(o.get(k)), show(n.get(k)))
        })
        .collect()
}

/// Opens the journal at `path` for appending, for a batch run with `args`. An existing
/// journal with records is never truncated: with `resume` its records are returned (a last line
/// cut short by a kill is dropped from the file) provided it was written with the same `args`;
/// without `resume` the run is refused. A new or empty journal gets the argument line first.
///
/// # Errors
/// A journal of an earlier run without `resume`, a journal of other arguments, I/O failures.
pub fn open_journal<T: DeserializeOwned>(
    path: &Path,
    args: &Value,
    resume: bool,
    what: &str,
) -> anyhow::Result<(Vec<T>, File)> {
    let exists = path.exists();
    let contents = if exists {
        read_contents::<T>(path, what)?
    } else {
        Contents {
            args: None,
            records: Vec::new(),
            valid_len: 0,
        }
    };
    if exists && !resume && !contents.records.is_empty() {
        bail!(
            "{} holds {} finished records of an earlier run: pass --resume to complete that run, or remove the file to start afresh",
            path.display(),
            contents.records.len()
        );
    }
    let keep = resume && exists && (contents.args.is_some() || !contents.records.is_empty());
    if keep {
        match &contents.args {
            Some(old) if old != args => bail!(
                "{}: --resume refused: the journal was written by a batch with other arguments ({}); rerun with the journal's arguments, or remove it to start afresh",
                path.display(),
                differences(old, args).join("; ")
            ),
            Some(_) => {}
            None => eprintln!(
                "sbp: {}: the journal records no arguments (an older sbp wrote it): resuming on trust that they are the same",
                path.display()
            ),
        }
    }
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    let len = if keep { contents.valid_len } else { 0 };
    file.set_len(len)
        .and_then(|()| file.seek(std::io::SeekFrom::End(0)).map(|_| ()))
        .with_context(|| format!("cannot prepare {}", path.display()))?;
    if len == 0 {
        writeln!(file, "{}", json!({HEADER_KEY: 1, "args": args}))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok((if keep { contents.records } else { Vec::new() }, file))
}

/// Points `sink` at the journal (returning its earlier records with `resume`), at standard
/// output when `stdout` (records streamed as the output itself), or nowhere.
///
/// # Errors
/// Those of [`open_journal`].
pub fn open_sink<T: DeserializeOwned>(
    sink: &Sink,
    journal: Option<&Path>,
    stdout: bool,
    args: &Value,
    resume: bool,
    what: &str,
) -> anyhow::Result<Vec<T>> {
    let mut slot = sink
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let (records, writer): (Vec<T>, Box<dyn Write + Send>) = match journal {
        Some(p) => {
            let (records, file) = open_journal(p, args, resume, what)?;
            (records, Box::new(std::io::BufWriter::new(file)))
        }
        None if stdout => (Vec::new(), Box::new(std::io::stdout())),
        None => (Vec::new(), Box::new(std::io::sink())),
    };
    *slot = writer;
    Ok(records)
}

/// Writes one record line to the sink and flushes it; a failed write ends the process (see
/// [`stop_on_write_error`]).
pub fn append(sink: &Sink, line: &str, sink_name: &str) {
    let mut sink = sink
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Err(e) = sink.write_all(line.as_bytes()).and_then(|()| sink.flush()) {
        stop_on_write_error(&e, sink_name);
    }
}

/// On SIGINT or SIGTERM: wait for the record line being written (the sink lock), flush, and
/// exit with 128 + the signal (130, 143), leaving the journal for `--resume`. Call it before
/// the journal is created, so that a journal on disk means a signal will be handled.
///
/// # Errors
/// The signal handler cannot be installed.
pub fn watch_signals(sink: Sink, journal: Option<PathBuf>) -> anyhow::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("sbp-signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let mut guard = sink.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                let _ = guard.flush();
                match &journal {
                    Some(p) if p.exists() => eprintln!(
                        "sbp: interrupted; finished records are in {}: rerun with --resume to complete the batch",
                        p.display()
                    ),
                    _ => eprintln!("sbp: interrupted"),
                }
                std::process::exit(128 + sig);
            }
        })?;
    Ok(())
}

/// A failed record write ends the batch at once: a closed pipe (`| head`) is a normal end
/// (exit 0), anything else (a full disk) exit 2 naming the file.
pub fn stop_on_write_error(e: &std::io::Error, sink_name: &str) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(i32::from(EXIT_OK));
    }
    eprintln!("sbp: cannot write the records to {sink_name}: {e}");
    std::process::exit(i32::from(EXIT_BAD_INPUT));
}

/// Parses `--shard I/N` (1-based; `1 <= I <= N`).
///
/// # Errors
/// Anything else, with the reason.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}` is not `I/N`"))?;
    let (i, n): (usize, usize) = (
        i.trim()
            .parse()
            .map_err(|_| format!("`{i}` is not a shard number"))?,
        n.trim()
            .parse()
            .map_err(|_| format!("`{n}` is not a shard count"))?,
    );
    if n == 0 || i == 0 || i > n {
        return Err(format!("shard {i}/{n}: need 1 <= I <= N"));
    }
    Ok((i, n))
}
