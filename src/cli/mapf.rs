//! `sbp mapf`: plan all agents of a MovingAI scenario at once, or check a plan file.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;
use clap::{Args, ValueEnum};
use serde_json::json;

use super::{EXIT_NOT_SOLVED, EXIT_OK, EXIT_UNSOLVABLE, Format, write_atomically};
use sbp::mapf::guide::Ties;
use sbp::mapf::lns::Destroy;
use sbp::mapf::plan::{PlanHeader, read_plan_file, write_plan_file};
use sbp::mapf::{
    FoundPlan, GuideKind, MapfOptions, MapfReport, MapfStatus, Objective, Refine, Rules, solve,
    validate,
};
use sbp::puzzle::Board;
use sbp::puzzle::movingai::Agents;
use sbp::text::source_name;

/// Guide choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GuideArg {
    /// Harmonic potential, start at 1, goal at 0 (ties: breadth-first distance).
    Field,
    /// Harmonic potential with every cell weakly tied to a reservoir at 1, goal at 0.
    FieldAll,
    /// Equivalent cost (effective resistance) to the goal.
    Ceq,
    /// Breadth-first distance to the goal (the baseline).
    Distance,
}

impl From<GuideArg> for GuideKind {
    fn from(g: GuideArg) -> GuideKind {
        match g {
            GuideArg::Field => GuideKind::Field,
            GuideArg::FieldAll => GuideKind::FieldAll,
            GuideArg::Ceq => GuideKind::Ceq,
            GuideArg::Distance => GuideKind::Distance,
        }
    }
}

/// Tie rule of the harmonic guides on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TiesArg {
    /// Rank by value + 1e-9 × breadth-first distance.
    Additive,
    /// Values within 1e-9 (relative) are equal; then the distance decides.
    Snap,
    /// Values alone, exact ties at random.
    Raw,
}

impl From<TiesArg> for Ties {
    fn from(t: TiesArg) -> Ties {
        match t {
            TiesArg::Additive => Ties::Additive,
            TiesArg::Snap => Ties::Snap,
            TiesArg::Raw => Ties::Raw,
        }
    }
}

/// Objective choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// Sum of costs (the search minimises the steps agents spend off their goals).
    Soc,
    /// Makespan.
    Makespan,
}

impl From<ObjectiveArg> for Objective {
    fn from(o: ObjectiveArg) -> Objective {
        match o {
            ObjectiveArg::Soc => Objective::Soc,
            ObjectiveArg::Makespan => Objective::Makespan,
        }
    }
}

/// Refiner choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RefineArg {
    /// Large neighbourhood search: replan groups of agents against the others.
    Lns,
    /// LaCAM*: the search goes on, rewiring its graph.
    LacamStar,
    /// Stop at the first solution.
    None,
}

impl From<RefineArg> for Refine {
    fn from(r: RefineArg) -> Refine {
        match r {
            RefineArg::Lns => Refine::Lns,
            RefineArg::LacamStar => Refine::LacamStar,
            RefineArg::None => Refine::None,
        }
    }
}

/// LNS group choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DestroyArg {
    /// Random agents.
    Random,
    /// Agents around the most-used cells.
    Congestion,
    /// A late agent and the agents in its way.
    Delay,
    /// One of the three by their recent success (ALNS).
    Adaptive,
}

impl From<DestroyArg> for Destroy {
    fn from(d: DestroyArg) -> Destroy {
        match d {
            DestroyArg::Random => Destroy::Random,
            DestroyArg::Congestion => Destroy::Congestion,
            DestroyArg::Delay => Destroy::Delay,
            DestroyArg::Adaptive => Destroy::Adaptive,
        }
    }
}

