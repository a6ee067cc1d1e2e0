//! Reading a move list for a puzzle: a moves file (`sbp solve --out-moves`: tokens like
//! `7L 12U`, any whitespace between them) or the JSON object of `sbp solve --format json`.

use std::collections::HashMap;

use crate::puzzle::{Dir, Move, Puzzle, TileId};
use crate::text::ParseError;

/// Reads the moves in `text` (a moves file, or JSON when the first non-space character is
/// `{`) for `puzzle`. Labels are looked up in a hash map: `O(length)`. The moves are not
/// replayed here.
///
/// # Errors
/// A located [`ParseError`]: a token without a direction letter, an unknown tile label,
/// malformed JSON, a JSON object without moves.
pub fn read_moves(text: &str, file: &str, puzzle: &Puzzle) -> Result<Vec<Move>, ParseError> {
    let ids: HashMap<&str, TileId> = puzzle
        .labels
        .iter()
        .enumerate()
        .map(|(i, l)| (l.as_str(), i as TileId))
        .collect();
    if text.trim_start().starts_with('{') {
        return read_json(text, file, &ids);
    }
    let mut moves = Vec::new();
    for (i, line) in text.lines().enumerate() {
        for token in crate::text::tokens(line) {
            let word = token.text;
            let tile = word
                .char_indices()
                .last()
                .and_then(|(at, c)| Dir::from_letter(c).map(|d| (&word[..at], d)));
            let Some((label, dir)) = tile.filter(|(l, _)| !l.is_empty()) else {
                return Err(ParseError::new(
                    file,
                    i + 1,
                    token.column,
                    format!("`{word}` is not a move like `7L` (a tile label and U, D, L or R)"),
                ));
            };
            let Some(&tile) = ids.get(label) else {
                return Err(ParseError::new(
                    file,
                    i + 1,
                    token.column,
                    format!("no tile is labelled `{label}` on this board"),
                ));
            };
            moves.push(Move { tile, dir });
        }
    }
    Ok(moves)
}

/// The `moves` list of `sbp solve --format json`.
fn read_json(text: &str, file: &str, ids: &HashMap<&str, TileId>) -> Result<Vec<Move>, ParseError> {
    #[derive(serde::Deserialize)]
    struct JsonMove {
        tile: String,
        dir: Dir,
    }
    #[derive(serde::Deserialize)]
    struct Doc {
        #[serde(default)]
        moves: Vec<JsonMove>,
        moves_file: Option<String>,
    }
    let doc: Doc = serde_json::from_str(text)
        .map_err(|e| ParseError::new(file, e.line(), e.column(), format!("bad JSON: {e}")))?;
    if doc.moves.is_empty() {
        if let Some(f) = doc.moves_file {
            return Err(ParseError::new(
                file,
                1,
                1,
                format!("the moves are in `{f}`: pass that file"),
            ));
        }
    }
    doc.moves
        .iter()
        .map(|m| {
            ids.get(m.tile.as_str())
                .map(|&tile| Move { tile, dir: m.dir })
                .ok_or_else(|| {
                    ParseError::new(
                        file,
                        1,
                        1,
                        format!("no tile is labelled `{}` on this board", m.tile),
                    )
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eight() -> Puzzle {
        Puzzle::parse("1 2 3\n4 5 6\n7 . 8\n", "p").unwrap()
    }

    #[test]
    fn text_and_json_give_the_same_moves() {
        let p = eight();
        let a = read_moves("8L\n 5D 5U\n", "m", &p).unwrap();
        let b = read_moves(
            r#"{"status":"solved","moves":[{"tile":"8","dir":"L"},{"tile":"5","dir":"D"},{"tile":"5","dir":"U"}]}"#,
            "m",
            &p,
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), 3);
        assert_eq!(a[0].dir, Dir::Left);
    }

    #[test]
    fn errors_are_located() {
        let p = eight();
        let e = read_moves("8L 9U", "m", &p).unwrap_err().to_string();
        assert!(e.contains("m:1:4") && e.contains("`9`"), "{e}");
        let e = read_moves("8L\n\n  8X", "m", &p).unwrap_err().to_string();
        assert!(e.contains("m:3:3"), "{e}");
        let e = read_moves("{\"moves\": [}", "m", &p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad JSON"), "{e}");
    }
}
