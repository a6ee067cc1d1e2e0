//! Styled text: the renderer's output, independent of any terminal library.

/// Number of heat-map shades: [`Color::Heat`] takes levels `0..HEAT_LEVELS`.
pub const HEAT_LEVELS: u8 = 16;

/// A colour. The named ones are the terminal's own palette; [`Color::Heat`] is a heat-map
/// shade that a backend turns into a concrete colour with `heat_rgb`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Color {
    /// The terminal's default foreground or background.
    #[default]
    Default,
    /// Black.
    Black,
    /// Red.
    Red,
    /// Green.
    Green,
    /// Yellow.
    Yellow,
    /// Blue.
    Blue,
    /// Magenta.
    Magenta,
    /// Cyan.
    Cyan,
    /// White.
    White,
    /// Dark grey.
    DarkGrey,
    /// Heat-map shade `0..HEAT_LEVELS`: 0 is the coldest (potential 0, the target), the
    /// highest level the hottest (potential 1, the tile's own cell).
    Heat(u8),
}

/// The heat-map level of a potential in `[0, 1]`: `round(p · (HEAT_LEVELS − 1))`, clamped.
/// Monotone non-decreasing in `p`; 0 maps to level 0 and 1 to the hottest level.
pub fn heat_level(potential: f64) -> u8 {
    let top = f64::from(HEAT_LEVELS - 1);
    if potential.is_nan() {
        return 0;
    }
    (potential.clamp(0.0, 1.0) * top).round() as u8
}

/// The RGB colour of a heat level: a ramp from deep blue (cold) through purple to red (hot).
/// Red grows and blue shrinks strictly with the level, so "hotter" is unambiguous.
pub fn heat_rgb(level: u8) -> (u8, u8, u8) {
    let t = f64::from(level.min(HEAT_LEVELS - 1)) / f64::from(HEAT_LEVELS - 1);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    (lerp(20.0, 215.0), lerp(30.0, 40.0), lerp(140.0, 20.0))
}

/// Foreground, background and attributes of a span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Style {
    /// Text colour.
    pub fg: Color,
    /// Background colour.
    pub bg: Color,
    /// Bold text.
    pub bold: bool,
    /// Foreground and background swapped.
    pub reverse: bool,
}

impl Style {
    /// The default style: terminal colours, no attributes.
    pub const PLAIN: Style = Style {
        fg: Color::Default,
        bg: Color::Default,
        bold: false,
        reverse: false,
    };

    /// A style with this foreground.
    pub fn fg(fg: Color) -> Style {
        Style { fg, ..Style::PLAIN }
    }

    /// This style with background `bg`.
    #[must_use]
    pub fn on(self, bg: Color) -> Style {
        Style { bg, ..self }
    }

    /// This style in bold.
    #[must_use]
    pub fn bold(self) -> Style {
        Style { bold: true, ..self }
    }

    /// This style reversed.
    #[must_use]
    pub fn reversed(self) -> Style {
        Style {
            reverse: true,
            ..self
        }
    }
}

/// A run of text in one style.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Span {
    /// The text (no control characters, no newlines).
    pub text: String,
    /// Its style.
    pub style: Style,
}

/// One screen line: spans laid out left to right.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Line {
    /// The spans.
    pub spans: Vec<Span>,
}

impl Line {
    /// An empty line.
    pub fn new() -> Line {
        Line::default()
    }

    /// A line of one unstyled span.
    pub fn plain(text: impl Into<String>) -> Line {
        let mut l = Line::new();
        l.push(text, Style::PLAIN);
        l
    }

    /// Appends text in `style`, merging with the last span when the style is the same.
    pub fn push(&mut self, text: impl Into<String>, style: Style) {
        let text = text.into();
        if text.is_empty() {
            return;
        }
        match self.spans.last_mut() {
            Some(last) if last.style == style => last.text.push_str(&text),
            _ => self.spans.push(Span { text, style }),
        }
    }

    /// Width in terminal columns, counting one column per character.
    pub fn width(&self) -> usize {
        self.spans.iter().map(|s| s.text.chars().count()).sum()
    }

    /// The text without styles.
    pub fn text(&self) -> String {
        self.spans.iter().map(|s| s.text.as_str()).collect()
    }

    /// The style of the character in column `col`, if the line is that wide.
    pub fn style_at(&self, col: usize) -> Option<Style> {
        let mut x = 0;
        for s in &self.spans {
            let n = s.text.chars().count();
            if col < x + n {
                return Some(s.style);
            }
            x += n;
        }
        None
    }

    /// The character in column `col`, if the line is that wide.
    pub fn char_at(&self, col: usize) -> Option<char> {
        self.text().chars().nth(col)
    }

    /// The line cut to at most `width` columns; a cut line ends in `…`.
    #[must_use]
    pub fn truncated(mut self, width: usize) -> Line {
        if self.width() <= width {
            return self;
        }
        let mut out = Line::new();
        let mut room = width.saturating_sub(1);
        for s in self.spans.drain(..) {
            if room == 0 {
                break;
            }
            let text: String = s.text.chars().take(room).collect();
            room -= text.chars().count();
            out.push(text, s.style);
        }
        if width > 0 {
            out.push("…", Style::PLAIN);
        }
        out
    }
}

/// A rendered screen: lines from the top, each no wider than the size it was rendered for.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Screen {
    /// The lines.
    pub lines: Vec<Line>,
}

impl Screen {
    /// The text of every line, newline-terminated, without styles.
    pub fn to_plain_text(&self) -> String {
        let mut out = String::new();
        for l in &self.lines {
            out.push_str(l.text().trim_end());
            out.push('\n');
        }
        out
    }

    /// The style at screen row `row`, column `col`.
    pub fn style_at(&self, row: usize, col: usize) -> Option<Style> {
        self.lines.get(row)?.style_at(col)
    }

    /// The character at screen row `row`, column `col`.
    pub fn char_at(&self, row: usize, col: usize) -> Option<char> {
        self.lines.get(row)?.char_at(col)
    }

    /// Width of the widest line.
    pub fn width(&self) -> usize {
        self.lines.iter().map(Line::width).max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_levels_are_monotone_and_span_the_range() {
        assert_eq!(heat_level(0.0), 0);
        assert_eq!(heat_level(1.0), HEAT_LEVELS - 1);
        assert_eq!(heat_level(-3.0), 0);
        assert_eq!(heat_level(7.0), HEAT_LEVELS - 1);
        let mut last = 0;
        for i in 0..=1000 {
            let l = heat_level(f64::from(i) / 1000.0);
            assert!(l >= last);
            last = l;
        }
    }

    #[test]
    fn hotter_levels_are_redder_and_less_blue() {
        for l in 1..HEAT_LEVELS {
            let (r0, _, b0) = heat_rgb(l - 1);
            let (r1, _, b1) = heat_rgb(l);
            assert!(r1 > r0 && b1 < b0, "level {l}");
        }
    }

    #[test]
    fn push_merges_equal_styles_and_truncation_marks_the_cut() {
        let mut l = Line::new();
        l.push("ab", Style::PLAIN);
        l.push("cd", Style::PLAIN);
        l.push("ef", Style::fg(Color::Red));
        assert_eq!(l.spans.len(), 2);
        assert_eq!(l.width(), 6);
        assert_eq!(l.style_at(4), Some(Style::fg(Color::Red)));
        assert_eq!(l.style_at(6), None);
        let t = l.clone().truncated(4);
        assert_eq!(t.text(), "abc…");
        assert_eq!(t.width(), 4);
        assert_eq!(l.clone().truncated(6), l);
    }
}
