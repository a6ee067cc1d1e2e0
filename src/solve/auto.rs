//! The default planner: the shortest solution a time budget allows, on every board.
//!
//! The auto planner (reached through [`super::solve()`]) always runs the complete hybrid
//! planner first (so the answer is never longer than its), and then, by board:
//! - small state spaces (walled boards the solvability check searched, boards with at most
//!   [`OptimalOptions::exhaustive_limit`] arrangements) and boards of at most
//!   [`OPTIMAL_CELLS`] open cells (the 15-puzzle with any number of blanks): a proven
//!   optimum, by exhaustive search or IDA* on the pattern databases; if the budget runs out
//!   first, restarting weighted A* on the same tables for what is left, and then the
//!   [`improve`](crate::improve) steps on the best solution found;
//! - boards of at most [`BOUNDED_CELLS`] open cells (the 24-, 35-, 48-puzzles, walled boards
//!   that small): on open rectangles beam search ([`crate::beam`], doubling widths) for
//!   [`BEAM_SHARE`] of the budget left, on walled boards exact placement's restarts (below) for
//!   [`SETTLE_SHARE_BOUNDED`] of it; a short improver pass on the best solution, then
//!   restarting weighted A*
//!   with falling weights on the strongest tables that are cached or can be built in the
//!   budget;
//! - larger boards: on open rectangles of at most [`BEAM_RECT_CELLS`] cells the staged beam
//!   first, for [`BEAM_SHARE`] of the budget left ([`beam_fits`]); on walled boards of at most
//!   [`SETTLE_CELLS`] open cells the complete planner with exact placement as its first pass,
//!   restarted in other line orders for [`SETTLE_SHARE`] of it ([`settle_fits`]), then, on
//!   boards of at least [`REFINISH_MIN_CELLS`] open cells, the end of the best solution
//!   re-solved on small boards cut from the board ([`refinish`]) for [`REFINISH_SHARE`] of
//!   the time left; elsewhere, where at least
//!   [`MAPF_BLANK_SHARE`] of the open cells are blank (maps with agents), rotation-free
//!   multi-agent path finding (LaCAM, then the LNS refiner) for [`MAPF_SHARE`] of the budget
//!   left, its parallel plan made one move at a time ([`mapf_fits`]); then the improver on
//!   the best solution until the budget is spent (not on solutions above
//!   [`MAX_IMPROVE_MOVES`](crate::improve::MAX_IMPROVE_MOVES) moves, nor when the hybrid
//!   planner used up the budget).
//!
//! The shortest replayed solution wins; its engine and the proven lower bound are reported,
//! and "optimal" is claimed only when the length equals a proven bound.

use std::time::{Duration, Instant};

use super::hybrid;
use super::options::{STRIP_WINDOW, SolveOptions};
use super::refinish;
use crate::agents::complete_rectangle;
use crate::beam::{self, BeamOptions};
use crate::improve::{ImproveOptions, improve};
use crate::mapf::{self, MapfOptions, Refine, Rules};
use crate::optimal::{
    BuildProgress, Goal, OptimalOptions, Outcome, PartitionSpec, heuristic, search_with,
    table_plan, tables_with,
};
use crate::pebble::planner::{FirstPass, PeelOrder, complete_with};
use crate::puzzle::movingai::Agents;
use crate::puzzle::search::arrangement_count;
use crate::puzzle::{Board, Cell, Move, Puzzle, Solvability};
use crate::solution::strip::Stripper;
use crate::solution::{
    Failure, OptimalError, Phase, Planner, SearchReport, Solution, Stats, Status,
};

/// The budget of `sbp solve` without `--time-limit`: 5 s of search and improvement (the
/// hybrid solution itself is never cut short without an explicit limit).
pub const DEFAULT_BUDGET: Duration = Duration::from_secs(5);

/// Without an explicit time limit, pattern tables estimated to build within this long are
/// built (once; they are cached) even beyond [`DEFAULT_BUDGET`]; the build is stopped at this
/// much past the start whatever the estimate said.
pub const DEFAULT_BUILD_ALLOWANCE: Duration = Duration::from_secs(12);

