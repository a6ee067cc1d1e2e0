//! Readers for the edge-list and DIMACS `.gr` graph formats (README, "Graph fields and planners").

use std::path::Path;

use ahash::AHashMap;

use super::{Graph, LabeledGraph};
pub use crate::text::ParseError;
use crate::text::{ReadError, Token, end_column, read_text, source_name, tokens};

/// Reads a graph file (`-` for standard input), choosing the format: DIMACS when the name ends in `.gr` or the text has a
/// `p sp N M` line, the edge list otherwise.
///
/// # Errors
/// I/O errors, and parse errors with file, line and column.
pub fn read_graph_file(path: &Path) -> Result<LabeledGraph, ReadError> {
    let text = read_text(path)?;
    let name = source_name(path);
    let dimacs = path.extension().is_some_and(|e| e == "gr") || looks_like_dimacs(&text);
    let graph = if dimacs {
        read_dimacs(&text, &name)?
    } else {
        read_edge_list(&text, &name)?
    };
    Ok(graph)
}

fn looks_like_dimacs(text: &str) -> bool {
    text.lines().any(|l| {
        let t = tokens(l);
        t.len() == 4 && t[0].text == "p" && t[1].text == "sp"
    })
}

/// Parses a positive, finite cost token.
fn parse_cost(file: &str, line: usize, tok: Token<'_>) -> Result<f64, ParseError> {
    let cost: f64 = tok.text.parse().map_err(|_| {
        ParseError::new(
            file,
            line,
            tok.column,
            format!("`{}` is not a number (expected the edge cost)", tok.text),
        )
    })?;
    if !super::cost_in_range(cost) {
        return Err(ParseError::new(
            file,
            line,
            tok.column,
            format!(
                "cost must be positive and finite, between 1e-280 and 1e280, found `{}`",
                tok.text
            ),
        ));
    }
    Ok(cost)
}

/// Parses the edge-list format: one edge `u v cost` per line, `#` starts a comment, labels are
/// any tokens. Parallel edges combine as parallel conductances. `O(E log E)`.
///
/// # Errors
/// Truncated or overlong lines, bad or non-positive costs, self-loops, and a file without edges.
///
/// # Example
/// ```
/// let g = sbp::graph::read_edge_list("a b 2\nb c 1.5 # comment\n", "g.txt").unwrap();
/// assert_eq!(g.graph.edge_count(), 2);
/// assert_eq!(g.vertex("c"), Some(2));
/// ```
pub fn read_edge_list(text: &str, file: &str) -> Result<LabeledGraph, ParseError> {
    let mut labels: Vec<String> = Vec::new();
    let mut index: AHashMap<String, usize> = AHashMap::new();
    let mut edges = Vec::new();
    let mut intern = |label: &str| -> usize {
        if let Some(&v) = index.get(label) {
            return v;
        }
        labels.push(label.to_string());
        index.insert(label.to_string(), labels.len() - 1);
        labels.len() - 1
    };
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let content = raw.split('#').next().unwrap_or("");
        let toks = tokens(content);
        match toks.len() {
            0 => continue,
            1 | 2 => {
                return Err(ParseError::new(
                    file,
                    line_no,
                    end_column(content),
                    format!(
                        "truncated line: expected `u v cost`, found {} token{}",
                        toks.len(),
                        if toks.len() == 1 { "" } else { "s" }
                    ),
                ));
            }
            3 => {}
            _ => {
                return Err(ParseError::new(
                    file,
                    line_no,
                    toks[3].column,
                    format!(
                        "unexpected `{}` after the cost: expected `u v cost`",
                        toks[3].text
                    ),
                ));
            }
        }
        let cost = parse_cost(file, line_no, toks[2])?;
        if toks[0].text == toks[1].text {
            return Err(ParseError::new(
                file,
                line_no,
                toks[1].column,
                format!("self-loop: `{}` joined to itself", toks[0].text),
            ));
        }
        let u = intern(toks[0].text);
        let v = intern(toks[1].text);
        edges.push((u, v, cost));
    }
    if edges.is_empty() {
        return Err(ParseError::new(
            file,
            1,
            1,
            "empty graph: no edges (expected lines `u v cost`)",
        ));
    }
    let graph = Graph::from_edges(labels.len(), edges)
        .map_err(|e| ParseError::new(file, 1, 1, e.to_string()))?;
    Ok(LabeledGraph::new(graph, labels))
}

