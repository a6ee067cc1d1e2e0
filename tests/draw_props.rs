//! Properties of the pictures on random inputs: field images keep Kirchhoff's law and point
//! every arrow downhill, animations end where the goal board's still frame puts every tile,
//! recordings have one event per frame in time order, and charts draw what they are given.

use crate::common;

use std::collections::BTreeMap;

use proptest::prelude::*;
use roxmltree::Document;
use sbp::draw::board::{Timing, animation_svg, frame_svg};
use sbp::draw::chart::{RateChart, RatePoint, RateSeries, rate_svg};
use sbp::draw::field::FieldPicture;
use sbp::draw::movie::{GifOptions, decode_gif, layout, puzzle_gif};
use sbp::field::{Method, solve as solve_field};
use sbp::generate::{instance_rng, solved, uniform};
use sbp::solution::Status;
use sbp::solve::{SolveOptions, solve};
use sbp::tui::Player;
use sbp::tui::cast::write_cast;

fn count_class(doc: &Document, class: &str) -> usize {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .count()
}

/// The `translate(x,y)` position of every tile group by label, in a document's final state:
/// the last `values` entry of its animation, or its fixed transform.
fn final_positions(svg: &str) -> BTreeMap<String, String> {
    let doc = Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("tile"))
        .map(|g| {
            let label = g
                .descendants()
                .find(|n| n.has_tag_name("text"))
                .and_then(|n| n.text())
                .unwrap()
                .trim()
                .to_string();
            let at = match g.children().find(|n| n.has_tag_name("animateTransform")) {
                Some(a) => a
                    .attribute("values")
                    .unwrap()
                    .rsplit(';')
                    .next()
                    .unwrap()
                    .to_string(),
                None => g
                    .attribute("transform")
                    .unwrap()
                    .trim_start_matches("translate(")
                    .trim_end_matches(')')
                    .to_string(),
            };
            (label, at)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(16, 64)))]

    /// On a random walled grid with random costs: one shaded square per vertex and a wall for
    /// every other cell; every arrow points from the higher to the lower potential and carries
    /// Ohm's flow; at every vertex but the source and sink the arrows in balance the arrows out
    /// (Kirchhoff); the document draws exactly the arrows of at least 1% of the largest flow.
    #[test]
    fn field_pictures_keep_kirchhoffs_law(grid in common::walled_grid(), pick in any::<(u64, u64)>()) {
        let n = grid.graph.vertex_count();
        let (s, t) = ((pick.0 % n as u64) as usize, (pick.1 % n as u64) as usize);
        prop_assume!(s != t);
        let f = solve_field(&grid.graph, &[(s, 1.0), (t, 0.0)], Method::Cholesky).unwrap();
        let cells = grid.rows() * grid.cols();
        let per_cell: Vec<Option<f64>> =
            (0..cells).map(|c| grid.vertex(c).map(|v| f.potentials[v])).collect();
        let cost = |a: usize, b: usize| {
            let e = grid.graph.find_edge(grid.vertex(a).unwrap(), grid.vertex(b).unwrap()).unwrap();
            grid.graph.edge(e).cost
        };
        let pic = FieldPicture::new(
            grid.rows(), grid.cols(), |c| grid.vertex(c).is_some(), &per_cell, cost,
            grid.cell(s), grid.cell(t),
        ).unwrap();
        let mut balance = vec![0.0; cells];
        for a in &pic.arrows {
            let (va, vb) = (per_cell[a.from].unwrap(), per_cell[a.to].unwrap());
            prop_assert!(va > vb);
            prop_assert!((a.flow - (va - vb) / cost(a.from, a.to)).abs() < 1e-12);
            balance[a.from] += a.flow;
            balance[a.to] -= a.flow;
        }
        let scale = pic.max_flow().max(1e-300);
        for v in 0..n {
            let c = grid.cell(v);
            if v != s && v != t {
                prop_assert!(balance[c].abs() <= 1e-8 * scale.max(1.0), "KCL at {c}: {}", balance[c]);
            }
        }
        let svg = pic.to_svg();
        let doc = Document::parse(&svg).unwrap();
        prop_assert_eq!(count_class(&doc, "cell"), n);
        prop_assert_eq!(count_class(&doc, "wall"), cells - n);
        prop_assert_eq!(count_class(&doc, "flow"), pic.drawn_arrows().count());
        let cut = 0.01 * pic.max_flow();
        prop_assert_eq!(pic.drawn_arrows().count(), pic.arrows.iter().filter(|a| a.flow >= cut).count());
    }

    /// A random board's solution, animated: every tile ends where the still frame of the goal
    /// board draws it, and every key time list starts at 0, ends at 1 and never falls.
    #[test]
    fn animations_end_on_the_goal_frame(rows in 2usize..=4, cols in 2usize..=4, blanks in 1usize..=2, seed in any::<u64>()) {
        let goal = solved(rows, cols, blanks, &[]);
        let p = uniform(&goal, &mut instance_rng(seed, &[rows as u64, cols as u64]));
        let sol = solve(&p, &SolveOptions::default());
        prop_assert_eq!(sol.status, Status::Solved);
        let svg = animation_svg(&p, &sol.moves, Timing::default(), "t").unwrap();
        let doc = Document::parse(&svg).unwrap();
        for a in doc.descendants().filter(|n| n.has_tag_name("animateTransform")) {
            let times: Vec<f64> = a.attribute("keyTimes").unwrap().split(';').map(|t| t.parse().unwrap()).collect();
            prop_assert_eq!(times[0], 0.0);
            prop_assert_eq!(*times.last().unwrap(), 1.0);
            prop_assert!(times.windows(2).all(|w| w[0] <= w[1]));
        }
        let end = final_positions(&svg);
        prop_assert_eq!(end.len(), p.labels.len());
        prop_assert_eq!(end, final_positions(&frame_svg(&p, &p.goal, None, "t")));
    }

    /// A random board's solution as a GIF at a random cap and cell size: as many frames as the
    /// cap allows (every step when they fit), the first showing each tile where the start board
    /// has it and the last each tile home — read from the tile's fill at each cell.
    #[test]
    fn gifs_start_on_the_start_and_end_on_the_goal(rows in 2usize..=5, cols in 2usize..=5, blanks in 1usize..=2, seed in any::<u64>(), cap in 2usize..=20, cell in 3u32..=30) {
        let goal = solved(rows, cols, blanks, &[]);
        let p = uniform(&goal, &mut instance_rng(seed, &[rows as u64, cols as u64, 7]));
        let sol = solve(&p, &SolveOptions::default());
        prop_assert_eq!(sol.status, Status::Solved);
        let opts = GifOptions { max_frames: cap, cell_px: Some(cell), ..GifOptions::default() };
        let mut bytes = Vec::new();
        let summary = puzzle_gif(&mut bytes, &p, &sol.moves, "t", &opts).unwrap();
        let g = decode_gif(&bytes).unwrap();
        prop_assert_eq!(g.frames.len(), summary.frames);
        prop_assert_eq!(g.frames.len(), (sol.moves.len() + 1).min(cap));
        prop_assert_eq!(summary.frame_steps[0], 0);
        prop_assert_eq!(*summary.frame_steps.last().unwrap(), sol.moves.len());
        let l = layout(rows, cols, &opts).unwrap();
        let hex = |h: &str| {
            let v = u32::from_str_radix(&h[1..], 16).unwrap();
            [(v >> 16) as u8, (v >> 8) as u8, v as u8]
        };
        let colour = |board: &sbp::puzzle::Board, c: usize| match board.cell(c) {
            sbp::puzzle::Cell::Tile(_) if p.goal.cell(c) == board.cell(c) => hex(sbp::draw::board::HOME),
            sbp::puzzle::Cell::Tile(_) => hex(sbp::draw::board::AWAY),
            _ => hex(sbp::draw::board::FLOOR_FILL),
        };
        let last = g.frames.len() - 1;
        for c in 0..rows * cols {
            let (cx, cy) = l.centre(c);
            // Off the label (drawn from 12 pixels a cell up), inside the fill.
            let (x, y) = if cell < 12 { (cx, cy) } else { (cx - cell / 2 + cell / 5, cy - cell / 2 + cell / 5) };
            prop_assert_eq!(g.pixel(0, x, y), colour(&p.start, c), "start {}", c);
            prop_assert_eq!(g.pixel(last, x, y), colour(&p.goal, c), "end {}", c);
        }
    }

    /// A recording has a header, one event per frame at `i / fps` and a last one after the
    /// hold, in time order.
    #[test]
    fn recordings_have_one_event_per_frame_in_order(blanks in 1usize..=2, seed in any::<u64>(), fps in 0.5f64..50.0, heat in any::<bool>()) {
        let goal = solved(3, 3, blanks, &[]);
        let p = uniform(&goal, &mut instance_rng(seed, &[3, 3]));
        let sol = solve(&p, &SolveOptions::default());
        let mut player = Player::new(&p, &sol, fps).unwrap();
        let mut out = Vec::new();
        let summary = write_cast(&mut out, &mut player, heat, "t").unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        prop_assert_eq!(lines.len(), sol.moves.len() + 3);
        prop_assert_eq!(summary.frames, sol.moves.len() + 1);
        let mut last = 0.0;
        for (i, line) in lines[1..].iter().enumerate() {
            let ev: serde_json::Value = serde_json::from_str(line).unwrap();
            let t = ev[0].as_f64().unwrap();
            prop_assert!(t >= last);
            if i <= sol.moves.len() {
                prop_assert!((t - i as f64 / fps).abs() < 1e-5);
            }
            last = t;
        }
    }

    /// A rate chart of random series names every series once in its legend and draws one
    /// error bar (three strokes in the series colour) per point.
    #[test]
    fn rate_charts_draw_every_series_and_point(series in proptest::collection::vec(proptest::collection::vec((0u32..=20, 1u32..=20), 1..5), 1..5)) {
        let chart = RateChart {
            title: "t".into(),
            x_label: "x".into(),
            series: series.iter().enumerate().map(|(i, pts)| RateSeries {
                name: format!("series {i}"),
                points: pts.iter().enumerate().map(|(k, &(a, b))| {
                    let (ok, n) = (a.min(b), b);
                    let [lo, hi] = sbp::experiment::wilson95(ok as usize, n as usize).unwrap();
                    RatePoint { x: 2.0 + k as f64, rate: f64::from(ok) / f64::from(n), ci_low: lo, ci_high: hi }
                }).collect(),
            }).collect(),
        };
        let svg = rate_svg(&chart).unwrap();
        let doc = Document::parse(&svg).unwrap();
        let texts: Vec<String> = doc.descendants().filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_string()).collect();
        for i in 0..series.len() {
            let name = format!("series {i}");
            prop_assert_eq!(texts.iter().filter(|t| **t == name).count(), 1);
        }
        let points: usize = series.iter().map(Vec::len).sum();
        // The series colours (tableau 10, in order).
        let colours = ["#1F77B4", "#FF7F0E", "#2CA02C", "#D62728", "#9467BD"];
        let strokes = doc.descendants().filter(|n| n.has_tag_name("line") && n.attribute("stroke-width") == Some("1")
            && n.attribute("stroke").is_some_and(|s| colours[..series.len()].contains(&s))).count();
        prop_assert_eq!(strokes, 3 * points);
    }
}
