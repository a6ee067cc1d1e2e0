//! `sbp view`: a self-contained HTML player for a puzzle solution or a MAPF plan, and the
//! `--view FILE.html` of `sbp solve` and `sbp mapf`.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;

use super::EXIT_OK;
use super::output::Output;
use sbp::mapf::Plan;
use sbp::mapf::plan::read_plan_file;
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use sbp::puzzle::{Board, Move, Puzzle};
use sbp::text::{read_text, source_name};
use sbp::view::{PageSummary, PlanPage, PuzzlePage, write_plan_page, write_puzzle_page};

/// Arguments of `sbp view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// A puzzle file (with --moves, or alone to play it yourself), a MovingAI map (with
    /// --plan, or with --scen and --moves for a solution of `sbp solve MAP --scen`), or a plan
    /// file (with --map).
    pub input: PathBuf,
    /// The moves of a puzzle solution: a `sbp solve --out-moves` file or the JSON of
    /// `sbp solve --format json`.
    #[arg(long, value_name = "FILE", conflicts_with = "plan")]
    pub moves: Option<PathBuf>,
    /// A MAPF plan in the lacam / mapf-visualizer format (INPUT is then the map).
    #[arg(long, value_name = "FILE")]
    pub plan: Option<PathBuf>,
    /// The map of a plan given as INPUT.
    #[arg(long, value_name = "MAP", conflicts_with = "plan")]
    pub map: Option<PathBuf>,
    /// A scenario: the goals of a plan whose file has no `goals=` line, or the agents of a map
    /// solved as a puzzle (`sbp solve MAP --scen`).
    #[arg(long, value_name = "FILE.scen")]
    pub scen: Option<PathBuf>,
    /// With --scen: the first N agents (default: as many as the plan has, or all).
    #[arg(long, value_name = "N")]
    pub agents: Option<usize>,
    /// Where to write the page (default: INPUT with the extension `.html`, in the current
    /// directory; no page unless asked when --gif or --png is given).
    #[arg(long, value_name = "FILE.html")]
    pub out: Option<PathBuf>,
    /// A puzzle solution's first and last frame side by side as a PNG.
    #[arg(long, value_name = "FILE.png", conflicts_with_all = ["plan", "map"])]
    pub png: Option<PathBuf>,
    #[command(flatten)]
    pub gifs: super::gif_args::GifArgs,
    /// With --gif: frames per second (0.1 to 50).
    #[arg(long, default_value_t = 8.0, requires = "gif")]
    pub fps: f64,
}

/// Writes a page through the one output writer (a temporary file renamed into place for a
/// regular file, in place for a FIFO or device): never a half-written page.
pub fn write_page(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<PageSummary, sbp::view::ViewError>,
) -> anyhow::Result<PageSummary> {
    let mut file = Output::create(path)?;
    let summary = write(&mut file).with_context(|| format!("cannot write {}", path.display()))?;
    file.commit()?;
    Ok(summary)
}

/// What a page holds, in one line.
fn describe(path: &Path, s: &PageSummary, what: &str) -> String {
    format!(
        "{}: {} of {} {what}, {:.2} MB ({} packing){}",
        path.display(),
        if what == "moves" {
            "a solution"
        } else {
            "a plan"
        },
        s.steps,
        s.bytes as f64 / 1e6,
        s.encoding,
        if s.ends_on_goal {
            ", ends on the goal"
        } else {
            ", does NOT end on the goal"
        }
    )
}

/// Writes the page of a puzzle solution (used by `sbp view` and `sbp solve --view`).
pub fn puzzle_page(
    path: &Path,
    puzzle: &Puzzle,
    moves: &[Move],
    title: String,
    info: Vec<(String, String)>,
) -> anyhow::Result<String> {
    let page = PuzzlePage {
        puzzle,
        moves,
        title,
        info,
    };
    let s = write_page(path, |mut w| write_puzzle_page(&mut w, &page))?;
    Ok(describe(path, &s, "moves"))
}

/// Writes the page of a plan (used by `sbp view` and `sbp mapf --view`).
pub fn plan_page(path: &Path, page: &PlanPage<'_>) -> anyhow::Result<String> {
    let s = write_page(path, |mut w| write_plan_page(&mut w, page))?;
    Ok(describe(path, &s, "steps"))
}

