use sbp::agents::Phase;
use sbp::pebble::peel::peel;
use sbp::pebble::structure::CellGraph;
use sbp::pebble::work::Work;
use sbp::puzzle::Cell;
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
use std::path::Path;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = read_map_file(Path::new(&a[1])).unwrap();
    let scen = read_scen_file(Path::new(&a[2])).unwrap();
    let n: usize = a[3].parse().unwrap();
    let p = scen.agents(&map, n).unwrap().puzzle(&map).unwrap();
    let g = CellGraph::open_cells(&p.start);
    let (comp, _) = g.components();
    let big: Vec<usize> = (0..g.len())
        .filter(|&v| comp[v] == comp[0])
        .map(|v| g.cell(v))
        .collect();
    let g = CellGraph::new(p.rows(), p.cols(), big);
    let goal: Vec<Cell> = g.cells().iter().map(|&c| p.goal.cell(c)).collect();
    let mut w = Work::new(p.start.clone(), Phase::Serial);
    let t = std::time::Instant::now();
    let frozen = peel(&mut w, &g, &goal, 2.0);
    let placed = frozen.iter().filter(|&&f| f).count();
    let tiles = goal.iter().filter(|c| matches!(c, Cell::Tile(_))).count();
    let correct = (0..g.len())
        .filter(|&v| matches!(goal[v], Cell::Tile(_)) && w.board.cell(g.cell(v)) == goal[v])
        .count();
    println!(
        "placed {placed} of {tiles} goal tiles, correct {correct}, moves {}, {:?}",
        w.moves.len(),
        t.elapsed()
    );
}
