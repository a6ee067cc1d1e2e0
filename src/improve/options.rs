//! The options of the improver.

use std::time::Instant;

/// Options of [`improve`](super::improve).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImproveOptions {
    /// Stop re-planning windows at this instant (the cheap steps run when it has not passed
    /// at the start; when it has, nothing runs).
    pub deadline: Option<Instant>,
    /// Positions one window's search may store before it gives up on that window.
    pub window_nodes: usize,
    /// Most cells a window's search region may have.
    pub max_region: usize,
    /// Longer solutions are returned unchanged: the improver holds a few copies of the moves,
    /// and within a budget of seconds its windows cannot shorten millions of moves noticeably.
    pub max_moves: usize,
}

/// The default of [`ImproveOptions::max_moves`]: 2²⁰ moves (8 MB a copy). Above it the
/// windows a budget of seconds allows gain next to nothing while the copies and the cycle
/// index hold over 100 MB: measured on open rectangles with the default 5 s (2026-12-22), the
/// improver shortened the hybrid's solution by 0.19 % on 32×32 (83 k moves), 0.09 % on 50×50
/// (319 k), 0.016 % on 70×70 (895 k) and not at all on 100×100 (2.6 M moves, 4.7 s and
/// 158 MB against the hybrid's 1.2 s and 33 MB).
pub const MAX_IMPROVE_MOVES: usize = 1 << 20;

impl Default for ImproveOptions {
    fn default() -> Self {
        ImproveOptions {
            deadline: None,
            window_nodes: 50_000,
            max_region: 48,
            max_moves: MAX_IMPROVE_MOVES,
        }
    }
}
