//! `sbp batch` and `sbp batch merge`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};
use serde_json::json;

use super::journal;
use super::solve_args::{PlannerArg, SearchArgs, parse_size};
use super::table::{BatchFormat, aligned, opt, progress_bar};
use super::{EXIT_NOT_SOLVED, EXIT_OK, write_atomically};
use sbp::experiment::boards::{self, Amount};
use sbp::experiment::{self, BatchControl, GroupStats, InputFormat, Record, summarize};
use sbp::solution::Planner;
use sbp::solve::SolveOptions;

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
    /// Multi-agent path finding runs: maps × scenarios × agent counts × guides.
    Mapf(Box<super::mapf_batch::MapfBatchArgs>),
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
        if let Some((a, b)) = t.split_once('-') {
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
        } else {
            let a: usize = t.parse().map_err(|_| format!("`{t}` is not a count"))?;
            Ok((a, a))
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
    /// numbers of agents, e.g. `100,200,400` (default: all of each scenario); counts above a
    /// scenario's size are skipped for it.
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
    /// Instances per (size, blanks), at most 10^6; with --input, at most this many instances.
    #[arg(long, value_parser = super::at_most::<1_000_000>)]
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
    /// Random walks of this many moves (at most 10^8) from the goal instead of uniform
    /// instances.
    #[arg(long, value_parser = super::at_most::<100_000_000>)]
    scramble: Option<usize>,
    /// Worker threads (1 runs serially, at most 1024); default: all cores.
    #[arg(long, value_parser = super::at_most::<1024>)]
    jobs: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BatchFormat::Table)]
    format: BatchFormat,
    /// Write the output here, complete or not at all (a temporary file renamed when done);
    /// meanwhile finished records stream to the journal `FILE.partial.jsonl`, which an
    /// interrupted run leaves behind for `--resume`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Complete an interrupted run: keep the records in `FILE.partial.jsonl` (from `--out`)
    /// and run only the instances that have none. The journal records the first run's
    /// arguments and refuses a resume with others.
    #[arg(long, requires = "out")]
    resume: bool,
    /// Per-instance time limit in seconds: a solve still running then stops, not solved.
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
    time_limit: Option<std::time::Duration>,
    /// Run only shard I of N (`I/N`, 1-based): the instances whose index is I−1 mod N.
    #[arg(long, value_parser = journal::parse_shard)]
    shard: Option<(usize, usize)>,
    /// Inputs instead of generated instances: a directory of `*.txt` puzzles, one puzzle file,
    /// a Korf-format file such as data/korf100.txt, or MovingAI scenarios (a `.scen` file or
    /// a directory of them, with `--agents`).
    #[arg(long)]
    input: Option<PathBuf>,
    /// How to read --input: `auto` takes a file for Korf format when its first data line is
    /// three integers and its second k² integers (k >= 2), for a puzzle file otherwise.
    #[arg(long, value_enum, default_value_t = InputFormatArg::Auto, requires = "input")]
    input_format: InputFormatArg,
    #[command(flatten)]
    search: SearchArgs,
    #[command(flatten)]
    plots: super::pictures::PlotArgs,
}

/// `--input-format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum InputFormatArg {
    /// Decide by the rule above (directories hold puzzle files).
    Auto,
    /// A Korf-format file.
    Korf,
    /// A puzzle file or a directory of them.
    Puzzle,
}

impl From<InputFormatArg> for InputFormat {
    fn from(f: InputFormatArg) -> Self {
        match f {
            InputFormatArg::Auto => InputFormat::Auto,
            InputFormatArg::Korf => InputFormat::Korf,
            InputFormatArg::Puzzle => InputFormat::Puzzle,
        }
    }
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
    #[command(flatten)]
    plots: super::pictures::PlotArgs,
}

pub fn run(args: BatchArgs) -> anyhow::Result<u8> {
    match args.sub {
        Some(BatchSub::Merge(m)) => merge(&m),
        Some(BatchSub::Mapf(m)) => super::mapf_batch::run(&m),
        None => run_batch(&args.run),
    }
}

