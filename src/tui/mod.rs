//! Terminal animation of puzzle solutions.
//!
//! - `render`: the **pure renderer** — a frame of a solution (board after `i` moves, the
//!   moves and their phases), view options (heat map, paused, speed, colours) and a terminal
//!   size in; styled [`Line`]s out. No terminal I/O, so it is unit-tested.
//! - [`player`]: playback state and what each key does (also pure).
//! - [`term`]: the crossterm side — a [`TerminalGuard`](term::TerminalGuard) and panic hook
//!   that always restore the terminal, drawing, the interactive event loop
//!   ([`run_interactive`](term::run_interactive)) and plain-text frames
//!   ([`write_plain`](term::write_plain)).
//! - [`cast`]: the same frames as an asciicast v2 recording ([`write_cast`](cast::write_cast)).
//!
//! The heat map shades each open cell by the moving tile's purpose field: the DHPF on the
//! non-wall cells with the tile's cell at potential 1 and its goal cell at 0, unit costs (the
//! tile "as if alone in the workspace"). Hotter shades mean higher potential; the tile follows
//! the flow from hot to cold.
//!
//! # Example
//!
//! ```
//! use sbp::tui::{Player, Size, View, render};
//! use sbp::{Puzzle, SolveOptions, solve};
//!
//! let p = Puzzle::parse("1 2 3\n4 . 6\n7 5 8\n", "p").unwrap();
//! let sol = solve(&p, &SolveOptions::default());
//! let player = Player::new(&p, &sol, 8.0).unwrap();
//! let view = View { color: false, ..View::default() };
//! let shown = render(&player.frame(), &view, Size { width: 80, height: 24 });
//! assert!(shown.screen.to_plain_text().starts_with("move 0/2"));
//! ```

pub mod cast;
pub mod player;
pub(crate) mod render;
pub(crate) mod style;
pub mod term;

pub use player::{Control, Key, Player, TuiError};
pub use render::{Frame, FrameGeometry, Layout, Rendered, Size, View, render};
pub use style::{Color, Line, Screen, Span, Style};
