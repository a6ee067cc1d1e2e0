//! Animated GIFs of a puzzle solution or a MAPF plan, for places a page cannot go (a chat, an
//! issue tracker).
//!
//! - **Frames**: at most [`GifOptions::max_frames`]; a longer solution is sampled evenly, the
//!   start and the end always included ([`sample_steps`]). Each frame shows the board after its
//!   step, a caption (`title · move k/n`) and a progress bar.
//! - **Size**: [`GifOptions::cell_px`] pixels per cell, or as many as fit
//!   [`GifOptions::max_width`] (at most [`MAX_AUTO_CELL`]); [`layout`] says where every cell
//!   is.
//! - **Drawing**: each distinct cell picture (a tile with its label in one of three colours, an
//!   agent, a goal, the floor, a wall) is rendered once — tiles with `resvg` from the same SVG
//!   as the still frames ([`super::board::tile_svg`]), agents with tiny-skia — and mapped onto
//!   one fixed 255-colour palette; a frame is then made by copying those pictures into the
//!   cells that changed. Only the rectangle that changed since the previous frame is encoded,
//!   its unchanged pixels transparent, so a frame costs about what moved.
//!
//! GIF rather than APNG: every chat and issue tracker animates a GIF (several show an APNG as
//! a still), and the pictures here are flat colours that fit a 256-colour palette.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::io::Write;

use resvg::tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Transform};

use super::DrawError;
use super::board::{AWAY, FLOOR_FILL, HOME, MOVING, tile_svg};
use super::palette::{INK, WALL};
use super::raster::{Fonts, Svg, new_pixmap};
use crate::counting::CountingWriter;
use crate::mapf::Plan;
use crate::puzzle::{Board, Cell, Move, Puzzle, TileId};

/// Default [`GifOptions::max_frames`].
pub const DEFAULT_MAX_FRAMES: usize = 300;
/// Default [`GifOptions::max_width`] in pixels.
pub const DEFAULT_MAX_WIDTH: u32 = 640;
/// Most pixels per cell chosen automatically.
pub const MAX_AUTO_CELL: u32 = 40;
/// Most frames per second (GIF delays are in hundredths of a second, and viewers slow down
/// delays under two of them).
pub const MAX_FPS: f64 = 50.0;
/// How long the first frame stays, in milliseconds.
pub const HOLD_START_MS: u32 = 1000;
/// How long the last frame stays, in milliseconds.
pub const HOLD_END_MS: u32 = 2000;

const MARGIN: u32 = 6;
const CAPTION: u32 = 18;
const BAR_GAP: u32 = 3;
const BAR: u32 = 4;
/// The narrowest picture, so that the caption has room.
const MIN_WIDTH: u32 = 240;
/// The palette index that marks unchanged pixels of a frame.
const TRANSPARENT: u8 = 255;

/// How a GIF is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GifOptions {
    /// Most frames (at least 2: the start and the end).
    pub max_frames: usize,
    /// Pixels per cell; `None` = as many as fit `max_width` (1 to [`MAX_AUTO_CELL`]).
    pub cell_px: Option<u32>,
    /// The widest board in pixels when `cell_px` is `None`.
    pub max_width: u32,
    /// Frames per second between the held first and last frames (0.1 to [`MAX_FPS`]).
    pub fps: f64,
}

impl Default for GifOptions {
    fn default() -> GifOptions {
        GifOptions {
            max_frames: DEFAULT_MAX_FRAMES,
            cell_px: None,
            max_width: DEFAULT_MAX_WIDTH,
            fps: 8.0,
        }
    }
}

/// What a GIF holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GifSummary {
    /// Frames written.
    pub frames: usize,
    /// Steps (moves or time steps) of the solution or plan.
    pub steps: usize,
    /// The step each frame shows, in order (0 = the start).
    pub frame_steps: Vec<usize>,
    /// Width and height in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixels per cell.
    pub cell_px: u32,
    /// Bytes written.
    pub bytes: u64,
}

/// Where the board sits in a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Pixels per cell.
    pub cell: u32,
    /// Left edge of the board.
    pub left: u32,
    /// Top edge of the board.
    pub top: u32,
    /// Columns of the board.
    pub cols: u32,
    /// Rows of the board.
    pub rows: u32,
    /// Width of the picture.
    pub width: u32,
    /// Height of the picture.
    pub height: u32,
}

