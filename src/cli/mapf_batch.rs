//! `sbp batch mapf`: MAPF runs over maps × scenarios × agent counts × guides, with the
//! success-rate-against-agents statistics.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use clap::Args;
use rayon::prelude::*;
use serde_json::json;

use super::journal;
use super::mapf::{GuideArg, ObjectiveArg, RefineArg, TiesArg};
use super::table::{BatchFormat, aligned, opt, progress_bar};
use super::{EXIT_NOT_SOLVED, EXIT_OK, write_atomically};
use sbp::experiment::mapf::{MapfGroup, MapfRecord, RunKey, summarize_mapf};
use sbp::mapf::guide::Ties;
use sbp::mapf::{GuideKind, MapfError, MapfOptions, Objective, Rules, solve};
use sbp::puzzle::Board;
use sbp::puzzle::movingai::{Scenario, read_map_file, read_scen_file};
use sbp::text::source_name;

/// Arguments of `sbp batch mapf`.
#[derive(Debug, Args)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "command-line flags: clap maps each switch to a bool"
)]
pub struct MapfBatchArgs {
    /// `.map` files or directories of them (default: the directory of each scenario and its
    /// parent). A scenario runs on the map its file names.
    #[arg(long, value_delimiter = ',')]
    map: Vec<PathBuf>,
    /// `.scen` files or directories of them.
    #[arg(long, value_delimiter = ',', required_unless_present = "merge")]
    scen: Vec<PathBuf>,
    /// Run nothing: recompute the statistics of these `jsonl` record files (e.g. the shards
    /// of one experiment, or a stored run).
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["scen", "map"])]
    merge: Vec<PathBuf>,
    /// Agent counts; counts above a scenario's size are skipped for it (a scenario that none
    /// fits is an error, as in `sbp batch --input`).
    #[arg(long, value_delimiter = ',', default_value = "50,100,200,400")]
    agents: Vec<usize>,
    /// Guides to sweep.
    #[arg(
        long,
        value_delimiter = ',',
        value_enum,
        default_value = "distance,field-all"
    )]
    guide: Vec<GuideArg>,
    /// Time limit per run, seconds (guides included).
    #[arg(long, default_value = "10", allow_negative_numbers = true, value_parser = super::parse_time_limit)]
    time_limit: Duration,
    /// Seed of the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// What improves each first solution until the time limit (`lns`, `lacam-star`; default
    /// `none`: first solutions; `--refine` alone: `lns`).
    #[arg(long, value_enum, num_args = 0..=1, default_value_t = RefineArg::None, default_missing_value = "lns")]
    refine: RefineArg,
    /// What --refine minimises.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Soc)]
    objective: ObjectiveArg,
    /// Forbid rotations.
    #[arg(long)]
    no_rotations: bool,
    /// Turn off PIBT's swap operation.
    #[arg(long)]
    no_swap: bool,
    /// PIBT draws per successor configuration (see `sbp mapf --samples`; `0`: automatic).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=64))]
    samples: u64,
    /// How the harmonic guides break ties and flat regions.
    #[arg(long, value_enum, default_value_t = TiesArg::Additive)]
    ties: TiesArg,
    /// Runs at once (default 1: timings are the point of the experiment; at most 1024).
    #[arg(long, default_value_t = 1, value_parser = super::at_most::<1024>)]
    jobs: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BatchFormat::Table)]
    format: BatchFormat,
    /// Write the output here, complete or not at all (written when the batch is done);
    /// meanwhile finished records stream to the journal `FILE.partial.jsonl`, which an
    /// interrupted run (SIGINT, SIGTERM, a kill) leaves behind for `--resume`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Complete an interrupted run: keep the records in `FILE.partial.jsonl` (from `--out`)
    /// and run only the runs that have none. The journal records the first run's arguments
    /// and refuses a resume with others.
    #[arg(long, requires = "out")]
    resume: bool,
    /// Run only shard I of N (`I/N`, 1-based): the runs whose index is I−1 mod N (indices
    /// count over every map, scenario, agent count and guide, as without --shard), e.g. one
    /// shard per task of a Slurm job array; `--merge` the shards' jsonl files afterwards.
    #[arg(long, value_parser = super::journal::parse_shard)]
    shard: Option<(usize, usize)>,
    /// Draw the success rate against the number of agents as SVG: one line per (map, guide),
    /// 95% Wilson intervals as error bars (PNG when FILE ends in `.png`).
    #[arg(long, value_name = "FILE.svg|.png")]
    plot: Option<PathBuf>,
    /// Draw the mean first-solution sum of costs against the number of agents as SVG, on
    /// log–log axes, one line per (map, guide), each map's mean lower bound dashed (PNG when
    /// FILE ends in `.png`).
    #[arg(long, value_name = "FILE.svg|.png")]
    plot_cost: Option<PathBuf>,
    /// With --plot-cost: draw the mean SOC / lower bound instead, one line for the first
    /// solutions and one for the refined plans of each guide.
    #[arg(long)]
    cost_ratio: bool,
    /// With --plot-cost: add other solvers' runs from a CSV file with the columns `series`,
    /// `agents`, `soc`, `soc_lb` (one line per run; a series is the mean of its runs).
    /// Implies --cost-ratio.
    #[arg(long, value_name = "FILE.csv", requires = "plot_cost")]
    external: Option<PathBuf>,
}

