//! An independent MAPF plan checker for the tests (it shares no code with
//! `sbp::mapf::plan::validate`), and small helpers.
#![allow(dead_code)]

use std::collections::HashMap;

use sbp::mapf::Plan;
use sbp::puzzle::movingai::{Agents, read_map};
use sbp::puzzle::{Board, Cell};

/// A map from rows of `.` (open) and `@` (wall).
pub fn map(rows: &[&str]) -> Board {
    let text = format!(
        "type octile\nheight {}\nwidth {}\nmap\n{}\n",
        rows.len(),
        rows[0].len(),
        rows.join("\n")
    );
    read_map(&text, "test.map").unwrap()
}

/// Open 4-neighbours of `c`.
/// A deterministic xorshift stream from `seed`: each call gives a number below its argument.
pub fn xorshift(seed: u64) -> impl FnMut(usize) -> usize {
    let mut s = seed | 1;
    move |k: usize| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % k as u64) as usize
    }
}

/// A proptest strategy: a random map with sides in `sides` (about 1/6 walls), `n` agents in
/// `agents` on distinct open cells with distinct goals (at least `spare` open cells left over),
/// and a seed for the rest.
pub fn random_instance(
    sides: std::ops::RangeInclusive<usize>,
    agents: std::ops::RangeInclusive<usize>,
    spare: usize,
) -> impl proptest::strategy::Strategy<Value = (Board, Agents, u64)> {
    use proptest::prelude::*;
    (sides.clone(), sides, agents, any::<u64>()).prop_filter_map(
        "too few open cells",
        move |(r, c, n, seed)| {
            let mut next = xorshift(seed);
            let m = random_map(r, c, 6, &mut next);
            let open: Vec<usize> = (0..r * c).filter(|&k| m.cell(k) != Cell::Wall).collect();
            if open.len() < n + spare {
                return None;
            }
            let mut draw = || {
                let mut cells = open.clone();
                for k in (1..cells.len()).rev() {
                    cells.swap(k, next(k + 1));
                }
                cells[..n].to_vec()
            };
            let agents = Agents {
                starts: draw(),
                goals: draw(),
            };
            Some((m, agents, seed))
        },
    )
}

/// An `r`×`c` map whose cells are walls with probability `1 / one_in`, drawn from `next`.
pub fn random_map(
    r: usize,
    c: usize,
    one_in: usize,
    next: &mut impl FnMut(usize) -> usize,
) -> Board {
    let rows: Vec<String> = (0..r)
        .map(|_| {
            (0..c)
                .map(|_| if next(one_in) == 0 { '@' } else { '.' })
                .collect()
        })
        .collect();
    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    map(&refs)
}

pub fn open_neighbours(m: &Board, c: usize) -> Vec<usize> {
    let (r, col) = (c / m.cols(), c % m.cols());
    let mut out = Vec::new();
    if r > 0 {
        out.push(c - m.cols());
    }
    if r + 1 < m.rows() {
        out.push(c + m.cols());
    }
    if col > 0 {
        out.push(c - 1);
    }
    if col + 1 < m.cols() {
        out.push(c + 1);
    }
    out.retain(|&u| m.cell(u) != Cell::Wall);
    out
}

/// Whether one joint step `a → b` is legal: everyone stays or moves to an open neighbour, no
/// shared cell, no swap, and (without `rotations`) no cycle of movers.
pub fn legal_step(m: &Board, a: &[usize], b: &[usize], rotations: bool) -> Result<(), String> {
    let n = a.len();
    for i in 0..n {
        if m.cell(b[i]) == Cell::Wall {
            return Err(format!("agent {i} on a wall"));
        }
        if a[i] != b[i] && !open_neighbours(m, a[i]).contains(&b[i]) {
            return Err(format!("agent {i} jumps"));
        }
        for j in 0..i {
            if b[i] == b[j] {
                return Err(format!("agents {j} and {i} collide"));
            }
            if a[i] == b[j] && a[j] == b[i] && a[i] != b[i] {
                return Err(format!("agents {j} and {i} swap"));
            }
        }
    }
    if !rotations {
        // Agent i moves into the cell agent `next[i]` leaves.
        let holder: HashMap<usize, usize> = (0..n).map(|i| (a[i], i)).collect();
        for start in 0..n {
            let mut k = start;
            for _ in 0..n {
                if a[k] == b[k] {
                    break;
                }
                match holder.get(&b[k]) {
                    Some(&next) if next == start => return Err("rotation".into()),
                    Some(&next) => k = next,
                    None => break,
                }
            }
        }
    }
    Ok(())
}