/// Parses DIMACS shortest-path format (`c` comments, one `p sp N M` line, arcs `a u v w` with
/// vertices `1..=N`). Arcs become undirected edges; when both directions of a pair appear, their
/// costs must agree (as multisets, so parallel arcs are fine), and one direction is kept.
/// Vertex labels are the numbers `"1"`..`"N"`. `O(M log M)`.
///
/// # Errors
/// Missing or repeated `p` line, unknown line kinds, vertices out of range, bad costs, an arc
/// count that differs from `M`, and disagreeing directions.
pub fn read_dimacs(text: &str, file: &str) -> Result<LabeledGraph, ParseError> {
    let mut header: Option<(usize, usize, usize)> = None; // (n, m, line)
    let mut arcs = DimacsArcs::default();
    let mut last_line = 1;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        last_line = line_no;
        let toks = tokens(raw);
        let Some(first) = toks.first() else { continue };
        let err = |col: usize, msg: String| ParseError::new(file, line_no, col, msg);
        match first.text {
            "c" => {}
            "p" => {
                if header.is_some() {
                    return Err(err(first.column, "second `p` line".into()));
                }
                let (n, m) = dimacs_problem_line(&toks, file, line_no)?;
                header = Some((n, m, line_no));
            }
            "a" => {
                let Some((n, _, _)) = header else {
                    return Err(err(
                        first.column,
                        "arc before the problem line `p sp N M`".into(),
                    ));
                };
                let (u, v, w) = dimacs_arc(&toks, raw, file, line_no, n)?;
                arcs.add(u, v, w, line_no);
            }
            other => {
                return Err(err(
                    first.column,
                    format!("unknown line kind `{other}`: expected `c`, `p` or `a`"),
                ));
            }
        }
    }
    let Some((n, m, p_line)) = header else {
        return Err(ParseError::new(
            file,
            last_line,
            1,
            "no problem line `p sp N M`: empty or not a DIMACS graph",
        ));
    };
    check_dimacs_counts(file, p_line, n, m, arcs.count)?;
    let edges = arcs.undirected(file)?;
    if edges.is_empty() {
        return Err(ParseError::new(file, p_line, 1, "empty graph: no arcs"));
    }
    let graph =
        Graph::from_edges(n, edges).map_err(|e| ParseError::new(file, p_line, 1, e.to_string()))?;
    let labels = (1..=n).map(|i| i.to_string()).collect();
    Ok(LabeledGraph::new(graph, labels))
}

