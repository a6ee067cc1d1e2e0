//! `sbp solve --animate` end to end: the real binary in a tmux pane (frames appear, keys work,
//! resizes redraw, `q`/Esc/Ctrl-C and a panic all leave the terminal on the main screen with
//! echo on), and `--plain` / no-terminal behaviour through pipes.
//!
//! These tests need tmux and script(1); where one is missing they say so on stderr and skip,
//! except under CI (`CI` set), where a missing tool fails them (`.ci/run` installs both).
//! `cli_animate_pty.rs` makes its own pseudo-terminal and covers frames, `q`, Ctrl-C and the
//! restored terminal without any outside program, so nothing essential depends on them.

use crate::common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

const SBP: &str = env!("CARGO_BIN_EXE_sbp");
/// Hang guard for a frame to appear: generous, so that a loaded machine cannot trip it.
const TIMEOUT: Duration = Duration::from_secs(60);

/// True when `program` is installed; under CI a missing one fails the test (see
/// [`common::tool`]), elsewhere the test says so and skips.
fn installed(program: &str, test: &str) -> bool {
    common::tool(program, test)
}

fn sbp(args: &[&str]) -> Output {
    Command::new(SBP)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .output()
        .expect("run sbp")
}

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("animate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A tmux server of its own (private socket, no config) with one detached session of a fixed
/// size. Dropping it kills the server, also when the test fails.
struct Tmux {
    socket: String,
    /// The server's socket file, which `kill-server` leaves behind.
    socket_path: Option<PathBuf>,
}

static SESSIONS: AtomicUsize = AtomicUsize::new(0);

impl Tmux {
    /// Starts `script` (run by `sh -c`) in a `width`×`height` pane.
    fn start(name: &str, width: u16, height: u16, script: &str) -> Tmux {
        let socket = format!(
            "sbp-{name}-{}-{}",
            std::process::id(),
            SESSIONS.fetch_add(1, Ordering::SeqCst)
        );
        let mut t = Tmux {
            socket,
            socket_path: None,
        };
        let out = t.command(&[
            "new-session",
            "-d",
            "-s",
            "t",
            "-x",
            &width.to_string(),
            "-y",
            &height.to_string(),
            script,
        ]);
        assert!(
            out.status.success(),
            "tmux new-session failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let path = t.var("socket_path");
        t.socket_path = (!path.is_empty()).then(|| PathBuf::from(path));
        t
    }

    fn command(&self, args: &[&str]) -> Output {
        Command::new("tmux")
            .args(["-L", &self.socket, "-f", "/dev/null"])
            .args(args)
            .env("TERM", "xterm-256color")
            .env_remove("TMUX")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdin(Stdio::null())
            .output()
            .unwrap_or_else(|e| {
                panic!("cannot run tmux ({e}): these tests need tmux installed (it is in CI)")
            })
    }

    /// The pane's visible text.
    fn capture(&self) -> String {
        let out = self.command(&["capture-pane", "-p", "-J", "-t", "t"]);
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// A tmux format variable of the pane, e.g. `alternate_on`.
    fn var(&self, name: &str) -> String {
        let out = self.command(&["display-message", "-p", "-t", "t", &format!("#{{{name}}}")]);
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// Polls the pane until `pred` holds; panics with the last capture after [`TIMEOUT`].
    fn wait_for(&self, what: &str, pred: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let pane = self.capture();
            if pred(&pane) {
                return pane;
            }
            assert!(
                start.elapsed() <= TIMEOUT,
                "timed out waiting for {what}; the pane shows:\n{pane}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn wait_for_text(&self, text: &str) -> String {
        self.wait_for(&format!("{text:?}"), |p| p.contains(text))
    }

    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "t"];
        args.extend_from_slice(keys);
        assert!(self.command(&args).status.success(), "send-keys {keys:?}");
    }

    fn literal(&self, text: &str) {
        assert!(
            self.command(&["send-keys", "-t", "t", "-l", text])
                .status
                .success()
        );
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.command(&["kill-server"]);
        if let Some(path) = &self.socket_path {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// A shell script: runs `sbp args`, records its exit code and the terminal settings after it,
/// then reads one line from the terminal (typed by the test) and prints it.
fn script(dir: &Path, env: &str, args: &str) -> String {
    let d = dir.display();
    format!(
        "{env} '{SBP}' {args}; echo $? > '{d}/rc'; stty -a > '{d}/stty'; echo READY; \
         read line; echo \"got=$line\"; sleep 60"
    )
}

fn read_when_present(path: &Path) -> String {
    let start = Instant::now();
    loop {
        if let Ok(s) = std::fs::read_to_string(path)
            && s.ends_with('\n')
        {
            return s;
        }
        assert!(
            start.elapsed() < TIMEOUT,
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Checks that the program is gone and the terminal is back: exit code as expected, main
/// screen, cursor visible, canonical mode with echo (by `stty -a` and by typing a line).
fn assert_restored(t: &Tmux, dir: &Path, rc: &str) -> String {
    let pane = t.wait_for_text("READY");
    assert_eq!(read_when_present(&dir.join("rc")).trim(), rc, "{pane}");
    assert_eq!(t.var("alternate_on"), "0", "still on the alternate screen");
    assert_eq!(t.var("cursor_flag"), "1", "cursor still hidden");
    let stty = read_when_present(&dir.join("stty"));
    let flags: Vec<&str> = stty.split([' ', ';', '\n']).collect();
    for flag in ["echo", "icanon", "isig", "icrnl", "opost"] {
        assert!(
            flags.contains(&flag),
            "{flag} is off after the animation:\n{stty}"
        );
    }
    // Nothing of the animation is left on the screen.
    for residue in ["q quit", "┌", "home "] {
        assert!(
            !pane.contains(residue),
            "{residue:?} left on screen:\n{pane}"
        );
    }
    // Typed text shows up (the tty echoes; `read` does not) and a line is read.
    t.literal("typed-by-the-test");
    t.wait_for_text("typed-by-the-test");
    t.keys(&["Enter"]);
    t.wait_for_text("got=typed-by-the-test");
    pane
}

/// The number `i` in the status line `move i/n`.
fn move_index(pane: &str) -> Option<usize> {
    let line = pane.lines().find(|l| l.starts_with("move "))?;
    line["move ".len()..].split('/').next()?.parse().ok()
}

#[test]
fn animation_shows_frames_obeys_keys_and_q_restores_the_terminal() {
    if !installed(
        "tmux",
        "animation_shows_frames_obeys_keys_and_q_restores_the_terminal",
    ) {
        return;
    }
    let dir = scratch("q");
    let t = Tmux::start(
        "q",
        80,
        24,
        &script(
            &dir,
            "",
            // The hybrid's 38 moves: long enough at 4 fps for the keys below.
            "solve puzzles/8-1blank.txt --planner hybrid --animate --fps 4",
        ),
    );
    let pane = t.wait_for("the first frames", |p| {
        move_index(p).is_some_and(|i| i >= 1) && p.contains("q quit")
    });
    assert!(pane.contains("/38 · "), "{pane}");
    assert!(pane.contains("planner hybrid"), "{pane}");
    assert!(pane.contains("┌───┬───┬───┐"), "{pane}");
    assert_eq!(t.var("alternate_on"), "1");
    assert_eq!(t.var("cursor_flag"), "0");

    // Space pauses; → and ← step; f shows the heat map; + speeds up.
    t.keys(&["Space"]);
    let pane = t.wait_for_text("paused");
    let i = move_index(&pane).unwrap();
    t.keys(&["Right"]);
    t.wait_for("a step forward", |p| move_index(p) == Some(i + 1));
    t.keys(&["Left", "Left"]);
    let back = i.saturating_sub(1);
    t.wait_for("two steps back", |p| move_index(p) == Some(back));
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(move_index(&t.capture()), Some(back), "paused but moving");
    t.keys(&["f"]);
    t.wait_for_text("purpose field");
    t.keys(&["Space", "+"]);
    t.wait_for_text("6 fps");

    // A resize redraws: too small, compact, then full again.
    t.command(&["resize-window", "-t", "t", "-x", "20", "-y", "6"]);
    t.wait_for_text("terminal too small");
    t.command(&["resize-window", "-t", "t", "-x", "40", "-y", "8"]);
    t.wait_for("the compact board", |p| p.contains("┌───────┐"));
    t.command(&["resize-window", "-t", "t", "-x", "80", "-y", "24"]);
    t.wait_for_text("┌───┬───┬───┐");

    t.keys(&["q"]);
    let pane = assert_restored(&t, &dir, "0");
    // The usual result is printed on the main screen afterwards.
    assert!(pane.contains("solved: 38 moves"), "{pane}");
}

#[test]
fn escape_quits_and_restores_the_terminal() {
    if !installed("tmux", "escape_quits_and_restores_the_terminal") {
        return;
    }
    let dir = scratch("esc");
    let t = Tmux::start(
        "esc",
        80,
        24,
        &script(&dir, "", "solve puzzles/walls-ring.txt --animate --fps 50"),
    );
    // Two moves at 50 fps: the animation reaches its end and waits there.
    t.wait_for_text("move 2/2");
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(t.var("alternate_on"), "1", "left before q");
    t.keys(&["Escape"]);
    assert_restored(&t, &dir, "0");
}

#[test]
fn ctrl_c_quits_and_restores_the_terminal() {
    if !installed("tmux", "ctrl_c_quits_and_restores_the_terminal") {
        return;
    }
    let dir = scratch("ctrlc");
    let t = Tmux::start(
        "ctrlc",
        80,
        24,
        &script(&dir, "", "solve puzzles/8-1blank.txt --animate --fps 2"),
    );
    // Any frame (raw mode is on once one is drawn; a Ctrl-C before would be a SIGINT).
    t.wait_for_text("q quit");
    t.keys(&["C-c"]);
    assert_restored(&t, &dir, "0");
}

#[test]
fn a_panic_restores_the_terminal_and_still_reports() {
    if !installed("tmux", "a_panic_restores_the_terminal_and_still_reports") {
        return;
    }
    if !cfg!(debug_assertions) {
        eprintln!("the panic injection exists in debug builds only; nothing to test here");
        return;
    }
    let dir = scratch("panic");
    let t = Tmux::start(
        "panic",
        100,
        30,
        &script(
            &dir,
            "RUST_BACKTRACE=0 SBP_DEBUG_PANIC_IN_ANIMATION=1",
            "solve puzzles/8-1blank.txt --animate",
        ),
    );
    let pane = assert_restored(&t, &dir, "101");
    assert!(pane.contains("panicked"), "{pane}");
    assert!(pane.contains("SBP_DEBUG_PANIC_IN_ANIMATION"), "{pane}");
}

#[test]
fn animate_without_a_terminal_says_so_and_exits_2() {
    let out = sbp(&["solve", "puzzles/8-1blank.txt", "--animate"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--animate needs a terminal"), "{err}");
    assert!(err.contains("--plain"), "{err}");
    // Bad speeds are bad usage too.
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--animate",
        "--plain",
        "--fps",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--fps"));
    // --plain and --fps only make sense with --animate.
    assert_eq!(
        sbp(&["solve", "puzzles/8-1blank.txt", "--plain"])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn plain_frames_when_piped_one_per_move_without_delay() {
    let started = Instant::now();
    // The default planner proves the optimum, 22 moves. At 0.1 fps they would take 220 s on a
    // terminal; piped there is no delay. The bound is a generous hang guard, far below the
    // paced time and far above any load.
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--animate",
        "--plain",
        "--fps",
        "0.1",
    ]);
    assert!(started.elapsed() < Duration::from_secs(120));
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains('\x1b'), "escape codes in plain output");
    let blocks: Vec<&str> = text.split("\n\n").collect();
    // 23 frames (0..=22 moves) and the usual result.
    assert_eq!(blocks.len(), 24, "{text}");
    for (i, frame) in blocks[..23].iter().enumerate() {
        let lines: Vec<&str> = frame.lines().collect();
        assert!(lines[0].starts_with(&format!("move {i}/22 · ")), "{frame}");
        assert!(lines[0].contains("planner auto"), "{frame}");
        assert_eq!(lines.len(), 8, "{frame}");
        assert_eq!(lines[1], "┌───┬───┬───┐");
        assert_eq!(lines[7], "└───┴───┴───┘");
    }
    assert!(blocks[0].contains("│ 4 │ 5 │ 7 │"));
    assert!(blocks[22].contains("· solved · home 8/8"));
    assert!(blocks[22].contains("│ 1 │ 2 │ 3 │"));
    assert!(blocks[23].contains("solved: 22 moves"), "{}", blocks[23]);
}

#[test]
fn plain_frames_to_a_closed_pipe_end_quietly() {
    let mut child = Command::new(SBP)
        .args([
            "solve",
            "puzzles/99-2blank-10x10.txt",
            "--animate",
            "--plain",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 64];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // The read end is dropped: the next writes fail with a broken pipe.
    let out = child.wait_with_output().unwrap();
    assert!(String::from_utf8_lossy(&first).starts_with("move 0/"));
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn unsolvable_prints_the_verdict_without_the_alternate_screen() {
    if !installed(
        "script",
        "unsolvable_prints_the_verdict_without_the_alternate_screen",
    ) {
        return;
    }
    let dir = scratch("unsolvable");
    let log = dir.join("typescript");
    let cmd = format!("'{SBP}' solve puzzles/15-unsolvable.txt --animate");
    let out = Command::new("script")
        .args(["-q", "-e", "-c", &cmd])
        .arg(&log)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .output()
        .expect("script(1) from util-linux");
    assert_eq!(out.status.code(), Some(3));
    let seen = std::fs::read_to_string(&log).unwrap();
    assert!(seen.contains("unsolvable: one blank"), "{seen}");
    assert!(
        !seen.contains("\x1b[?1049h"),
        "entered the alternate screen: {seen:?}"
    );
    // Piped, with --plain: the same verdict and code.
    let out = sbp(&["solve", "puzzles/15-unsolvable.txt", "--animate", "--plain"]);
    assert_eq!(out.status.code(), Some(3));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("unsolvable:") && !text.contains("move 0/"),
        "{text}"
    );
}

#[test]
fn plain_frames_on_a_terminal_are_paced_and_escape_free() {
    if !installed(
        "script",
        "plain_frames_on_a_terminal_are_paced_and_escape_free",
    ) {
        return;
    }
    let dir = scratch("plain-tty");
    let log = dir.join("typescript");
    // The hybrid planner answers in about a millisecond, so the elapsed time below is the
    // pacing; auto's search could hide missing pauses.
    let cmd =
        format!("'{SBP}' solve puzzles/8-1blank.txt --planner hybrid --animate --plain --fps 100");
    let started = Instant::now();
    let out = Command::new("script")
        .args(["-q", "-e", "-c", &cmd])
        .arg(&log)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .output()
        .expect("script(1) from util-linux");
    // 38 pauses of 10 ms between the 39 frames.
    assert!(started.elapsed() >= Duration::from_millis(380));
    assert_eq!(out.status.code(), Some(0));
    let seen = std::fs::read_to_string(&log).unwrap();
    assert!(
        !seen.contains('\x1b'),
        "escape codes on the terminal: {seen:?}"
    );
    assert!(seen.contains("move 0/38 · start"), "{seen}");
    assert!(seen.contains("move 38/38 · "), "{seen}");
    assert!(seen.contains("solved: 38 moves"), "{seen}");
}