fn default_out(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map_or_else(|| "view".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from(format!("{stem}.html"))
}

pub fn run(args: &ViewArgs) -> anyhow::Result<u8> {
    let pictures_only = args.gifs.gif.is_some() || args.png.is_some();
    let out = match &args.out {
        Some(p) => Some(p.clone()),
        None if pictures_only => None,
        None => Some(default_out(&args.input)),
    };
    args.gifs.check(args.fps)?;
    if let Some(p) = &args.png {
        super::pictures::check_png_path("--png", p)?;
    }
    if let Some(plan) = &args.plan {
        return view_plan(args, &args.input, plan, out.as_deref());
    }
    if let Some(map) = &args.map {
        return view_plan(args, map, &args.input, out.as_deref());
    }
    if super::maps::is_map(&args.input) && args.scen.is_none() {
        bail!(
            "{}: a map needs --plan PLAN (or --scen FILE.scen --moves FILE for a puzzle solution)",
            args.input.display()
        );
    }
    let loaded = super::maps::load(&args.input, args.scen.as_deref(), args.agents, None)?;
    let puzzle = loaded.puzzle;
    let moves = match &args.moves {
        Some(path) => {
            let text = read_text(path)?;
            sbp::view::moves::read_moves(&text, &source_name(path), &puzzle)?
        }
        None => Vec::new(),
    };
    let mut info = vec![
        (
            "board".to_string(),
            format!("{}×{}", puzzle.rows(), puzzle.cols()),
        ),
        ("moves".into(), moves.len().to_string()),
        (
            "lower bound".into(),
            puzzle.manhattan_lower_bound().to_string(),
        ),
    ];
    if moves.is_empty() {
        info.push((String::new(), "no solution given: play it yourself".into()));
    }
    let title = source_name(&args.input);
    if let Some(path) = &args.png {
        super::pictures::write_ends_png(path, &puzzle, &moves, &title)?;
        println!(
            "{}: first and last frame, {} moves",
            path.display(),
            moves.len()
        );
    }
    if let Some(path) = &args.gifs.gif {
        let opts = args.gifs.options(args.fps);
        println!(
            "{}",
            super::pictures::write_puzzle_gif(path, &puzzle, &moves, &title, &opts)?
        );
    }
    if let Some(out) = &out {
        println!("{}", puzzle_page(out, &puzzle, &moves, title, info)?);
    }
    Ok(EXIT_OK)
}

fn view_plan(
    args: &ViewArgs,
    map_path: &Path,
    plan_path: &Path,
    out: Option<&Path>,
) -> anyhow::Result<u8> {
    let map: Board = read_map_file(map_path)?;
    let text = read_text(plan_path)?;
    let file = read_plan_file(&text, &source_name(plan_path))?;
    let (cols, rows) = (map.cols(), map.rows());
    let plan: Plan = file.plan(cols, rows).with_context(|| {
        format!(
            "{} does not fit the map {}",
            plan_path.display(),
            map_path.display()
        )
    })?;
    let cell = |&(x, y): &(usize, usize)| y * cols + x;
    let n = plan.steps.first().map_or(0, Vec::len);
    let starts: Vec<usize> = match &file.starts {
        Some(s) => s.iter().map(cell).collect(),
        None => cells_usize(plan.steps.first()),
    };
    let goals: Vec<usize> = if let Some(scen) = &args.scen {
        let s = read_scen_file(scen)?;
        s.agents(&map, args.agents.unwrap_or(n))?.goals
    } else if let Some(g) = &file.goals {
        g.iter().map(cell).collect()
    } else {
        eprintln!(
            "sbp: {} has no goals= line and no --scen was given: the last step is taken as the goals",
            plan_path.display()
        );
        cells_usize(plan.steps.last())
    };
    let mut info: Vec<(String, String)> = vec![
        ("map".into(), format!("{cols}×{rows}")),
        ("agents".into(), starts.len().to_string()),
    ];
    for key in [
        "solver",
        "soc",
        "soc_lb",
        "makespan",
        "makespan_lb",
        "comp_time",
    ] {
        if let Some((_, v)) = file.header.iter().find(|(k, _)| k == key) {
            info.push((key.replace('_', " "), v.clone()));
        }
    }
    let rules = sbp::mapf::Rules { rotations: true };
    let verdict = match sbp::mapf::validate(&map, &starts, &goals, &plan, rules) {
        Ok(c) => format!("valid (soc {}, makespan {})", c.soc, c.makespan),
        Err(e) => {
            eprintln!("sbp: warning: the plan is not valid: {e}");
            format!("INVALID: {e}")
        }
    };
    info.push(("check".into(), verdict));
    if let Some(path) = &args.gifs.gif {
        let opts = args.gifs.options(args.fps);
        let title = source_name(plan_path);
        println!(
            "{}",
            super::pictures::write_plan_gif(path, &map, &goals, &plan, &title, &opts)?
        );
    }
    let Some(out) = out else {
        return Ok(EXIT_OK);
    };
    let page = PlanPage {
        map: &map,
        starts: &starts,
        goals: &goals,
        plan: &plan,
        title: source_name(plan_path),
        info,
    };
    println!("{}", plan_page(out, &page)?);
    Ok(EXIT_OK)
}

/// `sbp solve --view FILE.html`: the page of the solution just found (read back from the
/// moves file when the moves were streamed there).
pub fn after_solve(
    args: &super::solve_args::SolveArgs,
    puzzle: &Puzzle,
    sol: &sbp::solution::Solution,
    moves_file: Option<&Path>,
) -> anyhow::Result<()> {
    let Some(path) = &args.view else {
        return Ok(());
    };
    let streamed;
    let moves: &[Move] = match moves_file {
        Some(f) => {
            let text = read_text(f)?;
            streamed = sbp::view::moves::read_moves(&text, &source_name(f), puzzle)?;
            &streamed
        }
        None => &sol.moves,
    };
    let status = match sol.status {
        sbp::solution::Status::Solved => "solved",
        sbp::solution::Status::Failed => "not solved",
        sbp::solution::Status::Unsolvable => "unsolvable",
    };
    let info = vec![
        (
            "board".to_string(),
            format!("{}×{}", puzzle.rows(), puzzle.cols()),
        ),
        ("planner".into(), sol.planner.name().to_string()),
        ("status".into(), status.into()),
        ("moves".into(), moves.len().to_string()),
        ("lower bound".into(), sol.stats.lower_bound.to_string()),
        ("time".into(), format!("{:.1} ms", sol.stats.time_ms)),
    ];
    let line = puzzle_page(path, puzzle, moves, source_name(&args.file), info)?;
    eprintln!("sbp: {line}");
    Ok(())
}

/// `sbp mapf --view FILE.html`: the page of the best plan found.
pub fn after_mapf(
    path: &Path,
    title: String,
    map: &Board,
    agents: &sbp::puzzle::movingai::Agents,
    report: &sbp::mapf::MapfReport,
) -> anyhow::Result<()> {
    let Some(best) = &report.best else {
        eprintln!("sbp: no plan found: {} not written", path.display());
        return Ok(());
    };
    let info = vec![
        ("map".to_string(), format!("{}×{}", map.cols(), map.rows())),
        ("agents".into(), agents.starts.len().to_string()),
        ("soc".into(), best.costs.soc.to_string()),
        ("soc lb".into(), report.soc_lb.to_string()),
        ("makespan".into(), best.costs.makespan.to_string()),
        ("makespan lb".into(), report.makespan_lb.to_string()),
        (
            "time".into(),
            format!("{:.1} ms", best.elapsed.as_secs_f64() * 1e3),
        ),
    ];
    let page = PlanPage {
        map,
        starts: &agents.starts,
        goals: &agents.goals,
        plan: &best.plan,
        title,
        info,
    };
    eprintln!("sbp: {}", plan_page(path, &page)?);
    Ok(())
}

/// A plan step's cells as `usize` (none: empty).
fn cells_usize(step: Option<&Vec<u32>>) -> Vec<usize> {
    step.map_or_else(Vec::new, |s| s.iter().map(|&c| c as usize).collect())
}