/// Boards with at most this many open cells get the optimal search (IDA*).
pub const OPTIMAL_CELLS: usize = 16;

/// Boards with at most this many open cells get the bounded (anytime) search.
pub const BOUNDED_CELLS: usize = 64;

/// The share of the budget left after the hybrid planner that beam search gets where it runs.
pub const BEAM_SHARE: f64 = 0.85;

/// Open rectangles of the improver's tier with at most this many cells (20×20) get beam
/// search (staged, [`beam::staged`]); larger ones only the improver: on a 32×32 board the
/// staged beam did not finish a run within the default budget (measured once, 2026-12-18),
/// and on 100×100 not its narrowest run within seconds.
pub const BEAM_RECT_CELLS: usize = 400;

/// True when the auto planner runs beam search on `puzzle` of `tier`: open rectangles (no
/// walls) of the bounded tier and of at most [`BEAM_RECT_CELLS`] cells. Not on walled boards
/// and maps: there the whole-board beam was measured not to reach the goal (a walled 6×6 with
/// two blanks within 4000 moves, `benches/beam.rs`; walled 16×16 with two blanks and
/// `random-32-32-10` with 400 agents within 5× Manhattan: docs/experiments.md), so it would
/// only take the other engines' time. `O(1)`.
pub fn beam_fits(puzzle: &Puzzle, tier: Tier) -> bool {
    tier != Tier::Optimal
        && puzzle.wall_count() == 0
        && puzzle.rows() * puzzle.cols() <= BEAM_RECT_CELLS
}

/// Boards of the improver's tier without beam search on which at least this share of the open
/// cells is blank get rotation-free MAPF ([`mapf_fits`]): there the tiles are agents with
/// room to move at once, as on the maps of the MovingAI benchmarks.
pub const MAPF_BLANK_SHARE: f64 = 0.1;

/// The share of the budget left after the hybrid planner that rotation-free MAPF gets where it
/// runs (the improver has the rest).
pub const MAPF_SHARE: f64 = 0.85;

/// True when the auto planner runs rotation-free MAPF on `puzzle` of `tier`: boards of the
/// improver's tier where beam search does not run ([`beam_fits`]) and at least
/// [`MAPF_BLANK_SHARE`] of the open cells are blank. On `random-32-32-10` with 400 agents the
/// sequential form of its plan was measured at 1.17× the Manhattan bound against the complete
/// planner's 1.9× (docs/experiments.md). `O(1)`.
pub fn mapf_fits(puzzle: &Puzzle, tier: Tier) -> bool {
    let open = puzzle.rows() * puzzle.cols() - puzzle.wall_count();
    tier == Tier::Improve
        && !beam_fits(puzzle, tier)
        && puzzle.blank_count() as f64 >= MAPF_BLANK_SHARE * open as f64
}

/// True when the auto planner runs the complete planner again with exact placement as its
/// first pass ([`FirstPass::Exact`], restarted with other orders): walled boards of the
/// improver's and the bounded tier (there before the search) without MAPF ([`mapf_fits`])
/// and with at most 1 024 open cells (the pass's limit). `O(1)`.
pub fn settle_fits(puzzle: &Puzzle, tier: Tier) -> bool {
    let open = puzzle.rows() * puzzle.cols() - puzzle.wall_count();
    matches!(tier, Tier::Improve | Tier::Bounded)
        && puzzle.wall_count() > 0
        && !mapf_fits(puzzle, tier)
        && open <= SETTLE_CELLS
}

/// The share of the budget left after the hybrid planner that exact placement's restarts get
/// where they run on boards of the improver's tier (re-solving the end and the improver have
/// the rest): restarts gained more than the improver there.
pub const SETTLE_SHARE: f64 = 0.8;

/// [`SETTLE_SHARE`] on walled boards of the bounded tier, where restarting weighted A* follows
/// with the rest (at least a fifth of the budget, or it runs past it). Walled 8×8 boards
/// (10 % walls, two blanks, 8 boards of `--seed 77`): 6.02× Manhattan without the restarts,
/// 3.23× with them; on walled 5×5 boards the search still found the shorter solution.
pub const SETTLE_SHARE_BOUNDED: f64 = 0.6;