impl Layout {
    /// The pixel at the centre of `cell` (row-major index).
    pub fn centre(&self, cell: usize) -> (u32, u32) {
        let (r, c) = (
            (cell / self.cols as usize) as u32,
            (cell % self.cols as usize) as u32,
        );
        (
            self.left + c * self.cell + self.cell / 2,
            self.top + r * self.cell + self.cell / 2,
        )
    }

    /// The top-left pixel of `cell`.
    fn corner(&self, cell: usize) -> (u32, u32) {
        let (r, c) = (
            (cell / self.cols as usize) as u32,
            (cell % self.cols as usize) as u32,
        );
        (self.left + c * self.cell, self.top + r * self.cell)
    }
}

/// The layout of a `rows × cols` board under `opts`.
///
/// # Errors
/// [`DrawError::BadValue`] for a cell size of 0 or a picture wider or taller than 4096 pixels.
pub fn layout(rows: usize, cols: usize, opts: &GifOptions) -> Result<Layout, DrawError> {
    let (rows, cols) = (rows as u32, cols as u32);
    let cell = match opts.cell_px {
        Some(c) => c,
        None => (opts.max_width / cols.max(1)).clamp(1, MAX_AUTO_CELL),
    };
    if cell == 0 {
        return Err(DrawError::BadValue("a cell size of 0 pixels".into()));
    }
    let (bw, bh) = (cols * cell, rows * cell);
    let width = bw.max(MIN_WIDTH) + 2 * MARGIN;
    let height = MARGIN + CAPTION + bh + BAR_GAP + BAR + MARGIN;
    if width > 4096 || height > 4096 {
        return Err(DrawError::BadValue(format!(
            "a {width}×{height} GIF (a {cols}×{rows} board at {cell} pixels per cell); GIFs here are at most 4096 pixels on a side: choose fewer pixels per cell"
        )));
    }
    Ok(Layout {
        cell,
        left: (width - bw) / 2,
        top: MARGIN + CAPTION,
        cols,
        rows,
        width,
        height,
    })
}

/// The steps `0..=steps` that frames show when at most `cap` (≥ 2) frames are allowed: all of
/// them when they fit, else `cap` steps spread evenly, the first 0 and the last `steps`.
///
/// # Complexity
/// `O(min(steps, cap))`.
pub fn sample_steps(steps: usize, cap: usize) -> Vec<usize> {
    let cap = cap.max(2);
    if steps < cap {
        return (0..=steps).collect();
    }
    (0..cap)
        .map(|i| ((i as u128 * steps as u128 + (cap as u128 - 1) / 2) / (cap as u128 - 1)) as usize)
        .collect()
}

fn rgb(hex: &str) -> [u8; 3] {
    let v = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap_or(0);
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

fn mix(a: [u8; 3], b: [u8; 3], t: f64) -> [u8; 3] {
    let m = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
    [m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2])]
}

const WHITE: [u8; 3] = [255, 255, 255];
const STROKE: &str = "#555555";
const BAR_FILL: &str = "#7570b3";
const TRACK: &str = "#dddddd";

/// One fixed palette of at most 255 colours (index 255 marks unchanged pixels), with each
/// other colour sent to its nearest entry.
struct Palette {
    colours: Vec<[u8; 3]>,
    nearest: HashMap<[u8; 3], u8>,
}

impl Palette {
    fn new(wanted: impl IntoIterator<Item = [u8; 3]>) -> Palette {
        let mut colours: Vec<[u8; 3]> = Vec::new();
        for c in wanted {
            if colours.len() < usize::from(TRANSPARENT) && !colours.contains(&c) {
                colours.push(c);
            }
        }
        let nearest = colours
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, i as u8))
            .collect();
        Palette { colours, nearest }
    }

    fn index(&mut self, c: [u8; 3]) -> u8 {
        if let Some(&i) = self.nearest.get(&c) {
            return i;
        }
        let d = |p: &[u8; 3]| {
            (0..3)
                .map(|k| (i32::from(p[k]) - i32::from(c[k])).pow(2))
                .sum::<i32>()
        };
        let (i, _) = self
            .colours
            .iter()
            .enumerate()
            .min_by_key(|(_, p)| d(p))
            .expect("the palette is not empty");
        self.nearest.insert(c, i as u8);
        i as u8
    }

    /// The GIF's global colour table: 256 entries.
    fn table(&self) -> Vec<u8> {
        let mut t = Vec::with_capacity(768);
        for i in 0..256 {
            t.extend_from_slice(self.colours.get(i).unwrap_or(&WHITE));
        }
        t
    }

    /// A pixmap as palette indices.
    fn indices(&mut self, p: &Pixmap) -> Vec<u8> {
        p.pixels()
            .iter()
            .map(|px| {
                let c = px.demultiply();
                self.index([c.red(), c.green(), c.blue()])
            })
            .collect()
    }
}

