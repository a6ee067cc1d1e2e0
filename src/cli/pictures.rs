//! The pictures the commands write: batch charts (`--plot`, `--plot-moves`), the routing
//! figure (`route --plot`), field images (`graph field --grid ... --svg`, `solve --field
//! TILE --svg`), animated solutions (`solve --svg`, `--svg-frames`) and asciicast recordings
//! (`solve --animate --cast`). Every file is written atomically.
//!
//! PNG beside SVG: a chart flag takes its format from the file name (`--plot rate.png`), and
//! `--png FILE` stands beside each `--svg FILE`; a PNG is the same SVG rendered by `resvg` with
//! the embedded font. `--gif FILE` writes a solution or plan as an animated GIF
//! (`sbp::draw::movie`).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;

use super::solve_args::{SolveArgs, parse_size};
use super::write_atomically;
use sbp::draw::board::{Timing, animation_svg, frame_svg};
use sbp::draw::field::FieldPicture;
use sbp::draw::hops::{HopPlot, hops_svg};
use sbp::draw::movie::{self, GifOptions, GifSummary};
use sbp::draw::raster::{self, Fonts};
use sbp::draw::{batch, chart};
use sbp::experiment::{GroupStats, Record};
use sbp::graph::{Graph, Grid, LabeledGraph};
use sbp::puzzle::{Board, Cell, Move, Puzzle};
use sbp::solution::{Solution, Status};
use sbp::text::source_name;
use sbp::tui::Player;
use sbp::tui::cast::write_cast;
use sbp::tui::player::{MAX_FPS, MIN_FPS, check_fps};

/// The chart options of `sbp batch` and `sbp batch merge`. Each chart is SVG, or PNG when
/// its file name ends in `.png`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Draw the success rate against the board side as SVG (PNG for FILE.png): one line per
    /// planner (and blank count and CRF weight when the batch has several), 95% Wilson
    /// intervals as error bars.
    #[arg(long, value_name = "FILE.svg|.png")]
    pub plot: Option<PathBuf>,
    /// Draw the mean moves of solved instances against the board side as SVG (PNG for
    /// FILE.png), on log–log axes, with the mean Manhattan lower bound (and the optimum, for
    /// Korf-format input) dashed and an n³ reference line.
    #[arg(long, value_name = "FILE.svg|.png")]
    pub plot_moves: Option<PathBuf>,
    /// Draw the mean solution length over the proven lower bound against the board side as
    /// SVG (PNG for FILE.png), one line per planner (and blank count), the bound (ratio 1)
    /// dashed.
    #[arg(long, value_name = "FILE.svg|.png")]
    pub plot_ratio: Option<PathBuf>,
    /// Draw the mean solution length over the Manhattan lower bound against the board side as
    /// SVG (PNG for FILE.png), one line per planner (and blank count), the bound (ratio 1)
    /// dashed: every planner against the same bound.
    #[arg(long, value_name = "FILE.svg|.png")]
    pub plot_ratio_manhattan: Option<PathBuf>,
}

/// Image formats sbp does not write: a picture path named for one of them is refused.
const OTHER_FORMATS: &[&str] = &[
    "jpg", "jpeg", "gif", "bmp", "webp", "tif", "tiff", "pdf", "eps", "ps", "avif",
];

/// The format of a picture file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PictureFormat {
    /// SVG: any name but the ones below.
    Svg,
    /// PNG: a name ending in `.png`.
    Png,
}

