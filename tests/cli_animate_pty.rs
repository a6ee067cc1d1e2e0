//! `sbp solve --animate` in a pseudo-terminal made by the test itself (no tmux or other
//! programs needed): frames appear, `q` and Ctrl-C end it, and afterwards the terminal is off
//! the alternate screen, the cursor shown, and echo and line editing back on.

use std::io::{Read, Write};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use nix::pty::{OpenptyResult, Winsize, openpty};
use nix::sys::termios::{LocalFlags, tcgetattr};

/// Hang guard for a frame to appear: generous, so that a loaded machine cannot trip it.
const TIMEOUT: Duration = Duration::from_secs(60);

/// A child running in a fresh pseudo-terminal, with everything it writes collected.
struct Pty {
    terminal: OpenptyResult,
    child: Child,
    output: Arc<Mutex<Vec<u8>>>,
}

impl Pty {
    fn spawn(args: &[&str]) -> Pty {
        let size = Winsize {
            ws_row: 30,
            ws_col: 100,
            ws_xpixel: 0,
            ws_ypixel: 0,
        };
        let pty = openpty(Some(&size), None).expect("openpty");
        let io = || Stdio::from(pty.slave.try_clone().expect("dup slave"));
        let child = Command::new(env!("CARGO_BIN_EXE_sbp"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdin(io())
            .stdout(io())
            .stderr(io())
            .spawn()
            .expect("spawn sbp");
        let output = Arc::new(Mutex::new(Vec::new()));
        let sink = output.clone();
        let mut master = std::fs::File::from(pty.master.try_clone().expect("dup master"));
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n) = master.read(&mut buf) {
                if n == 0 {
                    break;
                }
                sink.lock().unwrap().extend_from_slice(&buf[..n]);
            }
        });
        Pty {
            terminal: pty,
            child,
            output,
        }
    }

    fn text(&self) -> String {
        String::from_utf8_lossy(&self.output.lock().unwrap()).into_owned()
    }

    fn wait_for(&self, what: &str) {
        let start = Instant::now();
        while !self.text().contains(what) {
            assert!(
                start.elapsed() < TIMEOUT,
                "no {what:?} in the output:\n{}",
                self.text()
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn type_keys(&self, bytes: &[u8]) {
        let mut master = std::fs::File::from(self.terminal.master.try_clone().unwrap());
        master.write_all(bytes).unwrap();
    }

    fn wait_exit(&mut self) -> i32 {
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code().expect("exited normally");
            }
            assert!(
                start.elapsed() < TIMEOUT,
                "sbp did not exit:\n{}",
                self.text()
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Checks that the terminal is as it was: the last alternate-screen switch leaves it, the
    /// cursor was shown again, and the line discipline echoes and edits lines.
    fn assert_restored(&self) {
        let out = self.text();
        let enter = out
            .find("\x1b[?1049h")
            .expect("entered the alternate screen");
        let leave = out.rfind("\x1b[?1049l").expect("left the alternate screen");
        assert!(leave > enter);
        assert!(
            out.rfind("\x1b[?25h").expect("cursor shown")
                > out.find("\x1b[?25l").expect("cursor hidden")
        );
        let modes = tcgetattr(&self.terminal.slave).unwrap();
        assert!(
            modes.local_flags.contains(LocalFlags::ECHO),
            "echo is back on"
        );
        assert!(
            modes.local_flags.contains(LocalFlags::ICANON),
            "line editing is back on"
        );
        assert!(
            modes.local_flags.contains(LocalFlags::ISIG),
            "signals are back on"
        );
    }
}

impl Drop for Pty {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn frames_appear_and_q_restores_the_terminal() {
    let mut t = Pty::spawn(&["solve", "puzzles/8-1blank.txt", "--animate", "--fps", "5"]);
    t.wait_for("move 1/");
    t.wait_for("planner auto");
    let during = tcgetattr(&t.terminal.slave).unwrap();
    assert!(
        !during.local_flags.contains(LocalFlags::ECHO),
        "raw mode while animating"
    );
    t.type_keys(b"q");
    assert_eq!(t.wait_exit(), 0);
    t.assert_restored();
    // The usual result follows on the main screen.
    let out = t.text();
    let leave = out.rfind("\x1b[?1049l").unwrap();
    assert!(out[leave..].contains("solved: "), "{}", &out[leave..]);
}

#[test]
fn ctrl_c_restores_the_terminal() {
    let mut t = Pty::spawn(&["solve", "puzzles/15-2blank.txt", "--animate", "--fps", "2"]);
    t.wait_for("move ");
    t.type_keys(b"\x03");
    assert_eq!(t.wait_exit(), 0);
    t.assert_restored();
}
