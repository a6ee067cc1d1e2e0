//! The pictures the commands write, parsed as XML and checked against the command's own
//! numbers: batch charts, the routing figure, field images of grids and tiles, animated
//! solutions and still frames; asciicast recordings; completions, man pages and `--version`.

use crate::common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Output;

use common::{ok, sbp, temp_path};
use roxmltree::{Document, Node};
use serde_json::Value;

fn json(out: &Output) -> Value {
    serde_json::from_slice(&ok(out).stdout).unwrap()
}

/// A fresh scratch path (any old file removed).
fn fresh(name: &str) -> PathBuf {
    let p = temp_path(name);
    let _ = std::fs::remove_file(&p);
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The trimmed text of every `<text>` element.
fn texts(doc: &Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or_default().trim().to_string())
        .collect()
}

fn with_class<'a>(doc: &'a Document, class: &str) -> Vec<Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .collect()
}

/// Polylines drawn with this stroke colour and width.
fn polylines<'a>(doc: &'a Document, stroke: &str, width: &str) -> Vec<Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| {
            n.has_tag_name("polyline")
                && n.attribute("stroke") == Some(stroke)
                && n.attribute("stroke-width") == Some(width)
        })
        .collect()
}

fn point_count(n: &Node) -> usize {
    n.attribute("points").unwrap().split_whitespace().count()
}

/// The stroke colour of the legend sample next to the legend entry `name`: the legend entries
/// are drawn in series order with the series colours (tableau 10).
const SERIES: [&str; 6] = [
    "#1F77B4", "#FF7F0E", "#2CA02C", "#D62728", "#9467BD", "#8C564B",
];

#[test]
#[expect(
    clippy::too_many_lines,
    reason = "one scenario: a batch, then each of its pictures checked in turn"
)]
fn batch_plots_draw_one_line_per_group_with_its_intervals() {
    let (rate, moves) = (fresh("batch-rate.svg"), fresh("batch-moves.svg"));
    let out = sbp(&[
        "batch",
        "--size",
        "2x2,3x3,4x4",
        "--blanks",
        "1,2",
        "--count",
        "6",
        "--seed",
        "3",
        "--planner",
        "field,hybrid",
        "--format",
        "json",
        "--plot",
        s(&rate),
        "--plot-moves",
        s(&moves),
    ]);
    let results = json(&out)["results"].as_array().unwrap().clone();
    assert_eq!(results.len(), 12);
    let svg = read(&rate);
    let doc = Document::parse(&svg).unwrap();
    let t = texts(&doc);
    for want in [
        "success rate (crf weight 2)",
        "board side n (n×n boards)",
        "success rate (95% Wilson interval)",
        "2",
        "3",
        "4",
        "100%",
    ] {
        assert!(t.contains(&want.to_string()), "{want} missing from {t:?}");
    }
    // One legend entry and one line of three points per (planner, blanks), in that order.
    let names = [
        "field, 1 blank",
        "field, 2 blanks",
        "hybrid, 1 blank",
        "hybrid, 2 blanks",
    ];
    for (i, name) in names.iter().enumerate() {
        assert_eq!(t.iter().filter(|x| x == name).count(), 1, "{name}");
        let lines = polylines(&doc, SERIES[i], "2");
        let data: Vec<_> = lines.iter().filter(|l| point_count(l) == 3).collect();
        assert_eq!(data.len(), 1, "{name}: {} lines", lines.len());
        // Three error bars of three strokes each (bar and two whiskers).
        let bars = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("line")
                    && n.attribute("stroke") == Some(SERIES[i])
                    && n.attribute("stroke-width") == Some("1")
            })
            .count();
        assert_eq!(bars, 9, "{name}");
    }
    assert!(polylines(&doc, SERIES[4], "2").is_empty(), "a fifth series");
    // The heights follow the rates: on the hybrid lines every point is at 100%, drawn at the
    // same height as the 100% tick label.
    let hundred_y: f64 = doc
        .descendants()
        .find(|n| n.has_tag_name("text") && n.text().unwrap_or("").trim() == "100%")
        .and_then(|n| n.attribute("y"))
        .unwrap()
        .parse()
        .unwrap();
    let hybrid = polylines(&doc, SERIES[2], "2");
    let line = hybrid.iter().find(|l| point_count(l) == 3).unwrap();
    for p in line.attribute("points").unwrap().split_whitespace() {
        let y: f64 = p.split(',').nth(1).unwrap().parse().unwrap();
        assert!(
            (y - hundred_y).abs() < 12.0,
            "{y} vs the 100% label at {hundred_y}"
        );
    }

    let svg = read(&moves);
    let doc = Document::parse(&svg).unwrap();
    let t = texts(&doc);
    for want in [
        "moves of solved instances (crf weight 2)",
        "board side n (n×n boards)",
        "mean moves",
        "∝ n³",
        "Manhattan bound, 1 blank",
        "Manhattan bound, 2 blanks",
    ] {
        assert!(t.contains(&want.to_string()), "{want} missing from {t:?}");
    }
    for name in names {
        assert!(t.contains(&name.to_string()), "{name}");
    }
}

