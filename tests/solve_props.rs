//! The planners against the replay check: hybrid must solve every two-blank board and every
//! solvable one-blank rectangle; field may fail but never claims a solve the replay denies.

use crate::common;

use proptest::prelude::*;
use sbp::generate::{instance_rng, solved, uniform};
use sbp::puzzle::{Board, Cell, Puzzle};
use sbp::solution::{Planner, Status};
use sbp::solve::{SolveOptions, solve};

fn board(rows: usize, cols: usize, blanks: usize, seed: u64) -> Puzzle {
    let mut rng = instance_rng(seed, &[rows as u64, cols as u64, blanks as u64]);
    uniform(&solved(rows, cols, blanks, &[]), &mut rng)
}

fn assert_solved(p: &Puzzle, options: &SolveOptions) -> Result<(), TestCaseError> {
    let sol = solve(p, options);
    prop_assert_eq!(
        sol.status,
        Status::Solved,
        "{:?}\n{}",
        sol.failure,
        p.to_text(false)
    );
    prop_assert!(p.verify(&sol.moves).is_ok());
    prop_assert_eq!(sol.stats.moves, sol.moves.len());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(40, 150)))]

    #[test]
    fn hybrid_solves_every_two_blank_board(rows in 2usize..=10, cols in 2usize..=10, seed in any::<u64>()) {
        assert_solved(&board(rows, cols, 2, seed), &SolveOptions::default())?;
    }

    #[test]
    fn hybrid_solves_every_solvable_one_blank_board(rows in 2usize..=10, cols in 3usize..=10, seed in any::<u64>(), flip in any::<bool>()) {
        let (r, c) = if flip { (cols, rows) } else { (rows, cols) };
        assert_solved(&board(r, c, 1, seed), &SolveOptions::default())?;
    }

    #[test]
    fn hybrid_with_the_stepper_opening(rows in 2usize..=6, cols in 2usize..=6, blanks in 1usize..=3, seed in any::<u64>()) {
        let options = SolveOptions::default().stepper_first(true);
        assert_solved(&board(rows, cols, blanks, seed), &options)?;
    }

    #[test]
    fn field_never_claims_a_false_solve(rows in 2usize..=4, cols in 2usize..=4, blanks in 1usize..=2, seed in any::<u64>()) {
        let p = board(rows, cols, blanks, seed);
        let options = SolveOptions::default().planner(Planner::Field).seed(seed);
        let sol = solve(&p, &options);
        if sol.status == Status::Solved {
            prop_assert!(p.verify(&sol.moves).is_ok());
        } else {
            prop_assert_eq!(sol.status, Status::Failed);
            prop_assert!(sol.failure.is_some());
            // The moves it made are legal even when it gives up.
            prop_assert!(p.start.replay(&sol.moves).is_ok());
        }
    }

    /// Arbitrary goals (blanks anywhere, not just at the end), and rectangles framed by walls.
    #[test]
    fn hybrid_reaches_arbitrary_goals_inside_walls(
        rows in 2usize..=7, cols in 2usize..=7, blanks in 1usize..=4, seed in any::<u64>(),
        frame in proptest::option::of((0usize..2, 0usize..2, 0usize..2, 0usize..2)),
    ) {
        prop_assume!(blanks < rows * cols);
        let mut rng = instance_rng(seed, &[rows as u64, cols as u64, blanks as u64, 99]);
        let base = solved(rows, cols, blanks, &[]);
        let goal = uniform(&base, &mut rng).start;
        let with_goal = Puzzle { labels: base.labels.clone(), start: goal.clone(), goal: goal.clone() };
        let start = uniform(&with_goal, &mut rng).start;
        let p = match frame {
            None => Puzzle { labels: base.labels.clone(), start, goal },
            Some((top, left, bottom, right)) => {
                let embed = |b: &Board| {
                    let (r2, c2) = (rows + top + bottom, cols + left + right);
                    let mut cells = vec![Cell::Wall; r2 * c2];
                    for r in 0..rows {
                        for c in 0..cols {
                            cells[(r + top) * c2 + c + left] = b.at(r, c);
                        }
                    }
                    Board::new(r2, c2, cells)
                };
                Puzzle { labels: base.labels.clone(), start: embed(&start), goal: embed(&goal) }
            }
        };
        assert_solved(&p, &SolveOptions::default())?;
    }
}