/// The runs of `--external`.
fn read_external(path: &Path) -> anyhow::Result<Vec<sbp::draw::mapf::ExternalRun>> {
    #[derive(serde::Deserialize)]
    struct Row {
        series: String,
        agents: usize,
        soc: Option<usize>,
        soc_lb: usize,
    }
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut runs = Vec::new();
    for (k, row) in reader.deserialize::<Row>().enumerate() {
        let row = row.with_context(|| format!("{}: record {}", path.display(), k + 1))?;
        // A run without a plan (an empty `soc`) has no ratio.
        if let Some(soc) = row.soc {
            runs.push(sbp::draw::mapf::ExternalRun {
                series: row.series,
                agents: row.agents,
                soc,
                soc_lb: row.soc_lb,
            });
        }
    }
    Ok(runs)
}

/// One scenario file and the map it runs on.
struct Case {
    map_name: String,
    scen_name: String,
    map: Board,
    scen: Scenario,
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map_or_else(|| source_name(p), |n| n.to_string_lossy().into_owned())
}

fn files_with(paths: &[PathBuf], ext: &str) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("cannot read directory {}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e == ext))
                .collect();
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Pairs each scenario with its map: a listed map of the name the scenario gives, or that
/// file beside the scenario or one directory up.
fn cases(a: &MapfBatchArgs) -> anyhow::Result<Vec<Case>> {
    let maps = files_with(&a.map, "map")?;
    let mut cases = Vec::new();
    for scen_path in files_with(&a.scen, "scen")? {
        let scen = read_scen_file(&scen_path)?;
        let listed = maps.iter().find(|m| {
            m.file_name()
                .is_some_and(|n| n.to_string_lossy() == scen.map_file)
        });
        let map_path = match listed {
            Some(m) => m.clone(),
            None if !a.map.is_empty() => continue,
            None => {
                let dir = scen_path.parent().unwrap_or(Path::new("."));
                let here = dir.join(&scen.map_file);
                let up = dir.join("..").join(&scen.map_file);
                if here.is_file() {
                    here
                } else if up.is_file() {
                    up
                } else {
                    bail!(
                        "{}: its map {} is neither beside it nor one directory up (give --map)",
                        scen_path.display(),
                        scen.map_file
                    );
                }
            }
        };
        cases.push(Case {
            map_name: file_name(&map_path),
            scen_name: file_name(&scen_path),
            map: read_map_file(&map_path)?,
            scen,
        });
    }
    if cases.is_empty() {
        bail!("no scenario matches the given maps");
    }
    Ok(cases)
}

/// Writes the charts `--plot` and `--plot-cost` ask for.
fn write_plots(
    a: &MapfBatchArgs,
    groups: &[MapfGroup],
    records: &[MapfRecord],
) -> anyhow::Result<()> {
    if let Some(path) = &a.plot {
        let svg = sbp::draw::chart::rate_svg(&sbp::draw::mapf::rate_chart(groups))
            .with_context(|| format!("cannot draw {}", path.display()))?;
        super::pictures::write_chart("--plot", path, &svg)?;
    }
    if let Some(path) = &a.plot_cost {
        let chart = if a.cost_ratio || a.external.is_some() {
            let external = match &a.external {
                Some(p) => read_external(p)?,
                None => Vec::new(),
            };
            sbp::draw::mapf::ratio_chart(records, &external)
        } else {
            sbp::draw::mapf::cost_chart(records)
        };
        let svg = sbp::draw::chart::moves_svg(&chart)
            .with_context(|| format!("cannot draw {} (no run was solved?)", path.display()))?;
        super::pictures::write_chart("--plot-cost", path, &svg)?;
    }
    Ok(())
}

fn merge(a: &MapfBatchArgs) -> anyhow::Result<u8> {
    if a.format == BatchFormat::Jsonl {
        bail!("--merge writes statistics: use --format table, json or csv");
    }
    let mut records = Vec::new();
    for f in &a.merge {
        records.extend(super::journal::read_records::<MapfRecord>(
            f,
            "MAPF batch record",
        )?);
    }
    let config = json!({
        "merged": a.merge.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "records": records.len(),
    });
    let groups = summarize_mapf(&records);
    write_plots(a, &groups, &records)?;
    emit(a.format, &config, &groups, a.out.as_deref())?;
    Ok(EXIT_OK)
}

pub fn run(a: &MapfBatchArgs) -> anyhow::Result<u8> {
    if let Some(p) = &a.plot {
        super::pictures::chart_format("--plot", p)?;
    }
    if let Some(p) = &a.plot_cost {
        super::pictures::chart_format("--plot-cost", p)?;
    }
    if !a.merge.is_empty() {
        return merge(a);
    }
    check_run_args(a)?;
    let cases = cases(a)?;
    let runs = plan_runs(a, &cases)?;
    let journal = a.out.as_deref().map(journal::journal_path);
    // Signals are watched before the journal exists, so a journal on disk means a signal
    // will be handled.
    let sink = journal::null_sink();
    journal::watch_signals(Arc::clone(&sink), journal.clone())?;
    let earlier: Vec<MapfRecord> = journal::open_sink(
        &sink,
        journal.as_deref(),
        a.format == BatchFormat::Jsonl,
        &journal_args(a, &cases, runs.len()),
        a.resume,
        "MAPF batch record",
    )?;
    let sink_name = journal.as_ref().map_or_else(
        || "standard output".to_string(),
        |p| p.display().to_string(),
    );
    let done: ahash::AHashSet<usize> = earlier.iter().map(|r| r.index).collect();
    let todo: Vec<usize> = (0..runs.len())
        .filter(|&i| a.shard.is_none_or(|(s, n)| i % n == s - 1))
        .filter(|i| !done.contains(i))
        .collect();
    let bar = progress_bar(
        (todo.len() + earlier.len()) as u64,
        earlier.len() as u64,
        "runs",
    );
    let run_one = |index: usize| -> MapfRecord {
        let record = run_case(a, &cases, runs[index], index);
        let mut line = serde_json::to_string(&record).expect("records serialize");
        line.push('\n');
        journal::append(&sink, &line, &sink_name);
        bar.inc(1);
        record
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs)
        .stack_size(512 << 20)
        .build()
        .context("cannot start the worker threads")?;
    let fresh: Vec<MapfRecord> = pool.install(|| todo.par_iter().map(|&i| run_one(i)).collect());
    bar.finish_and_clear();
    // From here on the sink lock is held, so a signal waits until the output is complete.
    let mut sink = sink
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    sink.flush()
        .with_context(|| format!("cannot write the records to {sink_name}"))?;
    let mut records = earlier;
    records.extend(fresh);
    records.sort_by_key(|r| r.index);
    let invalid = report_invalid_plans(&records);
    write_output(a, &cases, runs.len(), &records)?;
    if let Some(p) = &journal {
        let _ = std::fs::remove_file(p);
    }
    drop(sink);
    Ok(if invalid > 0 {
        EXIT_NOT_SOLVED
    } else {
        EXIT_OK
    })
}

/// The batch's result: the plots, then the records (jsonl to `--out`; on standard output they
/// were streamed already) or the statistics.
fn write_output(
    a: &MapfBatchArgs,
    cases: &[Case],
    runs: usize,
    records: &[MapfRecord],
) -> anyhow::Result<()> {
    write_plots(a, &summarize_mapf(records), records)?;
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
        (format, out) => emit(
            format,
            &run_config(a, cases, runs),
            &summarize_mapf(records),
            out.as_deref(),
        )?,
    }
    Ok(())
}

