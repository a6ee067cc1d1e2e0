//! What `sbp solve` prints: the text summary and the JSON document of a solution.

use std::fmt::Write as _;
use std::io::Write;

use super::Format;
use sbp::puzzle::{MoveList, Puzzle, Verdict};
use sbp::solution::{Planner, Solution, Status};
use sbp::text::source_name;

use super::solve_args::{SolveArgs, wants_plan};

/// Prints a solve's result in the format `args` asks for.
pub fn write_result(
    out: &mut impl Write,
    args: &SolveArgs,
    puzzle: &Puzzle,
    sol: &Solution,
) -> anyhow::Result<()> {
    let scheduled = match sol.status {
        // Streamed moves (`--out-moves`) are not held, so there is nothing to schedule.
        Status::Solved if wants_plan(args) && args.out_moves.is_none() => {
            Some(super::maps::schedule(puzzle, sol)?)
        }
        _ => None,
    };
    match args.format {
        Format::Json => {
            let doc = SolutionDoc::new(puzzle, sol, scheduled.as_ref(), args);
            // Streamed: the moves (and plan steps) go straight to the writer, one at a time.
            let mut w = std::io::BufWriter::with_capacity(1 << 16, &mut *out);
            serde_json::to_writer(&mut w, &doc)?;
            w.write_all(b"\n")?;
            w.flush()?;
        }
        Format::Text => {
            write_text(out, args, puzzle, sol)?;
            if let Some(s) = &scheduled {
                writeln!(
                    out,
                    "plan: makespan {}, sum of costs {} (lower bounds {} and {}), {} agents, validated",
                    s.costs.makespan,
                    s.costs.soc,
                    s.makespan_lb,
                    s.soc_lb,
                    s.starts.len()
                )?;
            }
        }
    }
    out.flush()?;
    Ok(())
}

/// The solution as the JSON object of the README's "JSON" section, serialized straight to the
/// writer: the moves as a compact array of `{"tile", "dir"}` objects produced one at a time.
/// Absent values (no reason, no ratio, no search report, no plan) are left out, not `null`.
#[derive(serde::Serialize)]
struct SolutionDoc<'a> {
    status: Status,
    planner: &'static str,
    rows: usize,
    cols: usize,
    blanks: usize,
    walls: usize,
    moves: MovesJson<'a>,
    stats: &'a sbp::solution::Stats,
    solvability: SolvabilityJson<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
    lower_bound: usize,
    optimal: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    moves_over_lower_bound: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    search: Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plan: Option<super::maps::PlanJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    moves_file: Option<String>,
}

/// `{"verdict": ..., "reason": ...}`.
#[derive(serde::Serialize)]
struct SolvabilityJson<'a> {
    verdict: Verdict,
    reason: &'a str,
}

/// The moves as `[{"tile": LABEL, "dir": D}, ...]`, serialized one move at a time.
struct MovesJson<'a> {
    moves: &'a [sbp::puzzle::Move],
    labels: &'a [String],
}

impl serde::Serialize for MovesJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct One<'a> {
            tile: &'a str,
            dir: sbp::puzzle::Dir,
        }
        s.collect_seq(self.moves.iter().map(|m| One {
            tile: &self.labels[m.tile as usize],
            dir: m.dir,
        }))
    }
}

impl<'a> SolutionDoc<'a> {
    fn new(
        puzzle: &'a Puzzle,
        sol: &'a Solution,
        scheduled: Option<&'a super::maps::Scheduled>,
        args: &SolveArgs,
    ) -> SolutionDoc<'a> {
        SolutionDoc {
            status: sol.status,
            planner: sol.planner.name(),
            rows: puzzle.rows(),
            cols: puzzle.cols(),
            blanks: puzzle.blank_count(),
            walls: puzzle.wall_count(),
            moves: MovesJson {
                moves: &sol.moves,
                labels: &puzzle.labels,
            },
            stats: &sol.stats,
            solvability: SolvabilityJson {
                verdict: sol.solvability.verdict,
                reason: &sol.solvability.reason,
            },
            reason: sol.reason(),
            lower_bound: sol.stats.lower_bound,
            optimal: sol.stats.optimal,
            moves_over_lower_bound: ratio(sol),
            // Small (not per move): a value, its absent members left out.
            search: sol.search.as_ref().and_then(|r| {
                let mut v = serde_json::to_value(r).ok()?;
                super::strip_nulls(&mut v);
                Some(v)
            }),
            plan: scheduled.map(|s| super::maps::PlanJson::new(puzzle, s)),
            moves_file: args.out_moves.as_ref().map(|p| p.display().to_string()),
        }
    }
}

