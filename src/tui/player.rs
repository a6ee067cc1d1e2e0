//! Playback state: where in the solution we are, paused or playing, how fast, heat map on or
//! off, and what each key does. Pure: no clock and no terminal, so it is tested directly.

use std::time::Duration;

use super::render::{Frame, View};
use crate::puzzle::ReplayError;
use crate::puzzle::{Board, Move, Puzzle};
use crate::solution::{Phase, Planner, Solution, Status};

/// The slowest playback, in moves per second.
pub const MIN_FPS: f64 = 0.1;
/// The fastest playback, in moves per second.
pub const MAX_FPS: f64 = 1000.0;

/// What can go wrong when animating.
#[derive(Debug, thiserror::Error)]
pub enum TuiError {
    /// The playback speed is out of range.
    #[error(
        "the speed must be between {min} and {max} moves per second, got {0}",
        min = MIN_FPS,
        max = MAX_FPS
    )]
    Fps(f64),
    /// The solution lists a different number of phases than moves.
    #[error("the solution has {moves} moves but {phases} phases")]
    Phases {
        /// Number of moves.
        moves: usize,
        /// Number of phases.
        phases: usize,
    },
    /// The solution's moves do not replay on the start board.
    #[error("the solution does not replay")]
    Replay(#[from] ReplayError),
    /// Full-screen animation needs a terminal on standard output.
    #[error("standard output is not a terminal")]
    NotATerminal,
    /// Reading from or writing to the terminal failed.
    #[error("terminal I/O failed")]
    Io(#[from] std::io::Error),
}
/// Factor by which `+` and `−` change the speed.
pub const SPEED_STEP: f64 = 1.5;

/// What a key asks for, independent of the terminal library.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// Pause or resume; at the end, replay from the start (space).
    TogglePause,
    /// One move back; pauses playback first (←).
    Back,
    /// One move forward; pauses playback first (→).
    Forward,
    /// Faster by [`SPEED_STEP`] (`+`).
    Faster,
    /// Slower by [`SPEED_STEP`] (`−`).
    Slower,
    /// Heat map on or off (`f`).
    ToggleHeat,
    /// Leave (`q`, Esc, Ctrl-C).
    Quit,
}

/// Whether to go on after a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Keep playing.
    Continue,
    /// Leave the animation.
    Quit,
}

/// Checks a playback speed.
///
/// # Errors
/// [`TuiError::Fps`] unless `MIN_FPS <= fps <= MAX_FPS`.
pub fn check_fps(fps: f64) -> Result<f64, TuiError> {
    if (MIN_FPS..=MAX_FPS).contains(&fps) {
        Ok(fps)
    } else {
        Err(TuiError::Fps(fps))
    }
}

/// A solution being played back.
///
/// Frame `i` shows the board after `i` moves, `0..=n`. Playback starts at frame 0 and advances
/// one move per [`tick`](Self::tick); on reaching the last frame it pauses there, so the final
/// board stays on screen until the user quits (or replays with space).
#[derive(Debug, Clone)]
pub struct Player<'a> {
    puzzle: &'a Puzzle,
    moves: &'a [Move],
    phases: &'a [Phase],
    planner: Planner,
    status: Status,
    board: Board,
    index: usize,
    paused: bool,
    heat: bool,
    fps: f64,
}

