//! `sbp batch` and `sbp batch merge`.

use std::io::{BufRead, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};
use serde_json::json;

use super::puzzle::{PlannerArg, parse_size};
use super::{EXIT_NOT_SOLVED, EXIT_OK, write_atomically};
use sbp::agents::{Planner, SolveOptions};
use sbp::experiment::boards::{self, Amount};
use sbp::experiment::{self, GroupStats, Record, summarize};

/// Output of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BatchFormat {
    /// An aligned plain-text table of the statistics.
    Table,
    /// `{"config": ..., "results": [...]}`.
    Json,
    /// One row of statistics per group.
    Csv,
    /// One JSON record per finished instance, streamed.
    Jsonl,
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BatchArgs {
    #[command(subcommand)]
    sub: Option<BatchSub>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum BatchSub {
    /// Recompute the statistics of `jsonl` record files (e.g. the shards of one run).
    Merge(MergeArgs),
}

/// One `--size` item: `RxC`, or ranges `R1-R2xC1-C2` for every size in between.
#[derive(Debug, Clone)]
struct Sizes(Vec<(usize, usize)>);

fn parse_sizes(s: &str) -> Result<Sizes, String> {
    let (r, c) = s
        .split_once(['x', 'X', '×'])
        .ok_or_else(|| format!("`{s}` is not a size like 4x4 or 3-16x3-16"))?;
    let range = |t: &str| -> Result<(usize, usize), String> {
        let t = t.trim();
        match t.split_once('-') {
            Some((a, b)) => {
                let a: usize = a
                    .trim()
                    .parse()
                    .map_err(|_| format!("`{t}` is not a range like 3-16"))?;
                let b: usize = b
                    .trim()
                    .parse()
                    .map_err(|_| format!("`{t}` is not a range like 3-16"))?;
                if a > b {
                    return Err(format!("range `{t}` is empty"));
                }
                Ok((a, b))
            }
            None => {
                let a: usize = t.parse().map_err(|_| format!("`{t}` is not a count"))?;
                Ok((a, a))
            }
        }
    };
    let ((r0, r1), (c0, c1)) = (range(r)?, range(c)?);
    let mut out = Vec::new();
    for rows in r0..=r1 {
        for cols in c0..=c1 {
            out.push(parse_size(&format!("{rows}x{cols}"))?);
        }
    }
    Ok(Sizes(out))
}

#[derive(Debug, Args)]
struct RunArgs {
    /// Board sizes, e.g. `3x3,4x4,5x5`; `3-16x3-16` is every size from 3×3 to 16×16.
    #[arg(long, value_delimiter = ',', value_parser = parse_sizes, default_value = "4x4")]
    size: Vec<Sizes>,
    /// Blanks, e.g. `1,2`; a percentage (`25%`) is of the open cells (at least 1).
    #[arg(long, value_delimiter = ',', value_parser = Amount::parse, default_value = "2")]
    blanks: Vec<Amount>,
    /// Walls, e.g. `0,10%,25%`: random wall cells placed as `sbp gen --walls` places them (the
    /// open cells kept connected); a percentage is of all cells.
    #[arg(long, value_delimiter = ',', value_parser = Amount::parse, default_value = "0")]
    walls: Vec<Amount>,
    /// With `--input` of MovingAI scenarios (a `.scen` file or a directory of them): the
    /// numbers of agents, e.g. `100,200,400` (default: all of each scenario).
    #[arg(long, value_delimiter = ',')]
    agents: Vec<usize>,
    /// With scenarios: the map (default: the one the scenario names, next to it or one
    /// directory up).
    #[arg(long)]
    map: Option<PathBuf>,
    /// Schedule every solution as a parallel plan, validated, and report makespan and sum of
    /// costs (always on for scenarios).
    #[arg(long)]
    plan: bool,
    /// Instances per (size, blanks); with --input, at most this many instances.
    #[arg(long)]
    count: Option<usize>,
    /// Seed of the instance generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Planners, e.g. `field,hybrid`.
    #[arg(long, value_delimiter = ',', value_enum, default_value = "hybrid")]
    planner: Vec<PlannerArg>,
    /// Conflict-resolving field weights to sweep, e.g. `0,1,2,4`.
    #[arg(long, value_delimiter = ',', default_value = "2")]
    crf_weight: Vec<f64>,
    /// Field stepper: random-walk escapes allowed (default: as many as the budget allows; 0 =
    /// the pure greedy stepper).
    #[arg(long)]
    escapes: Option<usize>,
    /// Field stepper move budget per instance (default 200 per cell).
    #[arg(long)]
    max_moves: Option<usize>,
    /// Random walks of this many moves from the goal instead of uniform instances.
    #[arg(long)]
    scramble: Option<usize>,
    /// Worker threads (1 runs serially); default: all cores.
    #[arg(long)]
    jobs: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BatchFormat::Table)]
    format: BatchFormat,
    /// Write the output here. json/csv/table are written to a temporary file and renamed
    /// when complete; meanwhile records stream to `FILE.partial.jsonl`. jsonl streams into
    /// FILE directly.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only shard I of N (`I/N`, 1-based): the instances whose index is I−1 mod N.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Inputs instead of generated instances: a directory of `*.txt` puzzles, one puzzle file,
    /// a Korf-format file such as data/korf100.txt, or MovingAI scenarios (a `.scen` file or
    /// a directory of them, with `--agents`).
    #[arg(long)]
    input: Option<PathBuf>,
}