/// A square picture of one cell, as palette indices.
type Sprite = Vec<u8>;

/// The frame being drawn, the previous one, and the encoder.
struct Canvas<W: Write> {
    layout: Layout,
    now: Vec<u8>,
    before: Vec<u8>,
    palette: Palette,
    encoder: gif::Encoder<CountingWriter<W>>,
    frames: usize,
}

fn gif_error(e: impl std::fmt::Display) -> DrawError {
    DrawError::Render(format!("cannot write the GIF: {e}"))
}

impl<W: Write> Canvas<W> {
    fn new(out: W, layout: Layout, palette: Palette) -> Result<Canvas<W>, DrawError> {
        let n = layout.width as usize * layout.height as usize;
        let mut palette = palette;
        let white = palette.index(WHITE);
        let mut encoder = gif::Encoder::new(
            CountingWriter::new(out),
            layout.width as u16,
            layout.height as u16,
            &palette.table(),
        )
        .map_err(gif_error)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(gif_error)?;
        Ok(Canvas {
            layout,
            now: vec![white; n],
            before: vec![TRANSPARENT; n],
            palette,
            encoder,
            frames: 0,
        })
    }

    fn blit(&mut self, x: u32, y: u32, w: u32, pixels: &[u8]) {
        let width = self.layout.width as usize;
        for (r, row) in pixels.chunks(w as usize).enumerate() {
            let start = (y as usize + r) * width + x as usize;
            self.now[start..start + row.len()].copy_from_slice(row);
        }
    }

    fn put_cell(&mut self, cell: usize, sprite: &[u8]) {
        let (x, y) = self.layout.corner(cell);
        self.blit(x, y, self.layout.cell, sprite);
    }

    /// The caption and the progress bar of step `k` of `n`.
    fn chrome(&mut self, title: &str, k: usize, n: usize, unit: &str) -> Result<(), DrawError> {
        let w = self.layout.width;
        let text = fit_caption(title, &format!(" · {unit} {k}/{n}"), w);
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{CAPTION}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/><text x="{}" y="13" font-size="12" text-anchor="middle" fill="{INK}">{}</text></svg>"#,
            w / 2,
            escape(&text)
        );
        let strip = Svg::parse(&svg, Fonts::WithSystem)?.render(1.0)?;
        let pixels = self.palette.indices(&strip);
        self.blit(0, MARGIN, w, &pixels[..(w * CAPTION) as usize]);
        let l = self.layout;
        let bar_w = l.cols * l.cell;
        let y = l.top + l.rows * l.cell + BAR_GAP;
        let done = if n == 0 {
            bar_w
        } else {
            (u64::from(bar_w) * k as u64 / n as u64) as u32
        };
        let (fill, track) = (
            self.palette.index(rgb(BAR_FILL)),
            self.palette.index(rgb(TRACK)),
        );
        let row: Vec<u8> = (0..bar_w)
            .map(|x| if x < done { fill } else { track })
            .collect();
        for dy in 0..BAR {
            self.blit(l.left, y + dy, bar_w, &row);
        }
        Ok(())
    }

    /// Encodes the frame: the whole picture first, then the rectangle that changed, its
    /// unchanged pixels transparent.
    fn emit(&mut self, delay_ms: u32) -> Result<(), DrawError> {
        let (w, h) = (self.layout.width as usize, self.layout.height as usize);
        let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
        for y in 0..h {
            let row = y * w;
            for x in 0..w {
                if self.now[row + x] != self.before[row + x] {
                    x0 = x0.min(x);
                    x1 = x1.max(x + 1);
                    y0 = y0.min(y);
                    y1 = y1.max(y + 1);
                }
            }
        }
        if x0 >= x1 {
            // Nothing changed: one transparent pixel carries the delay.
            (x0, y0, x1, y1) = (0, 0, 1, 1);
        }
        let mut buffer = Vec::with_capacity((x1 - x0) * (y1 - y0));
        for y in y0..y1 {
            for x in x0..x1 {
                let (a, b) = (self.now[y * w + x], self.before[y * w + x]);
                buffer.push(if a == b { TRANSPARENT } else { a });
            }
        }
        let frame = gif::Frame {
            left: x0 as u16,
            top: y0 as u16,
            width: (x1 - x0) as u16,
            height: (y1 - y0) as u16,
            buffer: std::borrow::Cow::Owned(buffer),
            delay: (delay_ms / 10).clamp(2, u32::from(u16::MAX)) as u16,
            dispose: gif::DisposalMethod::Keep,
            transparent: Some(TRANSPARENT),
            ..gif::Frame::default()
        };
        self.encoder.write_frame(&frame).map_err(gif_error)?;
        self.before.copy_from_slice(&self.now);
        self.frames += 1;
        Ok(())
    }

    /// Ends the GIF and sums it up: `steps` of the solution, `frame_steps` shown.
    fn finish(self, steps: usize, frame_steps: Vec<usize>) -> Result<GifSummary, DrawError> {
        let frames = self.frames;
        let layout = self.layout;
        let mut inner = self.encoder.into_inner().map_err(gif_error)?;
        inner.flush().map_err(gif_error)?;
        Ok(GifSummary {
            frames,
            steps,
            frame_steps,
            width: layout.width,
            height: layout.height,
            cell_px: layout.cell,
            bytes: inner.bytes(),
        })
    }
}

