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

/// The default of [`ImproveOptions::max_moves`]: 2²² moves (32 MB a copy).
pub const MAX_IMPROVE_MOVES: usize = 1 << 22;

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