#[derive(Debug, Args)]
struct MergeArgs {
    /// `jsonl` record files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output format (not jsonl).
    #[arg(long, value_enum, default_value_t = BatchFormat::Table)]
    format: BatchFormat,
    /// Write the output here (atomically).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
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

pub fn run(args: BatchArgs) -> anyhow::Result<u8> {
    match args.sub {
        Some(BatchSub::Merge(m)) => merge(m),
        None => run_batch(args.run),
    }
}

fn run_batch(a: RunArgs) -> anyhow::Result<u8> {
    for &w in &a.crf_weight {
        if !(w.is_finite() && w >= 0.0) {
            bail!("--crf-weight values must be finite and >= 0, got {w}");
        }
    }
    let sizes: Vec<(usize, usize)> = a.size.iter().flat_map(|s| s.0.iter().copied()).collect();
    if a.blanks.is_empty() || sizes.is_empty() || a.planner.is_empty() || a.crf_weight.is_empty() {
        bail!("--size, --blanks, --planner and --crf-weight need at least one value");
    }
    let is_scen = |p: &Path| {
        p.extension().is_some_and(|e| e == "scen")
            || (p.is_dir()
                && std::fs::read_dir(p).is_ok_and(|mut d| {
                    d.any(|e| e.is_ok_and(|e| e.path().extension().is_some_and(|x| x == "scen")))
                }))
    };
    let plain_rectangles = a.walls.iter().all(|w| *w == Amount::Count(0))
        && a.blanks.iter().all(|b| matches!(b, Amount::Count(_)));
    let mut instances = match &a.input {
        Some(path) if is_scen(path) => {
            let mut v = boards::from_scenarios(path, &a.agents, a.map.as_deref(), a.seed)?;
            if let Some(n) = a.count {
                v.truncate(n);
            }
            v
        }
        Some(path) => {
            if !a.agents.is_empty() {
                bail!("--agents needs --input of MovingAI scenarios (.scen)");
            }
            experiment::from_input(path, a.count, a.seed)?
        }
        None if plain_rectangles => {
            let counts: Vec<usize> = a.blanks.iter().map(|b| b.of(0)).collect();
            for &(r, c) in &sizes {
                for &b in &counts {
                    if b == 0 || b > r * c {
                        bail!("--blanks {b} does not fit a {r}x{c} board");
                    }
                }
            }
            experiment::generated(&sizes, &counts, a.count.unwrap_or(100), a.seed, a.scramble)
        }
        None => {
            for &(r, c) in &sizes {
                if r * c < 3 {
                    bail!("a {r}x{c} board is too small for walls");
                }
            }
            boards::walled(
                &sizes,
                &a.blanks,
                &a.walls,
                a.count.unwrap_or(100),
                a.seed,
                a.scramble,
            )
        }
    };
    if a.plan {
        for i in &mut instances {
            i.parallel = true;
        }
    }
    if let Some((i, n)) = a.shard {
        instances = experiment::shard(instances, i, n);
    }
    let configs: Vec<(Planner, f64)> = a
        .planner
        .iter()
        .flat_map(|&p| a.crf_weight.iter().map(move |&w| (Planner::from(p), w)))
        .collect();
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    // Records stream to a journal (or, for jsonl, to the output itself) as they finish, so an
    // interrupted run keeps everything it completed.
    let stream_path = match (&a.out, a.format) {
        (Some(out), BatchFormat::Jsonl) => Some(out.clone()),
        (Some(out), _) => Some(PathBuf::from(format!("{}.partial.jsonl", out.display()))),
        (None, _) => None,
    };
    let sink: Mutex<Box<dyn Write + Send>> = Mutex::new(match (&stream_path, a.format) {
        (Some(p), _) => Box::new(
            std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
        ),
        (None, BatchFormat::Jsonl) => Box::new(std::io::stdout()),
        (None, _) => Box::new(std::io::sink()),
    });
    let total = (instances.len() * configs.len()) as u64;
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} instances  {elapsed} elapsed, {eta} left",
            )
            .expect("valid template"),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let write_error: Mutex<Option<std::io::Error>> = Mutex::new(None);
    let done = |r: &Record| {
        if r.reason
            .as_deref()
            .is_some_and(|s| s.starts_with("REPLAY FAILED"))
        {
            bar.suspend(|| {
                eprintln!(
                    "sbp: {}: {}",
                    r.source,
                    r.reason.as_deref().unwrap_or_default()
                )
            });
        }
        let mut line = serde_json::to_string(r).expect("records serialize");
        line.push('\n');
        let mut sink = sink.lock().expect("sink lock");
        if let Err(e) = sink.write_all(line.as_bytes()).and_then(|()| sink.flush()) {
            write_error.lock().expect("error lock").get_or_insert(e);
        }
        bar.inc(1);
    };
    let base = SolveOptions {
        escapes: a.escapes.unwrap_or(usize::MAX),
        max_moves: a.max_moves,
        ..SolveOptions::default()
    };
    let records = experiment::run_batch(&instances, &configs, &base, jobs, &done)?;
    bar.finish_and_clear();
    if let Some(e) = write_error.into_inner().expect("error lock") {
        return Err(anyhow::Error::new(e).context("cannot write the records"));
    }
    let replay_failures = records
        .iter()
        .filter(|r| {
            r.reason
                .as_deref()
                .is_some_and(|s| s.starts_with("REPLAY FAILED"))
        })
        .count();
    if a.format != BatchFormat::Jsonl {
        let config = json!({
            "sizes": sizes.iter().map(|(r, c)| format!("{r}x{c}")).collect::<Vec<_>>(),
            "blanks": a.blanks.iter().map(|b| b.to_string()).collect::<Vec<_>>(),
            "walls": a.walls.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
            "agents": a.agents,
            "plan": a.plan,
            "count": a.count.unwrap_or(100),
            "seed": a.seed,
            "planners": configs.iter().map(|c| c.0.name()).collect::<std::collections::BTreeSet<_>>(),
            "crf_weights": a.crf_weight,
            "scramble": a.scramble,
            "escapes": a.escapes,
            "max_moves": a.max_moves,
            "jobs": jobs,
            "shard": a.shard.map(|(i, n)| format!("{i}/{n}")),
            "input": a.input.as_ref().map(|p| p.display().to_string()),
            "instances": instances.len(),
        });
        emit(a.format, &config, &summarize(&records), a.out.as_deref())?;
        if let Some(p) = &stream_path {
            let _ = std::fs::remove_file(p);
        }
    }
    if replay_failures > 0 {
        eprintln!(
            "sbp: {replay_failures} solutions failed their replay and were counted as failed"
        );
        return Ok(EXIT_NOT_SOLVED);
    }
    Ok(EXIT_OK)
}