fn run_batch(a: &RunArgs) -> anyhow::Result<u8> {
    super::pictures::check_plot_paths(&a.plots)?;
    let instances = batch_instances(a)?;
    let configs: Vec<(Planner, f64)> = a
        .planner
        .iter()
        .flat_map(|&p| a.crf_weight.iter().map(move |&w| (Planner::from(p), w)))
        .collect();
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    // Records stream to the journal (or, for jsonl without --out, to stdout) as they finish,
    // so an interrupted run keeps everything it completed.
    let journal = a.out.as_deref().map(journal::journal_path);
    // Signals are watched before the journal exists, so a journal on disk means a signal
    // will be handled.
    let sink = journal::null_sink();
    journal::watch_signals(Arc::clone(&sink), journal.clone())?;
    let earlier: Vec<Record> = journal::open_sink(
        &sink,
        journal.as_deref(),
        a.format == BatchFormat::Jsonl,
        &journal_args(a),
        a.resume,
        "batch record",
    )?;
    let sink_name = journal.as_ref().map_or_else(
        || "standard output".to_string(),
        |p| p.display().to_string(),
    );
    let skip: ahash::AHashSet<_> = earlier.iter().map(Record::key).collect();
    let total = (instances.len() * configs.len()) as u64;
    let bar = progress_bar(total, earlier.len() as u64, "instances");
    let done = |r: &Record| {
        if r.failed_check() {
            bar.suspend(|| eprintln!("sbp: {}: {}", r.source, r.reason.as_deref().unwrap_or("")));
        }
        let mut line = serde_json::to_string(r).expect("records serialize");
        line.push('\n');
        journal::append(&sink, &line, &sink_name);
        bar.inc(1);
    };
    let base = base_options(a)?;
    // Pattern databases are built (or read) once per goal before the instances run, so that
    // instance times are search times.
    let pdb_seconds = experiment::prepare_tables(&instances, &configs, &base);
    let stop = AtomicBool::new(false);
    let control = BatchControl {
        jobs,
        skip: &skip,
        stop: &stop,
    };
    let fresh = experiment::run_batch(&instances, &configs, &base, &control, &done)?;
    bar.finish_and_clear();
    // From here on the sink lock is held, so a signal waits until the output is complete.
    let mut sink = sink
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    sink.flush()
        .with_context(|| format!("cannot write the records to {sink_name}"))?;
    let mut records = earlier;
    records.extend(fresh);
    sort_records(&mut records);
    let replay_failures = records.iter().filter(|r| r.failed_check()).count();
    let stats = summarize(&records);
    super::pictures::write_batch_plots(&a.plots, &stats, &records)?;
    let config = || {
        let mut config = batch_config(a, &configs, jobs, instances.len());
        config["pdb_seconds"] = json!(pdb_seconds);
        config
    };
    write_output(a, &records, &stats, config)?;
    if let Some(p) = &journal {
        let _ = std::fs::remove_file(p);
    }
    drop(sink);
    if replay_failures > 0 {
        eprintln!(
            "sbp: {replay_failures} solutions failed their replay or their optimality check and were counted as failed"
        );
        return Ok(EXIT_NOT_SOLVED);
    }
    Ok(EXIT_OK)
}

