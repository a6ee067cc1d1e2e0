//! The options of the improver.

use std::time::Instant;

/// Options of [`improve`](super::improve).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImproveOptions {
    /// Stop re-planning windows at this instant (the cheap steps always run).
    pub deadline: Option<Instant>,
    /// Positions one window's search may store before it gives up on that window.
    pub window_nodes: usize,
    /// Most cells a window's search region may have.
    pub max_region: usize,
}

impl Default for ImproveOptions {
    fn default() -> Self {
        ImproveOptions {
            deadline: None,
            window_nodes: 50_000,
            max_region: 48,
        }
    }
}
