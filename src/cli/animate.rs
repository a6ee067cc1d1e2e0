//! `sbp solve --animate` (placeholder until the terminal animation lands).

use super::puzzle::SolveArgs;
use sbp::agents::Solution;
use sbp::puzzle::Puzzle;

pub fn run(_puzzle: &Puzzle, _sol: &Solution, _args: &SolveArgs) -> anyhow::Result<()> {
    anyhow::bail!("--animate is not available yet")
}
