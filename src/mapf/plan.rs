//! Parallel plans: where every agent is at every time step, the standard MAPF validity rules,
//! the costs (sum of costs, makespan), and the plain-text plan file of the lacam tools and
//! mapf-visualizer.
//!
//! Rules (the standard MAPF definition, LaCAM's convention): at each step every agent stays or
//! moves to a 4-neighbouring open cell; no two agents share a cell; no two agents swap along an
//! edge; following (moving into a cell its holder leaves in the same step) is allowed, in
//! chains, and so are rotations (a cycle of three or more agents each moving into the next
//! one's cell) unless [`Rules::rotations`] is off.

use std::fmt::Write as _;

use crate::puzzle::movingai::xy;
use crate::puzzle::{Board, Cell};
use crate::text::ParseError;

/// A parallel plan: `steps[t][i]` is agent `i`'s cell (row-major) at time `t`; `steps[0]`
/// holds the starts.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Plan {
    /// Cells of all agents at each time step.
    pub steps: Vec<Vec<u32>>,
}

/// Which simultaneous moves are allowed beyond the always-allowed following.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rules {
    /// Allow cycles of three or more agents each moving into the next one's cell.
    pub rotations: bool,
}

impl Default for Rules {
    fn default() -> Self {
        Rules { rotations: true }
    }
}

/// A plan's costs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct PlanCosts {
    /// Sum over agents of the last step at which each arrives at its goal and stays.
    pub soc: usize,
    /// The largest such step.
    pub makespan: usize,
}

/// The first thing wrong with a plan. Cells are `(x, y)` = (column, row), and messages name
/// them so: `x=4, y=0`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// The plan has no time steps.
    #[error("the plan has no time steps")]
    Empty,
    /// A step lists another number of agents than the instance has.
    #[error("step {step} lists {found} agents, the instance has {agents}")]
    AgentCount {
        /// The step.
        step: usize,
        /// Agents listed.
        found: usize,
        /// Agents of the instance.
        agents: usize,
    },
    /// An agent does not start on its start cell.
    #[error("agent {agent} starts at x={}, y={}, its start is x={}, y={}", .at.0, .at.1, .start.0, .start.1)]
    NotAtStart {
        /// The agent.
        agent: usize,
        /// Where the plan puts it at step 0.
        at: (usize, usize),
        /// Its start.
        start: (usize, usize),
    },
    /// An agent is off the map or on a blocked cell.
    #[error("step {step}: agent {agent} is on x={}, y={}, which is {why}", .at.0, .at.1)]
    Blocked {
        /// The step.
        step: usize,
        /// The agent.
        agent: usize,
        /// The cell.
        at: (usize, usize),
        /// `off the map` or `blocked`.
        why: &'static str,
    },
    /// An agent moves between cells that are not neighbours.
    #[error(
        "step {step}: agent {agent} jumps from x={}, y={} to x={}, y={}, which are not neighbours",
        .from.0, .from.1, .to.0, .to.1
    )]
    Jump {
        /// The step it arrives.
        step: usize,
        /// The agent.
        agent: usize,
        /// Cell at `step - 1`.
        from: (usize, usize),
        /// Cell at `step`.
        to: (usize, usize),
    },
    /// Two agents on one cell.
    #[error("step {step}: agents {a} and {b} are both on x={}, y={} (vertex conflict)", .at.0, .at.1)]
    Vertex {
        /// The step.
        step: usize,
        /// One agent.
        a: usize,
        /// The other.
        b: usize,
        /// The shared cell.
        at: (usize, usize),
    },
    /// Two agents swap cells along an edge.
    #[error(
        "step {step}: agents {a} and {b} swap x={}, y={} and x={}, y={} (edge conflict)",
        .from.0, .from.1, .to.0, .to.1
    )]
    Swap {
        /// The step they arrive.
        step: usize,
        /// One agent.
        a: usize,
        /// The other.
        b: usize,
        /// `a`'s cell before (`b`'s after).
        from: (usize, usize),
        /// `a`'s cell after (`b`'s before).
        to: (usize, usize),
    },
    /// A rotation where rotations are forbidden.
    #[error(
        "step {step}: agents {agents:?} rotate (each moves into the next one's cell), which is forbidden"
    )]
    Rotation {
        /// The step they arrive.
        step: usize,
        /// The agents of the cycle, in cycle order.
        agents: Vec<usize>,
    },
    /// An agent is not on its goal at the end.
    #[error("agent {agent} ends at x={}, y={}, its goal is x={}, y={}", .at.0, .at.1, .goal.0, .goal.1)]
    NotAtGoal {
        /// The agent.
        agent: usize,
        /// Its last cell.
        at: (usize, usize),
        /// Its goal.
        goal: (usize, usize),
    },
}