/// `title` and `tail`, the title cut from the left (after an ellipsis) so that the caption
/// fits `width` pixels at 12 pixels a line (about 7 pixels a character, generously).
fn fit_caption(title: &str, tail: &str, width: u32) -> String {
    let room = (width.saturating_sub(12) / 7) as usize;
    let (t, n) = (title.chars().count(), tail.chars().count());
    if t + n <= room {
        return format!("{title}{tail}");
    }
    let keep = room.saturating_sub(n + 1);
    let cut: String = title.chars().skip(t - keep.min(t)).collect();
    format!("…{cut}{tail}")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn check_options(opts: &GifOptions) -> Result<(), DrawError> {
    if opts.max_frames < 2 {
        return Err(DrawError::BadValue(format!(
            "at most {} frames: a GIF needs at least 2 (the start and the end)",
            opts.max_frames
        )));
    }
    if !(opts.fps.is_finite() && (0.1..=MAX_FPS).contains(&opts.fps)) {
        return Err(DrawError::BadValue(format!(
            "{} frames per second (0.1 to {MAX_FPS})",
            opts.fps
        )));
    }
    Ok(())
}

/// The delay of frame `i` of `count`.
fn delay_ms(i: usize, count: usize, fps: f64) -> u32 {
    if i == 0 {
        HOLD_START_MS
    } else if i + 1 == count {
        HOLD_END_MS
    } else {
        (1000.0 / fps).round() as u32
    }
}

/// A cell with 1-pixel white lines on its top and left edges (the floor's grid), as RGB.
fn cell_pixmap(side: u32, fill: [u8; 3]) -> Result<Pixmap, DrawError> {
    let mut p = new_pixmap(side, side)?;
    p.fill(resvg::tiny_skia::Color::from_rgba8(
        fill[0], fill[1], fill[2], 255,
    ));
    if side >= 6 {
        let white =
            resvg::tiny_skia::PremultipliedColorU8::from_rgba(255, 255, 255, 255).expect("opaque");
        let s = side as usize;
        let px = p.pixels_mut();
        for i in 0..s {
            px[i] = white;
            px[i * s] = white;
        }
    }
    Ok(p)
}

/// What a puzzle cell shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum PuzzleCell {
    Floor,
    Wall,
    Tile(TileId, u8),
}

const SHADES: [&str; 3] = [HOME, AWAY, MOVING];

/// The colours a puzzle GIF uses: flat fills, and the blends their edges and labels make.
fn puzzle_palette() -> Palette {
    let floor = rgb(FLOOR_FILL);
    let mut wanted = vec![
        WHITE,
        floor,
        rgb(WALL),
        rgb(INK),
        rgb(HOME),
        rgb(AWAY),
        rgb(MOVING),
        rgb(STROKE),
        rgb(BAR_FILL),
        rgb(TRACK),
    ];
    let ink = rgb(INK);
    let stroke = rgb(STROKE);
    for f in [WHITE, floor, rgb(HOME), rgb(AWAY), rgb(MOVING)] {
        wanted.extend((1..16).map(|i| mix(ink, f, f64::from(i) / 16.0)));
    }
    for f in [floor, rgb(HOME), rgb(AWAY), rgb(MOVING)] {
        wanted.extend((1..7).map(|i| mix(stroke, f, f64::from(i) / 7.0)));
        wanted.extend((1..5).map(|i| mix(floor, f, f64::from(i) / 5.0)));
    }
    Palette::new(wanted)
}

