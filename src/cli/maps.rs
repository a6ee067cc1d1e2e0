//! MovingAI maps as sliding puzzles on the command line: loading `MAP.map --scen FILE
//! --agents N`, scheduling a solution as a parallel plan (validated), the plan in JSON and as a
//! lacam plan file, and `sbp gen --map`.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, bail};
use rand::RngExt;

use sbp::cells::OpenCells;
use sbp::mapf::plan::{PlanHeader, write_plan_file};
use sbp::mapf::schedule::parallelize;
use sbp::mapf::{Plan, PlanCosts, Rules, validate};
use sbp::puzzle::movingai::{Agents, Scenario, read_map_file, read_scen_file, xy};
use sbp::puzzle::{Board, Cell, MAX_PUZZLE_BYTES, Puzzle, parse};
use sbp::solution::Solution;
use sbp::text::{read_text_limited, source_name};

/// A puzzle as loaded from the command line, and where it came from.
#[derive(Debug)]
pub struct Loaded {
    /// The puzzle (for a map: tile `i` is agent `i`, labelled `i`).
    pub puzzle: Puzzle,
    /// The map file's name as the scenario gives it, for a map instance.
    pub map_file: Option<String>,
}

/// True when `path` names a MovingAI map (`.map`).
pub fn is_map(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("map"))
}

/// The most cells of a board `solve` and `check` take (as `gen --size` enforces): larger
/// MovingAI maps are refused at once rather than worked on past `--time-limit`.
pub const MAX_SOLVE_CELLS: usize = 1 << 20;

/// Reads a puzzle file: `blank`, when given, is the label that stands for the blank
/// (`--blank 0`); a line that looks like a `#` comment gets a warning on standard error.
fn read_puzzle(file: &Path, blank: Option<&str>) -> anyhow::Result<Puzzle> {
    let name = source_name(file);
    let mut text = read_text_limited(file, MAX_PUZZLE_BYTES)?;
    for (line, row) in parse::comment_like_rows(&text) {
        eprintln!(
            "sbp: warning: {name}:{line}:1: `{row}` is read as a board row (a wall `#` and tiles); puzzle comments start with `;`"
        );
    }
    if let Some(label) = blank {
        text = parse::with_blank_label(&text, label);
    }
    Ok(Puzzle::parse(&text, &name)?)
}

/// Warns when the scenario names another map file than the one given (the sizes agreeing;
/// a size mismatch is refused when the agents are placed).
pub fn warn_other_map(map: &Path, scen_path: &Path, scen: &Scenario) {
    let given = map.file_name().map(|f| f.to_string_lossy().into_owned());
    let named = Path::new(&scen.map_file)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned());
    if let (Some(given), Some(named)) = (given, named)
        && !scen.map_file.is_empty()
        && given != named
    {
        eprintln!(
            "sbp: warning: {} is a scenario for {named}, but the map given is {given}",
            source_name(scen_path)
        );
    }
}

/// Loads a puzzle file, or a map with the first `agents` agents of a scenario; `blank` is a
/// puzzle file's label for the blank (`--blank`).
///
/// # Errors
/// Unreadable or malformed files (located), a map without `--scen`, `--scen`/`--agents` on a
/// puzzle file, a map above [`MAX_SOLVE_CELLS`], agents that do not fit the map.
pub fn load(
    file: &Path,
    scen: Option<&Path>,
    agents: Option<usize>,
    blank: Option<&str>,
) -> anyhow::Result<Loaded> {
    if !is_map(file) && scen.is_none() {
        if agents.is_some() {
            bail!("--agents needs a map and its scenario (`MAP.map --scen FILE.scen`)");
        }
        return Ok(Loaded {
            puzzle: read_puzzle(file, blank)?,
            map_file: None,
        });
    }
    if blank.is_some() {
        bail!(
            "--blank is for puzzle files: on a map, every passable cell without an agent is blank"
        );
    }
    let Some(scen) = scen else {
        bail!(
            "{}: a map needs its agents: add --scen FILE.scen (and --agents N)",
            file.display()
        );
    };
    let map = read_map_file(file)?;
    let cells = map.rows() * map.cols();
    if cells > MAX_SOLVE_CELLS {
        bail!(
            "{}: the map has {cells} cells ({}×{}, width×height), above the {MAX_SOLVE_CELLS} (2^20) cells `solve` and `check` take; `sbp mapf` plans all agents at once on maps of any size",
            source_name(file),
            map.cols(),
            map.rows()
        );
    }
    let s = read_scen_file(scen)?;
    warn_other_map(file, scen, &s);
    let n = agents.unwrap_or(s.agents.len());
    let a = s.agents(&map, n)?;
    let puzzle = a.puzzle(&map)?;
    let map_file = if s.map_file.is_empty() {
        file.file_name().map_or_else(
            || file.display().to_string(),
            |f| f.to_string_lossy().into(),
        )
    } else {
        s.map_file.clone()
    };
    Ok(Loaded {
        puzzle,
        map_file: Some(map_file),
    })
}