/// The instances a batch runs: generated or read, then sharded.
fn batch_instances(a: &RunArgs) -> anyhow::Result<Vec<experiment::BatchInstance>> {
    for &w in &a.crf_weight {
        if !(w.is_finite() && w >= 0.0) {
            bail!(
                "--crf-weight values must be finite and >= 0, got {}",
                super::short_number(w)
            );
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
            experiment::from_input(path, a.input_format.into(), a.count, a.seed)?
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
    Ok(instances)
}

/// The solver options every run of the batch shares.
fn base_options(a: &RunArgs) -> anyhow::Result<SolveOptions> {
    Ok(SolveOptions::default()
        .escapes(a.escapes.unwrap_or(usize::MAX))
        .max_moves(a.max_moves)
        .time_limit(a.time_limit)
        .optimal(a.search.options(a.time_limit)?))
}

/// Records in instance order, then planner, then CRF weight.
fn sort_records(records: &mut [Record]) {
    records.sort_by(|x, y| {
        (x.index, x.planner.name(), x.crf_weight.to_bits()).cmp(&(
            y.index,
            y.planner.name(),
            y.crf_weight.to_bits(),
        ))
    });
}

/// Writes the batch's result: the records (jsonl to `--out`; on standard output they were
/// streamed already) or the statistics with the run's `config`.
fn write_output(
    a: &RunArgs,
    records: &[Record],
    stats: &[GroupStats],
    config: impl FnOnce() -> serde_json::Value,
) -> anyhow::Result<()> {
    match (a.format, &a.out) {
        (BatchFormat::Jsonl, None) => {}
        (BatchFormat::Jsonl, Some(out)) => {
            let mut text = String::new();
            for r in records {
                text.push_str(&serde_json::to_string(r)?);
                text.push('\n');
            }
            write_atomically(out, text.as_bytes())?;
        }
        (format, out) => emit(format, &config(), stats, out.as_deref())?,
    }
    Ok(())
}

/// What decides a batch's runs and their results, recorded in its journal: `--resume`
/// refuses a journal of other arguments. (`--jobs`, `--out` and `--resume` are left out: they
/// change neither which runs there are nor what they compute.)
fn journal_args(a: &RunArgs) -> serde_json::Value {
    json!({
        "sizes": a.size.iter().flat_map(|s| s.0.iter()).map(|(r, c)| format!("{r}x{c}")).collect::<Vec<_>>(),
        "blanks": a.blanks.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "walls": a.walls.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "agents": a.agents,
        "map": a.map.as_ref().map(|p| p.display().to_string()),
        "plan": a.plan,
        "count": a.count,
        "seed": a.seed,
        "planners": a.planner.iter().map(|&p| Planner::from(p).name()).collect::<Vec<_>>(),
        "crf_weights": a.crf_weight,
        "escapes": a.escapes,
        "max_moves": a.max_moves,
        "scramble": a.scramble,
        "time_limit": a.time_limit.map(|d| d.as_secs_f64()),
        "shard": a.shard.map(|(i, n)| format!("{i}/{n}")),
        "input": a.input.as_ref().map(|p| p.display().to_string()),
        "input_format": format!("{:?}", a.input_format),
        "weight": a.search.weight,
        "anytime": a.search.anytime,
        "max_nodes": a.search.max_nodes,
        "partition": format!("{:?}", a.search.partition),
    })
}

/// The `config` object of json output.
fn batch_config(
    a: &RunArgs,
    configs: &[(Planner, f64)],
    jobs: usize,
    instances: usize,
) -> serde_json::Value {
    json!({
        "sizes": a.size.iter().flat_map(|s| s.0.iter()).map(|(r, c)| format!("{r}x{c}")).collect::<Vec<_>>(),
        "blanks": a.blanks.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "walls": a.walls.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "agents": a.agents,
        "plan": a.plan,
        "count": a.count.unwrap_or(100),
        "seed": a.seed,
        "planners": configs.iter().map(|c| c.0.name()).collect::<std::collections::BTreeSet<_>>(),
        "crf_weights": a.crf_weight,
        "scramble": a.scramble,
        "escapes": a.escapes,
        "max_moves": a.max_moves,
        "time_limit": a.time_limit.map(|d| d.as_secs_f64()),
        "jobs": jobs,
        "shard": a.shard.map(|(i, n)| format!("{i}/{n}")),
        "input": a.input.as_ref().map(|p| p.display().to_string()),
        "instances": instances,
        "weight": configs.iter().any(|c| c.0 == Planner::Bounded).then_some(a.search.weight),
        "max_nodes": a.search.max_nodes,
    })
}

fn merge(m: &MergeArgs) -> anyhow::Result<u8> {
    if m.format == BatchFormat::Jsonl {
        bail!("merge writes statistics: use --format table, json or csv");
    }
    super::pictures::check_plot_paths(&m.plots)?;
    let mut records = Vec::new();
    for f in &m.files {
        records.extend(journal::read_records::<Record>(f, "batch record")?);
    }
    // The same run (source, seed, planner, CRF weight) in several files counts once.
    let (records, duplicates) = experiment::deduplicate(records);
    if duplicates > 0 {
        eprintln!(
            "sbp: merge: {duplicates} duplicate records (same instance, seed, planner and CRF weight) counted once"
        );
    }
    let config = json!({
        "merged": m.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "records": records.len(),
        "duplicates_dropped": duplicates,
    });
    let stats = summarize(&records);
    super::pictures::write_batch_plots(&m.plots, &stats, &records)?;
    emit(m.format, &config, &stats, m.out.as_deref())?;
    Ok(EXIT_OK)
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
        "moves_over_lower_bound",
        "optimal",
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
            f(s.moves_over_lower_bound),
            s.optimal.to_string(),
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
        "95% CI", "moves", "median", "p95", "max", "×manh.", "×opt.", "×lb", "optimal", "ms",
        "ms p95", "stepper", "makespan", "soc",
    ];
    let mut rows: Vec<Vec<String>> = vec![
        header
            .iter()
            .map(std::string::ToString::to_string)
            .collect(),
    ];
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
            opt(s.moves_over_lower_bound, 3),
            s.optimal.to_string(),
            opt(s.time_ms_mean, 3),
            opt(s.time_ms_p95, 3),
            s.stepper_share
                .map_or("-".into(), |r| format!("{:.0}%", 100.0 * r)),
            opt(s.makespan_mean, 1),
            opt(s.soc_mean, 0),
        ]);
    }
    aligned(&rows, &[0, 3])
}