#[test]
fn merged_records_plot_like_the_run_that_wrote_them() {
    let (records, direct, merged) = (
        fresh("merge-records.jsonl"),
        fresh("merge-direct.svg"),
        fresh("merge-merged.svg"),
    );
    let args = [
        "batch",
        "--size",
        "3x3",
        "--blanks",
        "1,2",
        "--count",
        "5",
        "--seed",
        "4",
        "--planner",
        "hybrid",
    ];
    ok(&sbp(&[
        &args[..],
        &["--format", "jsonl", "--out", s(&records)],
    ]
    .concat()));
    ok(&sbp(&[&args[..], &["--plot", s(&direct)]].concat()));
    ok(&sbp(&["batch", "merge", s(&records), "--plot", s(&merged)]));
    let (a, b) = (read(&direct), read(&merged));
    Document::parse(&b).unwrap();
    // The same records give the same picture.
    assert_eq!(a, b);
}

#[test]
fn route_plot_has_one_bar_per_histogram_bin() {
    let plot = fresh("route.svg");
    let out = sbp(&[
        "route",
        "puzzles/graphs/masoud-fig5.txt",
        "--source",
        "1",
        "--target",
        "5",
        "--trials",
        "300",
        "--faults-per-hop",
        "1",
        "--seed",
        "2",
        "--format",
        "json",
        "--plot",
        s(&plot),
    ]);
    let doc_json = json(&out);
    let bins = doc_json["histogram"].as_object().unwrap();
    assert!(bins.len() >= 3, "{bins:?}");
    let svg = read(&plot);
    let doc = Document::parse(&svg).unwrap();
    let mut bars: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some(SERIES[0]))
        .collect();
    let x = |n: &Node| n.attribute("x").unwrap().parse::<f64>().unwrap();
    bars.sort_by(|a, b| x(a).total_cmp(&x(b)));
    assert_eq!(bars.len(), bins.len());
    // Bar heights are proportional to the counts.
    let heights: Vec<f64> = bars
        .iter()
        .map(|r| r.attribute("height").unwrap().parse::<f64>().unwrap())
        .collect();
    let counts: Vec<f64> = bins.values().map(|v| v.as_f64().unwrap()).collect();
    let scale = heights[0] / counts[0];
    for (h, c) in heights.iter().zip(&counts) {
        assert!((h - c * scale).abs() <= 2.0, "{heights:?} vs {counts:?}");
    }
    let t = texts(&doc);
    for want in [
        "hops per trial",
        "histogram",
        "hops to delivery",
        "trials",
        "trial",
    ] {
        assert!(t.contains(&want.to_string()), "{want} missing from {t:?}");
    }
    assert!(t.iter().any(|x| x.contains("300/300 delivered")), "{t:?}");
    // No packet delivered (the ping-pong graph with settled fields): the results are printed,
    // but there is nothing to draw, no file, and exit code 2.
    let none = fresh("route-none.svg");
    let out = sbp(&[
        "route",
        "puzzles/graphs/routing-pingpong.txt",
        "--source",
        "P",
        "--target",
        "T",
        "--sweeps",
        "2",
        "--trials",
        "20",
        "--plot",
        s(&none),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).contains("delivered 0 / 20"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no packet was delivered"));
    assert!(!none.exists());
}

/// `row,col: potential x` titles of the field cells, by cell name.
fn cell_potentials(doc: &Document) -> BTreeMap<String, f64> {
    with_class(doc, "cell")
        .iter()
        .map(|n| {
            let title = n
                .children()
                .find(|c| c.has_tag_name("title"))
                .and_then(|c| c.text())
                .unwrap();
            let (name, rest) = title.split_once(": potential ").unwrap();
            (name.to_string(), rest.parse().unwrap())
        })
        .collect()
}

#[test]
fn grid_field_image_matches_the_printed_field() {
    let svg_path = fresh("grid-field.svg");
    let out = sbp(&[
        "graph",
        "field",
        "--grid",
        "puzzles/walls-5x5.txt",
        "--source",
        "0,0",
        "--target",
        "4,4",
        "--format",
        "json",
        "--svg",
        s(&svg_path),
    ]);
    let field = json(&out);
    let potentials = field["potentials"].as_object().unwrap();
    let svg = read(&svg_path);
    let doc = Document::parse(&svg).unwrap();
    // One cell per open board cell, one wall per wall, nothing outside the field.
    assert_eq!(with_class(&doc, "cell").len(), 22);
    assert_eq!(with_class(&doc, "wall").len(), 3);
    assert_eq!(with_class(&doc, "cell outside").len(), 0);
    let drawn = cell_potentials(&doc);
    assert_eq!(drawn.len(), potentials.len());
    for (name, p) in potentials {
        assert!((drawn[name] - p.as_f64().unwrap()).abs() < 1e-4, "{name}");
    }
    // One arrow per printed flow of at least 1% of the largest.
    let flows: Vec<f64> = field["flows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["flow"].as_f64().unwrap())
        .collect();
    let max = flows.iter().copied().fold(0.0, f64::max);
    let big = flows.iter().filter(|&&f| f >= 0.01 * max).count();
    assert_eq!(with_class(&doc, "flow").len(), big);
    assert_eq!(with_class(&doc, "source").len(), 1);
    assert_eq!(with_class(&doc, "sink").len(), 1);
}

#[test]
fn grid_fields_on_maps_keep_to_the_source_region() {
    // random-32-32-10 has open cells cut off from the rest: they are drawn but not shaded.
    let svg_path = fresh("map-field.svg");
    let out = sbp(&[
        "graph",
        "field",
        "--grid",
        "data/maps/random-32-32-10.map",
        "--source",
        "0,0",
        "--target",
        "31,31",
        "--format",
        "json",
        "--svg",
        s(&svg_path),
    ]);
    let field = json(&out);
    let map = read(Path::new("data/maps/random-32-32-10.map"));
    let rows: Vec<&str> = map.lines().skip(4).collect();
    let open = rows
        .iter()
        .flat_map(|r| r.chars())
        .filter(|&c| matches!(c, '.' | 'G' | 'S'))
        .count();
    let text = read(&svg_path);
    let doc = Document::parse(&text).unwrap();
    let inside = with_class(&doc, "cell").len();
    let outside = with_class(&doc, "cell outside").len();
    assert_eq!(inside + outside, open);
    assert_eq!(with_class(&doc, "wall").len(), 32 * 32 - open);
    assert_eq!(inside, field["potentials"].as_object().unwrap().len());
}

#[test]
#[expect(
    clippy::too_many_lines,
    reason = "one scenario: each grid argument and its picture or error, in turn"
)]
fn open_grids_and_bad_grid_arguments() {
    let svg_path = fresh("open-grid.svg");
    ok(&sbp(&[
        "graph",
        "field",
        "--grid",
        "6x9",
        "--source",
        "0,0",
        "--target",
        "5,8",
        "--svg",
        s(&svg_path),
    ]));
    let text = read(&svg_path);
    let doc = Document::parse(&text).unwrap();
    assert_eq!(with_class(&doc, "cell").len(), 54);
    for (args, needle) in [
        (
            vec!["--grid", "0x3", "--source", "0,0", "--target", "0,1"],
            "--grid 0x3: size 0x3 is out of range",
        ),
        (
            vec!["--grid", "4x4", "--source", "0,0", "--target", "4,0"],
            "outside the 4×4 grid",
        ),
        (
            vec!["--grid", "4x4", "--source", "a", "--target", "1,1"],
            "not a grid cell",
        ),
        (
            vec![
                "--grid",
                "puzzles/walls-5x5.txt",
                "--source",
                "1,1",
                "--target",
                "0,0",
            ],
            "is a wall",
        ),
        (
            vec![
                "--grid",
                "puzzles/corridor.txt",
                "--source",
                "0,0",
                "--target",
                "1,0",
            ],
            "is a wall",
        ),
        (
            vec![
                "--grid",
                "no/such/file.map",
                "--source",
                "0,0",
                "--target",
                "1,1",
            ],
            "no/such/file.map",
        ),
    ] {
        let out = sbp(&[&["graph", "field"][..], &args].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // --svg needs a grid; a graph file and --grid exclude each other.
    let svg_path = fresh("not-a-grid.svg");
    let out = sbp(&[
        "graph",
        "field",
        "puzzles/graphs/masoud-fig5.txt",
        "--source",
        "1",
        "--target",
        "5",
        "--svg",
        s(&svg_path),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--grid"));
    assert!(!svg_path.exists());
}

#[test]
fn tile_field_image_shades_every_open_cell_and_marks_tile_and_goal() {
    let svg_path = fresh("tile-field.svg");
    let out = ok(&sbp(&[
        "solve",
        "puzzles/walls-5x5.txt",
        "--field",
        "1",
        "--svg",
        s(&svg_path),
    ]))
    .clone();
    assert!(out.stdout.is_empty(), "--field draws and does not solve");
    let text = read(&svg_path);
    let doc = Document::parse(&text).unwrap();
    assert_eq!(with_class(&doc, "cell").len(), 22);
    assert_eq!(with_class(&doc, "wall").len(), 3);
    let drawn = cell_potentials(&doc);
    // Tile 1 sits at 2,0 (potential 1) and belongs at 0,0 (potential 0).
    assert_eq!(drawn["2,0"], 1.0);
    assert_eq!(drawn["0,0"], 0.0);
    assert!(drawn.values().all(|p| (0.0..=1.0).contains(p)));
    let t = texts(&doc);
    // Every tile's label is written in its cell.
    for label in 1..=20 {
        assert!(t.contains(&label.to_string()), "{label}");
    }
    // Errors: an unknown tile, a tile already home, --field without --svg.
    let out = sbp(&[
        "solve",
        "puzzles/walls-5x5.txt",
        "--field",
        "99",
        "--svg",
        s(&svg_path),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no tile `99`"));
    let out = sbp(&[
        "solve",
        "puzzles/walls-ring.txt",
        "--field",
        "1",
        "--svg",
        s(&svg_path),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("on its goal cell"));
    assert_eq!(
        sbp(&["solve", "puzzles/walls-5x5.txt", "--field", "1"])
            .status
            .code(),
        Some(2)
    );
}

/// `x,y` of a `translate(x,y)`.
fn translate(t: &str) -> String {
    t.trim_start_matches("translate(")
        .trim_end_matches(')')
        .to_string()
}

#[test]
fn animated_solution_moves_every_tile_home_on_a_valid_timeline() {
    let svg_path = fresh("solution.svg");
    let out = sbp(&[
        "solve",
        "puzzles/15-2blank.txt",
        "--svg",
        s(&svg_path),
        "--fps",
        "10",
        "--format",
        "json",
    ]);
    let sol = json(&out);
    let moves = sol["moves"].as_array().unwrap().len();
    let text = read(&svg_path);
    let doc = Document::parse(&text).unwrap();
    let tiles = with_class(&doc, "tile");
    assert_eq!(tiles.len(), 14);
    let mut animated = 0;
    let mut finals = BTreeSet::new();
    for g in &tiles {
        let Some(a) = g.children().find(|n| n.has_tag_name("animateTransform")) else {
            finals.insert(translate(g.attribute("transform").unwrap()));
            continue;
        };
        let values: Vec<&str> = a.attribute("values").unwrap().split(';').collect();
        let key_times: Vec<f64> = a
            .attribute("keyTimes")
            .unwrap()
            .split(';')
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(values.len(), key_times.len());
        assert_eq!((key_times[0], *key_times.last().unwrap()), (0.0, 1.0));
        assert!(key_times.windows(2).all(|w| w[0] <= w[1]), "{key_times:?}");
        // Start, two keyframes per move of this tile, end.
        animated += (values.len() - 2) / 2;
        // 1 s hold, the moves at 10 per second, 1 s hold.
        assert_eq!(
            a.attribute("dur"),
            Some(format!("{}s", 2.0 + moves as f64 / 10.0).as_str())
        );
        finals.insert(values.last().unwrap().to_string());
    }
    assert_eq!(animated, moves);
    // The tiles end on fourteen distinct cells: the goal's (checked cell by cell in the unit
    // tests, which know the geometry).
    assert_eq!(finals.len(), 14);
}

#[test]
fn svg_frames_are_one_still_per_frame() {
    let dir = fresh("frames");
    let out = sbp(&[
        "solve",
        "puzzles/walls-ring.txt",
        "--svg-frames",
        s(&dir),
        "--format",
        "json",
    ]);
    let moves = json(&out)["moves"].as_array().unwrap().len();
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert_eq!(files.len(), moves + 1);
    assert_eq!(files[0], "frame-0000.svg");
    for (i, f) in files.iter().enumerate() {
        let text = read(&dir.join(f));
        let doc = Document::parse(&text).unwrap();
        assert_eq!(with_class(&doc, "tile").len(), 7, "{f}");
        assert_eq!(with_class(&doc, "wall").len(), 1, "{f}");
        assert!(texts(&doc)[0].contains(&format!("move {i}/{moves}")), "{f}");
    }
}

/// Checks an asciicast v2 file the way asciinema reads one: a JSON header with version 2,
/// width and height, then `[time, "o", data]` events with non-decreasing times. Returns the
/// header and the events.
fn check_asciicast(text: &str) -> (Value, Vec<(f64, String)>) {
    let mut lines = text.lines();
    let header: Value = serde_json::from_str(lines.next().expect("a header line")).unwrap();
    assert_eq!(header["version"], 2);
    assert!(header["width"].as_u64().unwrap() > 0);
    assert!(header["height"].as_u64().unwrap() > 0);
    let mut events = Vec::new();
    let mut last = 0.0;
    for line in lines {
        let ev: Value = serde_json::from_str(line).unwrap();
        let ev = ev.as_array().unwrap();
        assert_eq!(ev.len(), 3, "{line}");
        let t = ev[0].as_f64().unwrap();
        assert!(t >= last, "time {t} after {last}");
        last = t;
        assert_eq!(ev[1], "o");
        events.push((t, ev[2].as_str().unwrap().to_string()));
    }
    (header, events)
}

#[test]
fn cast_is_an_asciicast_v2_recording_of_every_frame() {
    let cast = fresh("solve.cast");
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--animate",
        "--cast",
        s(&cast),
        "--fps",
        "5",
        "--heat",
        "--format",
        "json",
    ]);
    // No terminal needed; the result is printed as usual.
    let moves = json(&out)["moves"].as_array().unwrap().len();
    let (header, events) = check_asciicast(&read(&cast));
    assert_eq!(events.len(), moves + 2);
    for (i, (t, data)) in events[..=moves].iter().enumerate() {
        assert!((t - i as f64 / 5.0).abs() < 1e-9);
        assert!(data.contains(&format!("move {i}/{moves}")), "frame {i}");
        // --heat: the heat map's legend is on every frame.
        assert!(data.contains("heat map"), "frame {i}");
    }
    assert!(events[moves].1.contains("solved"));
    let width = header["width"].as_u64().unwrap() as usize;
    let height = header["height"].as_u64().unwrap();
    // The boxed 3×3 board and the status line fit: 13 columns, 1 + 7 + 1 lines.
    assert!(width >= 24 && height == 9, "{width}×{height}");
    // Where asciinema is installed (always under CI), `asciinema cat` must read the file too
    // (it wants a terminal: script(1) provides one).
    let test = "cast_is_an_asciicast_v2_recording_of_every_frame";
    if common::tool("asciinema", test) && common::tool("script", test) {
        let o = std::process::Command::new("script")
            .args([
                "-qec",
                &format!("asciinema cat '{}'", s(&cast)),
                "/dev/null",
            ])
            .output()
            .unwrap();
        let printed = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{printed}");
        assert!(
            printed.contains(&format!("move {moves}/{moves}")),
            "{printed}"
        );
    }
    // --cast without --animate, with --plain, and a bad speed are usage errors.
    assert_eq!(
        sbp(&["solve", "puzzles/8-1blank.txt", "--cast", s(&cast)])
            .status
            .code(),
        Some(2)
    );
    let plain = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--animate",
        "--plain",
        "--cast",
        s(&cast),
    ]);
    assert_eq!(plain.status.code(), Some(2));
    let heat_plain = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--animate",
        "--plain",
        "--heat",
    ]);
    assert_eq!(heat_plain.status.code(), Some(2));
    let slow = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--animate",
        "--cast",
        s(&cast),
        "--fps",
        "0",
    ]);
    assert_eq!(slow.status.code(), Some(2));
}