/// Arguments of `sbp mapf`.
#[derive(Debug, Args)]
pub struct MapfArgs {
    /// MovingAI `.map` file.
    pub map: PathBuf,
    /// MovingAI `.scen` file; its first N agents make the instance.
    #[arg(long)]
    pub scen: PathBuf,
    /// Number of agents N (default: all agents of the scenario; with --check: as many as the
    /// plan has).
    #[arg(long)]
    pub agents: Option<usize>,
    /// Time limit in seconds for guides and search together.
    #[arg(long, default_value = "10", allow_negative_numbers = true, value_parser = super::parse_time_limit)]
    pub time_limit: Duration,
    /// Seed of the planner's tie-breaking.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The guide each agent ranks its candidate cells by.
    #[arg(long, value_enum, default_value_t = GuideArg::Distance)]
    pub guide: GuideArg,
    /// How the field and ceq guides break ties and flat regions.
    #[arg(long, value_enum, default_value_t = TiesArg::Additive)]
    pub ties: TiesArg,
    /// What --refine minimises.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Soc)]
    pub objective: ObjectiveArg,
    /// What improves the first solution until the time limit: large neighbourhood search
    /// (`lns`, the default), LaCAM*'s rewiring (`lacam-star`), or nothing (`none`: stop at the
    /// first solution). LNS also stops at the lower bound or after 2000 rounds without a gain.
    #[arg(long, value_enum, num_args = 0..=1, default_value_t = RefineArg::Lns, default_missing_value = "lns")]
    pub refine: RefineArg,
    /// How LNS chooses the agents it replans.
    #[arg(long, value_enum, default_value_t = DestroyArg::Adaptive)]
    pub destroy: DestroyArg,
    /// Agents per LNS group.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..=1024))]
    pub group_size: u64,
    /// Forbid rotations (cycles of three or more agents each moving into the next one's cell).
    #[arg(long)]
    pub no_rotations: bool,
    /// Turn off PIBT's swap operation.
    #[arg(long)]
    pub no_swap: bool,
    /// PIBT draws per successor configuration; the one of least cost plus heuristic is kept
    /// (LaCAM3's Monte-Carlo generation; better first solutions, proportionally slower steps).
    /// `0` (the default): 4 for at most 1000 agents, else 1.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=64))]
    pub samples: u64,
    /// Space-utilisation guides (LaCAM3's "scatter"): before the search each agent gets a path
    /// at most MARGIN steps over its shortest that crosses the others' paths least, and PIBT
    /// tries its next cell first (at most a quarter of the time left; none when its first round
    /// would not fit; with the distance guide only). A margin in steps, or
    /// `off`.
    #[arg(long, value_name = "MARGIN|off", default_value = "10", value_parser = parse_scatter)]
    pub scatter: ScatterArg,
    /// Write the plan here in the lacam / mapf-visualizer format (atomically).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write the plan as a self-contained HTML player (see `sbp view`).
    #[arg(long, value_name = "FILE.html", conflicts_with = "check")]
    pub view: Option<PathBuf>,
    #[command(flatten)]
    pub gifs: super::gif_args::GifArgs,
    /// With --gif: frames (time steps) per second (0.1 to 50).
    #[arg(long, default_value_t = 8.0, requires = "gif")]
    pub fps: f64,
    /// Do not plan: validate this plan file against the instance (exit 0 valid, 1 invalid).
    #[arg(long, conflicts_with_all = ["out", "refine"])]
    pub check: Option<PathBuf>,
}

/// `--scatter`: a margin, or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScatterArg(pub Option<u32>);

fn parse_scatter(s: &str) -> Result<ScatterArg, String> {
    match s {
        "off" | "none" | "no" => Ok(ScatterArg(None)),
        _ => s
            .parse::<u32>()
            .map(|m| ScatterArg(Some(m)))
            .map_err(|_| format!("expected a margin (steps) or `off`, got `{s}`")),
    }
}

