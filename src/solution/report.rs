//! What the optimal and bounded searches report: the engine, its figures and each pattern
//! table's source.

use std::path::PathBuf;

/// The abstraction a table's values are distances in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Abstraction {
    /// Only the pattern's tiles move, into any cell no pattern tile holds: admissible with any
    /// number of blanks.
    #[default]
    FreeCells,
    /// Exactly one blank: pattern tiles move into the blank, the blank passes other tiles for
    /// free; the minimum over the blank's cells. Admissible with one blank only.
    OneBlank,
}

impl Abstraction {
    /// The abstraction as the cache header names it.
    pub fn describe(self) -> &'static str {
        match self {
            Abstraction::FreeCells => {
                "free cells: only the pattern's tiles move, into any cell no pattern tile holds"
            }
            Abstraction::OneBlank => {
                "one blank: pattern tiles move into the blank, the blank passes other tiles for free; minimum over the blank's cells"
            }
        }
    }
}

/// What a search did, for the output.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SearchReport {
    /// `bidirectional bfs`, `ida*`, `weighted a*`, `restarting weighted a*` or `exhaustive
    /// search` (the solvability check's own search of a small walled board).
    pub engine: &'static str,
    /// Nodes generated (IDA*), expanded (A*) or states visited (BFS).
    pub nodes: u64,
    /// IDA* iterations.
    pub iterations: u32,
    /// The bound of the start position.
    pub initial_bound: usize,
    /// The bounded planner's weight.
    pub weight: Option<f64>,
    /// Group sizes of the partition, `6-6-3`.
    pub partition: Option<String>,
    /// True when the reflected lookup was used.
    pub reflected: bool,
    /// Table bytes.
    pub pdb_bytes: u64,
    /// Seconds spent loading or building tables.
    pub pdb_seconds: f64,
    /// Each table.
    pub tables: Vec<TableReport>,
    /// Seconds of search (after the tables).
    pub search_seconds: f64,
}

impl SearchReport {
    /// The report of `engine` before it ran: no nodes, no tables.
    pub fn named(engine: &'static str) -> SearchReport {
        SearchReport {
            engine,
            nodes: 0,
            iterations: 0,
            initial_bound: 0,
            weight: None,
            partition: None,
            reflected: false,
            pdb_bytes: 0,
            pdb_seconds: 0.0,
            tables: Vec::new(),
            search_seconds: 0.0,
        }
    }
}

/// What loading one table did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TableReport {
    /// The cache file (when a directory was given).
    pub file: Option<PathBuf>,
    /// Pattern tiles.
    pub tiles: usize,
    /// Table bytes.
    pub bytes: u64,
    /// The abstraction of its values.
    pub abstraction: Abstraction,
    /// `memory` (already loaded in this process), `disk` (read and verified), or `built`.
    pub source: &'static str,
    /// Why a file on disk was not used, when one was there.
    pub rejected: Option<String>,
    /// Why the built table could not be written, when it could not.
    pub write_error: Option<String>,
    /// Seconds spent reading or building.
    pub seconds: f64,
}
