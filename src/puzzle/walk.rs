//! Random walks on a board: legal moves chosen at random, never undoing the last one.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::{Board, Move};

/// Makes `k` random legal moves on `board`, never immediately undoing the last one unless it
/// must, and returns them. `O(k · blanks)`.
///
/// # Panics
/// Never: only moves found legal on `board` are applied.
pub fn random_walk(board: &mut Board, k: usize, rng: &mut ChaCha8Rng) -> Vec<Move> {
    let mut made: Vec<Move> = Vec::with_capacity(k);
    for _ in 0..k {
        let moves = board.legal_moves();
        let fresh: Vec<Move> = moves
            .iter()
            .copied()
            .filter(|m| Some(m.inverse()) != made.last().copied())
            .collect();
        let pool = if fresh.is_empty() { &moves } else { &fresh };
        if pool.is_empty() {
            break;
        }
        let mv = pool[rng.random_range(0..pool.len())];
        board.apply(mv).expect("legal move");
        made.push(mv);
    }
    made
}