pub fn run(args: &MapfArgs) -> anyhow::Result<u8> {
    if let Some(plan) = &args.check {
        return run_check(args, plan);
    }
    // The limit covers reading the map and the scenario too (a 4000×4000 map takes about half
    // a second), so the command ends within it plus the time to print.
    let started = std::time::Instant::now();
    args.gifs.check(args.fps)?;
    let (board, agents, _) = super::maps::load_agents(&args.map, &args.scen, args.agents)?;
    let limit = args
        .time_limit
        .saturating_sub(started.elapsed())
        .max(Duration::from_millis(1));
    let options = MapfOptions {
        guide: args.guide.into(),
        ties: args.ties.into(),
        objective: args.objective.into(),
        rules: Rules {
            rotations: !args.no_rotations,
        },
        time_limit: Some(limit),
        seed: args.seed,
        refine: args.refine.into(),
        destroy: args.destroy.into(),
        group_size: args.group_size as usize,
        swap: !args.no_swap,
        samples: args.samples as usize,
        scatter: args.scatter.0,
        ..MapfOptions::default()
    };
    let report =
        run_with_big_stack(move || solve(&board, &agents, &options).map(|r| (r, board, agents)))?;
    let (report, board, agents) = report;
    if let Some(out) = &args.out {
        let text = plan_file(args, &board, &agents, &report);
        write_atomically(out, text.as_bytes())?;
    }
    if let Some(path) = &args.view {
        let title = format!(
            "{} · {}",
            sbp::text::source_name(&args.map),
            sbp::text::source_name(&args.scen)
        );
        super::view::after_mapf(path, title, &board, &agents, &report)?;
    }
    write_gif(args, &board, &agents, &report)?;
    let mut stdout = std::io::stdout().lock();
    match args.format {
        Format::Text => write_text(&mut stdout, args, agents.starts.len(), &report)?,
        Format::Json => {
            let mut w = std::io::BufWriter::with_capacity(1 << 16, &mut stdout);
            serde_json::to_writer_pretty(&mut w, &report_json(args, &board, &agents, &report))?;
            w.write_all(b"\n")?;
            w.flush()?;
        }
    }
    Ok(match report.status {
        MapfStatus::Solved => EXIT_OK,
        MapfStatus::Failed => EXIT_NOT_SOLVED,
        MapfStatus::Unsolvable => EXIT_UNSOLVABLE,
    })
}

/// `sbp mapf --gif FILE`: the best plan found as an animated GIF.
fn write_gif(
    args: &MapfArgs,
    board: &sbp::puzzle::Board,
    agents: &sbp::puzzle::movingai::Agents,
    report: &sbp::mapf::MapfReport,
) -> anyhow::Result<()> {
    if let Some(path) = &args.gifs.gif {
        match &report.best {
            Some(best) => {
                let title = format!(
                    "{} · {} agents",
                    sbp::text::source_name(&args.map),
                    agents.starts.len()
                );
                let opts = args.gifs.options(args.fps);
                let line = super::pictures::write_plan_gif(
                    path,
                    board,
                    &agents.goals,
                    &best.plan,
                    &title,
                    &opts,
                )?;
                eprintln!("sbp: {line}");
            }
            None => eprintln!("sbp: no plan found: {} not written", path.display()),
        }
    }
    Ok(())
}