/// Solution length over the proven lower bound, for a solution (a failed solve's moves are no
/// solution, so they get no ratio).
fn ratio(sol: &Solution) -> Option<f64> {
    (sol.status == Status::Solved && sol.stats.lower_bound > 0)
        .then(|| sol.stats.moves as f64 / sol.stats.lower_bound as f64)
}

/// The line on the lower bound (and, for the optimal and bounded planners, the search).
fn bound_line(sol: &Solution) -> String {
    let s = &sol.stats;
    let mut line = format!("lower bound: {}", s.lower_bound);
    if s.optimal {
        line.push_str(" (the solution is optimal)");
    } else if let Some(r) = ratio(sol) {
        write!(line, " (moves {r:.3}× the bound)").unwrap();
    }
    if let Some(r) = &sol.search {
        write!(line, "; {}", r.engine).unwrap();
        if let Some(w) = r.weight {
            write!(line, " weight {}", super::short_number(w)).unwrap();
        }
        if r.nodes > 0 {
            write!(line, ", {} nodes", r.nodes).unwrap();
        }
        if let Some(p) = &r.partition {
            write!(
                line,
                ", pattern databases {p}{} ({:.1} MB, {:.2} s to load or build)",
                if r.reflected { " with reflection" } else { "" },
                r.pdb_bytes as f64 / 1e6,
                r.pdb_seconds
            )
            .unwrap();
        }
        write!(line, ", search {:.3} s", r.search_seconds).unwrap();
    }
    line
}

/// Where a solution's moves came from, for the `solved:` line: the field stepper's share and
/// the completion's by phase, or the search that found it.
fn move_breakdown(sol: &Solution) -> Vec<String> {
    let s = &sol.stats;
    if let (Planner::Auto, Some(r)) = (sol.planner, &sol.search) {
        return vec![format!("engine {}", r.engine)];
    }
    if sol.search.is_some() {
        return vec![format!("{} search", sol.planner.name())];
    }
    let mut parts = Vec::new();
    if s.stepper_moves > 0 || s.completion_moves == 0 {
        parts.push(format!("field stepper {}", s.stepper_moves));
    }
    if s.completion_moves > 0 {
        let named = [
            ("serialization", s.serial_moves),
            ("search", s.search_moves),
            ("transport", s.transport_moves),
            ("exchange", s.exchange_moves),
        ];
        let listed: Vec<String> = named
            .iter()
            .filter(|&&(name, n)| {
                n > 0
                    || (name == "serialization"
                        && s.search_moves == 0
                        && s.transport_moves + s.exchange_moves == 0)
            })
            .map(|(name, n)| format!("{name} {n}"))
            .collect();
        parts.push(format!(
            "completion {}: {}",
            s.completion_moves,
            listed.join(", ")
        ));
    }
    parts
}

pub fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn write_text(
    out: &mut impl Write,
    args: &SolveArgs,
    p: &Puzzle,
    sol: &Solution,
) -> anyhow::Result<()> {
    let file = &args.file;
    writeln!(
        out,
        "{}: {}×{}, {}, {}, planner {}",
        source_name(file),
        p.rows(),
        p.cols(),
        plural(p.blank_count(), "blank"),
        plural(p.wall_count(), "wall"),
        sol.planner.name()
    )?;
    let s = &sol.stats;
    match sol.status {
        Status::Solved => {
            match &args.out_moves {
                Some(path) => writeln!(out, "moves: written to {}", path.display())?,
                None => writeln!(
                    out,
                    "moves: {}",
                    MoveList {
                        moves: &sol.moves,
                        labels: &p.labels
                    }
                )?,
            }
            writeln!(out, "{}", bound_line(sol))?;
            writeln!(
                out,
                "solved: {} ({}) in {:.3} ms",
                plural(s.moves, "move"),
                move_breakdown(sol).join("; "),
                s.time_ms
            )?;
        }
        Status::Failed => {
            let complete = matches!(
                sol.planner,
                Planner::Optimal | Planner::Bounded | Planner::Auto
            ) && !sol.moves.is_empty()
                && p.verify(&sol.moves).is_ok();
            if complete {
                writeln!(
                    out,
                    "best moves: {}",
                    MoveList {
                        moves: &sol.moves,
                        labels: &p.labels
                    }
                )?;
            }
            writeln!(out, "{}", bound_line(sol))?;
            writeln!(
                out,
                "not solved after {} in {:.3} ms: {}",
                plural(s.moves, "move"),
                s.time_ms,
                sol.reason().unwrap_or_else(|| "gave up".into())
            )?;
        }
        Status::Unsolvable => {
            writeln!(out, "unsolvable: {}", sol.solvability.reason)?;
        }
    }
    Ok(())
}
