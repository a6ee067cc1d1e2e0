//! The crossterm side: terminal setup and restoration, drawing a [`Screen`], the interactive
//! event loop, and plain-text frames.
//!
//! # Restoring the terminal
//! [`TerminalGuard::enter`] installs (once per process) a panic hook that restores the terminal
//! and then calls the hook that was installed before it, so a panic message lands on the main
//! screen in cooked mode. Only then does it enter raw mode and the alternate screen. Dropping
//! the guard restores too, which covers the normal end, `q`/Esc/Ctrl-C (raw mode delivers
//! Ctrl-C as a key, not as a signal) and every error returned through `?`, write errors
//! included. Restoration runs at most once per entry.

use std::io::{self, IsTerminal, Write};
use std::sync::Once;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crossterm::event::{self, Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use crossterm::style::{self as cstyle, Attribute, Print, SetAttribute};
use crossterm::terminal::{self, ClearType};
use crossterm::{cursor, execute, queue};

use super::TuiError;
use super::player::{Control, Key, Player};
use super::render::{Size, View, render};
use super::style::{Color, Screen, Style, heat_rgb};

/// How often the screen is refreshed while nothing else happens (the elapsed-time clock).
const CLOCK_TICK: Duration = Duration::from_millis(100);

/// True while raw mode and the alternate screen are on.
static ACTIVE: AtomicBool = AtomicBool::new(false);
static HOOK: Once = Once::new();

/// Installs, once per process, a panic hook that calls [`restore_terminal`] and then the
/// previously installed hook.
pub fn install_panic_hook() {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore_terminal();
            previous(info);
        }));
    });
}

/// Leaves the alternate screen, shows the cursor and leaves raw mode, if a
/// [`TerminalGuard`] put the terminal in that state. Errors are ignored: this runs on the way
/// out, when there is nobody left to report them to.
pub fn restore_terminal() {
    if ACTIVE.swap(false, Ordering::SeqCst) {
        let mut out = io::stdout();
        let _ = execute!(
            out,
            SetAttribute(Attribute::Reset),
            cstyle::ResetColor,
            terminal::LeaveAlternateScreen,
            cursor::Show
        );
        let _ = terminal::disable_raw_mode();
    }
}

/// Raw mode, the alternate screen and a hidden cursor for as long as it lives.
#[derive(Debug)]
pub struct TerminalGuard {
    _private: (),
}

impl TerminalGuard {
    /// Installs the panic hook, then enters raw mode and the alternate screen and hides the
    /// cursor.
    ///
    /// # Errors
    /// Standard output is not a terminal, or the terminal refused; whatever was already
    /// changed is undone.
    pub fn enter() -> Result<TerminalGuard, TuiError> {
        if !io::stdout().is_terminal() {
            return Err(TuiError::NotATerminal);
        }
        install_panic_hook();
        terminal::enable_raw_mode()?;
        ACTIVE.store(true, Ordering::SeqCst);
        let guard = TerminalGuard { _private: () };
        execute!(
            io::stdout(),
            terminal::EnterAlternateScreen,
            cursor::Hide,
            terminal::Clear(ClearType::All)
        )?;
        Ok(guard)
    }
}

impl Drop for TerminalGuard {
    fn drop(&mut self) {
        restore_terminal();
    }
}

/// The crossterm colour for ours: named colours at normal intensity as backgrounds and bright
/// as foregrounds (readable on the heat shades); heat shades as RGB.
fn term_color(c: Color, background: bool) -> cstyle::Color {
    use cstyle::Color as C;
    match (c, background) {
        (Color::Default, _) => C::Reset,
        (Color::Black, _) => C::Black,
        (Color::DarkGrey, _) => C::DarkGrey,
        (Color::Red, false) => C::Red,
        (Color::Red, true) => C::DarkRed,
        (Color::Green, false) => C::Green,
        (Color::Green, true) => C::DarkGreen,
        (Color::Yellow, false) => C::Yellow,
        (Color::Yellow, true) => C::DarkYellow,
        (Color::Blue, false) => C::Blue,
        (Color::Blue, true) => C::DarkBlue,
        (Color::Magenta, false) => C::Magenta,
        (Color::Magenta, true) => C::DarkMagenta,
        (Color::Cyan, false) => C::Cyan,
        (Color::Cyan, true) => C::DarkCyan,
        (Color::White, false) => C::White,
        (Color::White, true) => C::Grey,
        (Color::Heat(level), _) => {
            let (r, g, b) = heat_rgb(level);
            C::Rgb { r, g, b }
        }
    }
}

fn queue_style(out: &mut impl Write, s: Style) -> io::Result<()> {
    queue!(
        out,
        SetAttribute(Attribute::Reset),
        cstyle::SetForegroundColor(term_color(s.fg, false)),
        cstyle::SetBackgroundColor(term_color(s.bg, true))
    )?;
    if s.bold {
        queue!(out, SetAttribute(Attribute::Bold))?;
    }
    if s.reverse {
        queue!(out, SetAttribute(Attribute::Reverse))?;
    }
    Ok(())
}

