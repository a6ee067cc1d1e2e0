//! Anytime search by restarts (after Richter, Thayer and Ruml's restarting weighted A*, 2010):
//! weighted A* runs again and again with falling weights, each run from scratch but pruning
//! every position that cannot beat the best solution so far (`g + h ≥ C`). Early runs with a
//! large weight find a solution fast; later ones, less greedy, find shorter ones; the last
//! weight is 1, plain A*, whose end (a goal, or an exhausted open list) proves the incumbent
//! optimal.
//!
//! A restart forgets the previous run's positions: unlike continuing one weighted search (the
//! open list ordered for the first weight keeps steering), each run's order fits its weight,
//! which is what makes the later solutions markedly shorter.

use super::geometry::Geometry;
use super::heuristic::Bound;
use super::ida::Limits;
use super::position::Position;
use super::wastar::{WeightedOptions, WeightedOutcome, weighted_astar};

/// The weights tried after `first`: each step brings the weight closer to 1, ending at 1.
pub fn schedule(first: f64) -> Vec<f64> {
    let mut out = vec![first.max(1.0)];
    for w in [3.0, 2.0, 1.6, 1.4, 1.25, 1.15, 1.08, 1.04, 1.0] {
        if w < *out.last().expect("non-empty") {
            out.push(w);
        }
    }
    out
}

/// Restarting weighted A* from `start` to `goal` under the admissible `bound`, with the
/// weights of [`schedule`]`(first_weight)`, until `limits` stop it or the last run ends.
/// The outcome's path is the best solution found, its `lower_bound` proven, `complete` true
/// when the last (weight 1) run ended and so the solution is optimal.
///
/// # Complexity
/// The sum of the runs, each `O(E log E)` for its `E` generated positions and at most
/// `max_states` stored ones.
pub fn restarting<B: Bound>(
    geometry: &Geometry,
    bound: &B,
    start: &Position,
    goal: &Position,
    first_weight: f64,
    limits: Limits,
    max_states: usize,
) -> WeightedOutcome {
    let mut best: Option<Vec<(u8, u8)>> = None;
    let mut total = WeightedOutcome {
        path: None,
        lower_bound: 0,
        complete: false,
        expanded: 0,
        stored: 0,
        solutions: 0,
    };
    for w in schedule(first_weight) {
        let incumbent = best.as_ref().map(|p| p.len() as u32);
        let run = weighted_astar(
            geometry,
            bound,
            start,
            goal,
            WeightedOptions {
                weight: w,
                anytime: false,
                limits: Limits {
                    max_nodes: limits.max_nodes.map(|m| m.saturating_sub(total.expanded)),
                    ..limits
                },
                max_states,
                incumbent,
            },
        );
        total.expanded += run.expanded;
        total.stored = total.stored.max(run.stored);
        // A run's bound is min(C_run, open) over what it did not prune; pruned positions
        // cannot beat the incumbent, so min(that, incumbent) is a proven bound.
        let lb = match (run.path.as_ref(), incumbent) {
            (None, Some(c)) if run.complete => c, // drained: nothing shorter exists
            (None, Some(c)) => run.lower_bound.min(c),
            (Some(_), _) | (None, None) => run.lower_bound,
        };
        total.lower_bound = total.lower_bound.max(lb);
        if let Some(p) = run.path {
            total.solutions += 1;
            best = Some(p);
        }
        let stopped = !run.complete;
        if w <= 1.0 && !stopped {
            total.complete = true;
            break;
        }
        if stopped && (limits.exceeded(total.expanded) || run.stored >= max_states) {
            break;
        }
        if best
            .as_ref()
            .is_some_and(|p| p.len() as u32 <= total.lower_bound)
        {
            total.complete = true;
            break;
        }
    }
    if let Some(p) = &best {
        total.lower_bound = total.lower_bound.min(p.len() as u32);
    }
    total.path = best;
    total
}
