//! SVG to PNG in pure Rust: the documents of this module's siblings rendered with `resvg`,
//! text set in the font embedded in the binary (a subset of `DejaVu Sans`, `assets/fonts/`),
//! system fonts only in addition — so a PNG has its text on a machine without any font.

use std::sync::{Arc, OnceLock};

use resvg::tiny_skia::{self, Pixmap, PixmapPaint, Transform};
use resvg::usvg::{self, fontdb};

use super::DrawError;

/// The embedded font: `DejaVu Sans` cut to Latin, Greek, punctuation, arrows and mathematical
/// operators (about 110 kB; licence in `assets/fonts/LICENSE`).
pub const EMBEDDED_FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-sbp.ttf");
/// The family name of [`EMBEDDED_FONT`], which `sans-serif` and unnamed text resolve to.
pub const EMBEDDED_FAMILY: &str = "DejaVu Sans";
/// How many pixels a PNG has per SVG unit: 2, sharp on high-density screens.
pub const PNG_SCALE: f32 = 2.0;

/// Which fonts the renderer may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fonts {
    /// The embedded font alone (what a machine without fonts gets).
    Embedded,
    /// The embedded font first, then the system's fonts for characters it lacks.
    WithSystem,
}

/// The font database for `fonts`, built once per process and shared.
///
/// # Complexity
/// The first call with [`Fonts::WithSystem`] scans the system's font directories (tens of
/// milliseconds); later calls are free.
pub fn font_database(fonts: Fonts) -> Arc<fontdb::Database> {
    static EMBEDDED: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    static SYSTEM: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    let build = |system: bool| {
        let mut db = fontdb::Database::new();
        db.load_font_data(EMBEDDED_FONT.to_vec());
        if system {
            db.load_system_fonts();
        }
        db.set_sans_serif_family(EMBEDDED_FAMILY);
        Arc::new(db)
    };
    match fonts {
        Fonts::Embedded => Arc::clone(EMBEDDED.get_or_init(|| build(false))),
        Fonts::WithSystem => Arc::clone(SYSTEM.get_or_init(|| build(true))),
    }
}

/// Parsing options that resolve every font to `db` (unnamed text to the embedded family).
fn options(db: Arc<fontdb::Database>) -> usvg::Options<'static> {
    usvg::Options {
        font_family: EMBEDDED_FAMILY.to_string(),
        fontdb: db,
        ..usvg::Options::default()
    }
}

/// Parses an SVG document once, for rendering at several places or scales.
pub struct Svg {
    tree: usvg::Tree,
}

impl Svg {
    /// Parses `svg` with `fonts`.
    ///
    /// # Errors
    /// [`DrawError::Render`] when the document does not parse.
    pub fn parse(svg: &str, fonts: Fonts) -> Result<Svg, DrawError> {
        let tree = usvg::Tree::from_str(svg, &options(font_database(fonts)))
            .map_err(|e| DrawError::Render(format!("the SVG does not parse: {e}")))?;
        Ok(Svg { tree })
    }

    /// Width and height in SVG units.
    pub fn size(&self) -> (f32, f32) {
        let s = self.tree.size();
        (s.width(), s.height())
    }

    /// The document at `scale` pixels per unit on an opaque white background.
    ///
    /// # Errors
    /// [`DrawError::Render`] for an empty or too large picture (more than 2^26 pixels).
    ///
    /// # Complexity
    /// Linear in the document's elements plus the pixels they cover.
    pub fn render(&self, scale: f32) -> Result<Pixmap, DrawError> {
        let (w, h) = self.size();
        let (pw, ph) = ((w * scale).ceil() as u32, (h * scale).ceil() as u32);
        let mut pixmap = new_pixmap(pw, ph)?;
        self.render_onto(&mut pixmap, scale);
        Ok(pixmap)
    }

    /// Draws the document at `scale` over what `pixmap` holds, from its top-left corner.
    pub fn render_onto(&self, pixmap: &mut Pixmap, scale: f32) {
        resvg::render(
            &self.tree,
            Transform::from_scale(scale, scale),
            &mut pixmap.as_mut(),
        );
    }
}

