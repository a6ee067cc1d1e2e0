//! `sbp view` pages opened in headless Chromium: the page runs to its first and last frame,
//! the screenshots are decoded, and every tile or agent is checked at its start cell at step
//! 0 and at its goal cell at the end, by colour at the cell (the colours are derived from the
//! ids by the formulas below, the same as the player's). No script errors: the page turns its
//! title into `sbp-error: ...` on any error or `console.error`, read back with `--dump-dom`.
//!
//! Chromium: `/usr/bin/chromium` or `$SBP_CHROMIUM`. Missing, the browser tests are skipped
//! outside CI and fail in CI (`CI` set).

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{ok, sbp};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use sbp::puzzle::{Cell, Puzzle};

/// A scratch path in Cargo's temporary directory, unique to this test process: the directory
/// is shared by every checkout that builds into the same target directory, and another run of
/// these tests must not overwrite a page while Chromium opens it.
fn temp_path(name: &str) -> PathBuf {
    common::temp_path(&format!("{}-{name}", std::process::id()))
}

/// [`temp_path`] holding `contents`.
fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = temp_path(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn fresh(name: &str) -> PathBuf {
    let p = temp_path(name);
    let _ = std::fs::remove_file(&p);
    p
}

/// The browser, or `None` (skip) outside CI; in CI a missing browser fails the test.
fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("SBP_CHROMIUM")
        .map_or_else(|| PathBuf::from("/usr/bin/chromium"), PathBuf::from);
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI is set but there is no Chromium at {} (.ci/run installs it)",
        path.display()
    );
    eprintln!(
        "skipped: no Chromium at {} (set SBP_CHROMIUM)",
        path.display()
    );
    None
}

/// Runs Chromium headless on `page#hash` with `extra` arguments; kills it after 120 s.
fn run_chromium(browser: &Path, page: &Path, hash: &str, extra: &[String]) -> Output {
    let profile = temp_path(&format!(
        "chromium-profile-{}",
        page.file_stem().unwrap().to_string_lossy()
    ));
    let url = format!(
        "file://{}#{hash}",
        std::fs::canonicalize(page).unwrap().display()
    );
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--virtual-time-budget=20000",
            &format!("--user-data-dir={}", profile.display()),
        ])
        .args(extra)
        .arg(&url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    let deadline = Instant::now() + Duration::from_secs(120);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("chromium did not finish with {url} in 120 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let _ = std::fs::remove_dir_all(&profile);
    out
}

/// An RGB screenshot.
struct Shot {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Shot {
    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) is off the screenshot"
        );
        let o = (y * self.width + x) * 3;
        [self.rgb[o], self.rgb[o + 1], self.rgb[o + 2]]
    }
}

fn decode_png(path: &Path) -> Shot {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut decoder = png::Decoder::new(file);
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("unexpected PNG colour type {other:?}"),
    };
    let (width, height) = (info.width as usize, info.height as usize);
    let mut rgb = Vec::with_capacity(width * height * 3);
    for px in buf[..width * height * channels].chunks(channels) {
        rgb.extend_from_slice(&px[..3]);
    }
    Shot { width, height, rgb }
}

/// Screenshot of `page` at `hash` (the player hides its controls with `shot`).
fn screenshot(browser: &Path, page: &Path, hash: &str, w: usize, h: usize) -> Shot {
    let png = fresh(&format!(
        "{}-{}.png",
        page.file_stem().unwrap().to_string_lossy(),
        hash.replace(['&', '='], "_")
    ));
    let out = run_chromium(
        browser,
        page,
        hash,
        &[
            format!("--screenshot={}", png.display()),
            format!("--window-size={w},{h}"),
        ],
    );
    assert!(
        png.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    decode_png(&png)
}

/// The page's title after it ran to `hash`: `sbp-ok ...`, or the first error.
fn title(browser: &Path, page: &Path, hash: &str) -> String {
    let out = run_chromium(
        browser,
        page,
        hash,
        &[
            "--dump-dom".into(),
            "--enable-logging=stderr".into(),
            "--v=0".into(),
        ],
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("Uncaught"),
        "script error in the console:\n{stderr}"
    );
    let start = dom.find("<title>").expect("a title") + "<title>".len();
    let end = start + dom[start..].find("</title>").unwrap();
    dom[start..end].to_string()
}

// The player's colours (src/view/player.js).
const WALL: [u8; 3] = [40, 40, 48];
const FREE: [u8; 3] = [238, 238, 232];

fn agent_rgb(id: usize) -> [u8; 3] {
    let mut h = (id as u32 + 1).wrapping_mul(0x9E37_79B1);
    h ^= h >> 15;
    h = h.wrapping_mul(0x85EB_CA77);
    h ^= h >> 13;
    [
        (60 + (h & 0xff) % 180) as u8,
        (60 + ((h >> 8) & 0xff) % 180) as u8,
        (60 + ((h >> 16) & 0xff) % 180) as u8,
    ]
}

fn goal_rgb(cell: usize, rows: usize, cols: usize) -> [u8; 3] {
    let (r, c) = (cell / cols, cell % cols);
    [
        (70 + 150 * c / (cols - 1).max(1)) as u8,
        (80 + 120 * r / (rows - 1).max(1)) as u8,
        (210 - 110 * (r + c) / (rows + cols - 2).max(1)) as u8,
    ]
}

fn near(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= 3)
}