/// What decides the batch's runs and their results, recorded in its journal: `--resume`
/// refuses a journal of other arguments (`--jobs`, `--out`, `--resume`, the format and the
/// plots are left out).
fn journal_args(a: &MapfBatchArgs, cases: &[Case], runs: usize) -> serde_json::Value {
    let mut args = run_config(a, cases, runs);
    if let Some(o) = args.as_object_mut() {
        o.remove("jobs");
        o.insert(
            "cases".into(),
            json!(
                cases
                    .iter()
                    .map(|c| format!("{} on {}", c.scen_name, c.map_name))
                    .collect::<Vec<_>>()
            ),
        );
    }
    args
}

fn check_run_args(a: &MapfBatchArgs) -> anyhow::Result<()> {
    if a.jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    if a.agents.contains(&0) {
        bail!("--agents values must be at least 1");
    }
    Ok(())
}

/// One run of the batch: a case, its number of agents, a guide.
type Run = (usize, usize, GuideKind);

/// Every (case, agents, guide) run, in a fixed order; the agents of each case are checked
/// once, before any run, so bad input fails fast.
fn plan_runs(a: &MapfBatchArgs, cases: &[Case]) -> anyhow::Result<Vec<Run>> {
    let mut runs: Vec<Run> = Vec::new();
    for (c, case) in cases.iter().enumerate() {
        // Counts above the scenario's size are skipped for it (as `sbp batch --input` does);
        // when none fits, the smallest is asked for and its error reported.
        let fits = |n: usize| n <= case.scen.agents.len();
        let smallest = a.agents.iter().copied().min().unwrap_or(1);
        for &n in &a.agents {
            if !fits(n) && (a.agents.iter().any(|&m| fits(m)) || n != smallest) {
                continue;
            }
            case.scen
                .agents(&case.map, n)
                .with_context(|| format!("{} on {}", case.scen_name, case.map_name))?;
            for &g in &a.guide {
                runs.push((c, n, g.into()));
            }
        }
    }
    Ok(runs)
}