/// Renders puzzle cells once each.
struct PuzzleSprites<'a> {
    puzzle: &'a Puzzle,
    side: u32,
    cache: HashMap<PuzzleCell, Sprite>,
}

impl PuzzleSprites<'_> {
    fn get(&mut self, what: PuzzleCell, palette: &mut Palette) -> Result<&Sprite, DrawError> {
        if !self.cache.contains_key(&what) {
            let floor = rgb(FLOOR_FILL);
            let pixmap = match what {
                PuzzleCell::Floor => cell_pixmap(self.side, floor)?,
                PuzzleCell::Wall => cell_pixmap(self.side, rgb(WALL))?,
                PuzzleCell::Tile(t, shade) => {
                    let fill = SHADES[usize::from(shade)];
                    if self.side < 6 {
                        cell_pixmap(self.side, rgb(fill))?
                    } else {
                        let mut p = cell_pixmap(self.side, floor)?;
                        let svg = tile_svg(&self.puzzle.labels[t as usize], fill, self.side);
                        Svg::parse(&svg, Fonts::WithSystem)?.render_onto(&mut p, 1.0);
                        p
                    }
                }
            };
            self.cache.insert(what, palette.indices(&pixmap));
        }
        Ok(&self.cache[&what])
    }
}

/// Writes the solution `moves` of `puzzle` as an animated GIF to `out`.
///
/// Tiles on their goal cell are green, elsewhere amber, and the tile of the last move pink
/// (not in the first and last frames); the last frame of a solution shows every tile green.
///
/// # Errors
/// [`DrawError::BadValue`] for moves that do not replay, bad options or too large a picture;
/// [`DrawError::Render`] when writing fails.
///
/// # Complexity
/// `O(moves)` to replay, plus per frame `O(changed cells · cell² + picture)`; each distinct
/// tile picture is rendered once.
pub fn puzzle_gif<W: Write>(
    out: W,
    puzzle: &Puzzle,
    moves: &[Move],
    title: &str,
    opts: &GifOptions,
) -> Result<GifSummary, DrawError> {
    check_options(opts)?;
    let start = &puzzle.start;
    let l = layout(start.rows(), start.cols(), opts)?;
    let n = moves.len();
    let steps = sample_steps(n, opts.max_frames);
    let mut canvas = Canvas::new(out, l, puzzle_palette())?;
    let mut sprites = PuzzleSprites {
        puzzle,
        side: l.cell,
        cache: HashMap::new(),
    };
    let cells = start.cells().len();
    let mut shown: Vec<Option<PuzzleCell>> = vec![None; cells];
    let mut board = start.clone();
    let mut applied = 0;
    for (i, &k) in steps.iter().enumerate() {
        while applied < k {
            board.apply(moves[applied]).map_err(|e| {
                DrawError::BadValue(format!("move {} does not replay ({e})", applied + 1))
            })?;
            applied += 1;
        }
        let moving = (i > 0 && i + 1 < steps.len()).then(|| moves[k - 1].tile);
        for (cell, slot) in shown.iter_mut().enumerate() {
            let what = match board.cell(cell) {
                Cell::Wall => PuzzleCell::Wall,
                Cell::Blank => PuzzleCell::Floor,
                c @ Cell::Tile(t) => {
                    let shade = if Some(t) == moving {
                        2
                    } else {
                        u8::from(puzzle.goal.cell(cell) != c)
                    };
                    PuzzleCell::Tile(t, shade)
                }
            };
            if *slot != Some(what) {
                let sprite = sprites.get(what, &mut canvas.palette)?.clone();
                canvas.put_cell(cell, &sprite);
                *slot = Some(what);
            }
        }
        canvas.chrome(title, k, n, "move")?;
        canvas.emit(delay_ms(i, steps.len(), opts.fps))?;
    }
    canvas.finish(n, steps)
}

/// How many agent colours a plan GIF cycles through.
pub const AGENT_COLOURS: usize = 40;

/// The colour of agent `i` (cycling after [`AGENT_COLOURS`]): hues a golden angle apart,
/// saturated and mid-light so that they stand out from the floor and the walls.
pub fn agent_rgb(i: usize) -> [u8; 3] {
    let h = ((i % AGENT_COLOURS) as f64 * 0.618_033_988_75).fract() * 6.0;
    let (s, v) = (0.75, if i % 2 == 0 { 0.85 } else { 0.65 });
    let c = v * s;
    let x = c * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    let to = |u: f64| ((u + m) * 255.0).round() as u8;
    [to(r), to(g), to(b)]
}