fn has_extension(path: &Path, ext: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

/// Refuses a `--svg` path named for another image format (`--svg x.png`, `.jpg`, `.pdf`,
/// ...): SVG bytes in a `.png` file open nowhere. Any other name (a FIFO, `/dev/stdout`) is
/// taken as it is.
///
/// # Errors
/// The path and the way out.
pub fn check_svg_path(flag: &str, path: &Path) -> anyhow::Result<()> {
    if has_extension(path, "png") {
        bail!(
            "{flag} {}: {flag} writes SVG; for a PNG use --png {}",
            path.display(),
            path.display()
        );
    }
    if OTHER_FORMATS.iter().any(|f| has_extension(path, f)) {
        bail!(
            "{flag} {}: sbp draws SVG and PNG; name the file `.svg` (and convert it if needed, e.g. `rsvg-convert -o {} {}`)",
            path.display(),
            path.display(),
            path.with_extension("svg").display()
        )
    }
    Ok(())
}

/// Refuses a `--png` path named for another image format (`--png x.svg`).
///
/// # Errors
/// The path and the way out.
pub fn check_png_path(flag: &str, path: &Path) -> anyhow::Result<()> {
    if has_extension(path, "svg") || OTHER_FORMATS.iter().any(|f| has_extension(path, f)) {
        bail!(
            "{flag} {}: {flag} writes PNG; name the file `.png`",
            path.display()
        );
    }
    Ok(())
}

/// The format of a chart path (`--plot FILE`): PNG for `.png`, SVG for any other name but
/// those of other image formats, which are refused.
///
/// # Errors
/// The path and the way out.
pub fn chart_format(flag: &str, path: &Path) -> anyhow::Result<PictureFormat> {
    if has_extension(path, "png") {
        return Ok(PictureFormat::Png);
    }
    if OTHER_FORMATS.iter().any(|f| has_extension(path, f)) {
        bail!(
            "{flag} {}: sbp draws SVG and PNG; name the file `.svg` or `.png`",
            path.display()
        );
    }
    Ok(PictureFormat::Svg)
}

/// The fonts PNGs and GIFs are drawn with: the embedded font, and the system's unless
/// `SBP_NO_SYSTEM_FONTS` is set (to see what a machine without fonts gets).
pub fn fonts() -> Fonts {
    if std::env::var_os("SBP_NO_SYSTEM_FONTS").is_some() {
        Fonts::Embedded
    } else {
        Fonts::WithSystem
    }
}

/// Writes `svg` rendered as a PNG (see [`raster::PNG_SCALE`]) to `path`.
///
/// # Errors
/// Rendering and writing failures, naming the path.
pub fn write_png(path: &Path, svg: &str) -> anyhow::Result<()> {
    let bytes = raster::svg_to_png(svg, fonts())
        .with_context(|| format!("cannot draw {}", path.display()))?;
    write_atomically(path, &bytes)
}

/// Writes a chart as SVG or PNG, as its file name says ([`chart_format`]).
///
/// # Errors
/// A refused name, rendering and writing failures.
pub fn write_chart(flag: &str, path: &Path, svg: &str) -> anyhow::Result<()> {
    match chart_format(flag, path)? {
        PictureFormat::Svg => write_atomically(path, svg.as_bytes()),
        PictureFormat::Png => write_png(path, svg),
    }
}

/// [`chart_format`] for every chart of `args`, before a batch runs.
///
/// # Errors
/// A chart path named for another image format.
pub fn check_plot_paths(args: &PlotArgs) -> anyhow::Result<()> {
    for (flag, path) in [
        ("--plot", &args.plot),
        ("--plot-moves", &args.plot_moves),
        ("--plot-ratio", &args.plot_ratio),
        ("--plot-ratio-manhattan", &args.plot_ratio_manhattan),
    ] {
        if let Some(p) = path {
            chart_format(flag, p)?;
        }
    }
    Ok(())
}

/// Writes an SVG document to `path` (checked to be `.svg`, see [`check_svg_path`]).
fn write_svg(flag: &str, path: &Path, svg: &str) -> anyhow::Result<()> {
    check_svg_path(flag, path)?;
    write_atomically(path, svg.as_bytes())
}

/// Writes the charts `args` asks for from a batch's statistics and records.
pub fn write_batch_plots(
    args: &PlotArgs,
    stats: &[GroupStats],
    records: &[Record],
) -> anyhow::Result<()> {
    if let Some(path) = &args.plot {
        let svg = chart::rate_svg(&batch::rate_chart(stats))
            .with_context(|| format!("cannot draw {}", path.display()))?;
        write_chart("--plot", path, &svg)?;
    }
    if let Some(path) = &args.plot_moves {
        let svg = chart::moves_svg(&batch::moves_chart(stats, records))
            .with_context(|| format!("cannot draw {} (no instance was solved?)", path.display()))?;
        write_chart("--plot-moves", path, &svg)?;
    }
    if let Some(path) = &args.plot_ratio {
        let svg = chart::moves_svg(&batch::ratio_chart(stats))
            .with_context(|| format!("cannot draw {} (no instance was solved?)", path.display()))?;
        write_chart("--plot-ratio", path, &svg)?;
    }
    if let Some(path) = &args.plot_ratio_manhattan {
        let svg = chart::moves_svg(&batch::manhattan_ratio_chart(stats))
            .with_context(|| format!("cannot draw {} (no instance was solved?)", path.display()))?;
        write_chart("--plot-ratio-manhattan", path, &svg)?;
    }
    Ok(())
}

/// Writes the routing figure: hops per trial and their histogram (`None` = not delivered).
pub fn write_hop_plot(path: &Path, title: String, hops: Vec<Option<usize>>) -> anyhow::Result<()> {
    let svg = hops_svg(&HopPlot { title, hops })
        .with_context(|| format!("cannot draw {}", path.display()))?;
    write_chart("--plot", path, &svg)
}

/// A grid graph for `sbp graph field --grid`: the open cells connected to the source, vertices
/// named `row,col`.
pub struct GridGraph {
    /// The board of walls and open cells the grid came from.
    pub board: Board,
    /// The grid on the source's connected open cells, unit costs.
    pub grid: Grid,
    /// The same graph with `row,col` labels.
    pub labeled: LabeledGraph,
    /// The name of the grid in messages.
    pub name: String,
}

/// Reads `row,col` (0-based).
fn parse_cell(label: &str, role: &str, board: &Board) -> anyhow::Result<usize> {
    let parsed = label.split_once(',').and_then(|(r, c)| {
        Some((
            r.trim().parse::<usize>().ok()?,
            c.trim().parse::<usize>().ok()?,
        ))
    });
    let Some((r, c)) = parsed else {
        bail!("the {role} `{label}` is not a grid cell `row,col` (0-based)");
    };
    if r >= board.rows() || c >= board.cols() {
        bail!(
            "the {role} {r},{c} is outside the {}×{} grid",
            board.rows(),
            board.cols()
        );
    }
    let cell = r * board.cols() + c;
    if board.cell(cell) == Cell::Wall {
        bail!("the {role} {r},{c} is a wall");
    }
    Ok(cell)
}

/// The board of a `--grid` argument: `RxC` (an open grid), a MovingAI `.map` file, or a
/// puzzle file (its start board's walls; tiles and blanks are open cells).
fn grid_board(spec: &str) -> anyhow::Result<(Board, String)> {
    let path = Path::new(spec);
    let looks_like_size = spec.contains(['x', 'X', '×'])
        && spec
            .chars()
            .all(|c| c.is_ascii_digit() || " xX×".contains(c));
    if looks_like_size && !path.exists() {
        let (rows, cols) = parse_size(spec).map_err(|e| anyhow::anyhow!("--grid {spec}: {e}"))?;
        let board = Board::new(rows, cols, vec![Cell::Blank; rows * cols]);
        return Ok((board, format!("{rows}×{cols} grid")));
    }
    super::maps::read_board(path)
}

/// Loads the grid of `--grid SPEC` restricted to the open cells connected to `source`.
///
/// # Errors
/// Unreadable or malformed grids; a source or target that is not an open cell `row,col` of
/// the grid; a target not connected to the source.
pub fn load_grid(spec: &str, source: &str, target: &str) -> anyhow::Result<GridGraph> {
    let (board, name) = grid_board(spec)?;
    let s = parse_cell(source, "source", &board).with_context(|| name.clone())?;
    let t = parse_cell(target, "target", &board).with_context(|| name.clone())?;
    let open = |cell: usize| board.cell(cell) != Cell::Wall;
    let full = Grid::new(board.rows(), board.cols(), open, |_, _| 1.0)?;
    let (comp, _) = full.graph.components();
    let home = comp[full.vertex(s).expect("the source is open")];
    let connected = |cell: usize| full.vertex(cell).is_some_and(|v| comp[v] == home);
    if !connected(t) {
        bail!("{name}: the target {target} is not connected to the source {source}");
    }
    let grid = Grid::new(board.rows(), board.cols(), connected, |_, _| 1.0)?;
    let labels = (0..grid.graph.vertex_count())
        .map(|v| {
            let cell = grid.cell(v);
            format!("{},{}", cell / board.cols(), cell % board.cols())
        })
        .collect();
    let labeled = LabeledGraph::new(grid.graph.clone(), labels);
    Ok(GridGraph {
        board,
        grid,
        labeled,
        name,
    })
}

/// Writes the image of a field on a `--grid` graph: `potentials` per vertex of
/// `g.grid`, source `s` and target `t` as vertices.
pub fn write_grid_field(
    out: Pictures<'_>,
    g: &GridGraph,
    potentials: &[f64],
    s: usize,
    t: usize,
    title: String,
) -> anyhow::Result<()> {
    let (rows, cols) = (g.board.rows(), g.board.cols());
    let per_cell: Vec<Option<f64>> = (0..rows * cols)
        .map(|cell| g.grid.vertex(cell).map(|v| potentials[v]))
        .collect();
    let graph: &Graph = &g.grid.graph;
    let cost = |a: usize, b: usize| {
        let (va, vb) = (g.grid.vertex(a), g.grid.vertex(b));
        va.zip(vb)
            .and_then(|(x, y)| graph.find_edge(x, y))
            .map_or(f64::NAN, |e| graph.edge(e).cost)
    };
    let picture = FieldPicture::new(
        rows,
        cols,
        |cell| g.board.cell(cell) != Cell::Wall,
        &per_cell,
        cost,
        g.grid.cell(s),
        g.grid.cell(t),
    )
    .context("cannot draw the field")?
    .with_title(title);
    out.write(&picture.to_svg())
}

/// Where a still picture goes: `--svg FILE`, `--png FILE`, or both.
#[derive(Debug, Clone, Copy)]
pub struct Pictures<'a> {
    /// `--svg FILE`.
    pub svg: Option<&'a Path>,
    /// `--png FILE`.
    pub png: Option<&'a Path>,
}