/// Solves run number `index` and records it.
fn run_case(a: &MapfBatchArgs, cases: &[Case], (c, n, guide): Run, index: usize) -> MapfRecord {
    let case = &cases[c];
    let objective: Objective = a.objective.into();
    let rules = Rules {
        rotations: !a.no_rotations,
    };
    let key = RunKey {
        index,
        map: case.map_name.clone(),
        scen: case.scen_name.clone(),
        agents: n,
        guide,
        objective,
        rotations: rules.rotations,
        seed: a.seed,
        refine: a.refine.into(),
    };
    let agents = case.scen.agents(&case.map, n).expect("checked above");
    let options = MapfOptions {
        guide,
        ties: a.ties.into(),
        objective,
        rules,
        time_limit: Some(a.time_limit),
        seed: a.seed,
        refine: a.refine.into(),
        swap: !a.no_swap,
        samples: a.samples as usize,
        ..MapfOptions::default()
    };
    let started = Instant::now();
    match solve(&case.map, &agents, &options) {
        Ok(report) => MapfRecord::new(key, &report),
        Err(e @ MapfError::InvalidPlan(_)) => MapfRecord::invalid(
            key,
            &e.to_string(),
            started.elapsed().as_secs_f64() * 1000.0,
        ),
        Err(e) => MapfRecord::failed(key, e.to_string(), started.elapsed().as_secs_f64() * 1000.0),
    }
}

/// Names every run whose plan failed validation on standard error; how many there were.
fn report_invalid_plans(records: &[MapfRecord]) -> usize {
    let invalid: Vec<&MapfRecord> = records.iter().filter(|r| r.invalid_plan).collect();
    for r in &invalid {
        eprintln!(
            "sbp: {} ({} agents, {}): {}",
            r.scen,
            r.agents,
            r.guide.name(),
            r.reason.as_deref().unwrap_or("")
        );
    }
    invalid.len()
}

