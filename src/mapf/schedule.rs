//! Sequential solutions as parallel plans: every move is scheduled at the earliest time step
//! its agent and its destination allow.
//!
//! A move of agent `a` from cell `u` to `v` happens at step `t = max(t_a + 1, f_v)`, where `t_a`
//! is the step of `a`'s previous move and `f_v` the step at which `v`'s last occupant left it
//! (`0` for a cell blank at the start). Moving into a cell in the step its occupant leaves it is
//! *following*, which the standard rules allow. Swaps and rotations never arise: in the
//! sequential order a move needs its destination already empty, so the moves of one step that
//! follow each other form chains, never cycles. Every plan is checked by
//! [`super::plan::validate`] anyway (with rotations forbidden, the stricter rule).

use super::plan::Plan;
use crate::puzzle::{Board, Move, ReplayError};

/// Schedules the sequential `moves` from `start` into a parallel plan of the board's tiles
/// (agent `i` is tile `i`; `steps[0]` holds their start cells). Makespan at most
/// `moves.len()`. `O(moves + T·N)`.
///
/// # Errors
/// The first illegal move, as [`Board::replay`] reports it.
///
/// # Panics
/// Never: a move that applied leaves its tile on the board.
///
/// # Example
/// ```
/// use sbp::mapf::schedule::parallelize;
/// use sbp::puzzle::{Dir, Move, Puzzle};
/// // Two tiles in a row with a blank in front: the second follows the first in the same step.
/// let p = Puzzle::parse("1 2 .\n\n. 1 2\n", "p").unwrap();
/// let moves = [Move { tile: 1, dir: Dir::Right }, Move { tile: 0, dir: Dir::Right }];
/// let plan = parallelize(&p.start, &moves).unwrap();
/// assert_eq!(plan.steps.len(), 2);
/// assert_eq!(plan.steps[1], vec![1, 2]);
/// ```
pub fn parallelize(start: &Board, moves: &[Move]) -> Result<Plan, ReplayError> {
    let agents = start.tile_count();
    let mut board = start.clone();
    let mut last = vec![0usize; agents];
    let mut free_at: Vec<usize> = board
        .cells()
        .iter()
        .map(|c| {
            if *c == crate::puzzle::Cell::Blank {
                0
            } else {
                usize::MAX
            }
        })
        .collect();
    // Each agent's arrivals: (step, cell), starting with (0, start cell).
    let mut timeline: Vec<Vec<(usize, usize)>> = (0..agents as u32)
        .map(|t| vec![(0, board.position(t).unwrap_or(usize::MAX))])
        .collect();
    let mut makespan = 0;
    for (index, &mv) in moves.iter().enumerate() {
        let from = board.position(mv.tile).ok_or(ReplayError {
            index,
            error: crate::puzzle::MoveError::UnknownTile(mv.tile),
        })?;
        board
            .apply(mv)
            .map_err(|error| ReplayError { index, error })?;
        let to = board.position(mv.tile).expect("just moved");
        let a = mv.tile as usize;
        let t = (last[a] + 1).max(free_at[to]);
        last[a] = t;
        free_at[from] = t;
        free_at[to] = usize::MAX;
        timeline[a].push((t, to));
        makespan = makespan.max(t);
    }
    let mut steps = vec![vec![0u32; agents]; makespan + 1];
    for (a, arrivals) in timeline.iter().enumerate() {
        for (k, &(t, cell)) in arrivals.iter().enumerate() {
            let until = arrivals.get(k + 1).map_or(makespan + 1, |&(next, _)| next);
            for row in &mut steps[t..until] {
                row[a] = super::plan::cell32(cell);
            }
        }
    }
    Ok(Plan { steps })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{instance_rng, random_walk};
    use crate::mapf::plan::{Rules, validate};
    use crate::puzzle::Puzzle;
    use proptest::prelude::*;

    fn check(p: &Puzzle, moves: &[Move]) -> crate::mapf::PlanCosts {
        let plan = parallelize(&p.start, moves).unwrap();
        let end = p.start.replay(moves).unwrap();
        let agents = p.start.tile_count() as u32;
        let starts: Vec<usize> = (0..agents).map(|t| p.start.position(t).unwrap()).collect();
        let goals: Vec<usize> = (0..agents).map(|t| end.position(t).unwrap()).collect();
        let costs = validate(&p.start, &starts, &goals, &plan, Rules { rotations: false })
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(plan.steps.len() <= moves.len() + 1);
        costs
    }

    #[test]
    fn independent_moves_share_a_step() {
        let p = Puzzle::parse("1 . 2 .\n", "p").unwrap();
        let moves = [
            Move {
                tile: 0,
                dir: crate::puzzle::Dir::Right,
            },
            Move {
                tile: 1,
                dir: crate::puzzle::Dir::Right,
            },
        ];
        let costs = check(&p, &moves);
        assert_eq!(costs.makespan, 1);
        assert_eq!(costs.soc, 2);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Random walks on walled boards schedule into valid plans no longer than the walk.
        #[test]
        fn random_walks_schedule_validly(rows in 2usize..6, cols in 2usize..6, blanks in 1usize..4,
                                         len in 0usize..200, seed in 0u64..1000) {
            prop_assume!(blanks < rows * cols);
            let goal = crate::generate::solved(rows, cols, blanks, &[]);
            let mut board = goal.goal.clone();
            let mut rng = instance_rng(seed, &[]);
            let moves = random_walk(&mut board, len, &mut rng);
            let p = Puzzle { labels: goal.labels.clone(), start: goal.goal.clone(), goal: board };
            let costs = check(&p, &moves);
            prop_assert!(costs.makespan <= moves.len());
        }
    }
}