impl<'a> Pictures<'a> {
    /// The pictures of `--svg` and `--png`.
    pub fn of(svg: Option<&'a PathBuf>, png: Option<&'a PathBuf>) -> Pictures<'a> {
        Pictures {
            svg: svg.map(PathBuf::as_path),
            png: png.map(PathBuf::as_path),
        }
    }

    /// Refuses names of the wrong format, before any work.
    pub fn check(&self) -> anyhow::Result<()> {
        if let Some(p) = self.svg {
            check_svg_path("--svg", p)?;
        }
        if let Some(p) = self.png {
            check_png_path("--png", p)?;
        }
        Ok(())
    }

    /// Writes `svg` to the SVG file and, rendered, to the PNG file.
    pub fn write(&self, svg: &str) -> anyhow::Result<()> {
        if let Some(p) = self.svg {
            write_svg("--svg", p, svg)?;
        }
        if let Some(p) = self.png {
            check_png_path("--png", p)?;
            write_png(p, svg)?;
        }
        Ok(())
    }
}

/// `sbp solve FILE --field TILE --svg OUT` (or `--png OUT`): draws the tile's purpose field
/// on the start board (without solving) and returns exit code 0.
pub fn write_tile_field(puzzle: &Puzzle, args: &SolveArgs) -> anyhow::Result<u8> {
    let name = source_name(&args.file);
    let out = Pictures::of(args.svg.as_ref(), args.png.as_ref());
    let Some(label) = &args.field else {
        bail!("--field needs --svg FILE or --png FILE");
    };
    if out.svg.is_none() && out.png.is_none() {
        bail!("--field needs --svg FILE or --png FILE");
    }
    out.check()?;
    out.write(&tile_field(puzzle, label, &name)?.to_svg())?;
    Ok(super::EXIT_OK)
}