/// Writes the escape sequences that draw `screen` on a terminal of `size`, line by line from
/// the top-left corner, clearing what an earlier frame left to the right and below. The
/// renderer keeps every line within the width; a line that fills it is not followed by a
/// line clear, which some terminals would apply to its last column.
///
/// # Errors
/// Only those of `out`.
pub fn draw(out: &mut impl Write, screen: &Screen, size: Size) -> io::Result<()> {
    queue!(out, terminal::BeginSynchronizedUpdate)?;
    for (y, line) in screen.lines.iter().enumerate().take(size.height) {
        queue!(out, cursor::MoveTo(0, y as u16))?;
        for span in &line.spans {
            queue_style(out, span.style)?;
            queue!(out, Print(&span.text))?;
        }
        queue!(out, SetAttribute(Attribute::Reset), cstyle::ResetColor)?;
        if line.width() < size.width {
            queue!(out, terminal::Clear(ClearType::UntilNewLine))?;
        }
    }
    if screen.lines.len() < size.height {
        queue!(
            out,
            cursor::MoveTo(0, screen.lines.len() as u16),
            terminal::Clear(ClearType::FromCursorDown)
        )?;
    }
    queue!(out, terminal::EndSynchronizedUpdate)?;
    Ok(())
}

/// The playback key for a key event: space, ← →, `+`/`=`, `-`/`_`, `f`, `q`/Esc/Ctrl-C.
pub fn key_of(ev: &KeyEvent) -> Option<Key> {
    if ev.kind == KeyEventKind::Release {
        return None;
    }
    if ev.modifiers.contains(KeyModifiers::CONTROL) {
        return matches!(ev.code, KeyCode::Char('c' | 'C')).then_some(Key::Quit);
    }
    Some(match ev.code {
        KeyCode::Char(' ') => Key::TogglePause,
        KeyCode::Left => Key::Back,
        KeyCode::Right => Key::Forward,
        KeyCode::Char('+' | '=') => Key::Faster,
        KeyCode::Char('-' | '_' | '−') => Key::Slower,
        KeyCode::Char('f' | 'F') => Key::ToggleHeat,
        KeyCode::Char('q' | 'Q') | KeyCode::Esc => Key::Quit,
        _ => return None,
    })
}

fn terminal_size() -> io::Result<Size> {
    let (w, h) = terminal::size()?;
    Ok(Size::new(usize::from(w), usize::from(h)))
}

/// Plays `player` full-screen until the user quits: alternate screen, raw mode, hidden
/// cursor, one move per `1/fps` seconds, keys as in [`key_of`], a redraw on every resize. At
/// the last frame playback pauses and the final board stays on screen until `q` (space
/// replays, ← steps back). The terminal is restored on every way out (see the module docs).
///
/// In debug builds only, the environment variable `SBP_DEBUG_PANIC_IN_ANIMATION` makes the loop
/// panic right after drawing the first frame; the integration tests use it to check that a
/// panic restores the terminal.
///
/// # Errors
/// [`TuiError::NotATerminal`] when standard output is not a terminal; terminal I/O errors.
///
/// # Panics
/// In debug builds, on purpose, when `SBP_DEBUG_PANIC_IN_ANIMATION` is set (see above).
pub fn run_interactive(player: &mut Player) -> Result<(), TuiError> {
    let guard = TerminalGuard::enter()?;
    let started = Instant::now();
    let mut stdout = io::stdout();
    let mut size = terminal_size()?;
    let mut buf: Vec<u8> = Vec::new();
    let mut shown: Option<Screen> = None;
    let mut next_move = started + player.interval();
    loop {
        let view: View = player.view(Some(started.elapsed()), true, true);
        let screen = render(&player.frame(), &view, size).screen;
        if shown.as_ref() != Some(&screen) {
            buf.clear();
            draw(&mut buf, &screen, size)?;
            stdout.write_all(&buf)?;
            stdout.flush()?;
            shown = Some(screen);
            #[cfg(debug_assertions)]
            assert!(
                std::env::var_os("SBP_DEBUG_PANIC_IN_ANIMATION").is_none(),
                "SBP_DEBUG_PANIC_IN_ANIMATION is set: panicking inside the animation"
            );
        }
        let now = Instant::now();
        let timeout = if player.playing() {
            next_move.saturating_duration_since(now).min(CLOCK_TICK)
        } else {
            CLOCK_TICK
        };
        if event::poll(timeout)? {
            match event::read()? {
                Event::Key(ev) => {
                    if let Some(key) = key_of(&ev) {
                        let was_playing = player.playing();
                        if player.handle(key) == Control::Quit {
                            break;
                        }
                        let speed = matches!(key, Key::Faster | Key::Slower);
                        if player.playing() && (!was_playing || speed) {
                            // Resumed, or the speed changed: the next move is one interval away.
                            next_move = Instant::now() + player.interval();
                        }
                    }
                }
                Event::Resize(w, h) => {
                    size = Size::new(usize::from(w), usize::from(h));
                    execute!(stdout, terminal::Clear(ClearType::All))?;
                    shown = None;
                }
                _ => {}
            }
        }
        let now = Instant::now();
        if player.playing() && now >= next_move {
            player.tick();
            next_move += player.interval();
            if next_move < now {
                next_move = now + player.interval();
            }
        }
    }
    drop(guard);
    Ok(())
}