impl<'a> Player<'a> {
    /// A player at frame 0, playing at `fps` moves per second.
    ///
    /// # Errors
    /// A speed outside `MIN_FPS..=MAX_FPS`, a phase list that does not match the moves, or moves
    /// that do not replay on the start board.
    pub fn new(puzzle: &'a Puzzle, sol: &'a Solution, fps: f64) -> Result<Player<'a>, TuiError> {
        let fps = check_fps(fps)?;
        if sol.phases.len() != sol.moves.len() {
            return Err(TuiError::Phases {
                moves: sol.moves.len(),
                phases: sol.phases.len(),
            });
        }
        puzzle.start.replay(&sol.moves)?;
        Ok(Player {
            puzzle,
            moves: &sol.moves,
            phases: &sol.phases,
            planner: sol.planner,
            status: sol.status,
            board: puzzle.start.clone(),
            index: 0,
            paused: sol.moves.is_empty(),
            heat: false,
            fps,
        })
    }

    /// The current frame, `0..=len()`.
    pub fn index(&self) -> usize {
        self.index
    }

    /// Number of moves.
    pub fn len(&self) -> usize {
        self.moves.len()
    }

    /// True when the solution has no moves.
    pub fn is_empty(&self) -> bool {
        self.moves.is_empty()
    }

    /// The board after `index()` moves.
    pub fn board(&self) -> &Board {
        &self.board
    }

    /// True while paused (also at the end).
    pub fn paused(&self) -> bool {
        self.paused
    }

    /// True while playing: not paused and not at the end.
    pub fn playing(&self) -> bool {
        !self.paused && !self.at_end()
    }

    /// True at the last frame.
    pub fn at_end(&self) -> bool {
        self.index == self.moves.len()
    }

    /// True when the heat map is on.
    pub fn heat(&self) -> bool {
        self.heat
    }

    /// Moves per second.
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// Time between two moves at the current speed.
    pub fn interval(&self) -> Duration {
        Duration::from_secs_f64(1.0 / self.fps)
    }

    /// The frame to render.
    pub fn frame(&self) -> Frame<'_> {
        Frame {
            puzzle: self.puzzle,
            board: &self.board,
            moves: self.moves,
            phases: self.phases,
            index: self.index,
            planner: self.planner,
            status: self.status,
        }
    }

    /// The view options for the current state.
    pub fn view(&self, elapsed: Option<Duration>, color: bool, keys: bool) -> View {
        View {
            heat: self.heat,
            paused: self.paused,
            fps: self.fps,
            elapsed,
            color,
            keys,
        }
    }

    /// One move forward; false at the end.
    ///
    /// # Panics
    /// Never: [`Player::new`] checked that the moves replay, so each move and its inverse apply.
    pub fn step_forward(&mut self) -> bool {
        let Some(&mv) = self.moves.get(self.index) else {
            return false;
        };
        self.board
            .apply(mv)
            .expect("moves were checked to replay in Player::new");
        self.index += 1;
        true
    }

    /// One move back; false at the start.
    ///
    /// # Panics
    /// Never: [`Player::new`] checked that the moves replay, so each move and its inverse apply.
    pub fn step_back(&mut self) -> bool {
        if self.index == 0 {
            return false;
        }
        self.index -= 1;
        self.board
            .apply(self.moves[self.index].inverse())
            .expect("the inverse of a made move is legal");
        true
    }

    /// Jumps to frame `index` (clamped to the last frame).
    pub fn seek(&mut self, index: usize) {
        let index = index.min(self.moves.len());
        if index < self.index {
            self.board = self.puzzle.start.clone();
            self.index = 0;
        }
        while self.index < index {
            self.step_forward();
        }
    }

    /// The playback clock: advances one move when playing and pauses on reaching the end.
    /// Returns true when the frame changed.
    pub fn tick(&mut self) -> bool {
        if !self.playing() {
            return false;
        }
        self.step_forward();
        if self.at_end() {
            self.paused = true;
        }
        true
    }

    /// Acts on a key.
    pub fn handle(&mut self, key: Key) -> Control {
        match key {
            Key::TogglePause if self.at_end() => {
                if !self.is_empty() {
                    self.seek(0);
                    self.paused = false;
                }
            }
            Key::TogglePause => self.paused = !self.paused,
            Key::Back => {
                self.paused = true;
                self.step_back();
            }
            Key::Forward => {
                self.paused = true;
                self.step_forward();
            }
            Key::Faster => self.fps = (self.fps * SPEED_STEP).min(MAX_FPS),
            Key::Slower => self.fps = (self.fps / SPEED_STEP).max(MIN_FPS),
            Key::ToggleHeat => self.heat = !self.heat,
            Key::Quit => return Control::Quit,
        }
        Control::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::{SolveOptions, solve};

    fn eight() -> (Puzzle, Solution) {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/8-1blank.txt")).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        assert_eq!(sol.status, Status::Solved);
        (p, sol)
    }

    #[test]
    fn plays_to_the_end_and_stays_there() {
        let (p, sol) = eight();
        let mut pl = Player::new(&p, &sol, 8.0).unwrap();
        assert!(pl.playing());
        let mut ticks = 0;
        while pl.tick() {
            ticks += 1;
        }
        assert_eq!(ticks, sol.moves.len());
        assert!(pl.at_end() && pl.paused() && !pl.playing());
        assert!(p.is_goal(pl.board()));
        assert!(!pl.tick());
        assert_eq!(pl.handle(Key::Forward), Control::Continue);
        assert_eq!(pl.index(), sol.moves.len());
        // Space at the end replays from the start.
        pl.handle(Key::TogglePause);
        assert_eq!(pl.index(), 0);
        assert!(pl.playing());
        assert_eq!(*pl.board(), p.start);
    }

    #[test]
    fn arrows_pause_and_step_both_ways() {
        let (p, sol) = eight();
        let mut pl = Player::new(&p, &sol, 8.0).unwrap();
        pl.tick();
        pl.tick();
        pl.handle(Key::Forward);
        assert!(pl.paused());
        assert_eq!(pl.index(), 3);
        assert_eq!(*pl.board(), p.start.replay(&sol.moves[..3]).unwrap());
        assert!(!pl.tick(), "paused: the clock does nothing");
        for i in (0..3).rev() {
            pl.handle(Key::Back);
            assert_eq!(pl.index(), i);
            assert_eq!(*pl.board(), p.start.replay(&sol.moves[..i]).unwrap());
        }
        pl.handle(Key::Back);
        assert_eq!(pl.index(), 0);
        assert_eq!(*pl.board(), p.start);
        pl.handle(Key::TogglePause);
        assert!(pl.playing());
        pl.handle(Key::TogglePause);
        assert!(pl.paused());
        pl.seek(10);
        assert_eq!(*pl.board(), p.start.replay(&sol.moves[..10]).unwrap());
        pl.seek(4);
        assert_eq!(*pl.board(), p.start.replay(&sol.moves[..4]).unwrap());
    }

    #[test]
    fn speed_and_heat_keys() {
        let (p, sol) = eight();
        let mut pl = Player::new(&p, &sol, 8.0).unwrap();
        pl.handle(Key::Faster);
        assert!((pl.fps() - 12.0).abs() < 1e-12);
        pl.handle(Key::Slower);
        pl.handle(Key::Slower);
        assert!((pl.fps() - 8.0 / 1.5).abs() < 1e-12);
        for _ in 0..100 {
            pl.handle(Key::Faster);
        }
        assert_eq!(pl.fps(), MAX_FPS);
        for _ in 0..100 {
            pl.handle(Key::Slower);
        }
        assert_eq!(pl.fps(), MIN_FPS);
        assert_eq!(pl.interval(), Duration::from_secs(10));
        assert!(!pl.heat());
        pl.handle(Key::ToggleHeat);
        assert!(pl.heat() && pl.view(None, true, true).heat);
        assert_eq!(pl.handle(Key::Quit), Control::Quit);
    }

    #[test]
    fn rejects_bad_speeds_and_inconsistent_solutions() {
        let (p, mut sol) = eight();
        for fps in [0.0, -1.0, f64::NAN, f64::INFINITY, 0.05, 1001.0] {
            assert!(
                matches!(Player::new(&p, &sol, fps), Err(TuiError::Fps(_))),
                "{fps}"
            );
        }
        sol.phases.pop();
        assert!(matches!(
            Player::new(&p, &sol, 8.0),
            Err(TuiError::Phases { .. })
        ));
        sol.phases.push(Phase::Search);
        sol.moves.swap(0, 1);
        assert!(matches!(
            Player::new(&p, &sol, 8.0),
            Err(TuiError::Replay(_))
        ));
    }

    #[test]
    fn an_empty_solution_starts_at_its_end() {
        let p = Puzzle::parse("1 2\n3 .\n", "t").unwrap();
        let sol = solve(&p, &SolveOptions::default());
        assert!(sol.moves.is_empty());
        let mut pl = Player::new(&p, &sol, 8.0).unwrap();
        assert!(pl.at_end() && !pl.playing());
        pl.handle(Key::TogglePause);
        assert!(pl.at_end() && !pl.playing());
    }
}
