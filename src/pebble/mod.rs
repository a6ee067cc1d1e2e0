//! Pebble motion: the sliding puzzle on the open cells of any board — walls anywhere, any
//! number of regions, any number of blanks. Exact verdicts and a complete planner.
//!
//! - [`structure`]: the open cells as a graph; cut vertices and what they separate; blocks.
//! - `reach`: exact single-tile reachability (which states of one tile are mutually
//!   reachable when the others are unlabelled).
//! - [`verdict`]: the exact solvability verdict on any board; [`solvability()`]: the verdict
//!   on every board (rectangles by the classical rules), with a shortest solution of small
//!   walled boards.
//! - `work`: the board being solved, moves, undo, conjugation, carrying a blank.
//! - `mover`: moving one tile to a chosen cell whenever that is possible.
//! - `transport`: unlabelled motion (blanks to their goal cells) and turning cycles.
//! - `gadget`: swaps and 3-cycles by conjugation in small windows.
//! - `rotation`: 3-cycles from the blank's closed walks in any 2-connected block (fallback).
//! - `peel`: field-guided serialization on any region (the fast first pass).
//! - `settle`: exact placement, a shortest walk of one blank per tile (the short first pass).
//! - [`planner`]: the complete planner, region by region.
//!
//! # Example
//!
//! ```
//! use sbp::Puzzle;
//! use sbp::pebble::solvability;
//! use sbp::puzzle::Verdict;
//!
//! // Two tiles in a corridor cannot pass each other.
//! let p = Puzzle::parse("2 1 .\n", "p").unwrap();
//! let v = solvability(&p);
//! assert_eq!(v.verdict, Verdict::Unsolvable);
//! ```

pub(crate) mod gadget;
pub(crate) mod mover;
pub(crate) mod peel;
pub mod planner;
pub(crate) mod reach;
pub(crate) mod rotation;
pub(crate) mod settle;
pub mod solvability;
pub mod structure;
pub(crate) mod transport;
pub mod verdict;
pub(crate) mod work;

pub use crate::solution::Stuck;
pub use reach::MAX_KEYS;
pub use solvability::{solvability, solvability_and_search};
