//! Colours shared by the pictures.

/// Distinct series colours (the "tableau 10" set), as RGB.
const SERIES: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// The colour of series `i` (cycling after ten).
pub fn series_rgb(i: usize) -> (u8, u8, u8) {
    SERIES[i % SERIES.len()]
}

/// Potential 0 (the sink): a light blue.
const COLD: (f64, f64, f64) = (103.0, 169.0, 207.0);
/// Potential 1/2: near white.
const MID: (f64, f64, f64) = (247.0, 247.0, 247.0);
/// Potential 1 (the source): a light red.
const HOT: (f64, f64, f64) = (239.0, 138.0, 98.0);

/// The fill of a cell at `potential` in `[0, 1]` (clamped; NaN counts as 0): light blue at 0,
/// white at 1/2, light red at 1, linear in between. Light enough everywhere for dark arrows and
/// labels on top. Red minus blue grows strictly with the potential, so hotter is unambiguous.
pub fn potential_rgb(potential: f64) -> (u8, u8, u8) {
    let p = if potential.is_nan() {
        0.0
    } else {
        potential.clamp(0.0, 1.0)
    };
    let (a, b, t) = if p < 0.5 {
        (COLD, MID, 2.0 * p)
    } else {
        (MID, HOT, 2.0 * p - 1.0)
    };
    let lerp = |x: f64, y: f64| (x + (y - x) * t).round() as u8;
    (lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// `#rrggbb`.
pub fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// Fill of wall cells.
pub const WALL: &str = "#3a3a3a";
/// Fill of open cells outside the field (not connected to the source).
pub const OUTSIDE: &str = "#d9d9d9";
/// Arrows, labels and grid lines.
pub const INK: &str = "#222222";
/// Marks of the source.
pub const SOURCE: &str = "#b2182b";
/// Marks of the sink.
pub const SINK: &str = "#2166ac";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_runs_from_cold_to_hot_monotonely() {
        assert_eq!(potential_rgb(0.0), (103, 169, 207));
        assert_eq!(potential_rgb(0.5), (247, 247, 247));
        assert_eq!(potential_rgb(1.0), (239, 138, 98));
        assert_eq!(potential_rgb(-1.0), potential_rgb(0.0));
        assert_eq!(potential_rgb(f64::NAN), potential_rgb(0.0));
        assert_eq!(potential_rgb(2.0), potential_rgb(1.0));
        let warmth = |(r, _, b): (u8, u8, u8)| i32::from(r) - i32::from(b);
        let mut last = warmth(potential_rgb(0.0));
        for i in 1..=100 {
            let w = warmth(potential_rgb(f64::from(i) / 100.0));
            assert!(w > last, "{i}: {w} after {last}");
            last = w;
        }
    }

    #[test]
    fn hex_is_seven_characters() {
        assert_eq!(hex((1, 171, 255)), "#01abff");
        assert_eq!(hex(series_rgb(10)), hex(series_rgb(0)));
    }
}
