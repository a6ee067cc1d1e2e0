//! Why a solve failed, as types: the dispatcher's [`Failure`] and the engines' own errors it
//! wraps (so that every engine can name them without knowing the others).

use crate::puzzle::{TileId, VerifyError};

/// Why serialization could not finish. None of these happens on a solvable board; they are
/// reported instead of panicking so that a bug shows up as a failed solve.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SerialError {
    /// No blank could be routed to the cell a leader needed.
    #[error("no blank can reach cell {0}")]
    BlankCutOff(usize),
    /// A purpose field had no path to the target.
    #[error("tile {0} has no path to its target")]
    NoPath(TileId),
    /// The exhaustive search of a small block found no solution.
    #[error("the final block has no solution (the board is unsolvable)")]
    BlockUnsolvable,
    /// The deadline passed.
    #[error("the time limit was reached")]
    TimeLimit,
}

/// Why a pebble-motion step is impossible from the current arrangement (the planner then tries
/// another way; the last of these is reported when none works).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Blocked {
    /// No blank can reach the vertex.
    #[error("no blank can reach vertex {vertex}")]
    NoBlankReaches {
        /// The vertex.
        vertex: usize,
    },
    /// The tile's purpose field finds no open path to its goal.
    #[error("tile {tile} has no open path home")]
    NoPathHome {
        /// The tile.
        tile: TileId,
    },
    /// The tile's field descent does not end at its goal.
    #[error("tile {tile}'s field does not lead home")]
    FieldMissesHome {
        /// The tile.
        tile: TileId,
    },
    /// Placing the gadget's tiles cut a tile off from its slot.
    #[error("tile cut off")]
    TileCutOff,
    /// Placing the gadget's tiles cut a slot off.
    #[error("slot cut off")]
    SlotCutOff,
    /// No blank reaches the gadget's window.
    #[error("no blank reaches the window")]
    NoBlankReachesWindow,
    /// The window holds too few blanks for the exchange.
    #[error("too few blanks in the window")]
    TooFewBlanksInWindow,
    /// The window's shape admits no exchange of the kind asked.
    #[error("the window admits no such exchange")]
    NoExchangeInWindow,
    /// No window near two tiles swaps them.
    #[error("no window swaps tiles {x} and {y}")]
    NoWindowSwaps {
        /// One tile.
        x: TileId,
        /// The other.
        y: TileId,
    },
    /// The exact swap search found no state with the two tiles exchanged.
    #[error("tiles {x} and {y} are not directly swappable")]
    NotDirectlySwappable {
        /// One tile.
        x: TileId,
        /// The other.
        y: TileId,
    },
    /// The region is too large for the exact swap search.
    #[error("region too large for the exact swap search")]
    SwapRegionTooLarge,
    /// The exact swap search would have too many states.
    #[error("too many states for the exact swap search")]
    SwapStatesTooMany,
    /// The exact swap search reached its state limit.
    #[error("exact swap search limit")]
    SwapSearchLimit,
    /// No 2×3 window near three tiles cycles them.
    #[error("no 2×3 window cycles tiles {x}, {y} and {z}")]
    NoWindowCycles {
        /// First tile.
        x: TileId,
        /// Second tile.
        y: TileId,
        /// Third tile.
        z: TileId,
    },
    /// There is no blank to move with.
    #[error("no blank to move with")]
    NoBlank,
    /// The single-tile reachability layout would be too large.
    #[error("single-tile reachability needs {keys} states, more than the limit of {limit}")]
    LayoutTooLarge {
        /// States needed.
        keys: usize,
        /// The limit.
        limit: usize,
    },
    /// The target cell would have to be blank.
    #[error("the target itself cannot be blank")]
    TargetMustStayFilled,
    /// The tile cannot reach the vertex.
    #[error("tile {tile} cannot reach vertex {vertex}")]
    CannotReach {
        /// The tile.
        tile: TileId,
        /// The vertex.
        vertex: usize,
    },
    /// No exchange method swapped the two tiles.
    #[error("tiles {x} and {y} could not be swapped")]
    SwapFailed {
        /// One tile.
        x: TileId,
        /// The other.
        y: TileId,
    },
    /// The block is too large for the rotation search.
    #[error("block too large for the rotation search")]
    BlockTooLarge,
    /// No word of rotations moves the three tiles as asked.
    #[error("no word moves the three tiles")]
    NoRotationWord,
}

/// Why a planning step could not be carried out.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Stuck {
    /// The step is impossible from here (a tile cannot reach a cell, a gadget does not fit).
    #[error(transparent)]
    Blocked(#[from] Blocked),
    /// A planner invariant was broken (an illegal slide): a bug, reported instead of a panic.
    #[error("internal error: {0}")]
    Internal(String),
    /// The solve's time limit passed.
    #[error("the time limit was reached")]
    TimeLimit,
}

/// How the stepper ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StepperEnd {
    /// The goal was reached.
    Solved,
    /// The move budget ran out.
    Budget,
    /// Every legal move returns to a visited state.
    Cycle,
    /// No tile reached its target for too long.
    Stalled,
    /// The first move without positive score (only when asked to stop there).
    FirstStall,
    /// The deadline passed.
    TimeLimit,
}

impl StepperEnd {
    /// A sentence for reports.
    pub fn describe(&self) -> &'static str {
        match self {
            StepperEnd::Solved => "solved",
            StepperEnd::Budget => "the move budget ran out",
            StepperEnd::Cycle => "every legal move returns to a state already visited (a cycle)",
            StepperEnd::Stalled => "stalled: no new tile reached its target for too long",
            StepperEnd::FirstStall => "no move with a positive combined flow is left",
            StepperEnd::TimeLimit => "the time limit was reached",
        }
    }
}

