//! The paper's planner as such: every tile is an agent with its own purpose field, a
//! conflict-resolving field makes occupied cells expensive, and a stepper slides tiles by the
//! combined flow. Purely local, so not complete: it detects cycles and stalls and gives up.
//!
//! For a candidate move of tile `t` from `a` into the blank `b`:
//! - the tile's field is a DHPF on the open cells with `a` at 1 and `t`'s target at 0, where
//!   an edge into or out of a cell held by another tile costs `1 + w` (the CRF) instead of 1;
//! - its share is the flow on `a → b` over the total outflow of `a`, in `[−1, 1]`; a tile at
//!   its target has share −1 for leaving it;
//! - the move also opens `a`: the best share among the other tiles next to `a` that want to
//!   enter it is added with weight 1/2 (the blank goes where it is wanted).
//!
//! The highest-scoring move that does not return to a visited state is made (ties broken by
//! the seeded generator).

use ahash::AHashSet;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::puzzle::walk::random_walk;
use crate::puzzle::{Board, Cell, Move, Puzzle, TileId};
use crate::solution::StepperEnd;

use crate::cell_field::{CellField, crf_cost};
use crate::puzzle::geometry::Rect;
use crate::solution::strip::{board_hash, tile_key};

/// Weight of the "opens a cell another tile wants" term.
const PULL: f64 = 0.5;

/// Result of a stepper run.
#[derive(Debug, Clone)]
pub struct StepperRun {
    /// The board where the stepper stopped.
    pub board: Board,
    /// The moves it made.
    pub moves: Vec<Move>,
    /// Why it stopped.
    pub end: StepperEnd,
    /// Fields solved.
    pub fields: usize,
    /// Random-walk escapes made.
    pub escapes: usize,
}

/// Options of a stepper run.
#[derive(Debug, Clone, Copy)]
pub struct StepperOptions {
    /// Weight of the conflict-resolving field.
    pub crf_weight: f64,
    /// Most moves to make.
    pub max_moves: usize,
    /// Seed for tie-breaking.
    pub seed: u64,
    /// Stop at the first step whose best move has no positive score.
    pub stop_at_first_stall: bool,
    /// How many times a cycle or a stall may be escaped by a random walk (the randomized
    /// potential-field planner's remedy for local minima) before giving up.
    pub escapes: usize,
    /// Stop when this instant passes.
    pub deadline: Option<std::time::Instant>,
}

/// Runs the field stepper from `start` towards `puzzle.goal`.
///
/// # Complexity
/// Per move, one field per tile next to a blank or next to the cell it opens: `O(B)` fields of
/// the board's size.
pub fn run(puzzle: &Puzzle, start: &Board, options: StepperOptions) -> StepperRun {
    let mut stepper = Stepper::new(puzzle, start, options);
    loop {
        if let Some(end) = stepper.step() {
            return stepper.finish(end);
        }
    }
}

/// A scored candidate move: its score, the move, and the state hash after it.
type Candidate = (f64, Move, u64);

/// The stepper's state between moves.
struct Stepper<'p> {
    puzzle: &'p Puzzle,
    options: StepperOptions,
    targets: Vec<usize>,
    rng: ChaCha8Rng,
    board: Board,
    hash: u64,
    visited: AHashSet<u64>,
    moves: Vec<Move>,
    fields: usize,
    /// Most tiles on their targets so far, and moves since that was last beaten.
    best_home: usize,
    since_best: usize,
    patience: usize,
    escapes: usize,
}