/// Runs `f` on a thread with a large stack: PIBT's priority inheritance recurses once per
/// agent it pushes. The rayon workers (PIBT draws in parallel with `--samples`) get the same
/// stack size.
pub fn run_with_big_stack<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, sbp::mapf::MapfError> + Send + 'static,
) -> anyhow::Result<T> {
    // Fails only when the global pool exists already (then it is kept as it is).
    let _ = rayon::ThreadPoolBuilder::new()
        .stack_size(512 << 20)
        .build_global();
    let handle = std::thread::Builder::new()
        .name("mapf".into())
        .stack_size(512 << 20)
        .spawn(f)
        .context("cannot start the planner thread")?;
    match handle.join() {
        Ok(r) => Ok(r?),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

fn ratio(x: usize, lb: usize) -> Option<f64> {
    (lb > 0).then(|| x as f64 / lb as f64)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

fn write_text(w: &mut impl Write, args: &MapfArgs, n: usize, r: &MapfReport) -> anyhow::Result<()> {
    let status = match r.status {
        MapfStatus::Solved => "solved",
        MapfStatus::Failed => "not solved",
        MapfStatus::Unsolvable => "unsolvable",
    };
    writeln!(w, "status: {status}")?;
    if let Some(reason) = &r.reason {
        writeln!(w, "reason: {reason}")?;
    }
    writeln!(
        w,
        "guide: {}  objective: {}  rotations: {}  seed: {}",
        GuideKind::from(args.guide).name(),
        Objective::from(args.objective).name(),
        if args.no_rotations { "no" } else { "yes" },
        args.seed
    )?;
    let line = |w: &mut dyn Write, name: &str, p: &FoundPlan| -> std::io::Result<()> {
        writeln!(
            w,
            "{name}: {:.1} ms  soc {} (lb {}, ×{:.3})  makespan {} (lb {}, ×{:.3})",
            ms(p.elapsed),
            p.costs.soc,
            r.soc_lb,
            ratio(p.costs.soc, r.soc_lb).unwrap_or(1.0),
            p.costs.makespan,
            r.makespan_lb,
            ratio(p.costs.makespan, r.makespan_lb).unwrap_or(1.0),
        )
    };
    if let Some(first) = &r.first {
        line(w, "first solution", first)?;
    }
    if let (Some(best), true) = (&r.best, args.refine != RefineArg::None) {
        line(w, "best solution", best)?;
    }
    if let Some(l) = &r.lns {
        writeln!(
            w,
            "refine: lns  rounds: {}  groups: {} (replanned {}, accepted {}, improved {})  \
             restarts: {}",
            l.rounds, l.proposed, l.replanned, l.accepted, l.improved, r.restarts
        )?;
    }
    if let (Some(first), Some(last)) = (r.scatter_collisions.first(), r.scatter_collisions.last()) {
        writeln!(
            w,
            "scatter: {:.1} ms  rounds: {}  collisions: {first} -> {last}  length: {}{}",
            ms(r.scatter_time),
            r.scatter_collisions.len(),
            r.scatter_length,
            if r.late_scatter {
                "  (after the first solution; the search run again along it)"
            } else {
                ""
            }
        )?;
    }
    writeln!(
        w,
        "agents: {n}  guides: {:.1} ms  total: {:.1} ms  nodes: {}  iterations: {}{}",
        ms(r.setup),
        ms(r.elapsed),
        r.nodes,
        r.iterations,
        if r.exhausted && r.status == MapfStatus::Solved {
            "  (search space exhausted: optimal for the objective's cost model)"
        } else {
            ""
        }
    )?;
    if let Some(out) = &args.out {
        writeln!(w, "plan written to {}", out.display())?;
    }
    Ok(())
}

fn costs_json(p: &FoundPlan, r: &MapfReport) -> serde_json::Value {
    json!({
        "time_ms": ms(p.elapsed),
        "soc": p.costs.soc,
        "makespan": p.costs.makespan,
        "soc_over_lb": ratio(p.costs.soc, r.soc_lb),
        "makespan_over_lb": ratio(p.costs.makespan, r.makespan_lb),
    })
}

/// The JSON document of a run: the summary (absent values left out, not `null`) and the plan,
/// streamed step by step.
#[derive(serde::Serialize)]
struct ReportDoc<'a> {
    #[serde(flatten)]
    summary: serde_json::Value,
    #[serde(skip_serializing_if = "Option::is_none")]
    plan: Option<super::maps::StepsJson<'a>>,
}

fn report_json<'a>(
    args: &MapfArgs,
    board: &Board,
    agents: &Agents,
    r: &'a MapfReport,
) -> ReportDoc<'a> {
    let mut summary = json!({
        "status": r.status,
        "reason": r.reason,
        "solver": solver_name(args),
        "map": args.map.display().to_string(),
        "scen": args.scen.display().to_string(),
        "agents": agents.starts.len(),
        "guide": GuideKind::from(args.guide).name(),
        "objective": Objective::from(args.objective).name(),
        "rotations": !args.no_rotations,
        "seed": args.seed,
        "soc": r.best.as_ref().map(|b| b.costs.soc),
        "soc_lb": r.soc_lb,
        "soc_over_lb": r.best.as_ref().and_then(|b| ratio(b.costs.soc, r.soc_lb)),
        "makespan": r.best.as_ref().map(|b| b.costs.makespan),
        "makespan_lb": r.makespan_lb,
        "makespan_over_lb": r.best.as_ref().and_then(|b| ratio(b.costs.makespan, r.makespan_lb)),
        "first": r.first.as_ref().map(|p| costs_json(p, r)),
        "best": r.best.as_ref().map(|p| costs_json(p, r)),
        "stats": {
            "time_ms": ms(r.elapsed),
            "setup_ms": ms(r.setup),
            "scatter_ms": ms(r.scatter_time),
            "scatter_collisions": r.scatter_collisions,
            "scatter_length": r.scatter_length,
            "late_scatter": r.late_scatter,
            "restarts": r.restarts,
            "nodes": r.nodes,
            "iterations": r.iterations,
            "exhausted": r.exhausted,
            "flat_share": r.flat_share,
            "improvements": r.improvements.iter().map(|&(t, c)| json!([ms(t), c])).collect::<Vec<_>>(),
            "refine": Refine::from(args.refine).name(),
            "lns": r.lns,
        },
    });
    super::strip_nulls(&mut summary);
    ReportDoc {
        summary,
        plan: r
            .best
            .as_ref()
            .map(|b| super::maps::StepsJson::new(&b.plan.steps, board.cols())),
    }
}

