//! The verdict on whether a goal is reachable (decided by [`crate::pebble::solvability()`]).

/// The verdict of [`crate::pebble::solvability()`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// The goal is reachable.
    Solvable,
    /// The goal is provably unreachable.
    Unsolvable,
    /// Not decided: deciding would exceed a stated resource limit (see
    /// [`crate::pebble::MAX_KEYS`]); never the answer on boards of practical size.
    Unknown,
}

/// A verdict with the reason it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Solvability {
    /// Solvable, unsolvable or unknown.
    pub verdict: Verdict,
    /// Why, in a sentence.
    pub reason: String,
}

/// Walled boards with at most this many arrangements of their pieces are also searched
/// exhaustively by [`crate::pebble::solvability_and_search`], for a shortest solution.
pub const SEARCH_LIMIT: usize = 60_000;
