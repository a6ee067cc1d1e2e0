//! The beam engine: every solution it returns replays and reaches the goal, on random boards
//! with walls and several blanks (whole-board runs) and on open rectangles (staged runs), and
//! it respects its length bound.

use proptest::prelude::*;
use sbp::beam::{BeamError, BeamOptions, Model, one_blank_form, run, search, staged};
use sbp::generate::{instance_rng, random_walk, random_walls, solved, uniform};
use sbp::pebble::solvability;
use sbp::puzzle::search::{SearchOutcome, bfs};
use sbp::puzzle::symmetry::Symmetry;
use sbp::puzzle::{Puzzle, Verdict};

/// A random solvable board with `walls` random walls (kept connected) and `blanks` blanks.
fn board(rows: usize, cols: usize, walls: usize, blanks: usize, seed: u64) -> Option<Puzzle> {
    let mut rng = instance_rng(seed, &[rows as u64, cols as u64, walls as u64, 7]);
    let walls = random_walls(rows, cols, walls, &mut rng);
    if blanks >= rows * cols - walls.len() {
        return None;
    }
    let p = uniform(&solved(rows, cols, blanks, &walls), &mut rng);
    (solvability(&p).verdict == Verdict::Solvable).then_some(p)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn beam_solutions_replay_and_reach_the_goal(
        rows in 2usize..=6, cols in 2usize..=6, walls in 0usize..=5, blanks in 1usize..=5,
        width in 1usize..=64, seed in any::<u64>(),
    ) {
        let Some(p) = board(rows, cols, walls, blanks, seed) else { return Ok(()) };
        let options = BeamOptions {
            first_width: width,
            max_width: 4 * width,
            max_moves: 400,
            ..BeamOptions::default()
        };
        let (moves, report) = search(&p, &options).unwrap();
        prop_assert!(report.runs >= 1);
        if let Some(moves) = moves {
            prop_assert!(moves.len() < 400);
            prop_assert!(p.verify(&moves).is_ok(), "beam moves do not replay to the goal");
            prop_assert!(report.solved_runs >= 1);
            // Each move shifts one tile by one cell: never below the Manhattan bound.
            prop_assert!(moves.len() >= p.manhattan_lower_bound());
        } else {
            prop_assert_eq!(report.solved_runs, 0);
        }
    }

    #[test]
    fn staged_runs_replay_on_open_rectangles(
        rows in 3usize..=7, cols in 3usize..=7, blanks in 1usize..=3, seed in any::<u64>(),
    ) {
        let Some(p) = board(rows, cols, 0, blanks, seed) else { return Ok(()) };
        if let Some(moves) = staged(&p, 64, 5000, None) {
            prop_assert!(moves.len() < 5000);
            prop_assert!(p.verify(&moves).is_ok(), "staged moves do not replay to the goal");
        }
    }

    /// The one-blank form of a board with two to four blanks is solvable (its parities
    /// agree; on a rectangle that is exactly solvability, checked here by breadth-first
    /// search), and a shortest solution of it, with the extra tiles' moves dropped and the
    /// lead move first, solves the board.
    #[test]
    fn one_blank_forms_are_solvable_and_their_solutions_solve_the_board(
        shape in proptest::sample::select(vec![(2usize, 2usize), (2, 3), (3, 2), (2, 4), (4, 2), (3, 3)]),
        blanks in 2usize..=4, seed in any::<u64>(),
    ) {
        // At most nine cells: the form's state space (9! arrangements) is searched whole.
        let Some(p) = board(shape.0, shape.1, 0, blanks, seed) else { return Ok(()) };
        let (lead, form) = one_blank_form(&p).expect("a form of every open rectangle with two blanks or more");
        prop_assert!(lead.len() <= 1);
        prop_assert_eq!(form.blank_count(), 1);
        prop_assert_eq!(form.tile_count(), p.tile_count() + blanks - 1);
        let (perm, blank) = form.one_blank_parity();
        prop_assert_eq!(perm, blank);
        let SearchOutcome::Found(form_moves) = bfs(&form.start, &form.goal, 1 << 22) else {
            return Err(TestCaseError::fail("the form has no solution"));
        };
        let tiles = p.tile_count() as u32;
        let moves: Vec<_> = lead.iter().copied()
            .chain(form_moves.into_iter().filter(|m| m.tile < tiles))
            .collect();
        prop_assert!(p.verify(&moves).is_ok(), "the form's solution does not solve the board");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Moves made on a symmetric image of a board, mapped back, are legal on the board and
    /// lead to the board whose image the image's moves lead to.
    #[test]
    fn moves_on_a_symmetric_image_map_back_to_the_same_motion(
        rows in 1usize..=6, cols in 1usize..=6, walls in 0usize..=4, blanks in 1usize..=4,
        which in 0usize..8, steps in 0usize..60, seed in any::<u64>(),
    ) {
        let Some(p) = board(rows, cols, walls, blanks, seed) else { return Ok(()) };
        let sym = Symmetry::ALL[which];
        let image = sym.puzzle(&p);
        prop_assert_eq!(&image.goal, &sym.board(&p.goal));
        let mut end_image = image.start.clone();
        let on_image = random_walk(&mut end_image, steps, &mut instance_rng(seed, &[3]));
        let back = sym.moves_back(&on_image);
        let end = p.start.replay(&back).map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        prop_assert_eq!(sym.board(&end), end_image);
    }
}

#[test]
fn staged_runs_on_every_symmetric_image_solve_the_board() {
    // What `search` does with time no wider run fits in: a run on an image, mapped back.
    for blanks in [1, 2] {
        let p = board(7, 9, 0, blanks, 21).unwrap();
        for sym in Symmetry::ALL {
            let image = sym.puzzle(&p);
            let moves = staged(&image, 64, 5000, None).expect("a staged solution");
            assert!(image.verify(&moves).is_ok());
            assert!(p.verify(&sym.moves_back(&moves)).is_ok(), "{sym:?}");
        }
    }
}

#[test]
fn twenty_by_twenty_with_two_blanks_is_staged_on_its_one_blank_form() {
    // Before the one-blank form the staged beam did not finish on 20×20 with two blanks at
    // widths 64 and 256 (docs/experiments.md); on the form it does, well under 3× Manhattan.
    let p = board(20, 20, 0, 2, 5).unwrap();
    let options = BeamOptions {
        first_width: 256,
        max_width: 256,
        max_moves: 5 * p.manhattan_lower_bound(),
        ..BeamOptions::default()
    };
    let (moves, _) = search(&p, &options).unwrap();
    let moves = moves.expect("a staged solution on the one-blank form");
    assert!(p.verify(&moves).is_ok());
    let ratio = moves.len() as f64 / p.manhattan_lower_bound() as f64;
    assert!(ratio < 3.0, "{ratio:.3}× Manhattan");
}

#[test]
fn whole_board_runs_solve_small_boards_and_wider_beams_are_kept_only_when_shorter() {
    let mut solved_boards = 0;
    for seed in 0..12u64 {
        let Some(p) = board(4, 4, 0, 1 + (seed % 2) as usize, seed) else {
            continue;
        };
        let model = Model::new(&p).unwrap();
        let narrow = run(&model, 16, 2000, None);
        let (best, report) = search(
            &p,
            &BeamOptions {
                first_width: 16,
                max_width: 256,
                max_moves: 2000,
                ..BeamOptions::default()
            },
        )
        .unwrap();
        let best = best.expect("a 4×4 board is solved by a beam of width 16 to 256");
        p.verify(&best).unwrap();
        if let Some(n) = narrow {
            p.verify(&n).unwrap();
            assert!(best.len() <= n.len(), "the search keeps the shortest run");
        }
        assert!(report.best_width >= 16 && report.widest <= 256);
        solved_boards += 1;
    }
    assert!(solved_boards >= 10);
}

#[test]
fn a_tile_cut_off_from_its_goal_is_reported() {
    // Wall in the middle column: tile 1 on the left, its goal on the right.
    let p = Puzzle::parse("1 # .\n. # .\n\n. # 1\n. # .\n", "cut").unwrap();
    assert!(matches!(Model::new(&p), Err(BeamError::Unreachable(0))));
}