impl<'p> Stepper<'p> {
    fn new(puzzle: &'p Puzzle, start: &Board, options: StepperOptions) -> Stepper<'p> {
        let targets = (0..puzzle.tile_count() as TileId)
            .map(|t| puzzle.goal.position(t).expect("tile in goal"))
            .collect();
        let hash = board_hash(start);
        let mut s = Stepper {
            puzzle,
            options,
            targets,
            rng: ChaCha8Rng::seed_from_u64(options.seed),
            board: start.clone(),
            hash,
            visited: AHashSet::from_iter([hash]),
            moves: Vec::new(),
            fields: 0,
            best_home: 0,
            since_best: 0,
            patience: 50 + 10 * start.cells().len(),
            escapes: 0,
        };
        s.best_home = s.home();
        s
    }

    /// Tiles on their targets.
    fn home(&self) -> usize {
        (0..self.targets.len())
            .filter(|&t| self.board.position(t as TileId) == Some(self.targets[t]))
            .count()
    }

    /// One step: the end when the run is over, else `None` after a move or an escape.
    fn step(&mut self) -> Option<StepperEnd> {
        if self.board == self.puzzle.goal {
            return Some(StepperEnd::Solved);
        }
        if self
            .options
            .deadline
            .is_some_and(|d| std::time::Instant::now() >= d)
        {
            return Some(StepperEnd::TimeLimit);
        }
        if self.moves.len() >= self.options.max_moves {
            return Some(StepperEnd::Budget);
        }
        let best = self.best_moves();
        let stuck = match best.first() {
            None => Some(StepperEnd::Cycle),
            Some(&(score, _, _)) if self.options.stop_at_first_stall && score <= 0.0 => {
                return Some(StepperEnd::FirstStall);
            }
            Some(_) => {
                let (_, mv, next_hash) = best[self.rng.random_range(0..best.len())];
                self.make(mv, next_hash)
            }
        };
        stuck.and_then(|end| self.escape(end))
    }

    /// The highest-scoring moves that do not return to a visited state (all ties).
    fn best_moves(&mut self) -> Vec<Candidate> {
        let mut cache: Vec<(TileId, Option<CellField>)> = Vec::new();
        let mut best: Vec<Candidate> = Vec::new();
        for mv in self.board.legal_moves() {
            let from = self.board.position(mv.tile).expect("tile on board");
            let to = self.board.neighbor(from, mv.dir).expect("legal move");
            let next_hash = self.hash ^ tile_key(mv.tile, from) ^ tile_key(mv.tile, to);
            if self.visited.contains(&next_hash) {
                continue;
            }
            let mut score = self.share(&mut cache, mv.tile, to);
            // Pull: the best share of another tile next to `from` towards `from`.
            let pullers: Vec<TileId> = crate::puzzle::Dir::ALL
                .iter()
                .filter_map(|&d| self.board.neighbor(from, d))
                .filter_map(|n| match self.board.cell(n) {
                    Cell::Tile(u) if u != mv.tile => Some(u),
                    _ => None,
                })
                .collect();
            let pull = pullers
                .into_iter()
                .map(|u| self.share(&mut cache, u, from).max(0.0))
                .fold(0.0, f64::max);
            score += PULL * pull;
            match best.first() {
                Some(&(s, _, _)) if score < s - 1e-12 => {}
                Some(&(s, _, _)) if score <= s + 1e-12 => best.push((score, mv, next_hash)),
                _ => best = vec![(score, mv, next_hash)],
            }
        }
        best
    }

    /// Share of tile `t`'s flow from its cell towards `to`; fields cached for this step.
    fn share(&mut self, cache: &mut Vec<(TileId, Option<CellField>)>, t: TileId, to: usize) -> f64 {
        let at = self.board.position(t).expect("tile on board");
        if at == self.targets[t as usize] {
            return -1.0;
        }
        let k = if let Some(k) = cache.iter().position(|(u, _)| *u == t) {
            k
        } else {
            let board = &self.board;
            let occupied = |c: usize| c != at && matches!(board.cell(c), Cell::Tile(_));
            let w = self.options.crf_weight;
            let field = CellField::new(
                Rect::board(board.rows(), board.cols()),
                board.cols(),
                |c| board.cell(c) != Cell::Wall,
                |a, b| crf_cost(w, occupied(a), occupied(b)),
                at,
                self.targets[t as usize],
            );
            self.fields += 1;
            cache.push((t, field));
            cache.len() - 1
        };
        match &cache[k].1 {
            Some(f) => {
                let out = f.outflow(at);
                if out > 0.0 {
                    f.flow(at, to).unwrap_or(0.0) / out
                } else {
                    0.0
                }
            }
            None => -1.0,
        }
    }

    /// Makes a move; `Some(Stalled)` when no new tile has come home for too long.
    fn make(&mut self, mv: Move, next_hash: u64) -> Option<StepperEnd> {
        self.board.apply(mv).expect("legal move");
        self.hash = next_hash;
        self.visited.insert(next_hash);
        self.moves.push(mv);
        let now_home = self.home();
        if now_home > self.best_home {
            self.best_home = now_home;
            self.since_best = 0;
        } else {
            self.since_best += 1;
            if self.since_best > self.patience {
                return Some(StepperEnd::Stalled);
            }
        }
        None
    }

    /// Escapes a cycle or stall by a random walk while escapes are left; else ends the run.
    fn escape(&mut self, end: StepperEnd) -> Option<StepperEnd> {
        if self.escapes >= self.options.escapes {
            return Some(end);
        }
        self.escapes += 1;
        let cells = self.board.cells().len();
        let walk = random_walk(&mut self.board, cells, &mut self.rng);
        self.moves.extend(walk);
        self.hash = board_hash(&self.board);
        self.visited.insert(self.hash);
        self.best_home = self.home();
        self.since_best = 0;
        None
    }

    fn finish(self, end: StepperEnd) -> StepperRun {
        StepperRun {
            board: self.board,
            moves: self.moves,
            end,
            fields: self.fields,
            escapes: self.escapes,
        }
    }
}