/// What a GIF holds, in one line.
pub fn describe_gif(path: &Path, s: &GifSummary, unit: &str) -> String {
    let sampled = if s.frames < s.steps + 1 {
        format!(" (sampled from {} {unit})", s.steps)
    } else {
        format!(" ({} {unit})", s.steps)
    };
    format!(
        "{}: GIF of {} frames{sampled}, {}×{} px at {} px per cell, {:.1} kB",
        path.display(),
        s.frames,
        s.width,
        s.height,
        s.cell_px,
        s.bytes as f64 / 1e3
    )
}

/// Writes the GIF of a puzzle solution through the one output writer.
///
/// # Errors
/// Drawing (moves that do not replay, too large a picture) and writing failures.
pub fn write_puzzle_gif(
    path: &Path,
    puzzle: &Puzzle,
    moves: &[Move],
    title: &str,
    opts: &GifOptions,
) -> anyhow::Result<String> {
    let mut summary = None;
    super::output::write_with(path, |out| {
        let s = movie::puzzle_gif(out, puzzle, moves, title, opts)
            .with_context(|| format!("cannot draw {}", path.display()))?;
        summary = Some(s);
        Ok(())
    })?;
    Ok(describe_gif(path, &summary.expect("written"), "moves"))
}

/// Writes the GIF of a MAPF plan through the one output writer.
///
/// # Errors
/// Drawing (a plan that does not fit the map, too large a picture) and writing failures.
pub fn write_plan_gif(
    path: &Path,
    map: &Board,
    goals: &[usize],
    plan: &sbp::mapf::Plan,
    title: &str,
    opts: &GifOptions,
) -> anyhow::Result<String> {
    let mut summary = None;
    super::output::write_with(path, |out| {
        let s = movie::plan_gif(out, map, goals, plan, title, opts)
            .with_context(|| format!("cannot draw {}", path.display()))?;
        summary = Some(s);
        Ok(())
    })?;
    Ok(describe_gif(path, &summary.expect("written"), "steps"))
}