/// A solution scheduled as a parallel plan and validated.
#[derive(Debug, Clone)]
pub struct Scheduled {
    /// The plan, `steps[t][i]` the cell of agent (tile) `i` at step `t`.
    pub plan: Plan,
    /// Its sum of costs and makespan, from the validator.
    pub costs: PlanCosts,
    /// Sum over agents of the start–goal distance (4-connected, agents ignored).
    pub soc_lb: usize,
    /// The largest such distance.
    pub makespan_lb: usize,
    /// Start cells by agent.
    pub starts: Vec<usize>,
}

/// Schedules `sol` (which must be solved) and validates the plan with rotations forbidden.
///
/// # Errors
/// A plan that fails validation (a bug, reported rather than printed as a plan).
pub fn schedule(puzzle: &Puzzle, sol: &Solution) -> anyhow::Result<Scheduled> {
    let plan = parallelize(&puzzle.start, &sol.moves)
        .context("internal error: the solution does not replay")?;
    let Agents { starts, goals } = Agents::of_puzzle(puzzle);
    let costs = validate(
        &puzzle.start,
        &starts,
        &goals,
        &plan,
        Rules { rotations: false },
    )
    .context("internal error: the parallel plan fails validation")?;
    let (soc_lb, makespan_lb) = distance_bounds(&puzzle.start, &starts, &goals);
    Ok(Scheduled {
        plan,
        costs,
        soc_lb,
        makespan_lb,
        starts,
    })
}

/// Sum and maximum over agents of the breadth-first distance from start to goal on the open
/// cells: the Manhattan distance on a board without walls (where it is exact), else a
/// breadth-first search per agent that stops at the goal.
///
/// # Complexity
/// `O(agents + cells)` without walls; `O(agents · cells)` at worst with them (each search
/// visits the cells nearer its start than its goal is).
fn distance_bounds(board: &Board, starts: &[usize], goals: &[usize]) -> (usize, usize) {
    let cols = board.cols();
    let mut sum = 0;
    let mut max = 0;
    let mut add = |d: usize| {
        sum += d;
        max = max.max(d);
    };
    if !board.cells().contains(&Cell::Wall) {
        for (&s, &t) in starts.iter().zip(goals) {
            add((s / cols).abs_diff(t / cols) + (s % cols).abs_diff(t % cols));
        }
        return (sum, max);
    }
    let g = OpenCells::of_open(board);
    let mut dist = vec![u32::MAX; g.len()];
    let mut seen: Vec<u32> = Vec::new();
    let mut queue = std::collections::VecDeque::new();
    for (&s, &t) in starts.iter().zip(goals) {
        let (Some(a), Some(b)) = (g.vertex(s), g.vertex(t)) else {
            continue;
        };
        for &v in &seen {
            dist[v as usize] = u32::MAX;
        }
        seen.clear();
        queue.clear();
        dist[a] = 0;
        seen.push(a as u32);
        queue.push_back(a as u32);
        while dist[b] == u32::MAX
            && let Some(v) = queue.pop_front()
        {
            let d = dist[v as usize] + 1;
            for &u in g.neighbor_ids(v as usize) {
                if dist[u as usize] == u32::MAX {
                    dist[u as usize] = d;
                    seen.push(u);
                    queue.push_back(u);
                }
            }
        }
        if dist[b] != u32::MAX {
            add(dist[b] as usize);
        }
    }
    (sum, max)
}