/// A cell index as a plan stores it (`u32`: half the memory of `usize` at 10 000 agents).
///
/// # Panics
/// If the index does not fit 32 bits (no map of practical size has 2³² cells).
pub fn cell32(c: usize) -> u32 {
    u32::try_from(c).expect("cell index fits u32")
}

impl Plan {
    /// A plan of one step: everyone at `starts`.
    pub fn at_rest(starts: &[usize]) -> Plan {
        Plan {
            steps: vec![starts.iter().map(|&c| cell32(c)).collect()],
        }
    }

    /// Number of agents (0 for an empty plan).
    pub fn agents(&self) -> usize {
        self.steps.first().map_or(0, Vec::len)
    }

    /// Each agent's cost: the first step from which it stays on its goal (`goals[i]`) to the
    /// end of the plan; an agent not on its goal at the end costs the plan's length. `O(T·N)`.
    pub fn costs(&self, goals: &[usize]) -> Vec<usize> {
        let last = self.steps.len().saturating_sub(1);
        (0..goals.len())
            .map(|i| {
                let mut t = last;
                let goal = cell32(goals[i]);
                if self.steps.get(last).map(|s| s[i]) != Some(goal) {
                    return self.steps.len();
                }
                while t > 0 && self.steps[t - 1][i] == goal {
                    t -= 1;
                }
                t
            })
            .collect()
    }

    /// Sum of costs and makespan (see [`costs`](Self::costs)).
    pub fn plan_costs(&self, goals: &[usize]) -> PlanCosts {
        let c = self.costs(goals);
        PlanCosts {
            soc: c.iter().sum(),
            makespan: c.iter().copied().max().unwrap_or(0),
        }
    }

    /// Drops trailing steps in which nothing moves. `O(T·N)`.
    pub fn trim(&mut self) {
        while self.steps.len() >= 2
            && self.steps[self.steps.len() - 1] == self.steps[self.steps.len() - 2]
        {
            self.steps.pop();
        }
    }
}

/// Checks `plan` against the instance — `starts[i]`, `goals[i]` on the open cells of `map`
/// — under `rules`, and returns its costs. This is the independent check behind every plan
/// `sbp` reports, and behind `sbp mapf --check`. `O(T·N + cells)`.
///
/// # Errors
/// The first violation in time order (within a step: counts, cells, jumps, vertex conflicts,
/// swaps, rotations), then an agent that ends off its goal.
///
/// # Panics
/// Never: an empty plan is reported as [`PlanError::Empty`] before the last step is read.
pub fn validate(
    map: &Board,
    starts: &[usize],
    goals: &[usize],
    plan: &Plan,
    rules: Rules,
) -> Result<PlanCosts, PlanError> {
    let cols = map.cols();
    let at = |c: usize| xy(c, cols);
    let n = starts.len();
    let first = plan.steps.first().ok_or(PlanError::Empty)?;
    let mut holder = vec![usize::MAX; map.cells().len()];
    for (step, cells) in plan.steps.iter().enumerate() {
        check_cells(map, step, cells, n)?;
        if step == 0 {
            for agent in 0..n {
                if first[agent] as usize != starts[agent] {
                    return Err(PlanError::NotAtStart {
                        agent,
                        at: at(first[agent] as usize),
                        start: at(starts[agent]),
                    });
                }
            }
        } else {
            check_jumps(step, &plan.steps[step - 1], cells, cols)?;
        }
        check_vertex_conflicts(step, cells, &mut holder, cols)?;
        if step > 0 {
            check_swaps_and_rotations(step, &plan.steps[step - 1], cells, rules, cols)?;
        }
    }
    let last = plan.steps.last().expect("non-empty");
    for agent in 0..n {
        if last[agent] as usize != goals[agent] {
            return Err(PlanError::NotAtGoal {
                agent,
                at: at(last[agent] as usize),
                goal: at(goals[agent]),
            });
        }
    }
    Ok(plan.plan_costs(goals))
}

