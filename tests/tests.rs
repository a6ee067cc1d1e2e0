//! The integration tests, one binary (as ripgrep does): one module per area. Compiling and
//! linking one binary instead of one per file is most of what a cold `cargo test` spends.

mod common;
mod mapf_check;

mod architecture;
mod auto_improve;
mod beam;
mod cli_animate;
mod cli_animate_pty;
mod cli_batch;
mod cli_batch_journal;
mod cli_graph_field;
mod cli_graph_plan;
mod cli_mapf;
mod cli_mapf_journal;
mod cli_maps;
mod cli_optimal;
mod cli_pictures;
mod cli_raster;
mod cli_solve;
mod docs_examples;
mod draw_props;
mod field_conditioning;
mod field_paper;
mod field_props;
mod fuzz;
mod mapf_complete;
mod mapf_lns;
mod mapf_props;
mod mapf_scatter;
mod optimal;
mod pebble_planner;
mod plan_counterexample;
mod plan_paper;
mod plan_props;
mod plan_routing;
mod regressions;
mod scale;
mod solvability_exhaustive;
mod solve_props;
mod view;
