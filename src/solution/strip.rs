//! Removing waste from a move list: any stretch that returns to a state seen before (a move
//! undone by the next is the shortest such stretch) is cut out, streaming, over a sliding window
//! of the latest moves ([`Stripper`]); the tests hold it against a whole-list reference.

use std::collections::VecDeque;

use ahash::AHashMap;

use crate::puzzle::{Board, Dir, Move, TileId};

/// A 64-bit key for "tile `t` on cell `c`"; a board's hash is the XOR over its tiles, so a move
/// updates it in `O(1)` (Zobrist hashing without a table).
pub fn tile_key(tile: crate::puzzle::TileId, cell: usize) -> u64 {
    let mut z = (u64::from(tile) << 32 | cell as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The hash of a whole board (XOR of [`tile_key`] over its tiles). `O(cells)`.
pub fn board_hash(board: &Board) -> u64 {
    board
        .cells()
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c {
            crate::puzzle::Cell::Tile(t) => Some(tile_key(*t, i)),
            _ => None,
        })
        .fold(0, |h, k| h ^ k)
}

/// Cuts every loop out of `moves` played from `start`, keeping `tags` (one per move) aligned.
/// The result reaches the same final state; it relies on 64-bit state hashes, so callers
/// replay the result to confirm it (a collision would show up there, not silently).
///
/// The whole-list reference the streaming [`Stripper`] is tested against (the solver streams).
///
/// # Complexity
/// `O(moves)` expected time and memory.
///
/// # Panics
/// When a move names a tile that is not on the board.
#[cfg(test)]
pub fn strip_waste<T: Copy>(start: &Board, moves: &[Move], tags: &[T]) -> (Vec<Move>, Vec<T>) {
    let mut board = start.clone();
    let mut hash = board_hash(&board);
    let mut kept: Vec<(Move, T)> = Vec::with_capacity(moves.len());
    // hashes[i] = hash of the state after i kept moves; index maps a hash back to its i.
    let mut hashes = vec![hash];
    let mut index: AHashMap<u64, usize> = AHashMap::from_iter([(hash, 0)]);
    for (&mv, &tag) in moves.iter().zip(tags) {
        let from = board.position(mv.tile).expect("tile on board");
        if board.apply(mv).is_err() {
            // Not a valid sequence: leave it to the caller's replay to report.
            return (moves.to_vec(), tags.to_vec());
        }
        let to = board.position(mv.tile).expect("tile on board");
        hash ^= tile_key(mv.tile, from) ^ tile_key(mv.tile, to);
        if let Some(&i) = index.get(&hash) {
            while hashes.len() > i + 1 {
                let h = hashes.pop().expect("non-empty");
                index.remove(&h);
                kept.pop();
            }
        } else {
            kept.push((mv, tag));
            hashes.push(hash);
            index.insert(hash, hashes.len() - 1);
        }
    }
    kept.into_iter().unzip()
}

/// Row and column change of a slide in `dir`.
fn delta(dir: Dir) -> (i64, i64) {
    match dir {
        Dir::Up => (-1, 0),
        Dir::Down => (1, 0),
        Dir::Left => (0, -1),
        Dir::Right => (0, 1),
    }
}

/// Streaming waste stripper: moves go in one at a time, moves that survive come out to `out`
/// once they are more than `window` moves old (or at [`finish`](Self::finish)). A stretch
/// that returns to a state among the last `window` kept states is cut out, as far as a
/// two-way associative table of recent state hashes (two slots per window move) remembers it
/// (a move undone by the next is always cut); every
/// cut is checked exactly (the cut moves displace no tile), so a hash collision cannot cut a
/// move that matters.
///
/// # Complexity
/// `O(1)` per move (plus the cut moves), `O(window + cells)` memory.
pub struct Stripper<T: Copy, F: FnMut(Move, T)> {
    board: Board,
    hash: u64,
    /// Kept moves not yet handed out, each with its tag and the hash of the state after it.
    pending: VecDeque<(Move, T, u64)>,
    /// Hash of the state before the first pending move.
    base: u64,
    /// Table of (hash, number of kept moves then), two candidate slots per hash.
    table: Vec<(u64, usize)>,
    mask: usize,
    out_count: usize,
    window: usize,
    out: F,
    cut: usize,
    broken: bool,
}

impl<T: Copy, F: FnMut(Move, T)> Stripper<T, F> {
    /// A stripper for moves played from `start`, handing kept moves to `out`.
    pub fn new(start: &Board, window: usize, out: F) -> Self {
        let hash = board_hash(start);
        let window = window.max(1);
        let slots = (2 * window).next_power_of_two();
        let mut s = Stripper {
            board: start.clone(),
            hash,
            pending: VecDeque::with_capacity(window.min(1 << 12) + 1),
            base: hash,
            table: vec![(0, usize::MAX); slots],
            mask: slots - 1,
            out_count: 0,
            window,
            out,
            cut: 0,
            broken: false,
        };
        s.remember(hash, 0);
        s
    }

    /// The two slots a hash may live in (two-way associative: a collision in one slot does
    /// not forget the state).
    fn slots(&self, hash: u64) -> [usize; 2] {
        [hash as usize & self.mask, (hash >> 32) as usize & self.mask]
    }

    fn remember(&mut self, hash: u64, kept: usize) {
        let [a, b] = self.slots(hash);
        let live = |s: &Self, slot: usize| {
            let (h, i) = s.table[slot];
            s.valid(h, i)
        };
        let slot = match (live(self, a), live(self, b)) {
            (false, _) => a,
            (true, true) if self.table[a].1 <= self.table[b].1 => a,
            _ => b,
        };
        self.table[slot] = (hash, kept);
    }

    /// True when the state after `i` kept moves is still pending (or is the base) and has
    /// hash `h`.
    fn valid(&self, h: u64, i: usize) -> bool {
        let kept = self.out_count + self.pending.len();
        if i == usize::MAX || i < self.out_count || i > kept {
            return false;
        }
        let at = if i == self.out_count {
            self.base
        } else {
            self.pending[i - self.out_count - 1].2
        };
        at == h
    }

    /// The number of kept moves after which the state had `hash`, if that state is still
    /// pending (or is the base) and the table remembers it.
    fn recall(&self, hash: u64) -> Option<usize> {
        self.slots(hash).into_iter().find_map(|slot| {
            let (h, i) = self.table[slot];
            (h == hash && self.valid(h, i)).then_some(i)
        })
    }

    /// Takes the next move. An illegal move switches stripping off: it and everything after
    /// are handed on unchanged, for the caller's replay to report.
    ///
    /// # Panics
    /// When a legal move's tile is not on the board afterwards (never: a slide keeps it).
    pub fn push(&mut self, mv: Move, tag: T) {
        if self.broken {
            (self.out)(mv, tag);
            return;
        }
        let from = self.board.position(mv.tile);
        if from.is_none() || self.board.apply(mv).is_err() {
            self.flush();
            self.broken = true;
            (self.out)(mv, tag);
            return;
        }
        let to = self.board.position(mv.tile).expect("tile on board");
        self.hash ^= tile_key(mv.tile, from.expect("checked")) ^ tile_key(mv.tile, to);
        let kept = self.out_count + self.pending.len();
        let undo = self.pending.back().is_some_and(|p| p.0 == mv.inverse());
        if let Some(i) = if undo {
            Some(kept - 1)
        } else {
            self.recall(self.hash)
        } && (undo || self.is_loop(i, mv))
        {
            self.pending.truncate(i - self.out_count);
            self.cut += kept - i + 1;
            return;
        }
        self.pending.push_back((mv, tag, self.hash));
        self.remember(self.hash, kept + 1);
        if self.pending.len() > self.window {
            let (m, t, h) = self.pending.pop_front().expect("pending move");
            self.base = h;
            self.out_count += 1;
            (self.out)(m, t);
        }
    }

    /// True when the pending moves after the `i`-th kept one, followed by `last`, move no tile
    /// in total (so the state really is the one after `i` kept moves).
    fn is_loop(&self, i: usize, last: Move) -> bool {
        let skip = i - self.out_count;
        let cut = self.pending.range(skip..).map(|p| p.0).chain([last]);
        let mut shift: Vec<(TileId, i64, i64)> = Vec::new();
        let mut far: AHashMap<TileId, (i64, i64)> = AHashMap::new();
        let small = self.pending.len() - skip < 32;
        for mv in cut {
            let (dr, dc) = delta(mv.dir);
            if small {
                match shift.iter_mut().find(|s| s.0 == mv.tile) {
                    Some(s) => (s.1, s.2) = (s.1 + dr, s.2 + dc),
                    None => shift.push((mv.tile, dr, dc)),
                }
            } else {
                let e = far.entry(mv.tile).or_default();
                (e.0, e.1) = (e.0 + dr, e.1 + dc);
            }
        }
        shift.iter().all(|s| (s.1, s.2) == (0, 0)) && far.values().all(|&d| d == (0, 0))
    }

    fn flush(&mut self) {
        while let Some((m, t, h)) = self.pending.pop_front() {
            self.base = h;
            self.out_count += 1;
            (self.out)(m, t);
        }
    }

    /// Hands out the pending moves and returns how many moves were cut.
    pub fn finish(mut self) -> usize {
        self.flush();
        self.cut
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    use crate::generate::{instance_rng, random_walk, solved, uniform};
    use proptest::prelude::*;

    fn board(rows: usize, cols: usize, blanks: usize, seed: u64) -> Puzzle {
        let mut rng = instance_rng(seed, &[rows as u64, cols as u64, blanks as u64]);
        uniform(&solved(rows, cols, blanks, &[]), &mut rng)
    }

    /// A wasteful move list: a random walk with random undo stretches spliced in.
    fn wasteful(p: &Puzzle, seed: u64, len: usize) -> Vec<Move> {
        let mut rng = instance_rng(seed, &[7]);
        let mut b = p.start.clone();
        let mut moves = Vec::new();
        while moves.len() < len {
            let walk = random_walk(&mut b, 1 + (moves.len() % 5), &mut rng);
            moves.extend(walk.iter().copied());
            if moves.len() % 3 == 0 {
                for &m in walk.iter().rev() {
                    b.apply(m.inverse()).unwrap();
                    moves.push(m.inverse());
                }
            }
        }
        moves
    }

    fn stream(start: &Board, moves: &[Move], window: usize) -> (Vec<Move>, usize) {
        let mut kept = Vec::new();
        let mut s = Stripper::new(start, window, |mv, ()| kept.push(mv));
        for &mv in moves {
            s.push(mv, ());
        }
        let cut = s.finish();
        (kept, cut)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Whatever the window, the streamed moves are legal, reach the same state, and account for
        /// every move; with a window as long as the list they are never longer than the input and
        /// contain no move undone by the next.
        #[test]
        fn streaming_stripper_keeps_the_end_state(rows in 2usize..=5, cols in 2usize..=5, seed in any::<u64>(), len in 1usize..400, window in 1usize..64) {
            let p = board(rows, cols, 2, seed);
            let moves = wasteful(&p, seed, len);
            let end = p.start.replay(&moves).unwrap();
            for w in [window, moves.len()] {
                let (kept, cut) = stream(&p.start, &moves, w);
                prop_assert_eq!(kept.len() + cut, moves.len());
                prop_assert_eq!(p.start.replay(&kept).unwrap(), end.clone());
            }
            let (kept, _) = stream(&p.start, &moves, moves.len());
            prop_assert!(kept.windows(2).all(|w| w[1] != w[0].inverse()), "an undo survived");
            let (whole, _) = strip_waste(&p.start, &moves, &vec![(); moves.len()]);
            prop_assert_eq!(p.start.replay(&whole).unwrap(), end);
        }
    }

    #[test]
    fn undone_moves_and_loops_vanish() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "p").unwrap();
        let m = |t: crate::puzzle::TileId, d| Move { tile: t, dir: d };
        // 8 right, 8 left (undo), then a loop around the bottom-right 2×2 block and back.
        let moves = [
            m(7, Dir::Right),
            m(7, Dir::Left),
            m(5, Dir::Down),
            m(4, Dir::Right),
            m(7, Dir::Up),
            m(5, Dir::Left),
            m(5, Dir::Right),
            m(7, Dir::Down),
            m(4, Dir::Left),
            m(5, Dir::Up),
        ];
        let tags = vec![(); moves.len()];
        let (kept, _) = strip_waste(&p.start, &moves, &tags);
        assert!(kept.is_empty(), "{kept:?}");
        assert_eq!(p.start.replay(&moves).unwrap(), p.start);
    }

    #[test]
    fn streaming_stripper_matches_the_whole_list_stripper() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "p").unwrap();
        let m = |t: crate::puzzle::TileId, d| Move { tile: t, dir: d };
        let moves = [
            m(7, Dir::Right),
            m(7, Dir::Left),
            m(5, Dir::Down),
            m(4, Dir::Right),
            m(7, Dir::Up),
            m(5, Dir::Left),
            m(5, Dir::Right),
            m(7, Dir::Down),
            m(4, Dir::Left),
            m(5, Dir::Up),
            m(7, Dir::Right),
        ];
        let tags = vec![(); moves.len()];
        let (whole, _) = strip_waste(&p.start, &moves, &tags);
        for window in [1, 2, 3, 100] {
            let mut kept = Vec::new();
            let mut s = Stripper::new(&p.start, window, |mv, ()| kept.push(mv));
            for &mv in &moves {
                s.push(mv, ());
            }
            let cut = s.finish();
            assert_eq!(cut + kept.len(), moves.len());
            assert_eq!(
                p.start.replay(&kept).unwrap(),
                p.start.replay(&moves).unwrap()
            );
            if window >= moves.len() {
                assert_eq!(kept, whole);
            }
        }
    }

    #[test]
    fn useful_moves_stay() {
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 . 8\n", "p").unwrap();
        let moves = [Move {
            tile: 7,
            dir: Dir::Left,
        }];
        let (kept, tags) = strip_waste(&p.start, &moves, &[1u8]);
        assert_eq!(kept, moves);
        assert_eq!(tags, vec![1]);
    }
}