/// The first and the last frame of a solution side by side, as one PNG (`--png FILE`): the
/// still frames `--svg-frames` writes, rendered.
///
/// # Errors
/// Moves that do not replay; rendering and writing failures.
pub fn write_ends_png(
    path: &Path,
    puzzle: &Puzzle,
    moves: &[Move],
    name: &str,
) -> anyhow::Result<()> {
    check_png_path("--png", path)?;
    let mut end = puzzle.start.clone();
    for (i, &m) in moves.iter().enumerate() {
        end.apply(m)
            .with_context(|| format!("move {} of the solution does not replay", i + 1))?;
    }
    let n = moves.len();
    let first = frame_svg(puzzle, &puzzle.start, None, &format!("{name} · start"));
    let last = frame_svg(puzzle, &end, None, &format!("{name} · after {n} moves"));
    let render = |svg: &str| {
        raster::Svg::parse(svg, fonts())
            .and_then(|d| d.render(raster::PNG_SCALE))
            .with_context(|| format!("cannot draw {}", path.display()))
    };
    let both = raster::side_by_side(&[render(&first)?, render(&last)?], 40)
        .with_context(|| format!("cannot draw {}", path.display()))?;
    let bytes =
        raster::png_bytes(&both).with_context(|| format!("cannot draw {}", path.display()))?;
    write_atomically(path, &bytes)
}

