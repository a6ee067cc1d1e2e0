//! `sbp route`: routing on the fly through failing routers (paper §6).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use serde_json::{Map, Value, json};

use super::graph::{describe_field_error, endpoints, load};
use super::{EXIT_OK, Format};
use sbp::graph::LabeledGraph;
use sbp::plan::routing::{Mode, RoutingError, RoutingOptions, RoutingReport, Trial, route};
use sbp::text::source_name;

/// Arguments of `sbp route`.
#[derive(Debug, Args)]
pub struct RouteArgs {
    /// Graph file: edge list `u v cost` or DIMACS `.gr`.
    graph: PathBuf,
    /// Router where the packet starts.
    #[arg(long, allow_hyphen_values = true)]
    source: String,
    /// Router the packet is for.
    #[arg(long, allow_hyphen_values = true)]
    target: String,
    /// Number of independent trials (at most 10^7).
    #[arg(long, default_value_t = 1000, value_parser = super::at_most::<10_000_000>)]
    trials: usize,
    /// Random routers (other than the holder and the target) down at each hop.
    #[arg(long, default_value_t = 0)]
    faults_per_hop: usize,
    /// Seed of start potentials, faults and update orders.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Potential-update rounds per hop in the decentralized mode (the paper's procedure: 1;
    /// at most 10^6).
    #[arg(long, default_value_t = 1, value_parser = super::at_most::<1_000_000>)]
    sweeps: usize,
    /// Give up on a packet after this many rounds (at most 10^8).
    #[arg(long, default_value_t = 1000, value_parser = super::at_most::<100_000_000>)]
    max_hops: usize,
    /// Hop by hop while potentials settle, or converge first and lay the whole path.
    #[arg(long, value_enum, default_value_t = ModeArg::Decentralized)]
    mode: ModeArg,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Draw the hops to delivery per trial and their histogram (the paper's Fig. 14) as SVG
    /// (PNG when FILE ends in `.png`).
    #[arg(long, value_name = "FILE.svg|.png")]
    plot: Option<PathBuf>,
    /// Stop after this many seconds (exit 1, nothing printed but the reason).
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
    time_limit: Option<std::time::Duration>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModeArg {
    /// Forward the packet at every round of asynchronous potential updates.
    Decentralized,
    /// Converge, then lay the whole path from the field.
    Centralized,
}

/// Runs `sbp route` (within `--time-limit`, when given).
pub fn run(args: RouteArgs) -> anyhow::Result<u8> {
    if let Some(p) = &args.plot {
        super::pictures::chart_format("--plot", p)?;
    }
    super::with_time_limit(args.time_limit, "routing", move || run_route(&args))
}

fn run_route(args: &RouteArgs) -> anyhow::Result<u8> {
    let path = &args.graph;
    let g = load(path)?;
    let (s, t) = endpoints(&g, &args.source, &args.target, path)?;
    let (mode, mode_name) = match args.mode {
        ModeArg::Decentralized => (Mode::Decentralized, "decentralized"),
        ModeArg::Centralized => (Mode::Centralized, "centralized"),
    };
    let options = RoutingOptions {
        trials: args.trials,
        faults_per_hop: args.faults_per_hop,
        seed: args.seed,
        sweeps: args.sweeps,
        max_hops: args.max_hops,
        mode,
    };
    let report = route(&g.graph, s, t, &options)
        .map_err(|e| match e {
            RoutingError::Field(f) => anyhow::anyhow!(describe_field_error(&g, &f)),
            other => anyhow::anyhow!(other),
        })
        .with_context(|| format!("{}: cannot route", source_name(path)))?;
    let mut out = std::io::stdout().lock();
    match args.format {
        Format::Json => {
            let doc = route_json(args, &g, &report, mode_name);
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => write_route_text(&mut out, args, &g, &report, mode_name)?,
    }
    let delivered = report.delivered();
    if let Some(plot) = &args.plot {
        let title = format!(
            "routing {} → {} on {}: {delivered}/{} delivered, {} fault(s) per hop, {mode_name}",
            args.source,
            args.target,
            source_name(path),
            report.trials.len(),
            args.faults_per_hop
        );
        let hops = report.trials.iter().map(|t| t.delivered.then_some(t.hops));
        super::pictures::write_hop_plot(plot, title, hops.collect())?;
    }
    Ok(EXIT_OK)
}

/// The trial a report shows as its example: the first delivered one, else the first.
fn example_trial(report: &RoutingReport) -> &Trial {
    report
        .trials
        .iter()
        .find(|t| t.delivered)
        .unwrap_or(&report.trials[0])
}

/// The JSON document of `sbp route --format json`.
fn route_json(
    args: &RouteArgs,
    g: &LabeledGraph,
    report: &RoutingReport,
    mode_name: &str,
) -> Value {
    let labels =
        |p: &[usize]| -> Vec<String> { p.iter().map(|&v| g.label(v).to_string()).collect() };
    let stats = report.hop_stats();
    let mut hist = Map::new();
    for (&hops, &count) in &report.histogram() {
        hist.insert(hops.to_string(), json!(count));
    }
    let paths: Vec<Value> = report
        .path_counts()
        .iter()
        .map(|(p, c)| json!({"path": labels(p), "trials": c}))
        .collect();
    let waits: usize = report.trials.iter().map(|t| t.waits).sum();
    json!({
        "mode": mode_name,
        "trials": report.trials.len(),
        "delivered": report.delivered(),
        "delivery_rate": report.delivery_rate(),
        "hops_mean": stats.map(|s| s.0),
        "hops_min": stats.map(|s| s.1),
        "hops_max": stats.map(|s| s.2),
        "histogram": hist,
        "waits": waits,
        "example_path": labels(&example_trial(report).path),
        "paths": paths,
        "faults_per_hop": args.faults_per_hop,
        "sweeps": args.sweeps,
        "max_hops": args.max_hops,
        "seed": args.seed,
    })
}

/// The text report of `sbp route`: summary, hop histogram, example and most frequent paths.
fn write_route_text(
    out: &mut impl Write,
    args: &RouteArgs,
    g: &LabeledGraph,
    report: &RoutingReport,
    mode_name: &str,
) -> anyhow::Result<()> {
    let labels =
        |p: &[usize]| -> Vec<String> { p.iter().map(|&v| g.label(v).to_string()).collect() };
    let delivered = report.delivered();
    let histogram = report.histogram();
    let paths = report.path_counts();
    let waits: usize = report.trials.iter().map(|t| t.waits).sum();
    writeln!(
        out,
        "route {} → {} on {}: {} trials, {mode_name}, {} sweep(s) per hop, {} fault(s) per hop, seed {}",
        args.source,
        args.target,
        source_name(&args.graph),
        report.trials.len(),
        args.sweeps,
        args.faults_per_hop,
        args.seed
    )?;
    writeln!(
        out,
        "delivered {delivered} / {} ({:.1}%) within {} rounds",
        report.trials.len(),
        100.0 * report.delivery_rate(),
        args.max_hops
    )?;
    match report.hop_stats() {
        Some((mean, min, max)) => {
            writeln!(out, "hops mean {mean:.2}, min {min}, max {max}")?;
        }
        None => writeln!(out, "no packet was delivered")?,
    }
    if waits > 0 {
        writeln!(out, "rounds with no forward (packet held): {waits}")?;
    }
    let most = histogram.values().copied().max().unwrap_or(1);
    writeln!(out, "histogram (hops: trials)")?;
    for (&hops, &count) in &histogram {
        let bar = "█".repeat((40 * count).div_ceil(most));
        writeln!(out, "{hops:>5}: {count:>6} {bar}")?;
    }
    writeln!(
        out,
        "example path: {}",
        labels(&example_trial(report).path).join(" → ")
    )?;
    writeln!(out, "paths taken (most frequent first):")?;
    for (p, c) in paths.iter().take(10) {
        writeln!(out, "{c:>6}  {}", labels(p).join(" → "))?;
    }
    if paths.len() > 10 {
        writeln!(out, "   ... {} more distinct paths", paths.len() - 10)?;
    }
    Ok(())
}