/// The `N` and `M` of a DIMACS problem line `p sp N M`.
fn dimacs_problem_line(
    toks: &[Token<'_>],
    file: &str,
    line_no: usize,
) -> Result<(usize, usize), ParseError> {
    let err = |col: usize, msg: String| ParseError::new(file, line_no, col, msg);
    if toks.len() != 4 || toks[1].text != "sp" {
        return Err(err(
            toks[0].column,
            "expected the problem line `p sp N M`".into(),
        ));
    }
    let n = parse_count(file, line_no, toks[2], "vertex count N")?;
    let m = parse_count(file, line_no, toks[3], "arc count M")?;
    // Nothing is allocated from N or M: a header that promises more than the file
    // can hold is refused once the arcs are counted (see `check_dimacs_counts`).
    if n >= u32::MAX as usize {
        return Err(err(
            toks[2].column,
            format!("{n} vertices: at most {} are supported", u32::MAX - 1),
        ));
    }
    Ok((n, m))
}

/// The zero-based ends and the cost of a DIMACS arc line `a u v w` on a graph of `n` vertices.
fn dimacs_arc(
    toks: &[Token<'_>],
    raw: &str,
    file: &str,
    line_no: usize,
    n: usize,
) -> Result<(usize, usize, f64), ParseError> {
    let err = |col: usize, msg: String| ParseError::new(file, line_no, col, msg);
    if toks.len() < 4 {
        return Err(err(
            end_column(raw),
            format!(
                "truncated arc: expected `a u v w`, found {} token{}",
                toks.len(),
                if toks.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    if toks.len() > 4 {
        return Err(err(
            toks[4].column,
            format!("unexpected `{}` after the arc cost", toks[4].text),
        ));
    }
    let u = parse_vertex(file, line_no, toks[1], n)?;
    let v = parse_vertex(file, line_no, toks[2], n)?;
    let w = parse_cost(file, line_no, toks[3])?;
    if u == v {
        return Err(err(
            toks[2].column,
            format!("self-loop at vertex {}", u + 1),
        ));
    }
    Ok((u, v, w))
}

/// The arc count must be the announced `m`, and the announced `n` vertices must all be touched
/// by some arc.
fn check_dimacs_counts(
    file: &str,
    p_line: usize,
    n: usize,
    m: usize,
    arc_count: usize,
) -> Result<(), ParseError> {
    if arc_count != m {
        return Err(ParseError::new(
            file,
            p_line,
            1,
            format!("the problem line announces {m} arcs but the file has {arc_count}"),
        ));
    }
    if n > 2 * arc_count {
        return Err(ParseError::new(
            file,
            p_line,
            1,
            format!(
                "the problem line announces {n} vertices but {arc_count} arcs touch at most {} of them: a graph file must not announce isolated vertices",
                2 * arc_count
            ),
        ));
    }
    Ok(())
}

/// The arcs of a DIMACS file grouped by vertex pair, in order of first appearance.
#[derive(Default)]
struct DimacsArcs {
    pairs: AHashMap<(usize, usize), PairArcs>,
    order: Vec<(usize, usize)>,
    count: usize,
}

/// The costs of the arcs between one vertex pair, by direction, and the first arc's line.
struct PairArcs {
    forward: Vec<f64>,
    backward: Vec<f64>,
    line: usize,
}

impl DimacsArcs {
    fn add(&mut self, u: usize, v: usize, w: f64, line: usize) {
        self.count += 1;
        let key = (u.min(v), u.max(v));
        let order = &mut self.order;
        let entry = self.pairs.entry(key).or_insert_with(|| {
            order.push(key);
            PairArcs {
                forward: Vec::new(),
                backward: Vec::new(),
                line,
            }
        });
        if u < v {
            entry.forward.push(w);
        } else {
            entry.backward.push(w);
        }
    }

    /// One undirected edge per arc of one direction; both directions must agree.
    fn undirected(mut self, file: &str) -> Result<Vec<(usize, usize, f64)>, ParseError> {
        let mut edges = Vec::new();
        for key in self.order {
            let Some(arcs) = self.pairs.get_mut(&key) else {
                continue;
            };
            let kept = match (arcs.forward.is_empty(), arcs.backward.is_empty()) {
                (false, false) => {
                    arcs.forward.sort_by(f64::total_cmp);
                    arcs.backward.sort_by(f64::total_cmp);
                    if arcs.forward != arcs.backward {
                        return Err(ParseError::new(
                            file,
                            arcs.line,
                            1,
                            format!(
                                "arcs {a}→{b} cost {:?} but {b}→{a} cost {:?}: the two directions of an undirected edge must agree",
                                arcs.forward,
                                arcs.backward,
                                a = key.0 + 1,
                                b = key.1 + 1
                            ),
                        ));
                    }
                    &arcs.forward
                }
                (false, true) => &arcs.forward,
                _ => &arcs.backward,
            };
            edges.extend(kept.iter().map(|&w| (key.0, key.1, w)));
        }
        Ok(edges)
    }
}

fn parse_count(file: &str, line: usize, tok: Token<'_>, what: &str) -> Result<usize, ParseError> {
    tok.text.parse().map_err(|_| {
        ParseError::new(
            file,
            line,
            tok.column,
            format!("`{}` is not a valid {what}", tok.text),
        )
    })
}

fn parse_vertex(file: &str, line: usize, tok: Token<'_>, n: usize) -> Result<usize, ParseError> {
    match tok.text.parse::<usize>() {
        Ok(v) if (1..=n).contains(&v) => Ok(v - 1),
        Ok(v) => Err(ParseError::new(
            file,
            line,
            tok.column,
            format!("unknown vertex {v}: vertices are 1..={n}"),
        )),
        Err(_) => Err(ParseError::new(
            file,
            line,
            tok.column,
            format!("`{}` is not a vertex number", tok.text),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> ParseError {
        read_edge_list(text, "g.txt").unwrap_err()
    }

    #[test]
    fn edge_list_errors_name_line_and_column() {
        let e = err("a b 1\nc d\n");
        assert_eq!((e.line, e.column), (2, 4));
        assert!(e.message.contains("truncated"), "{e}");
        let e = err("a b x1\n");
        assert_eq!((e.line, e.column), (1, 5));
        assert!(e.message.contains("not a number"));
        let e = err("a b -2\n");
        assert!(e.message.contains("positive"));
        let e = err("a b 1e999\n");
        assert!(e.message.contains("positive and finite"));
        let e = err("a b NaN\n");
        assert!(e.message.contains("positive and finite"));
        let e = err("a a 1\n");
        assert!(e.message.contains("self-loop"));
        let e = err("a b 1 2\n");
        assert_eq!(e.column, 7);
        let e = err("# only a comment\n\n");
        assert!(e.message.contains("empty"));
    }

    #[test]
    fn edge_list_parallel_edges_combine() {
        let g = read_edge_list("a b 2\nb a 2\n", "g").unwrap();
        assert_eq!(g.graph.edge_count(), 1);
        assert_eq!(g.graph.edge(0).cost, 1.0);
    }

    #[test]
    fn dimacs_reads_and_checks_directions() {
        let g = read_dimacs(
            "c hi\np sp 3 4\na 1 2 5\na 2 1 5\na 2 3 1\na 3 2 1\n",
            "g.gr",
        )
        .unwrap();
        assert_eq!(g.graph.edge_count(), 2);
        assert_eq!(g.label(2), "3");
        let e = read_dimacs("p sp 2 2\na 1 2 5\na 2 1 4\n", "g.gr").unwrap_err();
        assert!(e.message.contains("must agree"), "{e}");
        let e = read_dimacs("p sp 2 1\na 1 3 5\n", "g.gr").unwrap_err();
        assert_eq!((e.line, e.column), (2, 5));
        let e = read_dimacs("p sp 2 2\na 1 2 5\n", "g.gr").unwrap_err();
        assert!(e.message.contains("announces 2 arcs"));
        let e = read_dimacs("a 1 2 5\n", "g.gr").unwrap_err();
        assert!(e.message.contains("before the problem line"));
        let e = read_dimacs("", "g.gr").unwrap_err();
        assert!(e.message.contains("no problem line"));
        let e = read_dimacs("p sp 2 1\na 1 2\n", "g.gr").unwrap_err();
        assert!(e.message.contains("truncated"));
        let e = read_dimacs("p sp 2 1\nx 1 2\n", "g.gr").unwrap_err();
        assert!(e.message.contains("unknown line kind"));
    }
}
