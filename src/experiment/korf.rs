//! Reader for Korf-format instance files (`data/korf100.txt`): two lines per
//! instance, `id optimal_length nodes` and the cells row by row with `0` as the blank; the goal
//! is `0 1 2 …` (blank top-left).

use crate::puzzle::{Board, Cell, Puzzle, TileId};
use crate::text::{ParseError, tokens};

/// One instance with its published optimal length.
#[derive(Debug, Clone)]
pub struct KorfInstance {
    /// The instance id.
    pub id: usize,
    /// The published optimal solution length (for the blank-top-left goal).
    pub optimal: usize,
    /// The puzzle, goal `. 1 2 … n` row-major.
    pub puzzle: Puzzle,
}

/// True when the first data line is a Korf header (three integers) and the second a board of
/// `k²` integers, `k >= 2`. No puzzle file passes: its first two rows have the same width, and
/// 3 is not a square.
pub fn looks_like_korf(text: &str) -> bool {
    let mut data = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with(';'));
    let integers = |l: &str| {
        let t = tokens(l);
        t.iter()
            .all(|t| t.text.parse::<u64>().is_ok())
            .then_some(t.len())
    };
    let header = data.next().and_then(integers);
    let board = data.next().and_then(integers);
    match (header, board) {
        (Some(3), Some(cells)) => {
            let k = (cells as f64).sqrt().round() as usize;
            k >= 2 && k * k == cells
        }
        _ => false,
    }
}

/// Parses a Korf-format file. Boards must be square with the numbers `0..n²−1` each once.
///
/// # Errors
/// Located errors for bad headers, bad numbers, boards of the wrong size or with repeats, and
/// a header without a board.
pub fn read_korf(text: &str, file: &str) -> Result<Vec<KorfInstance>, ParseError> {
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with(';'))
        .collect();
    let mut out = Vec::new();
    for pair in lines.chunks(2) {
        let (hl, header) = pair[0];
        let head = tokens(header);
        if head.len() != 3 {
            return Err(ParseError::new(
                file,
                hl,
                1,
                "expected `id optimal_length nodes`",
            ));
        }
        let num = |k: usize, what: &str| -> Result<usize, ParseError> {
            head[k].text.parse().map_err(|_| {
                ParseError::new(
                    file,
                    hl,
                    head[k].column,
                    format!("`{}` is not a valid {what}", head[k].text),
                )
            })
        };
        let (id, optimal) = (num(0, "instance id")?, num(1, "optimal length")?);
        let Some(&(bl, board)) = pair.get(1) else {
            return Err(ParseError::new(
                file,
                hl,
                1,
                format!("instance {id} has no board line"),
            ));
        };
        let (side, start) = korf_board(board, id, file, bl)?;
        let cells = side * side;
        let goal: Vec<Cell> = (0..cells)
            .map(|v| {
                if v == 0 {
                    Cell::Blank
                } else {
                    Cell::Tile((v - 1) as TileId)
                }
            })
            .collect();
        out.push(KorfInstance {
            id,
            optimal,
            puzzle: Puzzle {
                labels: (1..cells).map(|i| i.to_string()).collect(),
                start: Board::new(side, side, start),
                goal: Board::new(side, side, goal),
            },
        });
    }
    Ok(out)
}

/// The board line `bl` of instance `id`: its side and cells (0 the blank, `v` tile `v − 1`),
/// checked to be a square holding `0..n²−1` once each.
fn korf_board(
    board: &str,
    id: usize,
    file: &str,
    bl: usize,
) -> Result<(usize, Vec<Cell>), ParseError> {
    let cells = tokens(board);
    let side = (cells.len() as f64).sqrt().round() as usize;
    if side < 2 || side * side != cells.len() {
        return Err(ParseError::new(
            file,
            bl,
            1,
            format!("instance {id}: {} cells is not a square board", cells.len()),
        ));
    }
    let mut seen = vec![false; cells.len()];
    let mut start = Vec::with_capacity(cells.len());
    for tok in &cells {
        let v: usize = tok
            .text
            .parse()
            .ok()
            .filter(|&v| v < cells.len())
            .ok_or_else(|| {
                ParseError::new(
                    file,
                    bl,
                    tok.column,
                    format!("`{}` is not a number in 0..{}", tok.text, cells.len()),
                )
            })?;
        if std::mem::replace(&mut seen[v], true) {
            return Err(ParseError::new(
                file,
                bl,
                tok.column,
                format!("{v} appears twice"),
            ));
        }
        start.push(if v == 0 {
            Cell::Blank
        } else {
            Cell::Tile((v - 1) as TileId)
        });
    }
    Ok((side, start))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pebble::solvability;
    use crate::puzzle::Verdict;

    #[test]
    fn reads_the_bundled_korf_file() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/korf100.txt"))
                .unwrap();
        assert!(looks_like_korf(&text));
        let all = read_korf(&text, "korf100.txt").unwrap();
        assert_eq!(all.len(), 100);
        assert_eq!((all[0].id, all[0].optimal), (1, 57));
        let mean = all.iter().map(|k| k.optimal).sum::<usize>() as f64 / 100.0;
        assert!((mean - 53.05).abs() < 1e-9);
        for k in &all {
            assert_eq!(
                solvability(&k.puzzle).verdict,
                Verdict::Solvable,
                "instance {}",
                k.id
            );
            // The optimum can never beat the Manhattan bound.
            assert!(k.puzzle.manhattan_lower_bound() <= k.optimal);
        }
    }

    #[test]
    fn errors_are_located() {
        let e = read_korf("1 57 9\n1 2 3\n", "k").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.message.contains("not a square"));
        let e = read_korf("1 x 9\n0 1 2 3\n", "k").unwrap_err();
        assert_eq!((e.line, e.column), (1, 3));
        let e = read_korf("1 5 9\n0 1 1 3\n", "k").unwrap_err();
        assert_eq!((e.line, e.column), (2, 5));
        let e = read_korf("1 5 9\n", "k").unwrap_err();
        assert!(e.message.contains("no board"));
    }
}