/// The most open cells [`settle_fits`] admits.
pub const SETTLE_CELLS: usize = 1024;

/// Estimated build time of a table entry, in nanoseconds on two cores (measured: the 6-6-3
/// free-cell tables of the 15-puzzle, 11.4 M entries, take about 5 s).
const BUILD_NS_PER_ENTRY: f64 = 450.0;

/// Which way the auto planner goes on a board.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tier {
    /// A proven optimum: exhaustive search or IDA*.
    Optimal,
    /// Anytime bounded search (restarting weighted A*).
    Bounded,
    /// The hybrid planner and the improver.
    Improve,
}

/// The tier of `puzzle` under `options` (see the module documentation). `O(1)`.
pub fn tier(puzzle: &Puzzle, options: &OptimalOptions) -> Tier {
    let open = puzzle.rows() * puzzle.cols() - puzzle.wall_count();
    if open > crate::optimal::geometry::MAX_OPEN
        || puzzle.tile_count() > crate::optimal::position::MAX_TILES
    {
        return Tier::Improve;
    }
    if open <= OPTIMAL_CELLS
        || arrangement_count(open, puzzle.blank_count()) <= options.exhaustive_limit
    {
        Tier::Optimal
    } else if open <= BOUNDED_CELLS {
        Tier::Bounded
    } else {
        Tier::Improve
    }
}

/// True when the auto planner can only return the hybrid planner's solution: a board of the
/// improver's tier whose lower bound (Manhattan distance with linear conflicts) already
/// exceeds the improver's [`ImproveOptions::max_moves`], so that the solution will too. The
/// dispatcher then streams the hybrid planner's moves instead of keeping them (9 bytes a
/// move: 190 MB for the 21 M moves of a 200×200 board). `O(cells)`.
pub(super) fn streams(puzzle: &Puzzle, options: &SolveOptions) -> bool {
    tier(puzzle, &options.optimal) == Tier::Improve
        && heuristic::manhattan_conflicts(puzzle) > ImproveOptions::default().max_moves
}

/// The best solution found so far and where it came from.
#[derive(Debug, Clone)]
struct Best {
    moves: Vec<Move>,
    phases: Vec<Phase>,
    engine: &'static str,
}

impl Best {
    fn offer(&mut self, moves: Vec<Move>, engine: &'static str) {
        if moves.len() < self.moves.len() {
            self.phases = vec![Phase::Search; moves.len()];
            self.moves = moves;
            self.engine = engine;
        }
    }
}