fn solver_name(args: &MapfArgs) -> String {
    format!("sbp-lacam-{}", GuideKind::from(args.guide).name())
}

fn plan_file(args: &MapfArgs, board: &Board, agents: &Agents, r: &MapfReport) -> String {
    let best = r.best.as_ref();
    let header = PlanHeader {
        map_file: args.map.file_name().map_or_else(
            || source_name(&args.map),
            |n| n.to_string_lossy().into_owned(),
        ),
        solver: solver_name(args),
        solved: best.is_some(),
        soc: best.map_or(0, |b| b.costs.soc),
        soc_lb: r.soc_lb,
        makespan: best.map_or(0, |b| b.costs.makespan),
        makespan_lb: r.makespan_lb,
        comp_time_ms: best.map_or(ms(r.elapsed), |b| ms(b.elapsed)),
    };
    let empty = sbp::mapf::Plan::default();
    write_plan_file(
        &header,
        board.cols(),
        &agents.starts,
        &agents.goals,
        best.map_or(&empty, |b| &b.plan),
    )
}

fn run_check(args: &MapfArgs, plan_path: &Path) -> anyhow::Result<u8> {
    if args.gifs.gif.is_some() {
        anyhow::bail!(
            "--gif draws the plan found here; for a plan file use `sbp view MAP --plan FILE --gif FILE.gif`"
        );
    }
    let text = sbp::text::read_text(plan_path)?;
    let name = source_name(plan_path);
    let file = read_plan_file(&text, &name)?;
    // A file that cannot be read, or whose header contradicts its steps, is bad input (exit
    // 2, above). A plan that reads well but is not a solution of the instance asked about —
    // for another number of agents (`--agents`), other starts or goals, a conflict, a jump —
    // is invalid: the verdict, exit 1.
    let n = args.agents.or(file.agents());
    let (board, agents, _) = super::maps::load_agents(&args.map, &args.scen, n)?;
    let rules = Rules {
        rotations: !args.no_rotations,
    };
    let verdict = match (file.agents(), agents.starts.len()) {
        (Some(planned), instance) if planned != instance => Err(format!(
            "{name}: the plan lists {planned} agents, the instance has {instance}"
        )),
        _ => file
            .check_instance(&name, board.cols(), &agents.starts, &agents.goals)
            .map_err(|e| e.to_string())
            .and_then(|()| {
                file.plan(board.cols(), board.rows())
                    .and_then(|plan| validate(&board, &agents.starts, &agents.goals, &plan, rules))
                    .map_err(|e| e.to_string())
            }),
    };
    let mut stdout = std::io::stdout().lock();
    match args.format {
        Format::Text => match &verdict {
            Ok(c) => writeln!(
                stdout,
                "valid: {} agents, {} steps, soc {}, makespan {}",
                agents.starts.len(),
                file.steps.len(),
                c.soc,
                c.makespan
            )?,
            Err(e) => writeln!(stdout, "invalid: {e}")?,
        },
        Format::Json => {
            let v = match &verdict {
                Ok(c) => json!({"valid": true, "agents": agents.starts.len(),
                    "steps": file.steps.len(), "soc": c.soc, "makespan": c.makespan}),
                Err(e) => json!({"valid": false, "agents": agents.starts.len(),
                    "steps": file.steps.len(), "error": e}),
            };
            let mut v = v;
            super::strip_nulls(&mut v);
            writeln!(stdout, "{}", serde_json::to_string_pretty(&v)?)?;
        }
    }
    Ok(if verdict.is_ok() {
        EXIT_OK
    } else {
        EXIT_NOT_SOLVED
    })
}
