//! PNG and GIF pictures, decoded and checked from their pixels: a solution GIF starts on the
//! start board and ends with every tile home, a plan GIF has every agent on its start and
//! then on its goal, the frame cap holds with both ends kept, charts and field images carry
//! their text with only the embedded font, and bad names and paths fail with exit code 2.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{ok, temp_path};
use sbp::draw::board::{AWAY, FLOOR_FILL, HOME};
use sbp::draw::movie::{GifOptions, agent_rgb, decode_gif, layout};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use sbp::puzzle::{Board, Cell, Puzzle};

const MAP: &str = "data/maps/random-32-32-10.map";
const SCEN: &str = "data/maps/scen/random-32-32-10-random-1.scen";

/// `sbp` with the system fonts switched off: what a machine without fonts gets.
fn sbp(args: &[&str]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_sbp"))
        .args(args)
        .env("SBP_NO_SYSTEM_FONTS", "1")
        .output()
        .expect("sbp runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn fresh(name: &str) -> PathBuf {
    let p = temp_path(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn rgb(hex: &str) -> [u8; 3] {
    let v = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap();
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// An RGB PNG: width, height, pixels.
fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// What a tile's fill shows on `board`: home (green), away (amber), the floor, or a wall.
fn expected(puzzle: &Puzzle, board: &Board, cell: usize) -> [u8; 3] {
    match board.cell(cell) {
        Cell::Blank => rgb(FLOOR_FILL),
        Cell::Wall => rgb(sbp_wall()),
        c if puzzle.goal.cell(cell) == c => rgb(HOME),
        Cell::Tile(_) => rgb(AWAY),
    }
}

fn sbp_wall() -> &'static str {
    "#3a3a3a"
}

/// Checks a puzzle GIF: at most `cap` frames, the first the start board and the last the goal
/// board, read at a point of each cell inside the tile's fill and off its label.
fn check_puzzle_gif(path: &Path, puzzle: &Puzzle, cap: usize) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let g = decode_gif(&bytes).unwrap();
    assert!(
        g.frames.len() >= 2 && g.frames.len() <= cap,
        "{}",
        g.frames.len()
    );
    let l = layout(puzzle.rows(), puzzle.cols(), &GifOptions::default()).unwrap();
    assert_eq!((g.width, g.height), (l.width, l.height));
    let last = g.frames.len() - 1;
    for cell in 0..puzzle.rows() * puzzle.cols() {
        let (cx, cy) = l.centre(cell);
        let (x, y) = (cx - l.cell / 2 + l.cell / 5, cy - l.cell / 2 + l.cell / 5);
        assert_eq!(
            g.pixel(0, x, y),
            expected(puzzle, &puzzle.start, cell),
            "start, cell {cell}"
        );
        assert_eq!(
            g.pixel(last, x, y),
            expected(puzzle, &puzzle.goal, cell),
            "end, cell {cell}"
        );
    }
    // The caption is drawn: dark pixels in the band above the board.
    let dark = (0..l.width)
        .flat_map(|x| (0..l.top).map(move |y| (x, y)))
        .filter(|&(x, y)| g.pixel(last, x, y).iter().all(|&c| c < 128))
        .count();
    assert!(dark > 30, "{dark} dark caption pixels");
    g.frames.len()
}

#[test]
fn solution_gif_starts_on_the_start_and_ends_with_every_tile_home() {
    let file = "puzzles/15-1blank.txt";
    let puzzle = Puzzle::read_file(Path::new(file)).unwrap();
    let gif = fresh("raster-15.gif");
    let out = sbp(&["solve", file, "--gif", s(&gif), "--max-frames", "12"]);
    ok(&out);
    let frames = check_puzzle_gif(&gif, &puzzle, 12);
    // The 15-puzzle's solution is longer than 11 moves: sampled, capped, both ends kept.
    assert_eq!(frames, 12);
    assert!(
        stderr(&out).contains("GIF of 12 frames (sampled from"),
        "{}",
        stderr(&out)
    );
    // A walled board (572 moves by default: sampled to the default cap of 300).
    let file = "puzzles/walls-5x5.txt";
    let walled = Puzzle::read_file(Path::new(file)).unwrap();
    let out = sbp(&["solve", file, "--gif", s(&gif), "--format", "json"]);
    let moves = serde_json::from_slice::<serde_json::Value>(&ok(&out).stdout).unwrap()["moves"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(check_puzzle_gif(&gif, &walled, 300), (moves + 1).min(300));
    // Every move shown when they fit.
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--gif",
        s(&gif),
        "--format",
        "json",
    ]);
    let moves = serde_json::from_slice::<serde_json::Value>(&ok(&out).stdout).unwrap()["moves"]
        .as_array()
        .unwrap()
        .len();
    let eight = Puzzle::read_file(Path::new("puzzles/8-1blank.txt")).unwrap();
    assert_eq!(check_puzzle_gif(&gif, &eight, 300), moves + 1);
}

#[test]
fn a_moves_file_makes_the_same_gif_through_solve_and_view() {
    let file = "puzzles/8-1blank.txt";
    let puzzle = Puzzle::read_file(Path::new(file)).unwrap();
    let (moves, a, b) = (
        fresh("raster-8.moves"),
        fresh("raster-8a.gif"),
        fresh("raster-8b.gif"),
    );
    ok(&sbp(&[
        "solve",
        file,
        "--out-moves",
        s(&moves),
        "--gif",
        s(&a),
    ]));
    let out = sbp(&["view", file, "--moves", s(&moves), "--gif", s(&b)]);
    assert!(String::from_utf8_lossy(&ok(&out).stdout).contains("GIF of"));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    check_puzzle_gif(&b, &puzzle, 300);
}

#[test]
fn plan_gif_has_every_agent_on_its_start_then_on_its_goal() {
    let map = read_map_file(Path::new(MAP)).unwrap();
    let agents = read_scen_file(Path::new(SCEN))
        .unwrap()
        .agents(&map, 40)
        .unwrap();
    let (gif, plan, viewed) = (
        fresh("raster-mapf.gif"),
        fresh("raster-mapf.plan"),
        fresh("raster-mapf-view.gif"),
    );
    ok(&sbp(&[
        "mapf",
        MAP,
        "--scen",
        SCEN,
        "--agents",
        "40",
        "--refine",
        "none",
        "--gif",
        s(&gif),
        "--max-frames",
        "6",
        "--out",
        s(&plan),
    ]));
    ok(&sbp(&[
        "view",
        MAP,
        "--plan",
        s(&plan),
        "--gif",
        s(&viewed),
    ]));
    let l = layout(map.rows(), map.cols(), &GifOptions::default()).unwrap();
    for (path, cap) in [(&gif, 6), (&viewed, 300)] {
        let g = decode_gif(&std::fs::read(path).unwrap()).unwrap();
        assert!(
            g.frames.len() >= 2 && g.frames.len() <= cap,
            "{}",
            g.frames.len()
        );
        let last = g.frames.len() - 1;
        for i in 0..40 {
            let (x, y) = l.centre(agents.starts[i]);
            assert_eq!(g.pixel(0, x, y), agent_rgb(i), "agent {i} at its start");
            let (x, y) = l.centre(agents.goals[i]);
            assert_eq!(g.pixel(last, x, y), agent_rgb(i), "agent {i} on its goal");
        }
    }
}

#[test]
fn solution_png_shows_the_start_and_the_end_side_by_side() {
    let file = "puzzles/15-1blank.txt";
    let puzzle = Puzzle::read_file(Path::new(file)).unwrap();
    let png = fresh("raster-15.png");
    ok(&sbp(&["solve", file, "--png", s(&png)]));
    let (w, _, px) = read_png(&png);
    let count = |half: usize, colour: [u8; 3]| {
        px.chunks(3)
            .enumerate()
            .filter(|(i, p)| (i % w as usize >= w as usize / 2) == (half == 1) && **p == colour)
            .count()
    };
    let away_at_start = (0..16)
        .filter(|&c| matches!(puzzle.start.cell(c), Cell::Tile(_)))
        .filter(|&c| puzzle.start.cell(c) != puzzle.goal.cell(c))
        .count();
    assert!(away_at_start > 0);
    // The end: every tile home, none away.
    assert_eq!(count(1, rgb(AWAY)), 0);
    let home_end = count(1, rgb(HOME));
    assert!(home_end > 0);
    // The start: as much amber per tile away as green per tile at the end.
    let per_tile_end = home_end as f64 / 15.0;
    let per_tile_start = count(0, rgb(AWAY)) as f64 / away_at_start as f64;
    assert!(
        (per_tile_start / per_tile_end - 1.0).abs() < 0.15,
        "{per_tile_start} vs {per_tile_end}"
    );
}

/// Dark pixels in the top `band` rows.
fn dark_in_top(path: &Path, band: f64) -> usize {
    let (w, h, px) = read_png(path);
    let rows = (f64::from(h) * band) as usize;
    px.chunks(3)
        .take(rows * w as usize)
        .filter(|p| p.iter().all(|&c| c < 100))
        .count()
}

#[test]
fn chart_and_field_pngs_carry_their_text_with_the_embedded_font_alone() {
    let (svg, png) = (fresh("raster-rate.svg"), fresh("raster-rate.png"));
    ok(&sbp(&[
        "batch",
        "--size",
        "3x3",
        "--count",
        "3",
        "--plot",
        s(&png),
        "--plot-moves",
        s(&svg),
    ]));
    assert!(dark_in_top(&png, 0.1) > 100, "no title text");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let (svg, png) = (fresh("raster-field.svg"), fresh("raster-field.png"));
    ok(&sbp(&[
        "graph",
        "field",
        "--grid",
        "6x6",
        "--source",
        "0,0",
        "--target",
        "5,5",
        "--svg",
        s(&svg),
        "--png",
        s(&png),
    ]));
    let doc = std::fs::read_to_string(&svg).unwrap();
    let width: f64 = doc
        .split("width=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap()
        .parse()
        .unwrap();
    let (w, _, _) = read_png(&png);
    assert_eq!(f64::from(w), (2.0 * width).ceil());
    assert!(dark_in_top(&png, 0.1) > 100, "no title text");
    let tile = fresh("raster-tile.png");
    ok(&sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--field",
        "1",
        "--png",
        s(&tile),
    ]));
    assert!(dark_in_top(&tile, 0.15) > 100, "no title text");
}