/// Step `step` places `n` agents, each on an open cell of `map`.
fn check_cells(map: &Board, step: usize, cells: &[u32], n: usize) -> Result<(), PlanError> {
    if cells.len() != n {
        return Err(PlanError::AgentCount {
            step,
            found: cells.len(),
            agents: n,
        });
    }
    let cols = map.cols();
    for (agent, &c) in cells.iter().enumerate() {
        let c = c as usize;
        let why = if c >= map.cells().len() {
            Some("off the map")
        } else if map.cell(c) == Cell::Wall {
            Some("blocked")
        } else {
            None
        };
        if let Some(why) = why {
            return Err(PlanError::Blocked {
                step,
                agent,
                at: (c % cols, c / cols),
                why,
            });
        }
    }
    Ok(())
}

/// Every agent stays or moves to a 4-neighbour between `prev` and step `step`.
fn check_jumps(step: usize, prev: &[u32], cells: &[u32], cols: usize) -> Result<(), PlanError> {
    for agent in 0..cells.len() {
        let (a, b) = (prev[agent] as usize, cells[agent] as usize);
        if a != b && crate::puzzle::Dir::between(a, b, cols).is_none() {
            return Err(PlanError::Jump {
                step,
                agent,
                from: xy(a, cols),
                to: xy(b, cols),
            });
        }
    }
    Ok(())
}

/// No two agents on one cell at step `step`; `holder` (all `usize::MAX`, one entry per cell)
/// is scratch space, left as it was found when the step passes.
fn check_vertex_conflicts(
    step: usize,
    cells: &[u32],
    holder: &mut [usize],
    cols: usize,
) -> Result<(), PlanError> {
    for (agent, &c) in cells.iter().enumerate() {
        let c = c as usize;
        if holder[c] != usize::MAX {
            let a = holder[c];
            return Err(PlanError::Vertex {
                step,
                a,
                b: agent,
                at: xy(c, cols),
            });
        }
        holder[c] = agent;
    }
    for &c in cells {
        holder[c as usize] = usize::MAX;
    }
    Ok(())
}

/// No two agents trade cells between `prev` and step `step`, and, unless `rules` allow them,
/// no cycle of agents each moving into the next one's old cell.
fn check_swaps_and_rotations(
    step: usize,
    prev: &[u32],
    cells: &[u32],
    rules: Rules,
    cols: usize,
) -> Result<(), PlanError> {
    let n = cells.len();
    // Who was where one step before.
    let mut was = ahash::AHashMap::with_capacity(n);
    for (agent, &c) in prev.iter().enumerate() {
        was.insert(c, agent);
    }
    let mut seen = vec![false; n];
    for agent in 0..n {
        let (a, b) = (prev[agent], cells[agent]);
        if a == b {
            continue;
        }
        if let Some(&other) = was.get(&b)
            && cells[other] == a
        {
            return Err(PlanError::Swap {
                step,
                a: agent,
                b: other,
                from: xy(a as usize, cols),
                to: xy(b as usize, cols),
            });
        }
        if rules.rotations || seen[agent] {
            continue;
        }
        // Follow the chain of agents each moving into the next one's old cell.
        let mut cycle = vec![agent];
        let mut cur = agent;
        seen[agent] = true;
        while let Some(&next) = was.get(&cells[cur]) {
            if next == agent {
                return Err(PlanError::Rotation {
                    step,
                    agents: cycle,
                });
            }
            if seen[next] || prev[next] == cells[next] {
                break;
            }
            seen[next] = true;
            cycle.push(next);
            cur = next;
        }
    }
    Ok(())
}