/// The independent plan checker: starts, legal steps, goals at the end.
pub fn check_plan(m: &Board, ag: &Agents, plan: &Plan, rotations: bool) {
    let steps: Vec<Vec<usize>> = plan.steps.iter().map(|s| widen(s)).collect();
    assert!(!steps.is_empty(), "empty plan");
    assert_eq!(steps[0], ag.starts, "plan does not start at the starts");
    for t in 1..steps.len() {
        if let Err(e) = legal_step(m, &steps[t - 1], &steps[t], rotations) {
            panic!("step {t}: {e}");
        }
    }
    assert_eq!(
        steps.last().unwrap(),
        &ag.goals,
        "plan does not end at the goals"
    );
}

/// A plan step's cells (`u32`, as `Plan` stores them) as `usize`.
pub fn widen(cells: &[u32]) -> Vec<usize> {
    cells.iter().map(|&c| c as usize).collect()
}

/// Parses the `t:(x,y),...` lines of a plan file by hand (independently of
/// `read_plan_file`) into row-major cells.
pub fn parse_plan_lines(text: &str, cols: usize) -> Plan {
    let mut steps = Vec::new();
    let mut in_solution = false;
    for line in text.lines() {
        if line == "solution=" {
            in_solution = true;
            continue;
        }
        if !in_solution || line.trim().is_empty() {
            continue;
        }
        let (_, rest) = line.split_once(':').expect("t:");
        let cells: Vec<u32> = rest
            .split("),")
            .filter(|t| !t.trim().is_empty())
            .map(|t| {
                let t = t.trim_start_matches('(');
                let (x, y) = t.split_once(',').expect("x,y");
                (y.parse::<usize>().unwrap() * cols + x.parse::<usize>().unwrap()) as u32
            })
            .collect();
        steps.push(cells);
    }
    Plan { steps }
}

/// The independent replay of one-move-at-a-time sliding moves on a map: tile `t` is agent
/// `t`, each move slides it one cell (`U`, `D`, `L`, `R`: row − 1, row + 1, column − 1,
/// column + 1) into an open cell no agent holds, and every agent ends on its goal.
pub fn check_moves(m: &Board, ag: &Agents, moves: &[sbp::puzzle::Move]) {
    use sbp::puzzle::Dir;
    let (rows, cols) = (m.rows(), m.cols());
    let mut at = ag.starts.clone();
    let mut holder: HashMap<usize, usize> = at.iter().enumerate().map(|(i, &c)| (c, i)).collect();
    for (k, mv) in moves.iter().enumerate() {
        let a = mv.tile as usize;
        assert!(a < at.len(), "move {k}: no agent {a}");
        let (r, c) = (at[a] / cols, at[a] % cols);
        let (nr, nc) = match mv.dir {
            Dir::Up => (r.checked_sub(1), Some(c)),
            Dir::Down => (Some(r + 1).filter(|&x| x < rows), Some(c)),
            Dir::Left => (Some(r), c.checked_sub(1)),
            Dir::Right => (Some(r), Some(c + 1).filter(|&x| x < cols)),
        };
        let (Some(nr), Some(nc)) = (nr, nc) else {
            panic!("move {k}: agent {a} leaves the map");
        };
        let to = nr * cols + nc;
        assert!(m.cell(to) != Cell::Wall, "move {k}: agent {a} into a wall");
        assert!(
            !holder.contains_key(&to),
            "move {k}: agent {a} into agent {}'s cell",
            holder[&to]
        );
        holder.remove(&at[a]);
        holder.insert(to, a);
        at[a] = to;
    }
    assert_eq!(at, ag.goals, "the moves do not end at the goals");
}