fn merge(m: MergeArgs) -> anyhow::Result<u8> {
    if m.format == BatchFormat::Jsonl {
        bail!("merge writes statistics: use --format table, json or csv");
    }
    let mut records = Vec::new();
    for f in &m.files {
        records.extend(read_records(f)?);
    }
    let config = json!({
        "merged": m.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "records": records.len(),
    });
    emit(m.format, &config, &summarize(&records), m.out.as_deref())?;
    Ok(EXIT_OK)
}

/// Reads a jsonl record file. A last line cut short (an interrupted write) is skipped with a
/// warning; any other bad line is an error naming it.
fn read_records(path: &Path) -> anyhow::Result<Vec<Record>> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let lines: Vec<String> = std::io::BufReader::new(file)
        .lines()
        .collect::<Result<_, _>>()
        .with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<Record>(line) {
            Ok(r) => out.push(r),
            Err(e) if i + 1 == lines.len() && e.is_eof() => {
                eprintln!(
                    "sbp: {}:{}: skipping a truncated last record",
                    path.display(),
                    i + 1
                );
            }
            Err(e) => bail!(
                "{}:{}:{}: not a batch record: {e}",
                path.display(),
                i + 1,
                e.column()
            ),
        }
    }
    Ok(out)
}

/// Writes statistics in `format` to stdout or atomically to `out`.
fn emit(
    format: BatchFormat,
    config: &serde_json::Value,
    stats: &[GroupStats],
    out: Option<&Path>,
) -> anyhow::Result<()> {
    let text = match format {
        BatchFormat::Json => {
            let mut s = serde_json::to_string_pretty(&json!({"config": config, "results": stats}))?;
            s.push('\n');
            s
        }
        BatchFormat::Csv => csv_text(stats)?,
        BatchFormat::Table | BatchFormat::Jsonl => table(stats),
    };
    match out {
        Some(path) => write_atomically(path, text.as_bytes()),
        None => Ok(std::io::stdout().lock().write_all(text.as_bytes())?),
    }
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

fn csv_text(stats: &[GroupStats]) -> anyhow::Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "rows",
        "cols",
        "blanks",
        "planner",
        "crf_weight",
        "instances",
        "solved",
        "failed",
        "unsolvable",
        "success_rate",
        "success_ci95_lo",
        "success_ci95_hi",
        "moves_mean",
        "moves_median",
        "moves_p95",
        "moves_max",
        "moves_over_manhattan",
        "moves_over_optimal",
        "time_ms_mean",
        "time_ms_p95",
        "stepper_share",
        "walls",
        "group",
        "makespan_mean",
        "soc_mean",
    ])?;
    let f = |x: Option<f64>| x.map_or_else(String::new, |v| v.to_string());
    for s in stats {
        w.write_record([
            s.rows.to_string(),
            s.cols.to_string(),
            s.blanks.to_string(),
            s.planner.name().to_string(),
            s.crf_weight.to_string(),
            s.instances.to_string(),
            s.solved.to_string(),
            s.failed.to_string(),
            s.unsolvable.to_string(),
            f(s.success_rate),
            f(s.success_ci95.map(|c| c[0])),
            f(s.success_ci95.map(|c| c[1])),
            f(s.moves_mean),
            f(s.moves_median),
            f(s.moves_p95),
            s.moves_max.map_or_else(String::new, |m| m.to_string()),
            f(s.moves_over_manhattan),
            f(s.moves_over_optimal),
            f(s.time_ms_mean),
            f(s.time_ms_p95),
            f(s.stepper_share),
            s.walls.to_string(),
            s.group.clone(),
            f(s.makespan_mean),
            f(s.soc_mean),
        ])?;
    }
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// A plain aligned table (first column left-aligned, the rest right-aligned).
fn table(stats: &[GroupStats]) -> String {
    let header = [
        "size", "walls", "blanks", "planner", "crf", "n", "solved", "failed", "unsolv.", "success",
        "95% CI", "moves", "median", "p95", "max", "×manh.", "×opt.", "ms", "ms p95", "stepper",
        "makespan", "soc",
    ];
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|s| s.to_string()).collect()];
    for s in stats {
        rows.push(vec![
            if s.group.is_empty() {
                format!("{}x{}", s.rows, s.cols)
            } else {
                format!("{} ({}x{})", s.group, s.rows, s.cols)
            },
            s.walls.to_string(),
            s.blanks.to_string(),
            s.planner.name().to_string(),
            format!("{}", s.crf_weight),
            s.instances.to_string(),
            s.solved.to_string(),
            s.failed.to_string(),
            s.unsolvable.to_string(),
            s.success_rate
                .map_or("-".into(), |r| format!("{:.1}%", 100.0 * r)),
            s.success_ci95.map_or("-".into(), |[lo, hi]| {
                format!("{:.1}–{:.1}%", 100.0 * lo, 100.0 * hi)
            }),
            opt(s.moves_mean, 1),
            opt(s.moves_median, 1),
            opt(s.moves_p95, 0),
            s.moves_max.map_or("-".into(), |m| m.to_string()),
            opt(s.moves_over_manhattan, 2),
            opt(s.moves_over_optimal, 2),
            opt(s.time_ms_mean, 3),
            opt(s.time_ms_p95, 3),
            s.stepper_share
                .map_or("-".into(), |r| format!("{:.0}%", 100.0 * r)),
            opt(s.makespan_mean, 1),
            opt(s.soc_mean, 0),
        ]);
    }
    let widths: Vec<usize> = (0..header.len())
        .map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in &rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(k, c)| {
                if k == 0 || k == 3 {
                    format!("{c:<w$}", w = widths[k])
                } else {
                    format!("{c:>w$}", w = widths[k])
                }
            })
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}