/// Writes every frame of `player` as plain text (no escape codes): frame `i` is its status
/// line (`move i/n · …`) followed by the boxed board, frames separated by one empty line.
/// Waits `delay` between frames when given. Leaves the player at its last frame.
///
/// # Errors
/// Those of `out` (a closed pipe shows up as [`io::ErrorKind::BrokenPipe`]).
pub fn write_plain(
    out: &mut impl Write,
    player: &mut Player,
    delay: Option<Duration>,
) -> io::Result<()> {
    player.seek(0);
    let view = View {
        heat: false,
        paused: false,
        fps: player.fps(),
        elapsed: None,
        color: false,
        keys: false,
    };
    loop {
        if player.index() > 0 {
            writeln!(out)?;
        }
        let screen = render(&player.frame(), &view, Size::UNBOUNDED).screen;
        out.write_all(screen.to_plain_text().as_bytes())?;
        out.flush()?;
        if !player.step_forward() {
            return Ok(());
        }
        if let Some(d) = delay {
            std::thread::sleep(d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;
    use crate::solve::{SolveOptions, solve};
    use crate::tui::style::Line;

    fn press(code: KeyCode, modifiers: KeyModifiers) -> Option<Key> {
        key_of(&KeyEvent::new(code, modifiers))
    }

    #[test]
    fn keys_map_to_playback_actions() {
        let none = KeyModifiers::NONE;
        assert_eq!(press(KeyCode::Char(' '), none), Some(Key::TogglePause));
        assert_eq!(press(KeyCode::Left, none), Some(Key::Back));
        assert_eq!(press(KeyCode::Right, none), Some(Key::Forward));
        assert_eq!(
            press(KeyCode::Char('+'), KeyModifiers::SHIFT),
            Some(Key::Faster)
        );
        assert_eq!(press(KeyCode::Char('='), none), Some(Key::Faster));
        assert_eq!(press(KeyCode::Char('-'), none), Some(Key::Slower));
        assert_eq!(press(KeyCode::Char('f'), none), Some(Key::ToggleHeat));
        assert_eq!(press(KeyCode::Char('q'), none), Some(Key::Quit));
        assert_eq!(press(KeyCode::Esc, none), Some(Key::Quit));
        assert_eq!(
            press(KeyCode::Char('c'), KeyModifiers::CONTROL),
            Some(Key::Quit)
        );
        assert_eq!(press(KeyCode::Char('f'), KeyModifiers::CONTROL), None);
        assert_eq!(press(KeyCode::Char('x'), none), None);
        let mut release = KeyEvent::new(KeyCode::Char('q'), none);
        release.kind = KeyEventKind::Release;
        assert_eq!(key_of(&release), None);
    }

    #[test]
    fn draw_positions_every_line_and_clears_the_rest() {
        let mut l = Line::new();
        l.push("ab", Style::fg(Color::Heat(3)).bold());
        let screen = Screen {
            lines: vec![l, Line::plain("0123456789")],
        };
        let mut buf = Vec::new();
        draw(&mut buf, &screen, Size::new(10, 5)).unwrap();
        let s = String::from_utf8(buf).unwrap();
        let (r, g, b) = heat_rgb(3);
        assert!(s.contains(&format!("38;2;{r};{g};{b}")), "{s:?}");
        assert!(s.contains("\x1b[1;1H") && s.contains("\x1b[2;1H"));
        // Line 1 is narrower than the screen and is cleared to its end; line 2 fills it and
        // is not; below the last line everything is cleared.
        assert_eq!(s.matches("\x1b[K").count(), 1);
        assert!(s.contains("\x1b[3;1H\x1b[J"));
    }

    #[test]
    fn plain_frames_cover_every_move_without_escapes() {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/walls-ring.txt")).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        let mut pl = Player::new(&p, &sol, 8.0).unwrap();
        let mut out = Vec::new();
        write_plain(&mut out, &mut pl, None).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(!text.contains('\x1b'));
        let frames: Vec<&str> = text.split("\n\n").collect();
        assert_eq!(frames.len(), sol.moves.len() + 1);
        for (i, f) in frames.iter().enumerate() {
            assert!(
                f.starts_with(&format!("move {i}/{}", sol.moves.len())),
                "{f}"
            );
        }
        assert!(pl.at_end());
        assert!(frames.last().unwrap().contains("solved"));
    }
}
