//! Deciding whether the goal is reachable from the start: rectangles by the classical rules,
//! every other board by the exact pebble-motion rules of [`super::verdict::decide`].

use crate::puzzle::geometry::{Rect, open_rectangle};
use crate::puzzle::search::{SearchOutcome, arrangement_count, bfs};
use crate::puzzle::{Board, Cell, Move, Puzzle, SEARCH_LIMIT, Solvability, Verdict};

/// Decides reachability (Johnson–Story 1879; Wilson 1974; README "Solvability"):
/// - open cells forming a rectangle of one row or column: tiles cannot pass each other, so the
///   goal is reachable iff the tiles appear in the same order;
/// - a rectangle with R, C ≥ 2 and two or more blanks: always reachable;
/// - one blank: reachable iff the permutation parity (blank counted as a piece) equals the
///   parity of the blank's Manhattan displacement (Johnson–Story; Wilson);
/// - every other board, walls anywhere: the exact pebble-motion rules of
///   [`super::verdict::decide`], region by region (tiles never cross walls; one blank:
///   blocks and Wilson's parity; two or more: single-tile reachability classes).
///
/// # Complexity
/// `O(cells)` for rectangles; linear in the reachability keys otherwise (see
/// [`crate::pebble`]).
///
/// # Example
/// ```
/// use sbp::pebble::solvability;
/// use sbp::puzzle::{Puzzle, Verdict};
/// let swapped = Puzzle::parse("1 2 3\n4 5 6\n8 7 .\n", "p").unwrap();
/// assert_eq!(solvability(&swapped).verdict, Verdict::Unsolvable);
/// ```
pub fn solvability(p: &Puzzle) -> Solvability {
    let say = |verdict, reason: String| Solvability { verdict, reason };
    let Some(Rect {
        rows: h, cols: w, ..
    }) = open_rectangle(&p.start)
    else {
        return super::verdict::decide(p);
    };
    if h == 1 || w == 1 {
        let order = |b: &Board| -> Vec<Cell> {
            b.cells()
                .iter()
                .copied()
                .filter(|c| matches!(c, Cell::Tile(_)))
                .collect()
        };
        return if order(&p.start) == order(&p.goal) {
            say(
                Verdict::Solvable,
                "a single line: the tiles are in the goal's order, and blanks can be shifted anywhere".into(),
            )
        } else {
            say(
                Verdict::Unsolvable,
                "a single line: tiles cannot pass each other and their order differs from the goal's".into(),
            )
        };
    }
    let blanks = p.blank_count();
    if blanks >= 2 {
        return say(
            Verdict::Solvable,
            format!(
                "{blanks} blanks on a {h}×{w} rectangle: any two tiles can be swapped in a 2×2 block holding both blanks, so every arrangement is reachable"
            ),
        );
    }
    parity_verdict(p, "one blank", "")
}

/// [`solvability`], and for solvable walled boards (not open rectangles) with at most
/// [`crate::puzzle::SEARCH_LIMIT`] arrangements, a shortest solution by exhaustive search (so that a planner
/// need not search again).
pub fn solvability_and_search(p: &Puzzle) -> (Solvability, Option<Vec<Move>>) {
    let verdict = solvability(p);
    let open = p.start.cells().len() - p.wall_count();
    if verdict.verdict != Verdict::Solvable
        || open_rectangle(&p.start).is_some()
        || arrangement_count(open, p.blank_count()) > SEARCH_LIMIT as u64
    {
        return (verdict, None);
    }
    match bfs(&p.start, &p.goal, SEARCH_LIMIT + 1) {
        SearchOutcome::Found(moves) => (verdict, Some(moves)),
        // The rules and the search disagree: never expected (the rules are checked against
        // exhaustive search in the tests); the search is a proof, so it wins.
        SearchOutcome::Exhausted { states } => (
            Solvability {
                verdict: Verdict::Unsolvable,
                reason: format!(
                    "exhaustive search visited all {states} reachable states without meeting the goal"
                ),
            },
            None,
        ),
        SearchOutcome::LimitReached => (verdict, None),
    }
}

/// The one-blank parity rule: reachable iff the permutation parity (blank counted as a piece)
/// equals the parity of the blank's displacement; `setting` and `source` frame the reason.
fn parity_verdict(p: &Puzzle, setting: &str, source: &str) -> Solvability {
    let (perm, blank) = p.one_blank_parity();
    let (pn, bn) = (parity_name(perm), parity_name(blank));
    if perm == blank {
        Solvability {
            verdict: Verdict::Solvable,
            reason: format!(
                "{setting}: the permutation parity ({pn}) equals the parity of the blank's displacement ({bn}){source}"
            ),
        }
    } else {
        Solvability {
            verdict: Verdict::Unsolvable,
            reason: format!(
                "{setting}: the permutation parity ({pn}) differs from the parity of the blank's displacement ({bn}); every move changes both"
            ),
        }
    }
}

fn parity_name(odd: bool) -> &'static str {
    if odd { "odd" } else { "even" }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verdict(text: &str) -> Verdict {
        solvability(&Puzzle::parse(text, "p").unwrap()).verdict
    }

    #[test]
    fn rectangles() {
        assert_eq!(verdict("1 2 3\n4 5 6\n7 8 .\n"), Verdict::Solvable);
        assert_eq!(verdict("1 2 3\n4 5 6\n8 7 .\n"), Verdict::Unsolvable);
        assert_eq!(verdict("1 2 3\n4 5 6\n8 . .\n"), Verdict::Solvable);
        assert_eq!(verdict("2 1 . 3\n"), Verdict::Unsolvable);
        assert_eq!(verdict(". 1 2 . 3\n"), Verdict::Solvable);
    }

    #[test]
    fn walls_around_a_rectangle_are_ignored() {
        assert_eq!(verdict("# # #\n2 1 .\n3 4 5\n"), Verdict::Unsolvable);
        assert_eq!(verdict("# # #\n1 2 .\n3 4 5\n"), Verdict::Solvable);
    }

    #[test]
    fn walled_boards_are_searched() {
        // A ring around a wall: tiles circulate but keep their cyclic order.
        assert_eq!(
            verdict("1 2 3\n8 # 4\n7 6 .\n\n1 2 3\n8 # 4\n7 . 6\n"),
            Verdict::Solvable
        );
        assert_eq!(
            verdict("2 1 3\n8 # 4\n7 6 .\n\n1 2 3\n8 # 4\n7 6 .\n"),
            Verdict::Unsolvable
        );
        assert_eq!(
            verdict("1 # 2\n. # .\n\n2 # 1\n. # .\n"),
            Verdict::Unsolvable
        );
    }
}