#[test]
fn unwritable_picture_paths_fail_cleanly() {
    let out = sbp(&[
        "solve",
        "puzzles/8-1blank.txt",
        "--svg",
        "/no/such/dir/x.svg",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/dir"));
    let out = sbp(&[
        "batch",
        "--size",
        "2x2",
        "--count",
        "2",
        "--plot",
        "/no/such/dir/x.svg",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn completions_for_bash_zsh_and_fish() {
    for shell in ["bash", "zsh", "fish"] {
        let out = sbp(&["completions", shell]);
        let script = String::from_utf8(ok(&out).stdout.clone()).unwrap();
        assert!(script.contains("sbp"), "{shell}");
        for sub in ["solve", "batch", "graph", "route", "completions", "man"] {
            assert!(script.contains(sub), "{shell}: {sub}");
        }
        assert!(script.contains("plot-moves"), "{shell}: a nested option");
        // Where the shell itself is installed (always under CI), it must accept the script's
        // syntax.
        let path = temp_path(&format!("sbp.{shell}"));
        std::fs::write(&path, &script).unwrap();
        if common::tool(shell, "completions_for_bash_zsh_and_fish") {
            let o = std::process::Command::new(shell)
                .arg("-n")
                .arg(&path)
                .output()
                .unwrap();
            assert!(
                o.status.success(),
                "{shell}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
    }
    assert_eq!(sbp(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn man_pages_for_the_command_and_each_subcommand() {
    let out = sbp(&["man"]);
    let page = String::from_utf8(ok(&out).stdout.clone()).unwrap();
    assert!(page.starts_with(".ie"), "{}", &page[..40.min(page.len())]);
    assert!(page.contains(".TH sbp 1"));
    assert!(page.contains(".SH NAME"));
    assert!(page.contains("sbp\\-solve(1)"), "see-also entries");
    assert!(page.contains(env!("CARGO_PKG_VERSION")));
    // What clap cannot generate: the format, the exit codes, the cache, examples; and no
    // reference to a `sbp-help(1)` page, which is never written.
    for section in [
        ".SH FORMAT",
        ".SH \"EXIT STATUS\"",
        ".SH FILES",
        ".SH EXAMPLES",
    ] {
        assert!(page.contains(section), "{section}");
    }
    assert!(page.contains("XDG_CACHE_HOME"), "the cache directory");
    assert!(page.contains("\\-\\-pdb\\-dir"), "its override");
    assert!(!page.contains("help("), "a page that is never written");
    assert!(page.find(".SH EXAMPLES") < page.find(".SH VERSION"));
    let dir = fresh("man");
    ok(&sbp(&["man", "--dir", s(&dir)]));
    for name in [
        "sbp.1",
        "sbp-solve.1",
        "sbp-batch.1",
        "sbp-graph-field.1",
        "sbp-route.1",
    ] {
        let text = read(&dir.join(name));
        assert!(text.contains(".SH SYNOPSIS"), "{name}");
    }
    assert!(read(&dir.join("sbp-solve.1")).contains("svg\\-frames"));
    assert!(read(&dir.join("sbp-solve.1")).contains(".SH \"EXIT STATUS\""));
    assert!(read(&dir.join("sbp.1")).contains(".SH FILES"));
    // Every page a page points at is written.
    for entry in std::fs::read_dir(&dir).unwrap() {
        let text = read(&entry.unwrap().path());
        for (at, _) in text.match_indices("(1)") {
            let name = text[..at]
                .rsplit(|c: char| c.is_whitespace() || c == '"')
                .next()
                .unwrap()
                .replace("\\-", "-");
            assert!(
                dir.join(format!("{name}.1")).exists(),
                "{name}(1) is not written"
            );
        }
    }
    assert!(!dir.join("sbp-help.1").exists());
}

#[test]
fn version_names_the_package_version() {
    let out = sbp(&["--version"]);
    assert_eq!(
        String::from_utf8(ok(&out).stdout.clone()).unwrap(),
        format!("sbp {}\n", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn mapf_batch_plots_draw_one_line_per_guide_against_agents() {
    let (rate, cost) = (fresh("mapf-rate.svg"), fresh("mapf-cost.svg"));
    let out = sbp(&[
        "batch",
        "mapf",
        "--scen",
        "data/maps/scen/empty-32-32-random-1.scen,data/maps/scen/empty-32-32-random-2.scen",
        "--agents",
        "10,20,40",
        "--guide",
        "distance,field-all",
        "--format",
        "json",
        "--plot",
        s(&rate),
        "--plot-cost",
        s(&cost),
    ]);
    let results = json(&out)["results"].as_array().unwrap().clone();
    assert_eq!(results.len(), 6);
    let svg = read(&rate);
    let doc = Document::parse(&svg).unwrap();
    let t = texts(&doc);
    for want in [
        "MAPF success rate on empty-32-32",
        "agents",
        "distance",
        "field-all",
        "100%",
    ] {
        assert!(t.contains(&want.to_string()), "{want} missing from {t:?}");
    }
    for (i, name) in ["distance", "field-all"].iter().enumerate() {
        let lines = polylines(&doc, SERIES[i], "2");
        let data: Vec<_> = lines.iter().filter(|l| point_count(l) == 3).collect();
        assert_eq!(data.len(), 1, "{name}: {} lines", lines.len());
    }
    let svg = read(&cost);
    let doc = Document::parse(&svg).unwrap();
    let t = texts(&doc);
    for want in [
        "MAPF first-solution sum of costs on empty-32-32",
        "sum of costs",
        "lower bound",
    ] {
        assert!(t.contains(&want.to_string()), "{want} missing from {t:?}");
    }
    // One cost line of three points per guide, and the dashed bound of the one map.
    for (i, name) in ["distance", "field-all"].iter().enumerate() {
        let lines = polylines(&doc, SERIES[i], "2");
        assert!(lines.iter().any(|l| point_count(l) == 3), "{name}");
    }
}