/// The auto planner after the solvability check (`verdict` not unsolvable; `shortest`: the
/// check's own exhaustive search of a small walled board, a shortest solution when it ran),
/// telling `progress` how table builds advance. The budget is `options.time_limit`, else
/// [`DEFAULT_BUDGET`].
///
/// # Complexity
/// The hybrid planner's (`O(moves)` on open rectangles), then bounded by the budget.
pub(super) fn solve_checked(
    puzzle: &Puzzle,
    options: &SolveOptions,
    verdict: Solvability,
    shortest: Option<Vec<Move>>,
    started: Instant,
    progress: &dyn BuildProgress,
) -> Solution {
    let budget = options.time_limit.unwrap_or(DEFAULT_BUDGET);
    let deadline = started + budget;
    let mut lower_bound = heuristic::manhattan_conflicts(puzzle);
    let mut report = SearchReport::named("hybrid");
    if let Some(moves) = shortest {
        report.engine = "exhaustive search";
        let len = moves.len();
        let best = Best {
            phases: vec![Phase::Search; len],
            moves,
            engine: "exhaustive search",
        };
        return finish(puzzle, verdict, best, len, report, started, None);
    }
    // The complete planner first: never worse than it. Without an explicit limit it runs to
    // the end, as `--planner hybrid` would.
    let hybrid = hybrid::solve_checked(
        puzzle,
        &options
            .planner(Planner::Hybrid)
            .time_limit(options.time_limit.map(|_| remaining(deadline))),
        verdict.clone(),
        None,
        Instant::now(),
    );
    if hybrid.status != Status::Solved {
        let mut sol = hybrid;
        sol.planner = Planner::Auto;
        return sol;
    }
    let hybrid_len = hybrid.moves.len();
    let mut best = Best {
        moves: hybrid.moves,
        phases: hybrid.phases,
        engine: "hybrid",
    };
    let tier = tier(puzzle, &options.optimal);
    // The improver: the whole budget where no search follows; before the bounded search a
    // short pass (its result is the incumbent to beat); after the optimal search only when
    // that search did not prove its answer (IDA* on cached tables takes about 0.1 s on the
    // 15-puzzle, less than the pass would).
    let improve_pass = |best: &mut Best, until: Instant| improve_best(puzzle, best, until);
    shorten_by_board(puzzle, options, tier, &mut best, deadline);
    match tier {
        Tier::Improve => improve_pass(&mut best, deadline),
        Tier::Bounded => improve_pass(&mut best, (Instant::now() + budget / 20).min(deadline)),
        Tier::Optimal => {}
    }
    let mut reason = None;
    if tier != Tier::Improve {
        match search_tier(puzzle, options, tier, deadline, best.moves.len(), progress) {
            Ok((outcome, how)) => {
                lower_bound = lower_bound.max(outcome.lower_bound);
                if let Some(moves) = outcome.moves {
                    best.offer(moves, how);
                }
                report = outcome.report;
                reason = outcome.stopped;
            }
            Err(why) => reason = Some(Failure::Search(why)),
        }
    }
    if tier == Tier::Optimal && best.moves.len() > lower_bound {
        // Not proven: whatever is left of the budget (at least a short pass) shortens the
        // best solution found.
        let pass = Instant::now() + budget / 20;
        improve_pass(
            &mut best,
            if options.time_limit.is_some() {
                deadline
            } else {
                deadline.max(pass)
            },
        );
    }
    report.engine = best.engine;
    debug_assert!(best.moves.len() <= hybrid_len);
    finish(puzzle, verdict, best, lower_bound, report, started, reason)
}

/// The engines that run after the hybrid planner by board, each for its share of the budget
/// left: beam search ([`beam_fits`]), exact placement's restarts ([`settle_fits`]),
/// rotation-free MAPF ([`mapf_fits`]). At most one of them fits a board.
fn shorten_by_board(
    puzzle: &Puzzle,
    options: &SolveOptions,
    tier: Tier,
    best: &mut Best,
    deadline: Instant,
) {
    let until = |share: f64| {
        let now = Instant::now();
        now + deadline.saturating_duration_since(now).mul_f64(share)
    };
    if beam_fits(puzzle, tier) {
        beam_best(puzzle, best, until(BEAM_SHARE));
    }
    if settle_fits(puzzle, tier) {
        let (crf, seed) = (options.crf_weight, options.seed);
        let share = if tier == Tier::Bounded {
            SETTLE_SHARE_BOUNDED
        } else {
            SETTLE_SHARE
        };
        let shortest = settle_best(puzzle, best, until(share), crf, seed);
        let open = puzzle.rows() * puzzle.cols() - puzzle.wall_count();
        if let Some(run) = shortest
            && open >= REFINISH_MIN_CELLS
        {
            refinish_best(puzzle, options, &run, best, until(REFINISH_SHARE));
        }
    }
    if mapf_fits(puzzle, tier) {
        mapf_best(puzzle, best, until(MAPF_SHARE), options.seed);
    }
}