/// Pixel size of a cell in `shot` mode: the board fits the window, whole pixels, at (0, 0).
fn cell_px(w: usize, h: usize, rows: usize, cols: usize) -> usize {
    (w / cols).min(h / rows).max(1)
}

/// Checks every cell of a puzzle screenshot: which tile (by colour), blank or wall.
fn check_puzzle_shot(shot: &Shot, p: &Puzzle, at_end: bool, w: usize, h: usize) {
    let (rows, cols) = (p.rows(), p.cols());
    let s = cell_px(w, h, rows, cols);
    let board = if at_end { &p.goal } else { &p.start };
    let mut wrong = Vec::new();
    for cell in 0..rows * cols {
        let expected = match board.cell(cell) {
            Cell::Wall => WALL,
            Cell::Blank => FREE,
            Cell::Tile(t) => goal_rgb(p.goal.position(t).unwrap(), rows, cols),
        };
        // A fifth of a cell in from the top-left corner: inside the tile, clear of the label.
        let (x, y) = ((cell % cols) * s + s / 5, (cell / cols) * s + s / 5);
        let got = shot.at(x, y);
        if !near(got, expected) {
            wrong.push(format!(
                "cell {cell}: {got:?}, expected {expected:?} ({:?})",
                board.cell(cell)
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} at {}:\n{}",
        if at_end { "last frame" } else { "first frame" },
        wrong.len(),
        wrong.join("\n")
    );
}

/// Checks a plan screenshot: agent `i` at `cells[i]` (its colour at the cell centre), and every
/// other cell free or wall.
fn check_plan_shot(
    shot: &Shot,
    walls: &[bool],
    rows: usize,
    cols: usize,
    cells: &[usize],
    w: usize,
    h: usize,
) {
    let s = cell_px(w, h, rows, cols);
    let mut expected: Vec<[u8; 3]> = walls
        .iter()
        .map(|&wall| if wall { WALL } else { FREE })
        .collect();
    for (i, &c) in cells.iter().enumerate() {
        expected[c] = agent_rgb(i);
    }
    let mut wrong = Vec::new();
    for (cell, &e) in expected.iter().enumerate() {
        let got = shot.at((cell % cols) * s + s / 2, (cell / cols) * s + s / 2);
        if !near(got, e) {
            wrong.push(format!(
                "cell ({}, {}): {got:?}, expected {e:?}",
                cell % cols,
                cell / cols
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} cells wrong:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// The hash that opens the page and plays it to its end through the animation loop (the
/// player's own clock, not a seek): the highest speed, within the virtual-time budget.
const PLAY_TO_END: &str = "shot&play&speed=1000000";

/// Asserts the page's title after `hash`: no error, at step `steps` (`at_end`) or 0, and all
/// `n` tiles or agents on their goals at the end.
fn assert_ok_title(browser: &Path, page: &Path, hash: &str, at_end: bool, steps: usize, n: usize) {
    let t = title(browser, page, hash);
    let at = if at_end { steps } else { 0 };
    let goal = if at == steps {
        format!("{n}/{n}")
    } else {
        String::new()
    };
    assert!(t.starts_with("sbp-ok"), "page title: {t}");
    assert!(t.contains(&format!("step={at}/{steps}")), "page title: {t}");
    assert!(t.contains(&format!("at_goal={goal}")), "page title: {t}");
}

/// The first frame (the page as it opens, and after a seek to 0) shows the start board; the
/// last frame (played to the end, and after a seek to the end) the goal board.
fn puzzle_roundtrip(browser: &Path, page: &Path, p: &Puzzle, steps: usize) {
    let (w, h) = (600, 600);
    let n = p.tile_count();
    for (hash, at_end) in [
        ("shot", false),
        ("shot&step=0", false),
        (PLAY_TO_END, true),
        ("shot&step=end", true),
    ] {
        check_puzzle_shot(&screenshot(browser, page, hash, w, h), p, at_end, w, h);
        assert_ok_title(browser, page, hash, at_end, steps, n);
    }
}

fn moves_in(page: &Path) -> usize {
    let html = std::fs::read_to_string(page).unwrap();
    let at = html.find("id=\"d-moves\">").unwrap() + "id=\"d-moves\">".len();
    let end = at + html[at..].find("</script>").unwrap();
    let b64 = html[at..end].trim();
    b64.len() / 4 * 3 - b64.bytes().rev().take_while(|&c| c == b'=').count()
}

#[test]
fn fifteen_puzzle_solution_plays_from_start_to_goal_in_chromium() {
    let page = fresh("view-15.html");
    ok(&sbp(&[
        "solve",
        "puzzles/15-2blank.txt",
        "--view",
        page.to_str().unwrap(),
    ]));
    let Some(browser) = chromium() else { return };
    let p = Puzzle::read_file(Path::new("puzzles/15-2blank.txt")).unwrap();
    let steps = moves_in(&page); // one byte a move (two blanks)
    assert!(steps > 0);
    puzzle_roundtrip(&browser, &page, &p, steps);
}

#[test]
fn walled_board_from_a_moves_file_plays_in_chromium() {
    let moves = fresh("view-walls.moves");
    let json = fresh("view-walls.json");
    // Two runs that must give the same solution: the hybrid planner is deterministic, the
    // default `auto` planner is not (it improves the solution until its time budget is spent).
    ok(&sbp(&[
        "solve",
        "puzzles/walls-5x5.txt",
        "--planner",
        "hybrid",
        "--out-moves",
        moves.to_str().unwrap(),
    ]));
    let out = ok(&sbp(&[
        "solve",
        "puzzles/walls-5x5.txt",
        "--planner",
        "hybrid",
        "--format",
        "json",
    ]))
    .stdout
    .clone();
    std::fs::write(&json, out).unwrap();
    let page = fresh("view-walls.html");
    let page_json = fresh("view-walls-json.html");
    let said = ok(&sbp(&[
        "view",
        "puzzles/walls-5x5.txt",
        "--moves",
        moves.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]))
    .stdout
    .clone();
    assert!(String::from_utf8_lossy(&said).contains("ends on the goal"));
    ok(&sbp(&[
        "view",
        "puzzles/walls-5x5.txt",
        "--moves",
        json.to_str().unwrap(),
        "--out",
        page_json.to_str().unwrap(),
    ]));
    // The moves file and the JSON give the same page.
    assert_eq!(
        std::fs::read(&page).unwrap(),
        std::fs::read(&page_json).unwrap()
    );
    let Some(browser) = chromium() else { return };
    let p = Puzzle::read_file(Path::new("puzzles/walls-5x5.txt")).unwrap();
    puzzle_roundtrip(&browser, &page, &p, moves_in(&page));
}

#[test]
fn playing_it_yourself_reaches_the_goal_with_the_arrow_keys() {
    // 8-puzzle one move from the goal: tile 8 slides left into the blank.
    let puzzle = temp_file("view-self.txt", "1 2 3\n4 5 6\n7 . 8\n");
    let page = fresh("view-self.html");
    ok(&sbp(&[
        "view",
        puzzle.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]));
    let Some(browser) = chromium() else { return };
    let p = Puzzle::read_file(&puzzle).unwrap();
    let (w, h) = (300, 300);
    check_puzzle_shot(
        &screenshot(&browser, &page, "shot&self&keys=L", w, h),
        &p,
        true,
        w,
        h,
    );
    let t = title(&browser, &page, "shot&self&keys=L");
    assert!(
        t.starts_with("sbp-ok") && t.contains("at_goal=8/8") && t.contains("self=1"),
        "{t}"
    );
    // A move off the board is refused, and undo takes the last move back.
    let t = title(&browser, &page, "shot&self&keys=LRU");
    assert!(t.contains("self=2") && t.contains("at_goal=7/8"), "{t}");
    let t = title(&browser, &page, "shot&self&keys=LRu");
    assert!(t.contains("self=1") && t.contains("at_goal=8/8"), "{t}");
}

fn map_plan_check(
    browser: &Path,
    page: &Path,
    map: &Path,
    starts: &[usize],
    goals: &[usize],
    steps: usize,
) {
    let board = read_map_file(map).unwrap();
    let walls: Vec<bool> = board.cells().iter().map(|c| *c == Cell::Wall).collect();
    let (rows, cols) = (board.rows(), board.cols());
    let (w, h) = (640, 640);
    for (hash, at_end) in [
        ("shot", false),
        (PLAY_TO_END, true),
        ("shot&step=end", true),
    ] {
        let cells = if at_end { goals } else { starts };
        check_plan_shot(
            &screenshot(browser, page, hash, w, h),
            &walls,
            rows,
            cols,
            cells,
            w,
            h,
        );
        assert_ok_title(browser, page, hash, at_end, steps, starts.len());
    }
}

#[test]
fn mapf_plan_plays_from_starts_to_goals_in_chromium() {
    let map = Path::new("data/maps/random-32-32-10.map");
    let scen = Path::new("data/maps/scen/random-32-32-10-random-1.scen");
    let page = fresh("view-mapf.html");
    let plan = fresh("view-mapf.plan");
    ok(&sbp(&[
        "mapf",
        map.to_str().unwrap(),
        "--scen",
        scen.to_str().unwrap(),
        "--agents",
        "120",
        "--out",
        plan.to_str().unwrap(),
        "--view",
        page.to_str().unwrap(),
    ]));
    let file =
        sbp::mapf::plan::read_plan_file(&std::fs::read_to_string(&plan).unwrap(), "plan").unwrap();
    let steps = file.steps.len() - 1;
    // `sbp view MAP --plan PLAN` writes the same page data as `sbp mapf --view`.
    let again = fresh("view-mapf-again.html");
    ok(&sbp(&[
        "view",
        map.to_str().unwrap(),
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]));
    let Some(browser) = chromium() else { return };
    let agents = read_scen_file(scen)
        .unwrap()
        .agents(&read_map_file(map).unwrap(), 120)
        .unwrap();
    map_plan_check(&browser, &page, map, &agents.starts, &agents.goals, steps);
    map_plan_check(&browser, &again, map, &agents.starts, &agents.goals, steps);
}

#[test]
fn a_plan_written_by_lacam3_plays_the_same() {
    // tests/data/lacam3-random-32-32-10-60.txt: the output of LaCAM3 (Okumura 2024, built from
    // github.com/Kei18/lacam3 at 1a269b7) on this map and scenario with 60 agents.
    let map = Path::new("data/maps/random-32-32-10.map");
    let plan = Path::new("tests/data/lacam3-random-32-32-10-60.txt");
    let page = fresh("view-lacam3.html");
    let said = ok(&sbp(&[
        "view",
        map.to_str().unwrap(),
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]))
    .stdout
    .clone();
    let said = String::from_utf8_lossy(&said).to_string();
    assert!(said.contains("ends on the goal"), "{said}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(
        html.contains("\"check\",\"valid"),
        "the page says whether the plan is valid"
    );
    let file =
        sbp::mapf::plan::read_plan_file(&std::fs::read_to_string(plan).unwrap(), "plan").unwrap();
    let board = read_map_file(map).unwrap();
    let cell = |&(x, y): &(usize, usize)| y * board.cols() + x;
    let starts: Vec<usize> = file.starts.as_ref().unwrap().iter().map(cell).collect();
    let goals: Vec<usize> = file.goals.as_ref().unwrap().iter().map(cell).collect();
    let Some(browser) = chromium() else { return };
    map_plan_check(&browser, &page, map, &starts, &goals, file.steps.len() - 1);
}

#[test]
fn bad_inputs_are_refused_with_their_place() {
    let moves = temp_file("view-bad.moves", "1L 99U\n");
    let out = sbp(&[
        "view",
        "puzzles/15-2blank.txt",
        "--moves",
        moves.to_str().unwrap(),
        "--out",
        fresh("view-bad.html").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("view-bad.moves:1:4") && err.contains("`99`"),
        "{err}"
    );
    assert!(!temp_path("view-bad.html").exists(), "no half-written page");
    // A legal token that is an illegal move: tile 9 cannot slide up off the board.
    let moves = temp_file("view-illegal.moves", "9U\n");
    let out = sbp(&[
        "view",
        "puzzles/15-2blank.txt",
        "--moves",
        moves.to_str().unwrap(),
        "--out",
        fresh("view-illegal.html").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("move 1 (9U)"));
    assert!(!temp_path("view-illegal.html").exists());
    let out = sbp(&["view", "data/maps/random-32-32-10.map"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--plan"));
}