/// Memory allowed for tables and search: 2 GB.
pub const MEMORY_LIMIT: u64 = 2_000_000_000;

/// Why a `--partition` text is not a partition.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PartitionError {
    /// Nothing was given.
    #[error("the partition is empty (give `auto` or sizes such as 7-8 or 6-6-3)")]
    Empty,
    /// A part is not a size (digits only, 1 to the largest pattern).
    #[error(
        "`{part}` is not a pattern size in 1..={max} (sizes are digits joined by `-`, e.g. 7-8 or 6-6-3)"
    )]
    Size {
        /// The offending part.
        part: String,
        /// The largest pattern.
        max: usize,
    },
    /// More groups than a partition holds.
    #[error("{count} patterns; at most {max}")]
    TooMany {
        /// Groups given.
        count: usize,
        /// Most groups a partition holds.
        max: usize,
    },
    /// The sizes do not add up to the puzzle's tiles.
    #[error("pattern sizes {sizes} do not add up to the {tiles} tiles")]
    Sum {
        /// The sizes, `7-6`.
        sizes: String,
        /// The puzzle's tiles.
        tiles: usize,
    },
}

/// Why the search could not run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OptimalError {
    /// More open cells or tiles than the search represents.
    #[error(
        "the board has {cells} open cells and {tiles} tiles; the optimal and bounded planners handle at most {} cells and {} tiles",
        max_cells,
        max_tiles
    )]
    TooLarge {
        /// Open cells.
        cells: usize,
        /// Tiles.
        tiles: usize,
        /// Most open cells handled.
        max_cells: usize,
        /// Most tiles handled.
        max_tiles: usize,
    },
    /// The partition does not fit the puzzle.
    #[error(transparent)]
    Partition(#[from] PartitionError),
    /// The time limit passed while the tables were being built (nothing half-built is kept).
    #[error("the time limit was reached while building the pattern databases")]
    TimeLimit,
    /// The tables would not fit the memory limit.
    #[error(
        "the pattern databases would take {bytes} bytes, more than the {}-byte limit; choose smaller patterns",
        MEMORY_LIMIT
    )]
    Memory {
        /// Bytes the tables need.
        bytes: u64,
    },
}

/// Why a solve did not end solved: every reason a planner gives, with its figures.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Failure {
    /// The goal is provably unreachable; the verdict's reason.
    #[error("{0}")]
    Unsolvable(String),
    /// The exhaustive search visited every reachable position without the goal.
    #[error("exhaustive search: the goal is unreachable")]
    Unreachable,
    /// The solve's time limit passed.
    #[error("the time limit was reached")]
    TimeLimit,
    /// The field stepper (best effort) gave up.
    #[error("the field stepper gave up after {escapes} random-walk escapes: {}", end.describe())]
    StepperGaveUp {
        /// Random-walk escapes it made.
        escapes: usize,
        /// How it ended.
        end: StepperEnd,
    },
    /// The rectangle serialization could not finish.
    #[error("completion failed: {0}")]
    Completion(SerialError),
    /// The pebble-motion planner could not carry out a step.
    #[error("the pebble planner got stuck: {0}")]
    PebbleStuck(Stuck),
    /// The optimal or bounded search could not run.
    #[error("{0}")]
    Search(OptimalError),
    /// The search stopped at its node limit.
    #[error("the node limit ({limit}) was reached")]
    NodeLimit {
        /// The limit.
        limit: u64,
    },
    /// The search stopped at its time limit.
    #[error("the time limit ({seconds} s) was reached after {nodes} nodes")]
    SearchTimeLimit {
        /// The limit in seconds.
        seconds: f64,
        /// Nodes searched.
        nodes: u64,
    },
    /// The search stopped at its memory limit.
    #[error("the memory limit ({positions} stored positions) was reached")]
    SearchMemory {
        /// Positions stored.
        positions: u64,
    },
    /// The search stopped for another reason.
    #[error("stopped after {nodes} nodes")]
    SearchStopped {
        /// Nodes searched.
        nodes: u64,
    },
    /// The search stopped, and the complete planner's solution does not meet the promise
    /// (optimal, or within the weight of the bound).
    #[error(
        "{why}; the best solution found (by the complete planner) has {moves} moves, and every solution has at least {lower_bound}"
    )]
    NotProven {
        /// Why the search stopped.
        why: Box<Failure>,
        /// Moves of the complete planner's solution.
        moves: usize,
        /// The proven lower bound.
        lower_bound: usize,
    },
    /// The search stopped and the complete planner failed too.
    #[error("{why}; the complete planner did not solve it either: {then}")]
    FallbackFailed {
        /// Why the search stopped.
        why: Box<Failure>,
        /// Why the complete planner failed.
        then: Box<Failure>,
    },
    /// The solution is longer than the move cap.
    #[error("the solution has {moves} moves, more than --max-moves {cap}")]
    MoveCap {
        /// Moves in the solution.
        moves: usize,
        /// The cap.
        cap: usize,
    },
    /// A planner's moves do not replay to the goal: a bug, reported instead of claimed.
    #[error("internal error: the planner's moves do not replay to the goal: {0}")]
    Replay(VerifyError),
    /// A solution's length contradicts the proven bound: a bug, reported instead of claimed.
    #[error("internal error: {moves} moves against the proven bound {bound} (weight {weight})")]
    BoundContradicted {
        /// Moves in the solution.
        moves: usize,
        /// The proven bound.
        bound: usize,
        /// The promised weight.
        weight: f64,
    },
}