/// Shortens `best` with the improver until `until`, naming the engine "... + improver" when
/// it gains. The improver's complexity (see [`improve`]).
fn improve_best(puzzle: &Puzzle, best: &mut Best, until: Instant) {
    let options = ImproveOptions {
        deadline: Some(until),
        ..ImproveOptions::default()
    };
    // Not when the budget is spent already, nor on solutions too long for it (it would hand
    // back a copy: 8 bytes a move).
    if Instant::now() >= until || best.moves.len() > options.max_moves {
        return;
    }
    let (improved, _) = improve(&puzzle.start, &best.moves, &options);
    let engine = match best.engine {
        "hybrid" => "hybrid + improver",
        "restarting weighted a*" => "restarting weighted a* + improver",
        "beam" => "beam + improver",
        MAPF_ENGINE => "rotation-free lacam + lns + improver",
        SETTLE_ENGINE => "exact placement + improver",
        REFINISH_ENGINE => "exact placement + re-solved end + improver",
        other => other,
    };
    best.offer(improved, engine);
}

/// The complete planner with exact placement as its first pass ([`FirstPass::Exact`]),
/// restarted with other line orders until `until`: [`PeelOrder::Greedy`], the three fixed
/// [`PeelOrder`]s, then [`PeelOrder::Mixed`] orders drawn from `seed`, two at a time on the
/// rayon pool (one per core here), with `crf` and `seed`. Each solution's waste is stripped;
/// the shortest that replays replaces `best` if it is shorter (engine "exact placement") and
/// is returned (for [`refinish_best`]). On walled 16×16 boards with 10 % walls a run
/// takes about 45 ms, and the best of 30 orders was 35 % shorter than the hybrid's field pass
/// (eight boards, docs/experiments.md).
///
/// # Complexity
/// Per run the complete planner's, with `O(n²)` per placement (`n` open cells); as many runs
/// as the budget allows.
fn settle_best(
    puzzle: &Puzzle,
    best: &mut Best,
    until: Instant,
    crf: f64,
    seed: u64,
) -> Option<Vec<Move>> {
    use rayon::prelude::*;
    let run = |order: PeelOrder| -> Option<Vec<Move>> {
        let (moves, _) = complete_with(
            puzzle,
            &puzzle.start,
            crf,
            Some(until),
            &complete_rectangle,
            FirstPass::Exact(order),
        )
        .ok()?;
        let mut kept = Vec::with_capacity(moves.len());
        let mut stripper = Stripper::new(&puzzle.start, STRIP_WINDOW, |mv, ()| kept.push(mv));
        for (mv, _) in moves {
            stripper.push(mv, ());
        }
        stripper.finish();
        puzzle.verify(&kept).is_ok().then_some(kept)
    };
    let batch = rayon::current_num_threads().max(2);
    let mut orders = [PeelOrder::Greedy]
        .into_iter()
        .chain(PeelOrder::ALL)
        .chain((0u64..).map(|k| PeelOrder::Mixed(seed.wrapping_mul(0x9E37_79B9).wrapping_add(k))));
    let mut shortest: Option<Vec<Move>> = None;
    while Instant::now() < until {
        let round: Vec<PeelOrder> = orders.by_ref().take(batch).collect();
        let found: Vec<Vec<Move>> = round.into_par_iter().filter_map(run).collect();
        for moves in found {
            if shortest.as_ref().is_none_or(|s| moves.len() < s.len()) {
                shortest = Some(moves);
            }
        }
    }
    if let Some(moves) = &shortest {
        best.offer(moves.clone(), SETTLE_ENGINE);
    }
    shortest
}

/// The engine name of a solution from the complete planner with exact placement.
const SETTLE_ENGINE: &str = "exact placement";

/// The engine name of a solution whose end was re-solved on a small board
/// ([`refinish_best`]).
const REFINISH_ENGINE: &str = "exact placement + re-solved end";

/// The share of the budget left after exact placement's restarts that re-solving the end ([`refinish`]) gets
/// (the improver has the rest).
pub const REFINISH_SHARE: f64 = 0.6;

/// Boards with fewer open cells than this are not re-solved in parts ([`refinish`]); the
/// small boards it cuts usually have fewer (at most 96 cells differ, plus the margin), so
/// their own solves seldom cut again, and then within their own share of the time. Only the
/// shortest of exact placement's runs is re-solved: the three shortest, each with a third of
/// the time, gave 4.48× Manhattan against 4.41× (10 walled 16×16 boards of `--seed 2612`).
pub const REFINISH_MIN_CELLS: usize = 150;