/// The one-at-a-time sliding moves of a plan without rotations: within each step the movers
/// form chains (each following the one ahead into the cell it leaves), and each chain slides
/// head first into the blank it ends at. Tile `i` is agent `i`, as in
/// [`Agents::puzzle`](crate::puzzle::movingai::Agents::puzzle), so the result replays with
/// [`Puzzle::verify`](crate::puzzle::Puzzle::verify). `O(T·N)`.
///
/// # Errors
/// [`PlanError::Jump`] for a move between cells that are not neighbours and
/// [`PlanError::Rotation`] for a cycle of movers (a swap included); the plan is otherwise
/// assumed valid (see [`validate`]).
pub fn sequentialize(plan: &Plan, cols: usize) -> Result<Vec<crate::puzzle::Move>, PlanError> {
    use crate::puzzle::{Dir, Move, TileId};
    let mut moves = Vec::new();
    let mut into: ahash::AHashMap<u32, usize> = ahash::AHashMap::new();
    let mut held: ahash::AHashSet<u32> = ahash::AHashSet::new();
    for step in 1..plan.steps.len() {
        let (prev, cells) = (&plan.steps[step - 1], &plan.steps[step]);
        into.clear();
        held.clear();
        held.extend(prev.iter().copied());
        let moving: Vec<usize> = (0..prev.len()).filter(|&i| prev[i] != cells[i]).collect();
        for &i in &moving {
            into.insert(cells[i], i);
        }
        let before = moves.len();
        for &head in moving.iter().filter(|&&i| !held.contains(&cells[i])) {
            let mut agent = head;
            loop {
                let (a, b) = (prev[agent], cells[agent]);
                let (ua, ub) = (a as usize, b as usize);
                let dir = Dir::between(ua, ub, cols).ok_or(PlanError::Jump {
                    step,
                    agent,
                    from: xy(ua, cols),
                    to: xy(ub, cols),
                })?;
                moves.push(Move {
                    tile: agent as TileId,
                    dir,
                });
                match into.get(&a) {
                    Some(&next) => agent = next,
                    None => break,
                }
            }
        }
        if moves.len() - before != moving.len() {
            let stuck: Vec<usize> = moving
                .iter()
                .copied()
                .filter(|&i| held.contains(&cells[i]))
                .filter(|&i| !moves[before..].iter().any(|m| m.tile as usize == i))
                .collect();
            return Err(PlanError::Rotation {
                step,
                agents: stuck,
            });
        }
    }
    Ok(moves)
}

/// The header fields of a plan file, in the order the lacam tools write them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanHeader {
    /// The map file name (as the scenario names it).
    pub map_file: String,
    /// The solver's name.
    pub solver: String,
    /// Whether the plan solves the instance.
    pub solved: bool,
    /// Sum of costs.
    pub soc: usize,
    /// Lower bound on the sum of costs (sum of the agents' distances).
    pub soc_lb: usize,
    /// Makespan.
    pub makespan: usize,
    /// Lower bound on the makespan (largest distance).
    pub makespan_lb: usize,
    /// Computation time in milliseconds.
    pub comp_time_ms: f64,
}

/// Writes a plan in the plain-text format of the lacam tools and mapf-visualizer: `key=value`
/// header lines, `starts=` and `goals=` as `(x,y),` lists, `solution=`, then one line per step
/// `t:(x,y),(x,y),...,` — a comma after every tuple, the last included. `O(T·N)`.
pub fn write_plan_file(
    header: &PlanHeader,
    cols: usize,
    starts: &[usize],
    goals: &[usize],
    plan: &Plan,
) -> String {
    let mut out = String::new();
    let tuples = |out: &mut String, cells: &mut dyn Iterator<Item = usize>| {
        for c in cells {
            let (x, y) = xy(c, cols);
            let _ = write!(out, "({x},{y}),");
        }
        out.push('\n');
    };
    let _ = writeln!(out, "agents={}", starts.len());
    let _ = writeln!(out, "map_file={}", header.map_file);
    let _ = writeln!(out, "solver={}", header.solver);
    let _ = writeln!(out, "solved={}", u8::from(header.solved));
    let _ = writeln!(out, "soc={}", header.soc);
    let _ = writeln!(out, "soc_lb={}", header.soc_lb);
    let _ = writeln!(out, "makespan={}", header.makespan);
    let _ = writeln!(out, "makespan_lb={}", header.makespan_lb);
    let _ = writeln!(out, "comp_time={}", header.comp_time_ms.round() as u64);
    out.push_str("starts=");
    tuples(&mut out, &mut starts.iter().copied());
    out.push_str("goals=");
    tuples(&mut out, &mut goals.iter().copied());
    out.push_str("solution=\n");
    for (t, cells) in plan.steps.iter().enumerate() {
        let _ = write!(out, "{t}:");
        tuples(&mut out, &mut cells.iter().map(|&c| c as usize));
    }
    out
}