/// The plan as JSON: costs, bounds and the cells of every agent at every step as `[x, y]`,
/// serialized straight to the writer (one step at a time, no value per cell held).
#[derive(serde::Serialize)]
pub struct PlanJson<'a> {
    agents: usize,
    makespan: usize,
    soc: usize,
    makespan_lb: usize,
    soc_lb: usize,
    validated: bool,
    steps: StepsJson<'a>,
}

/// Plan steps as `[[[x, y], ...], ...]`.
pub struct StepsJson<'a> {
    steps: &'a [Vec<u32>],
    cols: usize,
}

impl<'a> StepsJson<'a> {
    /// The steps (row-major cells) of a plan on a map of `cols` columns.
    pub fn new(steps: &'a [Vec<u32>], cols: usize) -> StepsJson<'a> {
        StepsJson { steps, cols }
    }
}

impl serde::Serialize for StepsJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        struct Step<'a>(&'a [u32], usize);
        impl serde::Serialize for Step<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_seq(self.0.iter().map(|&c| {
                    let (x, y) = xy(c as usize, self.1);
                    [x, y]
                }))
            }
        }
        s.collect_seq(self.steps.iter().map(|row| Step(row, self.cols)))
    }
}

impl<'a> PlanJson<'a> {
    /// The JSON view of a scheduled plan on `puzzle`.
    pub fn new(puzzle: &Puzzle, s: &'a Scheduled) -> PlanJson<'a> {
        PlanJson {
            agents: s.starts.len(),
            makespan: s.costs.makespan,
            soc: s.costs.soc,
            makespan_lb: s.makespan_lb,
            soc_lb: s.soc_lb,
            validated: true,
            steps: StepsJson {
                steps: &s.plan.steps,
                cols: puzzle.cols(),
            },
        }
    }
}

/// The plan in the lacam / mapf-visualizer text format; an unsolved instance gets `solved=0`
/// and no steps.
pub fn plan_file(
    puzzle: &Puzzle,
    map_file: &str,
    sol: &Solution,
    scheduled: Option<&Scheduled>,
) -> String {
    let Agents { starts, goals } = Agents::of_puzzle(puzzle);
    let (soc_lb, makespan_lb) = distance_bounds(&puzzle.start, &starts, &goals);
    let empty = Plan::default();
    let header = PlanHeader {
        map_file: map_file.to_string(),
        solver: format!("sbp-{}", sol.planner.name()),
        solved: scheduled.is_some(),
        soc: scheduled.map_or(0, |s| s.costs.soc),
        soc_lb,
        makespan: scheduled.map_or(0, |s| s.costs.makespan),
        makespan_lb,
        comp_time_ms: sol.stats.time_ms,
    };
    write_plan_file(
        &header,
        puzzle.cols(),
        &starts,
        &goals,
        scheduled.map_or(&empty, |s| &s.plan),
    )
}

/// `sbp gen --map`: `agents` random agents on the map's passable cells, each goal a random
/// free cell of its start's region, as a `.scen` file (the last column is the 4-connected
/// start–goal distance, not an octile one) or, with `as_puzzle`, as a puzzle file.
///
/// # Errors
/// An unreadable map, or more agents than passable cells minus one.
pub fn gen_on_map(
    map_path: &Path,
    agents: usize,
    seed: u64,
    as_puzzle: bool,
) -> anyhow::Result<String> {
    let map = read_map_file(map_path)?;
    let g = OpenCells::of_open(&map);
    if agents == 0 || agents >= g.len() {
        bail!(
            "--agents must be between 1 and {} (the map has {} passable cells and needs a blank)",
            g.len().saturating_sub(1),
            g.len()
        );
    }
    let (comp, count) = g.components();
    let mut by_region: Vec<Vec<usize>> = vec![Vec::new(); count];
    for v in 0..g.len() {
        by_region[comp[v]].push(v);
    }
    let mut rng =
        sbp::generate::instance_rng(seed, &[map.rows() as u64, map.cols() as u64, agents as u64]);
    // Starts: a uniform sample of the passable cells.
    let mut cells: Vec<usize> = (0..g.len()).collect();
    for i in 0..agents {
        let j = rng.random_range(i..cells.len());
        cells.swap(i, j);
    }
    let starts = &cells[..agents];
    // Goals: within each region a uniform sample of its cells, as many as it has agents.
    let mut goal_of = vec![usize::MAX; agents];
    for (r, region) in by_region.iter().enumerate() {
        let mine: Vec<usize> = (0..agents).filter(|&i| comp[starts[i]] == r).collect();
        let mut pool = region.clone();
        for k in 0..mine.len() {
            let j = rng.random_range(k..pool.len());
            pool.swap(k, j);
        }
        // A region full of agents cannot move anything: keep its agents in place.
        let full = mine.len() == region.len();
        for (k, &i) in mine.iter().enumerate() {
            goal_of[i] = if full { starts[i] } else { pool[k] };
        }
    }
    if as_puzzle {
        let place = |cells: &[usize]| {
            let mut b = map.cells().to_vec();
            for (i, &v) in cells.iter().enumerate() {
                b[g.cell(v)] = Cell::Tile(i as u32);
            }
            Board::new(map.rows(), map.cols(), b)
        };
        let p = Puzzle {
            labels: (0..agents).map(|i| i.to_string()).collect(),
            start: place(starts),
            goal: place(&goal_of),
        };
        let mut out = format!(
            "; sbp gen --map {} --agents {agents} --seed {seed} --puzzle\n",
            map_path.display()
        );
        out.push_str(&p.to_text(true));
        return Ok(out);
    }
    let name = map_path.file_name().map_or_else(
        || map_path.display().to_string(),
        |f| f.to_string_lossy().into(),
    );
    let mut out = String::from("version 1\n");
    for i in 0..agents {
        let (s, t) = (starts[i], goal_of[i]);
        let d = if s == t {
            0
        } else {
            g.distances(s, |_| true)[t]
        };
        let (sx, sy) = xy(g.cell(s), map.cols());
        let (gx, gy) = xy(g.cell(t), map.cols());
        let _ = writeln!(
            out,
            "{}\t{name}\t{}\t{}\t{sx}\t{sy}\t{gx}\t{gy}\t{d}",
            d / 4,
            map.cols(),
            map.rows()
        );
    }
    Ok(out)
}

/// Reads a map and the first `n` agents of a scenario (all when `n` is `None`).
pub fn load_agents(
    map: &Path,
    scen: &Path,
    n: Option<usize>,
) -> anyhow::Result<(Board, sbp::puzzle::movingai::Agents, String)> {
    let board = read_map_file(map)?;
    let scenario = read_scen_file(scen)?;
    warn_other_map(map, scen, &scenario);
    let n = n.unwrap_or(scenario.agents.len());
    let agents = scenario.agents(&board, n)?;
    Ok((board, agents, scenario.map_file))
}

/// Reads a board from a MovingAI `.map` file or a puzzle file (its start board), with the
/// file's name.
///
/// # Errors
/// Unreadable files and located parse errors.
pub fn read_board(path: &Path) -> anyhow::Result<(Board, String)> {
    let name = source_name(path);
    let text = sbp::text::read_text(path)?;
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    let is_map = first
        .split_whitespace()
        .next()
        .is_some_and(|w| w.eq_ignore_ascii_case("type"));
    let board = if is_map {
        sbp::puzzle::movingai::read_map(&text, &name)?
    } else {
        Puzzle::parse(&text, &name)
            .with_context(|| format!("{name}: not a size RxC, a .map file or a puzzle file"))?
            .start
    };
    Ok((board, name))
}