/// The `config` object of the summary.
fn run_config(a: &MapfBatchArgs, cases: &[Case], runs: usize) -> serde_json::Value {
    let objective: Objective = a.objective.into();
    json!({
        "maps": cases.iter().map(|c| c.map_name.clone()).collect::<std::collections::BTreeSet<_>>(),
        "scenarios": cases.len(),
        "agents": a.agents,
        "guides": a.guide.iter().map(|&g| GuideKind::from(g).name()).collect::<Vec<_>>(),
        "time_limit_s": a.time_limit.as_secs_f64(),
        "seed": a.seed,
        "refine": sbp::mapf::Refine::from(a.refine).name(),
        "objective": objective.name(),
        "rotations": !a.no_rotations,
        "swap": !a.no_swap,
        "samples": a.samples,
        "ties": Ties::from(a.ties).name(),
        "jobs": a.jobs,
        "runs": runs,
        "shard": a.shard.map(|(i, n)| format!("{i}/{n}")),
    })
}

fn emit(
    format: BatchFormat,
    config: &serde_json::Value,
    groups: &[MapfGroup],
    out: Option<&Path>,
) -> anyhow::Result<()> {
    let text = match format {
        BatchFormat::Json => {
            let mut s =
                serde_json::to_string_pretty(&json!({"config": config, "results": groups}))?;
            s.push('\n');
            s
        }
        BatchFormat::Csv => csv_text(groups)?,
        BatchFormat::Table | BatchFormat::Jsonl => table(groups),
    };
    match out {
        Some(path) => write_atomically(path, text.as_bytes()),
        None => Ok(std::io::stdout().lock().write_all(text.as_bytes())?),
    }
}

fn csv_text(groups: &[MapfGroup]) -> anyhow::Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "map",
        "agents",
        "guide",
        "instances",
        "solved",
        "failed",
        "unsolvable",
        "success_rate",
        "success_ci95_lo",
        "success_ci95_hi",
        "first_ms_mean",
        "first_ms_median",
        "first_ms_max",
        "first_soc_over_lb",
        "first_makespan_over_lb",
        "soc_over_lb",
        "makespan_over_lb",
    ])?;
    let f = |x: Option<f64>| x.map_or_else(String::new, |v| v.to_string());
    for g in groups {
        w.write_record([
            g.map.clone(),
            g.agents.to_string(),
            g.guide.name().to_string(),
            g.instances.to_string(),
            g.solved.to_string(),
            g.failed.to_string(),
            g.unsolvable.to_string(),
            f(g.success_rate),
            f(g.success_ci95.map(|c| c[0])),
            f(g.success_ci95.map(|c| c[1])),
            f(g.first_ms_mean),
            f(g.first_ms_median),
            f(g.first_ms_max),
            f(g.first_soc_over_lb),
            f(g.first_makespan_over_lb),
            f(g.soc_over_lb),
            f(g.makespan_over_lb),
        ])?;
    }
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// An aligned plain-text table (map and guide left-aligned).
fn table(groups: &[MapfGroup]) -> String {
    let header = [
        "map",
        "agents",
        "guide",
        "n",
        "solved",
        "failed",
        "unsolv.",
        "success",
        "95% CI",
        "first ms",
        "median",
        "max",
        "SOC/LB",
        "MS/LB",
        "best SOC/LB",
        "best MS/LB",
    ];
    let mut rows: Vec<Vec<String>> = vec![
        header
            .iter()
            .map(std::string::ToString::to_string)
            .collect(),
    ];
    for g in groups {
        rows.push(vec![
            g.map.clone(),
            g.agents.to_string(),
            g.guide.name().to_string(),
            g.instances.to_string(),
            g.solved.to_string(),
            g.failed.to_string(),
            g.unsolvable.to_string(),
            g.success_rate
                .map_or("-".into(), |r| format!("{:.0}%", 100.0 * r)),
            g.success_ci95.map_or("-".into(), |[lo, hi]| {
                format!("{:.0}–{:.0}%", 100.0 * lo, 100.0 * hi)
            }),
            opt(g.first_ms_mean, 1),
            opt(g.first_ms_median, 1),
            opt(g.first_ms_max, 1),
            opt(g.first_soc_over_lb, 3),
            opt(g.first_makespan_over_lb, 3),
            opt(g.soc_over_lb, 3),
            opt(g.makespan_over_lb, 3),
        ]);
    }
    aligned(&rows, &[0, 2])
}