/// A plan file as read: its `key=value` header lines (unknown keys kept), its starts and goals
/// when given, and the plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanFile {
    /// Every `key=value` line before `solution=`, in file order.
    pub header: Vec<(String, String)>,
    /// The `starts=` list, as `(x, y)`.
    pub starts: Option<Vec<(usize, usize)>>,
    /// The `goals=` list, as `(x, y)`.
    pub goals: Option<Vec<(usize, usize)>>,
    /// One list of `(x, y)` per step.
    pub steps: Vec<Vec<(usize, usize)>>,
    /// Where things are in the file, for messages.
    pub located: PlanLocations,
}

/// Lines and columns (1-based) of a plan file's parts, for located messages.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PlanLocations {
    /// The `agents=` line and the column of its value.
    pub agents: Option<(usize, usize)>,
    /// The `starts=` line and the column of each tuple.
    pub starts: Option<(usize, Vec<usize>)>,
    /// The `goals=` line and the column of each tuple.
    pub goals: Option<(usize, Vec<usize>)>,
    /// The line of each step.
    pub steps: Vec<usize>,
}

impl PlanFile {
    /// The plan on a map with `cols` columns and `rows` rows. `O(T·N)`.
    ///
    /// # Errors
    /// A coordinate off the map: the step and agent are named.
    pub fn plan(&self, cols: usize, rows: usize) -> Result<Plan, PlanError> {
        let mut steps = Vec::with_capacity(self.steps.len());
        for (step, cells) in self.steps.iter().enumerate() {
            let mut row = Vec::with_capacity(cells.len());
            for (agent, &(x, y)) in cells.iter().enumerate() {
                if x >= cols || y >= rows {
                    return Err(PlanError::Blocked {
                        step,
                        agent,
                        at: (x, y),
                        why: "off the map",
                    });
                }
                row.push(cell32(y * cols + x));
            }
            steps.push(row);
        }
        Ok(Plan { steps })
    }

    /// The number of agents the file is for: its `agents=` header, else the first step's
    /// count, else the `starts=` count (`None` for a file that says nothing).
    pub fn agents(&self) -> Option<usize> {
        self.header_agents()
            .or_else(|| self.steps.first().map(Vec::len))
            .or_else(|| self.starts.as_ref().map(Vec::len))
    }

    /// The `agents=` header's value (checked by [`read_plan_file`] to be a positive integer).
    fn header_agents(&self) -> Option<usize> {
        self.header
            .iter()
            .find(|(k, _)| k == "agents")
            .and_then(|(_, v)| v.parse().ok())
    }