/// Commands that must fail with exit 2, and what their message names.
const BAD: &[(&[&str], &str)] = &[
    (
        &[
            "solve",
            "puzzles/8-1blank.txt",
            "--png",
            "/no/such/dir/x.png",
        ],
        "/no/such/dir",
    ),
    (
        &[
            "solve",
            "puzzles/8-1blank.txt",
            "--gif",
            "/no/such/dir/x.gif",
        ],
        "/no/such/dir",
    ),
    (
        &["solve", "puzzles/8-1blank.txt", "--svg", "x.png"],
        "--png",
    ),
    (&["solve", "puzzles/8-1blank.txt", "--png", "x.svg"], ".png"),
    (&["solve", "puzzles/8-1blank.txt", "--gif", "x.png"], ".gif"),
    (
        &[
            "solve",
            "puzzles/8-1blank.txt",
            "--gif",
            "x.gif",
            "--max-frames",
            "1",
        ],
        "max-frames",
    ),
    (
        &[
            "solve",
            "puzzles/99-2blank-10x10.txt",
            "--gif",
            "x.gif",
            "--cell-px",
            "512",
        ],
        "4096",
    ),
    (
        &["batch", "--size", "2x2", "--count", "1", "--plot", "x.jpg"],
        "SVG and PNG",
    ),
    (
        &[
            "batch",
            "--size",
            "2x2",
            "--count",
            "1",
            "--plot",
            "/no/such/dir/x.png",
        ],
        "/no/such/dir",
    ),
    (
        &[
            "mapf",
            MAP,
            "--scen",
            SCEN,
            "--agents",
            "4",
            "--refine",
            "none",
            "--gif",
            "/no/such/dir/x.gif",
        ],
        "/no/such/dir",
    ),
];

#[test]
fn bad_names_and_paths_fail_with_exit_2_and_leave_nothing() {
    for (args, needle) in BAD {
        let out = sbp(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
    }
    for name in ["x.png", "x.svg", "x.gif", "x.jpg"] {
        assert!(!Path::new(name).exists(), "{name} written");
    }
}
