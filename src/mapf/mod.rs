//! Multi-agent path finding: all agents move at once on a grid map.
//!
//! - [`plan`]: parallel plans, their validity rules and costs, and the lacam plan file.
//! - [`instance`]: the open cells of a map as vertices, with the agents' starts and goals.
//! - [`guide`]: per-agent guides (harmonic field, equivalent cost, breadth-first distance).
//! - [`packed`]: the guides' distance rows in 12 bits a vertex.
//! - [`scatter`]: space-utilisation paths PIBT follows first (LaCAM3's "scatter").
//! - [`pibt`]: one step of all agents by priority inheritance with backtracking.
//! - [`lacam`]: the complete search over configurations (LaCAM, LaCAM*).
//! - [`lns`]: the anytime refiner (large neighbourhood search over groups of agents).
//! - [`stastar`]: one agent's space-time A* among the others' reservations.
//! - [`solve`](mod@solve): the planner end to end, every plan validated.
//! - [`schedule`]: sequential solutions (one move at a time) as parallel plans.
//!
//! # Example
//!
//! ```
//! use sbp::mapf::{MapfOptions, Rules, solve, validate};
//! use sbp::puzzle::movingai::{Agents, read_map};
//!
//! let map = read_map("type octile\nheight 2\nwidth 3\nmap\n...\n...\n", "m").unwrap();
//! // Two agents swap the ends of the top row.
//! let agents = Agents { starts: vec![0, 2], goals: vec![2, 0] };
//! let report = solve(&map, &agents, &MapfOptions::default()).unwrap();
//! let best = report.best.unwrap();
//! let costs = validate(&map, &agents.starts, &agents.goals, &best.plan, Rules::default()).unwrap();
//! assert_eq!(costs, best.costs);
//! ```

pub mod guide;
pub mod instance;
pub mod lacam;
pub mod lns;
pub mod packed;
pub mod pibt;
pub mod plan;
pub mod scatter;
pub mod schedule;
pub mod solve;
pub mod stastar;

pub use guide::{GuideKind, Guides};
pub use instance::Instance;
pub use lacam::{Objective, SearchOptions, SearchStatus};
pub use plan::{Plan, PlanCosts, PlanError, Rules, sequentialize, validate};
pub use solve::{FoundPlan, MapfError, MapfOptions, MapfReport, MapfStatus, Refine, solve};