/// The `--png` and `--gif` of `sbp solve` for `moves` (held, or read back from the moves
/// file).
pub fn write_solve_raster(puzzle: &Puzzle, moves: &[Move], args: &SolveArgs) -> anyhow::Result<()> {
    let name = source_name(&args.file);
    if let Some(path) = &args.png {
        write_ends_png(path, puzzle, moves, &name)?;
    }
    if let Some(path) = &args.gifs.gif {
        let line = write_puzzle_gif(path, puzzle, moves, &name, &args.gifs.options(args.fps))?;
        eprintln!("sbp: {line}");
    }
    Ok(())
}

/// Checks the picture options of `sbp solve` before solving: the names, and the speed of an
/// animated SVG or GIF.
pub fn check_solve_pictures(args: &SolveArgs) -> anyhow::Result<()> {
    if let Some(p) = &args.svg {
        check_svg_path("--svg", p)?;
    }
    if let Some(p) = &args.png {
        check_png_path("--png", p)?;
    }
    args.gifs.check(args.fps)?;
    if args.svg.is_some() && check_fps(args.fps).is_err() {
        bail!(
            "--fps must be between {MIN_FPS} and {MAX_FPS} moves per second, got {}",
            super::short_number(args.fps)
        );
    }
    Ok(())
}

/// Writes the solution pictures `sbp solve` asks for: `--svg` (the animated solution) and
/// `--svg-frames DIR`.
pub fn write_solve_pictures(
    puzzle: &Puzzle,
    sol: &Solution,
    args: &SolveArgs,
) -> anyhow::Result<()> {
    let name = source_name(&args.file);
    check_picture_size(puzzle, sol, args)?;
    if let Some(path) = &args.svg {
        let timing = Timing {
            seconds_per_move: 1.0 / args.fps,
            ..Timing::default()
        };
        let svg = animation_svg(
            puzzle,
            &sol.moves,
            timing,
            &solution_caption(puzzle, sol, &name),
        )
        .with_context(|| format!("cannot draw {}", path.display()))?;
        write_svg("--svg", path, &svg)?;
    }
    if let Some(dir) = &args.svg_frames {
        write_frames(dir, puzzle, sol, &name)?;
    }
    write_solve_raster(puzzle, &sol.moves, args)
}

/// Most moves an animated `--svg` draws (the document grows by about 50 bytes a move per
/// moving tile).
pub const SVG_MAX_MOVES: usize = 200_000;
/// Most tile·move steps an animated `--svg` computes (its time is `O(tiles · moves)`).
pub const SVG_MAX_WORK: u64 = 200_000_000;
/// Most moves `--svg-frames` writes frames for (one file per move, plus the start).
pub const MAX_FRAMES_MOVES: usize = 10_000;

/// Refuses `--svg` and `--svg-frames` for solutions above [`SVG_MAX_MOVES`] /
/// [`SVG_MAX_WORK`] and [`MAX_FRAMES_MOVES`], before anything is written, naming the
/// alternatives.
fn check_picture_size(puzzle: &Puzzle, sol: &Solution, args: &SolveArgs) -> anyhow::Result<()> {
    let moves = sol.moves.len();
    let tiles = puzzle.labels.len() as u64;
    if let Some(path) = &args.svg
        && (moves > SVG_MAX_MOVES || tiles.saturating_mul(moves as u64) > SVG_MAX_WORK)
    {
        bail!(
            "{}: not drawn: the solution has {moves} moves of {tiles} tiles, and an animated SVG is limited to {SVG_MAX_MOVES} moves and {SVG_MAX_WORK} tile·moves (larger ones take minutes and hundreds of MB, and browsers cannot play them); write the moves with --out-moves FILE or a recording with --animate --cast FILE.cast instead",
            path.display()
        );
    }
    if let Some(dir) = &args.svg_frames
        && moves > MAX_FRAMES_MOVES
    {
        bail!(
            "{}: not written: the solution has {moves} moves, and --svg-frames writes at most {MAX_FRAMES_MOVES} moves (one file each); write the moves with --out-moves FILE or a recording with --animate --cast FILE.cast instead",
            dir.display()
        );
    }
    Ok(())
}