/// Re-solves the end of `run` (a replayed solution) on small boards until `until`
/// ([`refinish`]), offering the result to `best`: from each point
/// of [`refinish::suffixes`], latest first, the cells still wrong there and a margin around
/// them ([`refinish::MARGINS`], wider while the small board is unsolvable) are solved by the
/// auto planner with an equal share of the time left (tables in memory only); a shorter
/// replayed whole replaces the run's end before the next point.
///
/// # Complexity
/// `O(moves)` per point to cut the board, plus the small boards' solves (bounded by the
/// time).
fn refinish_best(
    puzzle: &Puzzle,
    options: &SolveOptions,
    run: &[Move],
    best: &mut Best,
    until: Instant,
) {
    let mut current = run.to_vec();
    let points = refinish::suffixes(puzzle, &current);
    let count = points.len();
    for (i, k) in points.into_iter().enumerate() {
        let now = Instant::now();
        if now >= until {
            break;
        }
        let share = until.duration_since(now).div_f64((count - i) as f64);
        let Ok(board) = puzzle.start.replay(&current[..k]) else {
            break;
        };
        for margin in refinish::MARGINS {
            // No small board: nothing differs, or no blank is in it yet (a wider margin may
            // reach one), or it is the whole board.
            let Some(sub) = refinish::sub_puzzle(&puzzle.labels, &board, &puzzle.goal, margin)
            else {
                continue;
            };
            let (verdict, searched) = crate::pebble::solvability_and_search(&sub.puzzle);
            if verdict.verdict == crate::puzzle::Verdict::Unsolvable {
                continue;
            }
            let mut sub_options = options.planner(Planner::Auto).time_limit(Some(share));
            sub_options.optimal.pdb_dir = crate::optimal::PdbDir::Memory;
            let sol = solve_checked(
                &sub.puzzle,
                &sub_options,
                verdict,
                searched,
                Instant::now(),
                &crate::optimal::Silent,
            );
            if sol.status == Status::Solved && k + sol.moves.len() < current.len() {
                let mut moves = current[..k].to_vec();
                moves.extend(sub.moves_back(&sol.moves));
                if puzzle.verify(&moves).is_ok() {
                    current = moves;
                }
            }
            break;
        }
    }
    if current.len() < run.len() {
        best.offer(current, REFINISH_ENGINE);
    }
}

/// Beam search on `puzzle` until `until`, for solutions shorter than `best`'s; the best
/// replayed one found replaces it (engine "beam"). The beam's complexity (see
/// [`beam::search`]); nothing when the board is too large for it.
fn beam_best(puzzle: &Puzzle, best: &mut Best, until: Instant) {
    if Instant::now() >= until {
        return;
    }
    let options = BeamOptions {
        deadline: Some(until),
        max_moves: best.moves.len(),
        ..BeamOptions::default()
    };
    if let Ok((Some(moves), _)) = beam::search(puzzle, &options) {
        best.offer(moves, "beam");
    }
}

/// The engine name of a solution from rotation-free MAPF.
const MAPF_ENGINE: &str = "rotation-free lacam + lns";

/// Rotation-free multi-agent path finding on `puzzle` (its tiles as agents, its walls as the
/// map) until `until`: LaCAM's first plan refined by LNS, validated with rotations forbidden,
/// then made one move at a time ([`mapf::sequentialize`]: the movers of each step form
/// chains, each slid head first). The sequence replaces `best` if it is shorter (engine
/// [`MAPF_ENGINE`]); nothing if no plan is found in time. Its moves scheduled as a parallel
/// plan again ([`mapf::schedule::parallelize`], each move as early as possible) cost no more
/// than the MAPF plan: every move lands no later than in it.
///
/// # Complexity
/// The MAPF planner's ([`mapf::solve`]), bounded by the deadline; `O(T·N)` to sequentialize a
/// plan of makespan `T` over `N` agents.
fn mapf_best(puzzle: &Puzzle, best: &mut Best, until: Instant, seed: u64) {
    let left = until.saturating_duration_since(Instant::now());
    if left.is_zero() {
        return;
    }
    let (map, agents) = map_and_agents(puzzle);
    let options = MapfOptions {
        rules: Rules { rotations: false },
        refine: Refine::Lns,
        time_limit: Some(left),
        seed,
        ..MapfOptions::default()
    };
    let Ok(report) = mapf::solve(&map, &agents, &options) else {
        return;
    };
    let Some(found) = report.best else {
        return;
    };
    if let Ok(moves) = mapf::sequentialize(&found.plan, puzzle.cols()) {
        best.offer(moves, MAPF_ENGINE);
    }
}