/// The fill of agent `i`'s goal cell: its colour, light.
pub fn goal_rgb(i: usize) -> [u8; 3] {
    mix(agent_rgb(i), rgb(FLOOR_FILL), 0.65)
}

/// What a map cell shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum MapCell {
    Wall,
    /// The floor, or the goal of an agent colour.
    Ground(Option<u16>),
    /// An agent colour on a ground.
    Agent(u16, Option<u16>),
}

fn plan_palette() -> Palette {
    let floor = rgb(FLOOR_FILL);
    let ink = rgb(INK);
    let mut wanted = vec![WHITE, floor, rgb(WALL), ink, rgb(BAR_FILL), rgb(TRACK)];
    wanted.extend((1..16).map(|i| mix(ink, WHITE, f64::from(i) / 16.0)));
    for k in 0..AGENT_COLOURS {
        wanted.push(agent_rgb(k));
        wanted.push(goal_rgb(k));
    }
    for k in 0..AGENT_COLOURS {
        let a = agent_rgb(k);
        wanted.push(mix(a, floor, 1.0 / 3.0));
        wanted.push(mix(a, floor, 2.0 / 3.0));
        wanted.push(mix(a, goal_rgb(k), 0.5));
    }
    Palette::new(wanted)
}

fn map_sprite(side: u32, what: MapCell) -> Result<Pixmap, DrawError> {
    let ground = |g: Option<u16>| g.map_or(rgb(FLOOR_FILL), |k| goal_rgb(usize::from(k)));
    match what {
        MapCell::Wall => cell_pixmap(side, rgb(WALL)),
        MapCell::Ground(g) => cell_pixmap(side, ground(g)),
        MapCell::Agent(k, g) => {
            let a = agent_rgb(usize::from(k));
            if side < 4 {
                return cell_pixmap(side, a);
            }
            let mut p = cell_pixmap(side, ground(g))?;
            let s = side as f32;
            let path = PathBuilder::from_circle(s / 2.0 + 0.5, s / 2.0 + 0.5, 0.4 * s)
                .ok_or_else(|| DrawError::Render("cannot draw an agent".into()))?;
            let mut paint = Paint::default();
            paint.set_color_rgba8(a[0], a[1], a[2], 255);
            paint.anti_alias = true;
            p.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            );
            Ok(p)
        }
    }
}

/// Checks that `plan` and `goals` fit `map`; the number of cells.
fn check_plan(map: &Board, goals: &[usize], plan: &Plan) -> Result<usize, DrawError> {
    let Some(first) = plan.steps.first() else {
        return Err(DrawError::Empty("the plan has no step".into()));
    };
    let agents = first.len();
    let cells = map.cells().len();
    if goals.len() != agents {
        return Err(DrawError::BadValue(format!(
            "{} goals for {agents} agents",
            goals.len()
        )));
    }
    let open = |c: usize| c < cells && map.cell(c) != Cell::Wall;
    for (t, step) in plan.steps.iter().enumerate() {
        if step.len() != agents {
            return Err(DrawError::BadValue(format!(
                "step {t} has {} agents, step 0 {agents}",
                step.len()
            )));
        }
        if let Some(&c) = step.iter().find(|&&c| !open(c as usize)) {
            return Err(DrawError::BadValue(format!(
                "step {t} puts an agent on cell {c}, which is not an open cell of the map"
            )));
        }
    }
    if let Some(&c) = goals.iter().find(|&&c| !open(c)) {
        return Err(DrawError::BadValue(format!(
            "goal cell {c} is not an open cell of the map"
        )));
    }
    Ok(cells)
}

