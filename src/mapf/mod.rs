//! Multi-agent path finding: all agents move at once on a grid map.
//!
//! - [`plan`]: parallel plans, their validity rules and costs, and the lacam plan file.
//! - [`schedule`]: sequential solutions (one move at a time) as parallel plans.

pub mod plan;
pub mod schedule;

pub use plan::{Plan, PlanCosts, PlanError, Rules, validate};