/// The map of `puzzle` (its walls; every other cell open) and its tiles as agents (agent `t`
/// is tile `t`, as [`Agents::of_puzzle`] numbers them). `O(cells)`.
fn map_and_agents(puzzle: &Puzzle) -> (Board, Agents) {
    let cells = puzzle
        .start
        .cells()
        .iter()
        .map(|&c| {
            if c == Cell::Wall {
                Cell::Wall
            } else {
                Cell::Blank
            }
        })
        .collect();
    (
        Board::new(puzzle.rows(), puzzle.cols(), cells),
        Agents::of_puzzle(puzzle),
    )
}

/// Without an explicit limit, the search after a table build gets at least a fifth of the
/// budget even when the build took the rest.
fn budget_floor(options: &SolveOptions) -> Duration {
    options.time_limit.unwrap_or(DEFAULT_BUDGET) / 5
}

/// Time left until `deadline` (at least a millisecond, so limits stay positive).
fn remaining(deadline: Instant) -> Duration {
    deadline
        .saturating_duration_since(Instant::now())
        .max(Duration::from_millis(1))
}

/// The optimal or bounded search of `tier` on the strongest tables that are cached or can be
/// built in time; the outcome and the engine's name, or why no search ran.
fn search_tier(
    puzzle: &Puzzle,
    options: &SolveOptions,
    tier: Tier,
    deadline: Instant,
    incumbent: usize,
    progress: &dyn BuildProgress,
) -> Result<(Outcome, &'static str), OptimalError> {
    let explicit = options.time_limit.is_some();
    let build_deadline = if explicit {
        deadline
    } else {
        deadline.max(Instant::now() + DEFAULT_BUILD_ALLOWANCE)
    };
    let mut opt =
        choose_tables(puzzle, &options.optimal, build_deadline).ok_or(OptimalError::TimeLimit)?;
    // Tables first, until the build deadline (they then stay loaded for the searches below).
    let small = arrangement_count(
        puzzle.rows() * puzzle.cols() - puzzle.wall_count(),
        puzzle.blank_count(),
    ) <= opt.exhaustive_limit;
    // What loading or building the tables did; the searches below find them in memory, so
    // their own reports would say "memory, 0 s".
    let loaded = if small && tier == Tier::Optimal {
        None
    } else {
        let t = tables_with(puzzle, &opt, Some(build_deadline), progress)?;
        Some((t.reports, t.seconds))
    };
    let with_tables = |mut out: Outcome| {
        if let Some((reports, seconds)) = &loaded {
            if out.report.tables.len() == reports.len() {
                out.report.tables.clone_from(reports);
                out.report.pdb_seconds += seconds;
            }
        }
        out
    };
    opt.time_limit = Some(remaining(deadline));
    let goal = if tier == Tier::Optimal {
        Goal::Optimal
    } else {
        opt.anytime = true;
        opt.weight = 2.0;
        Goal::Bounded
    };
    // The tables may be built past the search budget (default mode only); the search then
    // still gets a share of the budget.
    let floor = if explicit {
        Duration::from_millis(1)
    } else {
        budget_floor(options)
    };
    let search_deadline = |now: Instant| deadline.max(now + floor);
    let first = match goal {
        Goal::Optimal => {
            // IDA* gets most of the budget; if it stops, restarting weighted A* the rest.
            let now = Instant::now();
            let end = search_deadline(now);
            let share = now + end.saturating_duration_since(now).mul_f64(0.7);
            let out = search_with(puzzle, goal, &opt, Some(share.max(now)), progress)?;
            if out.moves.is_some() || out.unreachable {
                return Ok((with_tables(out), "ida*"));
            }
            out
        }
        Goal::Bounded => {
            let out = search_with(
                puzzle,
                goal,
                &opt,
                Some(search_deadline(Instant::now())),
                progress,
            )?;
            return Ok((with_tables(out), "restarting weighted a*"));
        }
    };
    // IDA* ran out of time: bounded search for what is left, keeping IDA*'s proven bound.
    let mut rest = opt;
    rest.anytime = true;
    rest.weight = 1.5;
    let ida_bound = first.lower_bound;
    let mut out = search_with(
        puzzle,
        Goal::Bounded,
        &rest,
        Some(search_deadline(Instant::now())),
        progress,
    )?;
    out.lower_bound = out.lower_bound.max(ida_bound);
    if out.moves.as_ref().is_some_and(|m| m.len() >= incumbent) {
        out.moves = None;
    }
    out.stopped = first.stopped.or(out.stopped);
    Ok((with_tables(out), "restarting weighted a*"))
}