    /// Checks the file's `starts=` and `goals=` lines (when present) against the instance:
    /// the same number of agents, and agent `i`'s tuple equal to `(x, y)` of `starts[i]` and
    /// `goals[i]` (row-major cells on a map of `cols` columns). `O(N)`.
    ///
    /// # Errors
    /// The first disagreement, located at its line and column, the two cells given as
    /// `(x, y)`.
    pub fn check_instance(
        &self,
        file: &str,
        cols: usize,
        starts: &[usize],
        goals: &[usize],
    ) -> Result<(), ParseError> {
        let lists = [
            ("starts", &self.starts, &self.located.starts, starts),
            ("goals", &self.goals, &self.located.goals, goals),
        ];
        for (what, given, at, cells) in lists {
            let (Some(given), Some((line, columns))) = (given, at) else {
                continue;
            };
            if given.len() != cells.len() {
                return Err(ParseError::new(
                    file,
                    *line,
                    1,
                    format!(
                        "`{what}=` lists {} agents, the instance has {}",
                        given.len(),
                        cells.len()
                    ),
                ));
            }
            for (agent, (&(x, y), &cell)) in given.iter().zip(cells).enumerate() {
                let (ix, iy) = xy(cell, cols);
                if (x, y) != (ix, iy) {
                    return Err(ParseError::new(
                        file,
                        *line,
                        columns[agent],
                        format!(
                            "`{what}=` puts agent {agent} at x={x}, y={y}, but the instance's {} is x={ix}, y={iy}",
                            &what[..what.len() - 1]
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Parses a plan file written by [`write_plan_file`], the lacam tools or any solver that
/// follows their format. The trailing comma after the last tuple is optional; step numbers
/// must count up from 0. The header must agree with the steps: `agents=`, when given, is a
/// positive integer and every step, `starts=` and `goals=` list that many agents; without it
/// they all list as many as the first of them. `O(length)`.
///
/// # Errors
/// Located errors: a line that is neither `key=value` nor a step, a malformed tuple, a step
/// out of order, a header that disagrees with the steps.
pub fn read_plan_file(text: &str, file: &str) -> Result<PlanFile, ParseError> {
    let mut out = PlanFile::default();
    let mut in_solution = false;
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if in_solution {
            let Some((t, rest)) = line.split_once(':') else {
                return Err(ParseError::new(file, n, 1, "expected `t:(x,y),(x,y),...`"));
            };
            let expected = out.steps.len();
            if t.trim().parse::<usize>().ok() != Some(expected) {
                return Err(ParseError::new(
                    file,
                    n,
                    1,
                    format!("expected step {expected}, found `{t}`"),
                ));
            }
            let column = t.chars().count() + 2;
            let (cells, _) = tuples(rest, file, n, column)?;
            out.steps.push(cells);
            out.located.steps.push(n);
            continue;
        }
        let Some((key, value)) = line.split_once('=') else {
            return Err(ParseError::new(file, n, 1, "expected `key=value`"));
        };
        let column = key.chars().count() + 2;
        match key.trim() {
            "solution" => in_solution = true,
            "starts" => {
                let (cells, columns) = tuples(value, file, n, column)?;
                out.starts = Some(cells);
                out.located.starts = Some((n, columns));
            }
            "goals" => {
                let (cells, columns) = tuples(value, file, n, column)?;
                out.goals = Some(cells);
                out.located.goals = Some((n, columns));
            }
            k => {
                if k == "agents" {
                    if out.located.agents.is_some() {
                        return Err(ParseError::new(file, n, 1, "a second `agents=` line"));
                    }
                    let v = value.trim();
                    if !matches!(v.parse::<usize>(), Ok(a) if a > 0 && v.bytes().all(|b| b.is_ascii_digit()))
                    {
                        return Err(ParseError::new(
                            file,
                            n,
                            column,
                            format!(
                                "`agents={v}`: the number of agents must be a positive integer"
                            ),
                        ));
                    }
                    out.located.agents = Some((n, column));
                }
                out.header.push((k.to_string(), value.trim().to_string()));
            }
        }
    }
    if !in_solution {
        return Err(ParseError::new(
            file,
            text.lines().count().max(1),
            1,
            "no `solution=` line: the file holds no plan",
        ));
    }
    check_counts(&out, file)?;
    Ok(out)
}

/// Every step and the `starts=`/`goals=` lists name as many agents as `agents=` (or, without
/// it, as the first of them).
fn check_counts(f: &PlanFile, file: &str) -> Result<(), ParseError> {
    let Some(n) = f.agents() else {
        return Ok(());
    };
    let source = match f.located.agents {
        Some((line, _)) => format!("`agents={n}` on line {line}"),
        None if !f.steps.is_empty() => format!("step 0 (line {})", f.located.steps[0]),
        None => "`starts=`".to_string(),
    };
    let lists = [
        (
            "`starts=`",
            f.starts.as_ref(),
            f.located.starts.as_ref().map(|s| s.0),
        ),
        (
            "`goals=`",
            f.goals.as_ref(),
            f.located.goals.as_ref().map(|s| s.0),
        ),
    ];
    for (what, list, line) in lists {
        if let (Some(list), Some(line)) = (list, line)
            && list.len() != n
        {
            return Err(ParseError::new(
                file,
                line,
                1,
                format!("{what} lists {} agents, but {source} says {n}", list.len()),
            ));
        }
    }
    for (step, cells) in f.steps.iter().enumerate() {
        if cells.len() != n {
            return Err(ParseError::new(
                file,
                f.located.steps[step],
                1,
                format!(
                    "step {step} lists {} agents, but {source} says {n}",
                    cells.len()
                ),
            ));
        }
    }
    Ok(())
}

/// Tuples `(x, y)` as read, and the column of each.
type Tuples = (Vec<(usize, usize)>, Vec<usize>);

/// Parses `(x,y),(x,y),...` with an optional trailing comma; `column` is where `text` starts.
/// Returns the tuples and the column of each.
fn tuples(text: &str, file: &str, line: usize, column: usize) -> Result<Tuples, ParseError> {
    let mut out = Vec::new();
    let mut columns = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut k = 0;
    let bad = |k: usize, msg: &str| ParseError::new(file, line, column + k, msg);
    let skip_space = |k: &mut usize| {
        while *k < chars.len() && chars[*k].is_whitespace() {
            *k += 1;
        }
    };
    let number = |k: &mut usize| -> Option<usize> {
        let s = *k;
        while *k < chars.len() && chars[*k].is_ascii_digit() {
            *k += 1;
        }
        chars[s..*k].iter().collect::<String>().parse().ok()
    };
    loop {
        skip_space(&mut k);
        if k == chars.len() {
            return Ok((out, columns));
        }
        if chars[k] != '(' {
            return Err(bad(k, "expected `(`"));
        }
        columns.push(column + k);
        k += 1;
        let x = number(&mut k).ok_or_else(|| bad(k, "expected a column number"))?;
        if chars.get(k) != Some(&',') {
            return Err(bad(k, "expected `,` between x and y"));
        }
        k += 1;
        let y = number(&mut k).ok_or_else(|| bad(k, "expected a row number"))?;
        if chars.get(k) != Some(&')') {
            return Err(bad(k, "expected `)`"));
        }
        k += 1;
        out.push((x, y));
        skip_space(&mut k);
        match chars.get(k) {
            Some(',') => k += 1,
            None => return Ok((out, columns)),
            Some(_) => return Err(bad(k, "expected `,` after a tuple")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::movingai::read_map;

    fn map() -> Board {
        // 3×3 open, centre blocked.
        read_map("type octile\nheight 3\nwidth 3\nmap\n...\n.@.\n...\n", "m").unwrap()
    }

    fn plan(steps: &[&[usize]]) -> Plan {
        Plan {
            steps: steps
                .iter()
                .map(|s| s.iter().map(|&c| cell32(c)).collect())
                .collect(),
        }
    }

    #[test]
    fn following_is_allowed_and_costs_count_arrivals() {
        // Agent 0: 0 -> 1 -> 2; agent 1 follows it: 3 -> 0 -> 1... here: 3 -> 0 -> 0.
        let p = plan(&[&[0, 3], &[1, 0], &[2, 0]]);
        let c = validate(&map(), &[0, 3], &[2, 0], &p, Rules::default()).unwrap();
        assert_eq!(
            c,
            PlanCosts {
                soc: 3,
                makespan: 2
            }
        );
    }

    #[test]
    fn conflicts_are_named() {
        let m = map();
        let r = Rules::default();
        let swap = plan(&[&[0, 1], &[1, 0]]);
        assert!(matches!(
            validate(&m, &[0, 1], &[1, 0], &swap, r),
            Err(PlanError::Swap { step: 1, .. })
        ));
        let vertex = plan(&[&[0, 2], &[1, 1]]);
        assert!(matches!(
            validate(&m, &[0, 2], &[1, 1], &vertex, r),
            Err(PlanError::Vertex {
                step: 1,
                a: 0,
                b: 1,
                at: (1, 0)
            })
        ));
        let jump = plan(&[&[0], &[2]]);
        assert!(matches!(
            validate(&m, &[0], &[2], &jump, r),
            Err(PlanError::Jump { .. })
        ));
        let wall = plan(&[&[1], &[4]]);
        assert!(matches!(
            validate(&m, &[1], &[4], &wall, r),
            Err(PlanError::Blocked { why: "blocked", .. })
        ));
        let short = plan(&[&[0], &[1]]);
        assert!(matches!(
            validate(&m, &[0], &[2], &short, r),
            Err(PlanError::NotAtGoal { .. })
        ));
    }

    #[test]
    fn rotations_on_the_ring_need_permission() {
        // The 8 outer cells of the 3×3 ring, clockwise: 0 1 2 5 8 7 6 3.
        let ring = [0, 1, 2, 5, 8, 7, 6, 3];
        let starts: Vec<usize> = ring.to_vec();
        let after: Vec<usize> = (0..8).map(|k| ring[(k + 1) % 8]).collect();
        let p = plan(&[&starts, &after]);
        assert!(validate(&map(), &starts, &after, &p, Rules::default()).is_ok());
        assert!(matches!(
            validate(&map(), &starts, &after, &p, Rules { rotations: false }),
            Err(PlanError::Rotation { step: 1, .. })
        ));
        // A chain that is not closed is following, allowed without rotations.
        let chain_start = [0, 1, 2];
        let chain_end = [1, 2, 5];
        let p = plan(&[&chain_start, &chain_end]);
        assert!(
            validate(
                &map(),
                &chain_start,
                &chain_end,
                &p,
                Rules { rotations: false }
            )
            .is_ok()
        );
    }

    #[test]
    fn sequential_moves_replay_on_the_puzzle() {
        use crate::puzzle::movingai::Agents;
        // A chain of three agents along the top row and the right column, then back.
        let p = plan(&[&[0, 1, 2], &[1, 2, 5], &[0, 1, 2]]);
        let moves = sequentialize(&p, 3).unwrap();
        assert_eq!(moves.len(), 6);
        let agents = Agents {
            starts: vec![0, 1, 2],
            goals: vec![0, 1, 2],
        };
        agents.puzzle(&map()).unwrap().verify(&moves).unwrap();
        // A rotation has no sequential form.
        let ring = [0, 1, 2, 5, 8, 7, 6, 3];
        let after: Vec<usize> = (0..8).map(|k| ring[(k + 1) % 8]).collect();
        let r = plan(&[&ring, &after]);
        assert!(matches!(
            sequentialize(&r, 3),
            Err(PlanError::Rotation { step: 1, .. })
        ));
    }

    #[test]
    fn plan_files_round_trip() {
        let p = plan(&[&[0, 3], &[1, 0], &[2, 0]]);
        let header = PlanHeader {
            map_file: "m.map".into(),
            solver: "sbp".into(),
            solved: true,
            soc: 3,
            soc_lb: 3,
            makespan: 2,
            makespan_lb: 2,
            comp_time_ms: 1.2,
        };
        let text = write_plan_file(&header, 3, &[0, 3], &[2, 0], &p);
        assert!(text.contains("starts=(0,0),(0,1),\n"), "{text}");
        assert!(text.contains("\n2:(2,0),(0,0),\n"), "{text}");
        let f = read_plan_file(&text, "p").unwrap();
        assert_eq!(f.plan(3, 3).unwrap(), p);
        assert_eq!(f.starts, Some(vec![(0, 0), (0, 1)]));
        assert!(f.header.contains(&("soc".to_string(), "3".to_string())));
    }

    #[test]
    fn plan_file_errors_are_located() {
        let e = read_plan_file("agents=1\nsolution=\n0:(0,0),\n2:(1,0),\n", "p").unwrap_err();
        assert_eq!(e.line, 4);
        let e = read_plan_file("solution=\n0:(0,x),\n", "p").unwrap_err();
        assert_eq!((e.line, e.column), (2, 6));
        assert!(read_plan_file("agents=1\n", "p").is_err());
    }
}