/// A white pixmap of `width × height` pixels.
///
/// # Errors
/// [`DrawError::Render`] for an empty picture or one above 2^26 pixels (256 MB).
pub fn new_pixmap(width: u32, height: u32) -> Result<Pixmap, DrawError> {
    if u64::from(width) * u64::from(height) > 1 << 26 {
        return Err(DrawError::Render(format!(
            "a {width}×{height} picture is too large (at most 2^26 pixels; the SVG has no such limit)"
        )));
    }
    let mut pixmap = Pixmap::new(width, height)
        .ok_or_else(|| DrawError::Render(format!("cannot make a {width}×{height} picture")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    Ok(pixmap)
}

/// `pixmaps` side by side, `gap` pixels apart, top-aligned, on white.
///
/// # Errors
/// [`DrawError::Render`] for no pixmap or too large a result.
pub fn side_by_side(pixmaps: &[Pixmap], gap: u32) -> Result<Pixmap, DrawError> {
    if pixmaps.is_empty() {
        return Err(DrawError::Empty("no picture to put side by side".into()));
    }
    let width = pixmaps.iter().map(Pixmap::width).sum::<u32>() + gap * (pixmaps.len() as u32 - 1);
    let height = pixmaps.iter().map(Pixmap::height).max().unwrap_or(1);
    let mut out = new_pixmap(width, height)?;
    let mut x = 0;
    for p in pixmaps {
        out.draw_pixmap(
            x as i32,
            0,
            p.as_ref(),
            &PixmapPaint::default(),
            Transform::identity(),
            None,
        );
        x += p.width() + gap;
    }
    Ok(out)
}

/// `pixmap` as a PNG file (8-bit RGB: every picture here is opaque).
///
/// # Errors
/// [`DrawError::Render`] when the encoder fails.
///
/// # Complexity
/// Linear in the pixels.
pub fn png_bytes(pixmap: &Pixmap) -> Result<Vec<u8>, DrawError> {
    let mut rgb = Vec::with_capacity(pixmap.width() as usize * pixmap.height() as usize * 3);
    for p in pixmap.pixels() {
        let c = p.demultiply();
        rgb.extend_from_slice(&[c.red(), c.green(), c.blue()]);
    }
    let mut out = Vec::new();
    let fail = |e: png::EncodingError| DrawError::Render(format!("cannot encode the PNG: {e}"));
    {
        let mut encoder = png::Encoder::new(&mut out, pixmap.width(), pixmap.height());
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Balanced);
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(&rgb).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(out)
}

/// The SVG document `svg` as a PNG at [`PNG_SCALE`] pixels per unit.
///
/// # Errors
/// [`DrawError::Render`] when it does not parse, is too large, or cannot be encoded.
pub fn svg_to_png(svg: &str, fonts: Fonts) -> Result<Vec<u8>, DrawError> {
    png_bytes(&Svg::parse(svg, fonts)?.render(PNG_SCALE)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="120" height="40" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/><text x="4" y="28" font-size="24">sbp 3×3</text></svg>"#;

    fn dark_pixels(p: &Pixmap) -> usize {
        p.pixels().iter().filter(|c| c.red() < 128).count()
    }

    #[test]
    fn text_renders_with_the_embedded_font_alone() {
        let db = font_database(Fonts::Embedded);
        assert_eq!(db.len(), 1);
        let p = Svg::parse(TEXT, Fonts::Embedded)
            .unwrap()
            .render(1.0)
            .unwrap();
        assert_eq!((p.width(), p.height()), (120, 40));
        // Seven glyphs at 24 px: well over a hundred dark pixels, all inside the text's box.
        assert!(dark_pixels(&p) > 100, "{}", dark_pixels(&p));
        let no_text = TEXT.replace("sbp 3×3", "");
        let blank = Svg::parse(&no_text, Fonts::Embedded)
            .unwrap()
            .render(1.0)
            .unwrap();
        assert_eq!(dark_pixels(&blank), 0);
    }

    #[test]
    fn png_round_trips_size_and_colours() {
        let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="6"><rect width="5" height="6" fill="#ff0000"/></svg>"##;
        let bytes = svg_to_png(svg, Fonts::Embedded).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (20, 12));
        assert_eq!(&buf[0..3], &[255, 0, 0]);
        let right = (5 * 20 + 15) * 3;
        assert_eq!(&buf[right..right + 3], &[255, 255, 255]);
    }

    #[test]
    fn bad_documents_are_errors() {
        assert!(matches!(
            Svg::parse("<svg", Fonts::Embedded),
            Err(DrawError::Render(_))
        ));
        assert!(new_pixmap(1 << 13, 1 << 14).is_err());
    }
}