/// The search options with the strongest partition whose tables are cached or estimated to
/// build before `deadline`: the asked-for partition if it is explicit, else automatic
/// partitions of 2²³, 2²⁰, 2¹⁷, 2¹⁴ entries per table, the first that fits. `None` when none
/// does (or the board has no tables).
fn choose_tables(
    puzzle: &Puzzle,
    options: &OptimalOptions,
    deadline: Instant,
) -> Option<OptimalOptions> {
    let left = deadline
        .saturating_duration_since(Instant::now())
        .as_secs_f64();
    let fits = |spec: PartitionSpec| {
        let plan = table_plan(
            puzzle,
            &OptimalOptions {
                partition: spec,
                ..*options
            },
        )
        .ok()?;
        let seconds = plan.to_build() as f64 * BUILD_NS_PER_ENTRY * 1e-9;
        (seconds <= left).then_some(OptimalOptions {
            partition: spec,
            ..*options
        })
    };
    if matches!(options.partition, PartitionSpec::Sizes { .. }) {
        return fits(options.partition);
    }
    [23u32, 20, 17, 14].into_iter().find_map(|bits| {
        fits(PartitionSpec::Auto {
            max_entries: 1 << bits,
        })
    })
}

/// The solution of `best`, replayed; `lower_bound` proven; `optimal` only when the length
/// equals it.
fn finish(
    puzzle: &Puzzle,
    solvability: Solvability,
    best: Best,
    lower_bound: usize,
    report: SearchReport,
    started: Instant,
    reason: Option<Failure>,
) -> Solution {
    let moves = best.moves.len();
    let checked = puzzle.verify(&best.moves);
    let replays = checked.is_ok();
    let status = if replays {
        Status::Solved
    } else {
        Status::Failed
    };
    let proven = if replays {
        lower_bound.min(moves)
    } else {
        lower_bound
    };
    let by = |p: Phase| best.phases.iter().filter(|&&q| q == p).count();
    let counts = Stats {
        moves,
        stepper_moves: by(Phase::Stepper),
        completion_moves: moves - by(Phase::Stepper),
        serial_moves: by(Phase::Serial),
        search_moves: by(Phase::Search),
        transport_moves: by(Phase::Transport),
        exchange_moves: by(Phase::Exchange),
        raw_moves: moves,
        fields: 0,
        fields_recalled: 0,
        time_ms: started.elapsed().as_secs_f64() * 1e3,
        lower_bound: proven,
        optimal: replays && moves == proven,
    };
    // A search that stopped early says why only when the answer is not proven optimal.
    let failure = match checked {
        Ok(()) => (!counts.optimal).then_some(reason).flatten(),
        Err(e) => Some(Failure::Replay(e)),
    };
    Solution {
        status,
        planner: Planner::Auto,
        moves: best.moves,
        phases: best.phases,
        solvability,
        failure,
        stats: counts,
        search: Some(report),
    }
}