/// `walls-ring.txt · hybrid · 24 moves` (or `not solved`, `unsolvable`).
fn solution_caption(puzzle: &Puzzle, sol: &Solution, name: &str) -> String {
    let outcome = match sol.status {
        Status::Solved => format!("{} moves", sol.moves.len()),
        Status::Failed => format!("not solved ({} moves made)", sol.moves.len()),
        Status::Unsolvable => "unsolvable".to_string(),
    };
    format!(
        "{name} · {}×{} · {} · {outcome}",
        puzzle.rows(),
        puzzle.cols(),
        sol.planner.name()
    )
}

/// The purpose field of the tile labelled `label` on the start board: the DHPF on the open
/// cells with unit costs, the tile's cell at 1 and its goal cell at 0 (the field the
/// animation's heat map shows).
fn tile_field(puzzle: &Puzzle, label: &str, name: &str) -> anyhow::Result<FieldPicture> {
    let tile = puzzle
        .tile(label)
        .with_context(|| format!("{name}: the board has no tile `{label}`"))?;
    let board = &puzzle.start;
    let (source, sink) = (
        board.position(tile).expect("every tile is on the board"),
        puzzle.goal.position(tile).expect("every tile has a goal"),
    );
    if source == sink {
        bail!("{name}: tile {label} is on its goal cell already, so it has no purpose field");
    }
    let potentials = sbp::cell_field::heat_map(puzzle, board, tile)
        .with_context(|| format!("{name}: tile {label} cannot reach its goal cell"))?;
    let labels = board
        .cells()
        .iter()
        .map(|c| match c {
            Cell::Tile(t) => Some(puzzle.labels[*t as usize].clone()),
            _ => None,
        })
        .collect();
    let (rows, cols) = (board.rows(), board.cols());
    let goal = (sink / cols, sink % cols);
    Ok(FieldPicture::new(
        rows,
        cols,
        |cell| board.cell(cell) != Cell::Wall,
        &potentials,
        |_, _| 1.0,
        source,
        sink,
    )?
    .with_labels(labels)
    .with_title(format!(
        "{name}: purpose field of tile {label} (goal {},{})",
        goal.0, goal.1
    )))
}

/// One still SVG per frame: `DIR/frame-0000.svg` (the start) to `frame-N.svg` (after N moves),
/// numbers zero-padded to the width of N (at least 4 digits) so that the names sort in order.
fn write_frames(dir: &Path, puzzle: &Puzzle, sol: &Solution, name: &str) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let digits = sol.moves.len().to_string().len().max(4);
    let mut board = puzzle.start.clone();
    let n = sol.moves.len();
    for i in 0..=n {
        if i > 0 {
            board
                .apply(sol.moves[i - 1])
                .with_context(|| format!("move {i} of the solution does not replay"))?;
        }
        let moving = (i > 0).then(|| sol.moves[i - 1].tile);
        let what = if i == 0 {
            "start".to_string()
        } else {
            let m = sol.moves[i - 1];
            format!("{}{}", puzzle.labels[m.tile as usize], m.dir.letter())
        };
        let caption = format!("{name} · move {i}/{n} · {what}");
        let svg = frame_svg(puzzle, &board, moving, &caption);
        write_atomically(&dir.join(format!("frame-{i:0digits$}.svg")), svg.as_bytes())?;
    }
    Ok(())
}

/// Records the animation of `sol` as an asciicast v2 file (`--animate --cast FILE`).
pub fn write_cast_file(
    path: &Path,
    puzzle: &Puzzle,
    sol: &Solution,
    args: &SolveArgs,
) -> anyhow::Result<()> {
    let mut player = Player::new(puzzle, sol, args.fps).context("cannot animate the solution")?;
    let title = format!("sbp solve {}", source_name(&args.file));
    super::output::write_with(path, |out| {
        write_cast(out, &mut player, args.heat, &title)?;
        Ok(())
    })
}
