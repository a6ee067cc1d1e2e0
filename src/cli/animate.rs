//! `sbp solve --animate`: a full-screen animation on a terminal, or plain-text frames with
//! `--plain`.
//!
//! - Standard output not a terminal and no `--plain`: an error message on stderr and exit 2
//!   (checked before solving).
//! - An unsolvable board has nothing to animate: the verdict is printed and the exit code is
//!   3, without touching the screen.
//! - Full screen: playback pauses on the last frame and waits for `q` (space replays); after
//!   leaving the alternate screen the usual result (text or `--format json`) is printed, so the
//!   moves stay in the scrollback.
//! - `--plain`: one frame per move, paced by `--fps` on a terminal and written without delay
//!   otherwise, then the usual result.
//! - `--cast FILE`: the frames as an asciicast v2 recording (no terminal needed), then the
//!   usual result.
//!
//! The exit code is the solve's: 0 solved, 1 not solved, 3 unsolvable.

use std::io::{IsTerminal, Write};

use anyhow::{Context, bail};

use super::solve_args::SolveArgs;
use super::solve_output::write_result;
use sbp::puzzle::Puzzle;
use sbp::solution::{Solution, Status};
use sbp::tui::player::{MAX_FPS, MIN_FPS, check_fps};
use sbp::tui::{Player, term};

/// Checks the animation arguments before the solve: the speed, and a terminal unless `--plain`.
pub fn check(args: &SolveArgs) -> anyhow::Result<()> {
    if check_fps(args.fps).is_err() {
        bail!(
            "--fps must be between {MIN_FPS} and {MAX_FPS} moves per second, got {}",
            super::short_number(args.fps)
        );
    }
    if !args.plain && args.cast.is_none() && !std::io::stdout().is_terminal() {
        bail!(
            "--animate needs a terminal on standard output, which is redirected here; \
             use --animate --plain for plain-text frames"
        );
    }
    Ok(())
}

/// Animates `sol` and then prints the result.
pub fn run(puzzle: &Puzzle, sol: &Solution, args: &SolveArgs) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    if sol.status == Status::Unsolvable {
        return write_result(&mut stdout.lock(), args, puzzle, sol);
    }
    if let Some(path) = &args.cast {
        super::pictures::write_cast_file(path, puzzle, sol, args)?;
        return write_result(&mut stdout.lock(), args, puzzle, sol);
    }
    let mut player = Player::new(puzzle, sol, args.fps).context("cannot animate the solution")?;
    if args.heat {
        player.handle(sbp::tui::Key::ToggleHeat);
    }
    if args.plain {
        let delay = stdout.is_terminal().then(|| player.interval());
        let mut out = stdout.lock();
        term::write_plain(&mut out, &mut player, delay)?;
        writeln!(out)?;
        write_result(&mut out, args, puzzle, sol)
    } else {
        term::run_interactive(&mut player)?;
        write_result(&mut stdout.lock(), args, puzzle, sol)
    }
}