/// Writes a MAPF plan on `map` as an animated GIF to `out`: walls dark, each agent a disc in
/// its colour ([`agent_rgb`]), each goal cell a light shade of its agent's colour.
///
/// # Errors
/// [`DrawError::BadValue`] for an empty plan, steps of different sizes, cells off the map or
/// on walls, goals not one per agent, bad options or too large a picture;
/// [`DrawError::Render`] when writing fails.
///
/// # Complexity
/// `O(steps · agents)` to check, plus per frame `O(cells + changed cells · cell² + picture)`.
pub fn plan_gif<W: Write>(
    out: W,
    map: &Board,
    goals: &[usize],
    plan: &Plan,
    title: &str,
    opts: &GifOptions,
) -> Result<GifSummary, DrawError> {
    check_options(opts)?;
    let cells = check_plan(map, goals, plan)?;
    let l = layout(map.rows(), map.cols(), opts)?;
    let n = plan.steps.len() - 1;
    let steps = sample_steps(n, opts.max_frames);
    let mut canvas = Canvas::new(out, l, plan_palette())?;
    let colour = |i: usize| (i % AGENT_COLOURS) as u16;
    let mut ground: Vec<Option<u16>> = vec![None; cells];
    for (i, &g) in goals.iter().enumerate() {
        ground[g] = Some(colour(i));
    }
    let mut cache: HashMap<MapCell, Sprite> = HashMap::new();
    let mut shown: Vec<Option<MapCell>> = vec![None; cells];
    let mut now: Vec<MapCell> = (0..cells)
        .map(|c| {
            if map.cell(c) == Cell::Wall {
                MapCell::Wall
            } else {
                MapCell::Ground(ground[c])
            }
        })
        .collect();
    let base = now.clone();
    for (i, &k) in steps.iter().enumerate() {
        now.copy_from_slice(&base);
        for (a, &c) in plan.steps[k].iter().enumerate() {
            let c = c as usize;
            now[c] = MapCell::Agent(colour(a), ground[c]);
        }
        for (cell, (slot, &what)) in shown.iter_mut().zip(&now).enumerate() {
            if *slot != Some(what) {
                let sprite = match cache.entry(what) {
                    Entry::Occupied(e) => e.into_mut(),
                    Entry::Vacant(e) => {
                        e.insert(canvas.palette.indices(&map_sprite(l.cell, what)?))
                    }
                };
                canvas.put_cell(cell, sprite);
                *slot = Some(what);
            }
        }
        canvas.chrome(title, k, n, "step")?;
        canvas.emit(delay_ms(i, steps.len(), opts.fps))?;
    }
    canvas.finish(n, steps)
}

/// One frame of a GIF read back whole.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodedFrame {
    /// RGB pixels, row by row.
    pub rgb: Vec<u8>,
    /// Delay in milliseconds.
    pub delay_ms: u32,
}

/// A decoded GIF: its size and its frames, each composed over the ones before.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodedGif {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Every frame, whole.
    pub frames: Vec<DecodedFrame>,
}

impl DecodedGif {
    /// The colour of pixel `(x, y)` in frame `f`.
    pub fn pixel(&self, f: usize, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        let p = &self.frames[f].rgb;
        [p[i], p[i + 1], p[i + 2]]
    }
}

