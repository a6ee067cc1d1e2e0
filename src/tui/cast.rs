//! asciicast v2 recordings of the animation: the file format `asciinema play` and the
//! asciinema web player read.
//!
//! A recording is the terminal animation played without a terminal: frame `i` is rendered by
//! the same [`render`] the full-screen loop uses and turned into escape sequences by the same
//! [`draw`], at time `i / fps` seconds. The terminal size is the smallest that shows every
//! frame of this solution with the full (boxed) board. Differences from the live animation,
//! all because nobody presses keys in a recording: no key line, the clock in the status line
//! advances with each frame rather than every tenth of a second, and the last frame stays for
//! [`HOLD`] before the recording ends.
//!
//! The file: a header line `{"version": 2, "width": W, "height": H, "title": ..., "env":
//! {"TERM": "xterm-256color"}}`, then one event line `[time, "o", data]` per frame (times in
//! seconds, non-decreasing), then a last event after the hold that only resets attributes.

use std::io::Write;
use std::time::Duration;

use serde_json::json;

use super::TuiError;
use super::player::{Key, Player};
use super::render::{MIN_WIDTH, Size, render};
use super::style::Screen;
use super::term::draw;

/// How long the last frame stays before the recording ends.
pub const HOLD: Duration = Duration::from_secs(2);

/// What a recording holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CastSummary {
    /// The terminal size of the recording.
    pub size: Size,
    /// Frames recorded (moves + 1).
    pub frames: usize,
}

/// Calls `each(time, screen)` for the frame screens of `player` from the first to the last,
/// rendered for a terminal of `size` with the heat map as asked; one screen is held at a time.
/// Leaves the player at its last frame.
fn for_each_screen<E>(
    player: &mut Player,
    heat: bool,
    size: Size,
    mut each: impl FnMut(f64, &Screen) -> Result<(), E>,
) -> Result<usize, E> {
    if player.heat() != heat {
        player.handle(Key::ToggleHeat);
    }
    player.seek(0);
    let interval = player.interval().as_secs_f64();
    let mut frames = 0;
    loop {
        let t = player.index() as f64 * interval;
        let view = player.view(Some(Duration::from_secs_f64(t)), true, false);
        each(t, &render(&player.frame(), &view, size).screen)?;
        frames += 1;
        if !player.step_forward() {
            return Ok(frames);
        }
    }
}

/// The smallest terminal that shows every screen of `player` whole (one pass, nothing held).
fn fitting_size(player: &mut Player, heat: bool) -> Size {
    let (mut width, mut height) = (0, 0);
    let _ = for_each_screen(player, heat, Size::UNBOUNDED, |_, s| {
        width = width.max(s.width());
        height = height.max(s.lines.len());
        Ok::<(), std::convert::Infallible>(())
    });
    Size::new(width.max(MIN_WIDTH), height.max(1))
}

/// Seconds, rounded to microseconds (rounding keeps the order of non-decreasing times).
fn seconds(t: f64) -> f64 {
    (t * 1e6).round() / 1e6
}

/// Writes the asciicast v2 recording of `player`'s animation to `out`, with the heat map on
/// or off throughout, and returns its size and frame count. Leaves the player at its last
/// frame.
///
/// # Errors
/// Those of `out`.
///
/// # Panics
/// Never: the renderer writes UTF-8.
///
/// # Complexity
/// Two renders per frame (one to measure, one at the final size), so `O(frames · cells)`, plus
/// two field solves per frame with the heat map; one screen is held at a time, so memory is
/// that of the player, not of the recording.
pub fn write_cast(
    out: &mut impl Write,
    player: &mut Player,
    heat: bool,
    title: &str,
) -> Result<CastSummary, TuiError> {
    let size = fitting_size(player, heat);
    let header = json!({
        "version": 2,
        "width": size.width,
        "height": size.height,
        "title": title,
        "env": {"TERM": "xterm-256color"},
    });
    writeln!(out, "{header}")?;
    let mut buf = Vec::new();
    let mut last = 0.0;
    let frames = for_each_screen(player, heat, size, |t, screen| -> Result<(), TuiError> {
        buf.clear();
        if t == 0.0 {
            // Hide the cursor and start from a clear screen, as the live animation does.
            buf.extend_from_slice(b"\x1b[?25l\x1b[2J");
        }
        draw(&mut buf, screen, size)?;
        let data = std::str::from_utf8(&buf).expect("the renderer writes UTF-8");
        writeln!(out, "{}", json!([seconds(t), "o", data]))?;
        last = t;
        Ok(())
    })?;
    let end = last + HOLD.as_secs_f64();
    writeln!(out, "{}", json!([seconds(end), "o", "\u{1b}[0m"]))?;
    out.flush()?;
    Ok(CastSummary { size, frames })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;
    use crate::solve::{SolveOptions, solve};

    #[test]
    fn every_event_is_the_live_drawing_of_its_frame() {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/walls-ring.txt")).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        let mut pl = Player::new(&p, &sol, 4.0).unwrap();
        let mut out = Vec::new();
        let summary = write_cast(&mut out, &mut pl, true, "ring").unwrap();
        assert_eq!(summary.frames, sol.moves.len() + 1);
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), summary.frames + 2);
        let header: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
        assert_eq!(header["version"], 2);
        assert_eq!(header["width"], summary.size.width);
        assert_eq!(header["height"], summary.size.height);
        // Replay the player independently and compare each event with what the live loop would
        // write for that frame at that size.
        let mut check = Player::new(&p, &sol, 4.0).unwrap();
        check.handle(Key::ToggleHeat);
        for (i, line) in lines[1..=summary.frames].iter().enumerate() {
            let ev: serde_json::Value = serde_json::from_str(line).unwrap();
            assert_eq!(ev[0].as_f64().unwrap(), i as f64 * 0.25);
            assert_eq!(ev[1], "o");
            let view = check.view(Some(Duration::from_secs_f64(i as f64 * 0.25)), true, false);
            let r = render(&check.frame(), &view, summary.size);
            assert_eq!(r.layout, crate::tui::Layout::Full, "frame {i}");
            let mut want = Vec::new();
            if i == 0 {
                want.extend_from_slice(b"\x1b[?25l\x1b[2J");
            }
            draw(&mut want, &r.screen, summary.size).unwrap();
            assert_eq!(
                ev[2].as_str().unwrap().as_bytes(),
                want.as_slice(),
                "frame {i}"
            );
            check.step_forward();
        }
        let last: serde_json::Value = serde_json::from_str(lines.last().unwrap()).unwrap();
        assert_eq!(
            last[0].as_f64().unwrap(),
            sol.moves.len() as f64 * 0.25 + HOLD.as_secs_f64()
        );
    }
}