/// Reads a GIF (as written here: a global palette, frames kept under the next) into whole
/// frames, for checks and tests.
///
/// # Errors
/// [`DrawError::Render`] when the bytes are not such a GIF.
///
/// # Complexity
/// `O(frames · pixels)`.
pub fn decode_gif(bytes: &[u8]) -> Result<DecodedGif, DrawError> {
    let bad = |e: gif::DecodingError| DrawError::Render(format!("not a readable GIF: {e}"));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut d = options.read_info(bytes).map_err(bad)?;
    let (w, h) = (usize::from(d.width()), usize::from(d.height()));
    let global = d
        .global_palette()
        .map(<[u8]>::to_vec)
        .ok_or_else(|| DrawError::Render("the GIF has no global palette".into()))?;
    let mut canvas = vec![0u8; w * h * 3];
    let mut frames = Vec::new();
    while let Some(f) = d.read_next_frame().map_err(bad)? {
        let palette = f.palette.clone().unwrap_or_else(|| global.clone());
        let (fx, fy, fw) = (
            usize::from(f.left),
            usize::from(f.top),
            usize::from(f.width),
        );
        for (j, &ix) in f.buffer.iter().enumerate() {
            if Some(ix) == f.transparent {
                continue;
            }
            let (x, y) = (fx + j % fw, fy + j / fw);
            if x < w && y < h {
                let o = (y * w + x) * 3;
                let p = usize::from(ix) * 3;
                canvas[o..o + 3].copy_from_slice(&palette[p..p + 3]);
            }
        }
        frames.push(DecodedFrame {
            rgb: canvas.clone(),
            delay_ms: u32::from(f.delay) * 10,
        });
    }
    Ok(DecodedGif {
        width: w as u32,
        height: h as u32,
        frames,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solution::Status;
    use crate::solve::{SolveOptions, solve};

    #[test]
    fn long_titles_are_cut_from_the_left() {
        assert_eq!(fit_caption("a.txt", " · move 3/9", 240), "a.txt · move 3/9");
        let long = "/very/long/path/to/some/puzzle/file/named/15-1blank.txt";
        let c = fit_caption(long, " · move 30/57", 240);
        assert!(
            c.starts_with('…') && c.ends_with("15-1blank.txt · move 30/57"),
            "{c}"
        );
        assert!(c.chars().count() <= 228 / 7, "{c}");
    }

    #[test]
    fn samples_keep_the_ends_and_never_exceed_the_cap() {
        assert_eq!(sample_steps(3, 10), vec![0, 1, 2, 3]);
        assert_eq!(sample_steps(0, 10), vec![0]);
        for (n, cap) in [(10, 10), (11, 10), (1000, 7), (2_600_000, 300), (9, 2)] {
            let s = sample_steps(n, cap);
            assert!(s.len() <= cap, "{n} {cap}");
            assert_eq!((s[0], *s.last().unwrap()), (0, n));
            assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
        }
    }

    #[test]
    fn a_solution_gif_starts_at_the_start_and_ends_on_the_goal() {
        let p = Puzzle::read_file(std::path::Path::new("puzzles/8-1blank.txt")).unwrap();
        let sol = solve(&p, &SolveOptions::default());
        assert_eq!(sol.status, Status::Solved);
        let opts = GifOptions {
            max_frames: 5,
            ..GifOptions::default()
        };
        let mut bytes = Vec::new();
        let summary = puzzle_gif(&mut bytes, &p, &sol.moves, "8", &opts).unwrap();
        assert_eq!(summary.bytes, bytes.len() as u64);
        let g = decode_gif(&bytes).unwrap();
        assert_eq!(g.frames.len(), summary.frames);
        assert!(summary.frames <= 5);
        let l = layout(3, 3, &opts).unwrap();
        // A point inside each cell, off the label: a tile's fill says whether it is home.
        let probe = |cell: usize| {
            let (x, y) = l.corner(cell);
            (x + l.cell / 4, y + l.cell / 2)
        };
        let colour_of = |board: &Board, cell: usize| match board.cell(cell) {
            Cell::Blank => rgb(FLOOR_FILL),
            Cell::Wall => rgb(WALL),
            c @ Cell::Tile(_) => {
                if p.goal.cell(cell) == c {
                    rgb(HOME)
                } else {
                    rgb(AWAY)
                }
            }
        };
        let last = g.frames.len() - 1;
        for cell in 0..9 {
            let (x, y) = probe(cell);
            assert_eq!(g.pixel(0, x, y), colour_of(&p.start, cell), "start {cell}");
            assert_eq!(g.pixel(last, x, y), colour_of(&p.goal, cell), "end {cell}");
        }
    }

    #[test]
    fn bad_plans_and_options_are_errors() {
        let map = Board::new(
            2,
            2,
            vec![Cell::Blank, Cell::Wall, Cell::Blank, Cell::Blank],
        );
        let plan = Plan {
            steps: vec![vec![0], vec![1]],
        };
        let e = plan_gif(Vec::new(), &map, &[1], &plan, "t", &GifOptions::default());
        assert!(matches!(e, Err(DrawError::BadValue(_))), "{e:?}");
        let ok = Plan {
            steps: vec![vec![0], vec![2]],
        };
        let few = GifOptions {
            max_frames: 1,
            ..GifOptions::default()
        };
        assert!(plan_gif(Vec::new(), &map, &[2], &ok, "t", &few).is_err());
        let big = GifOptions {
            cell_px: Some(5000),
            ..GifOptions::default()
        };
        assert!(plan_gif(Vec::new(), &map, &[2], &ok, "t", &big).is_err());
        let mut bytes = Vec::new();
        let s = plan_gif(&mut bytes, &map, &[2], &ok, "t", &GifOptions::default()).unwrap();
        assert_eq!((s.frames, s.steps), (2, 1));
        let g = decode_gif(&bytes).unwrap();
        let l = layout(2, 2, &GifOptions::default()).unwrap();
        let (x, y) = l.centre(0);
        assert_eq!(g.pixel(0, x, y), agent_rgb(0));
        let (x, y) = l.centre(2);
        assert_eq!(g.pixel(1, x, y), agent_rgb(0));
        assert_eq!(g.pixel(0, x, y), goal_rgb(0));
    }
}
