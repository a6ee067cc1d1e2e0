//! Per-agent guides: how each agent ranks the cells around it on the way to its goal.
//!
//! Three guides, one interface, so the planner is the same code with the guide swapped:
//!
//! - [`GuideKind::Field`]: the agent's discrete harmonic potential, its start held at 1 and its
//!   goal at 0 (Kirchhoff's current law everywhere else). One grounded factorization of the
//!   map's Laplacian per connected component ([`PairSolver`] on a [`Grid`]), then one pair of
//!   triangular solves per agent. An agent whose start is its goal (or not in its goal's region)
//!   takes as source the vertex farthest (breadth-first) from the goal.
//! - [`GuideKind::Ceq`]: the equivalent cost (effective resistance) from each cell to the goal,
//!   `R(v, t) = d(v) − d(t) + 2·V(v)·R(r, t)`, where `r` is a fixed reference vertex of the
//!   component, `d(v) = R(v, r)` (one solve per vertex, once per map) and `V` the field with
//!   `r` at 1 and `t` at 0 (one solve per agent).
//! - [`GuideKind::Distance`]: the breadth-first distance to the goal (the baseline).
//!
//! **Ties and flat regions.** A harmonic potential is exactly constant on a pocket that hangs
//! off the rest of the map by a single cell (a dead end carries no flow), and in a dead end two
//! cells wide it varies only by a term that decays exponentially with the depth; computed
//! values there differ by rounding. By default ([`Ties::Additive`]) a harmonic guide ranks
//! cells by `value + DISTANCE_WEIGHT · distance`: where the potential resolves the order, it
//! decides; where it is flat to rounding, the breadth-first distance does; greedy descent
//! decreases one function and never cycles. [`Ties::Snap`] (values within a tolerance are
//! equal, then distance) and [`Ties::Raw`] (values alone) are kept for measurement;
//! [`Guides::flat_share`] measures how often rounding decides.

use rayon::prelude::*;

use super::instance::{DistRow, Instance};
use crate::field::{FieldError, PairSolver};
use crate::graph::Grid;

/// Relative tolerance below which two guide values count as equal under [`Ties::Snap`].
pub const FLAT_TOLERANCE: f64 = 1e-9;

/// Weight of the breadth-first distance added to a harmonic guide under [`Ties::Additive`].
pub const DISTANCE_WEIGHT: f64 = 1e-9;

/// Total conductance tying the cells of a component to the reservoir of
/// [`GuideKind::FieldAll`]: each of the `V` cells gets `RESERVOIR_CONDUCTANCE / V`, so the
/// screening length, about `sqrt(V / RESERVOIR_CONDUCTANCE)` = 10·√V cells, exceeds the
/// width of a 32×32 map several times, while the field's total current (of the order of
/// `RESERVOIR_CONDUCTANCE`) stays large enough for the solver's Kirchhoff check (with
/// `/ V²` the current was so small that rounding failed that check's relative tolerance).
pub const RESERVOIR_CONDUCTANCE: f64 = 1e-2;

/// The agents' distance tables, agent-major: 12-bit slots ([`super::packed`], rows of
/// `stride` bytes) where every distance fits, else `u16` slots where every distance fits.
#[derive(Debug, Clone)]
enum DistTable {
    Packed { bytes: Vec<u8>, stride: usize },
    Short(Vec<u16>),
    Wide(Vec<u32>),
}

/// Why a packed fill stopped.
enum PackedFill {
    /// The deadline passed.
    Expired,
    /// A distance does not fit 12 bits.
    TooFar,
}

/// Fills packed rows (one per agent, `stride` bytes each) in parallel, each searched into a
/// `u16` scratch row and packed ([`super::packed::pack_row`]).
fn fill_packed(
    inst: &Instance,
    bytes: &mut [u8],
    stride: usize,
    expired: &(impl Fn() -> bool + Sync),
) -> Result<(), PackedFill> {
    let bfs = crate::cells::GridBfs::<u16>::new(inst.cells());
    let v = inst.vertex_count();
    bytes
        .par_chunks_mut(stride.max(1))
        .enumerate()
        .try_for_each_init(
            || (crate::cells::GridBfsWork::default(), vec![0u16; v]),
            |(work, scratch), (i, row)| {
                if !bfs.fill(inst.goals[i] as usize, scratch, work, expired) {
                    Err(PackedFill::Expired)
                } else if !super::packed::pack_row(scratch, row) {
                    Err(PackedFill::TooFar)
                } else {
                    Ok(())
                }
            },
        )
}

/// Fills agent-major distance rows (one per agent, `v` slots each) in parallel; `false` when
/// `expired` stopped a search.
fn fill_rows<D: crate::cells::BfsDistance>(
    inst: &Instance,
    rows: &mut [D],
    v: usize,
    expired: &(impl Fn() -> bool + Sync),
) -> bool {
    let bfs = crate::cells::GridBfs::new(inst.cells());
    rows.par_chunks_mut(v.max(1))
        .enumerate()
        .try_for_each_init(crate::cells::GridBfsWork::default, |work, (i, row)| {
            bfs.fill(inst.goals[i] as usize, row, work, expired)
                .then_some(())
        })
        .is_some()
}

/// Every agent's distance row: packed where the `u16` table would take more than
/// `pack_above` bytes and every distance fits 12 bits, else `u16` slots where
/// [`distance_bytes`] allows them, else `u32`.
fn distance_table(
    inst: &Instance,
    pack_above: usize,
    expired: &(impl Fn() -> bool + Sync),
) -> Result<DistTable, GuideError> {
    let (n, v) = (inst.agents(), inst.vertex_count());
    let short = distance_bytes(v) == 2;
    if short && n.saturating_mul(v).saturating_mul(2) > pack_above {
        let stride = super::packed::row_bytes(v);
        let mut bytes = vec![0u8; n * stride];
        match fill_packed(inst, &mut bytes, stride, expired) {
            Ok(()) => return Ok(DistTable::Packed { bytes, stride }),
            Err(PackedFill::Expired) => return Err(GuideError::TimedOut),
            // A path longer than 4 094 cells: searched again into `u16` slots.
            Err(PackedFill::TooFar) => {}
        }
    }
    let (table, complete) = if short {
        let mut d = vec![0u16; n * v];
        let ok = fill_rows(inst, &mut d, v, expired);
        (DistTable::Short(d), ok)
    } else {
        let mut d = vec![0u32; n * v];
        let ok = fill_rows(inst, &mut d, v, expired);
        (DistTable::Wide(d), ok)
    };
    if complete {
        Ok(table)
    } else {
        Err(GuideError::TimedOut)
    }
}

/// Bytes per (agent, vertex) of the distance table on a map of `vertices` open cells.
pub fn distance_bytes(vertices: usize) -> usize {
    if vertices < usize::from(u16::MAX) {
        2
    } else {
        4
    }
}

/// Largest memory the per-agent tables may take (bytes).
pub const MAX_GUIDE_BYTES: usize = 8 << 30;

/// Distance tables whose `u16` form would take more than this many bytes (768 MiB) are packed
/// in 12 bits a vertex ([`super::packed`]) where every distance fits: a quarter less memory
/// (10 000 agents on `Berlin_1_256`, 47 000 open cells: 940 → 705 MB) for a search measured
/// 0–7 % slower (den520d, 10 000 agents, 14 interleaved pairs, 2026-12-22; the same plans).
/// Below it, `u16` slots (den520d at 10 000 agents, 560 MB, stays there).
pub const PACK_ABOVE_BYTES: usize = 768 << 20;

/// Which guide the agents follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GuideKind {
    /// Harmonic potential, start at 1, goal at 0.
    Field,
    /// Harmonic potential with every cell weakly tied to a reservoir at 1, goal at 0.
    FieldAll,
    /// Equivalent cost (effective resistance) to the goal.
    Ceq,
    /// Breadth-first distance to the goal.
    Distance,
}

impl GuideKind {
    /// Every guide, in the order the experiments list them.
    pub const ALL: [GuideKind; 4] = [
        GuideKind::Field,
        GuideKind::FieldAll,
        GuideKind::Ceq,
        GuideKind::Distance,
    ];

    /// The name used on the command line and in records.
    pub fn name(self) -> &'static str {
        match self {
            GuideKind::Field => "field",
            GuideKind::FieldAll => "field-all",
            GuideKind::Ceq => "ceq",
            GuideKind::Distance => "distance",
        }
    }
}

/// How a harmonic guide (field, Ceq) resolves flat regions and ties; the distance guide
/// ignores it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Ties {
    /// Rank by `value + DISTANCE_WEIGHT · distance`: where the potential is flat to rounding
    /// the distance decides, elsewhere the potential. Greedy descent strictly decreases one
    /// function, so it never cycles.
    #[default]
    Additive,
    /// Values within [`FLAT_TOLERANCE`] × (the agent's largest value) of the current cell's
    /// count as equal, and then the distance decides.
    Snap,
    /// The raw values; exact ties at random.
    Raw,
}

impl Ties {
    /// Every mode.
    pub const ALL: [Ties; 3] = [Ties::Additive, Ties::Snap, Ties::Raw];

    /// The mode's name.
    pub fn name(self) -> &'static str {
        match self {
            Ties::Additive => "additive",
            Ties::Snap => "snap",
            Ties::Raw => "raw",
        }
    }
}

/// Why guides could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GuideError {
    /// The per-agent tables would not fit [`MAX_GUIDE_BYTES`].
    #[error(
        "{agents} agents × {vertices} cells need {bytes} bytes of guide tables, more than the {limit}-byte limit"
    )]
    TooLarge {
        /// Agents.
        agents: usize,
        /// Open cells.
        vertices: usize,
        /// Bytes needed.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// A field could not be computed.
    #[error("field computation failed: {0}")]
    Field(#[from] FieldError),
    /// The deadline passed while the guides were being computed.
    #[error("time limit reached while computing the guides")]
    TimedOut,
}

/// Every agent's guide over every vertex: breadth-first distances to the goal (always; they
/// also give the lower bounds and the search heuristic) and, for the field and Ceq guides, the
/// guide values. Memory `N·V·2` bytes on maps of fewer than 65 535 open cells (`u16`
/// distances; `N·V·1.5` where that would pass [`PACK_ABOVE_BYTES`] and every distance fits 12
/// bits, [`super::packed`]; `N·V·4` on larger maps), plus `N·V·8` for field and Ceq.
#[derive(Debug, Clone)]
pub struct Guides {
    kind: GuideKind,
    ties: Ties,
    vertices: usize,
    dist: DistTable,
    value: Vec<f64>,
    tolerance: Vec<f64>,
}

impl Guides {
    /// Builds `kind` guides for every agent of `inst`, flat regions resolved the default way
    /// ([`Ties::Additive`]). Agents run in parallel (rayon).
    ///
    /// # Complexity
    /// Distance: `O(N·V)`. Field: one factorization per component with agents, then one solve
    /// (`O(nnz)` of the factor) per agent. Ceq: the field's work plus one solve per vertex.
    ///
    /// # Errors
    /// [`GuideError::TooLarge`] above [`MAX_GUIDE_BYTES`]; a factorization failure.
    pub fn new(inst: &Instance, kind: GuideKind) -> Result<Guides, GuideError> {
        Guides::with_ties(inst, kind, Ties::default())
    }

    /// As [`new`](Self::new) with flat regions resolved by `ties`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_ties(inst: &Instance, kind: GuideKind, ties: Ties) -> Result<Guides, GuideError> {
        Guides::until(inst, kind, ties, None)
    }

    /// As [`with_ties`](Self::with_ties), giving up when `deadline` passes (checked inside
    /// every breadth-first search and between the harmonic solves).
    ///
    /// # Errors
    /// As [`new`](Self::new), and [`GuideError::TimedOut`].
    pub fn until(
        inst: &Instance,
        kind: GuideKind,
        ties: Ties,
        deadline: Option<std::time::Instant>,
    ) -> Result<Guides, GuideError> {
        Guides::build(inst, kind, ties, deadline, PACK_ABOVE_BYTES)
    }

    /// [`until`](Self::until) with the distance rows packed ([`super::packed`]) when their
    /// `u16` form would take more than `pack_above` bytes.
    fn build(
        inst: &Instance,
        kind: GuideKind,
        ties: Ties,
        deadline: Option<std::time::Instant>,
        pack_above: usize,
    ) -> Result<Guides, GuideError> {
        let expired = || deadline.is_some_and(|d| std::time::Instant::now() >= d);
        // Past the deadline already (building the instance of a huge map can take that
        // long): nothing is allocated.
        if expired() {
            return Err(GuideError::TimedOut);
        }
        let (n, v) = (inst.agents(), inst.vertex_count());
        let per_cell = distance_bytes(v) + if kind == GuideKind::Distance { 0 } else { 8 };
        let bytes = n.saturating_mul(v).saturating_mul(per_cell);
        if bytes > MAX_GUIDE_BYTES {
            return Err(GuideError::TooLarge {
                agents: n,
                vertices: v,
                bytes,
                limit: MAX_GUIDE_BYTES,
            });
        }
        let dist = distance_table(inst, pack_above, &expired)?;
        if expired() {
            return Err(GuideError::TimedOut);
        }
        let mut guides = Guides {
            kind,
            ties,
            vertices: v,
            dist,
            value: Vec::new(),
            tolerance: Vec::new(),
        };
        let mut value = match kind {
            GuideKind::Distance => Vec::new(),
            GuideKind::Field | GuideKind::FieldAll | GuideKind::Ceq => {
                harmonic_values(inst, kind, &guides)?
            }
        };
        let tolerance = (0..n)
            .map(|i| {
                let row = if value.is_empty() {
                    &[][..]
                } else {
                    &value[i * v..(i + 1) * v]
                };
                let max = row
                    .iter()
                    .filter(|x| x.is_finite())
                    .fold(0.0_f64, |m, &x| m.max(x.abs()));
                FLAT_TOLERANCE * max
            })
            .collect();
        if ties == Ties::Additive && v > 0 {
            for (i, row) in value.chunks_mut(v).enumerate() {
                let dist = guides.distances(i);
                for (k, x) in row.iter_mut().enumerate() {
                    let d = dist.get(k as u32);
                    if d != u32::MAX {
                        *x += DISTANCE_WEIGHT * f64::from(d);
                    }
                }
            }
        }
        guides.value = value;
        guides.tolerance = tolerance;
        Ok(guides)
    }

    /// Bytes the guide tables take (distances, values, tolerances).
    pub fn bytes(&self) -> usize {
        let dist = match &self.dist {
            DistTable::Packed { bytes, .. } => bytes.len(),
            DistTable::Short(d) => 2 * d.len(),
            DistTable::Wide(d) => 4 * d.len(),
        };
        dist + 8 * self.value.len() + 8 * self.tolerance.len()
    }

    /// The guide's kind.
    pub fn kind(&self) -> GuideKind {
        self.kind
    }

    /// How flat regions are resolved.
    pub fn ties(&self) -> Ties {
        self.ties
    }

    /// Breadth-first distance from `v` to agent `i`'s goal (`u32::MAX` if unreachable).
    #[inline]
    pub fn distance(&self, i: usize, v: u32) -> u32 {
        use crate::cells::BfsDistance;
        let k = i * self.vertices + v as usize;
        match &self.dist {
            DistTable::Packed { bytes, stride } => {
                super::packed::get_at(bytes, i * stride, v as usize)
            }
            DistTable::Short(d) => d[k].widen(),
            DistTable::Wide(d) => d[k],
        }
    }

    /// Asks the processor to bring the cache line of agent `i`'s guide at `v` (its distance,
    /// and its value for a harmonic guide) closer, without waiting for it: PIBT calls this a
    /// few agents ahead of the one it plans, so that the reads of `key` hit the cache (each
    /// agent's row lies in another page; at 10 000 agents the rows take about 1 GB). A no-op
    /// off x86-64. `O(1)`.
    #[inline]
    pub fn prefetch(&self, i: usize, v: u32) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
            let k = i * self.vertices + v as usize;
            let line = match &self.dist {
                DistTable::Packed { bytes, stride } => bytes
                    [i * stride + super::packed::byte_of(v as usize)..]
                    .as_ptr()
                    .cast::<i8>(),
                DistTable::Short(d) => d[k..].as_ptr().cast::<i8>(),
                DistTable::Wide(d) => d[k..].as_ptr().cast::<i8>(),
            };
            // SAFETY: a prefetch is a hint: it never faults, writes nothing and changes no
            // value the program reads; the address lies inside the table all the same.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(line) };
            if let Some(x) = self.value.get(k) {
                // SAFETY: as above.
                unsafe { _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(x).cast::<i8>()) };
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = (i, v);
    }

    /// Breadth-first distances of every vertex to agent `i`'s goal (`u32::MAX` if unreachable).
    #[inline]
    pub fn distances(&self, i: usize) -> DistRow<'_> {
        let r = i * self.vertices..(i + 1) * self.vertices;
        match &self.dist {
            DistTable::Packed { bytes, stride } => DistRow::Packed {
                bytes: &bytes[i * stride..(i + 1) * stride],
                len: self.vertices,
            },
            DistTable::Short(d) => DistRow::Short(&d[r]),
            DistTable::Wide(d) => DistRow::Wide(&d[r]),
        }
    }

    /// Agent `i`'s guide value at `v` (with [`Ties::Additive`], the distance term included;
    /// the distance itself for the distance guide).
    #[inline]
    pub fn value(&self, i: usize, v: u32) -> f64 {
        if self.value.is_empty() {
            f64::from(self.distance(i, v))
        } else {
            self.value[i * self.vertices + v as usize]
        }
    }

    /// The difference `value(a) − value(b)`; under [`Ties::Snap`] zero when within the
    /// agent's flat tolerance.
    #[inline]
    fn difference(&self, i: usize, a: u32, b: u32) -> f64 {
        if self.value.is_empty() {
            return 0.0;
        }
        let d = self.value(i, a) - self.value(i, b);
        if self.ties == Ties::Snap && d.abs() <= self.tolerance[i] {
            0.0
        } else {
            d
        }
    }

    /// The ranking key of cell `u` for agent `i` standing on `from`: the guide's difference
    /// `value(u) − value(from)` (the distance difference for the distance guide; snapped under
    /// [`Ties::Snap`]) and a secondary key (the distance under [`Ties::Snap`], else 0).
    /// Smaller is better.
    #[inline]
    pub fn key(&self, i: usize, from: u32, u: u32) -> (f64, u32) {
        if self.value.is_empty() {
            let d = f64::from(self.distance(i, u)) - f64::from(self.distance(i, from));
            return (d, 0);
        }
        let secondary = if self.ties == Ties::Snap {
            self.distance(i, u)
        } else {
            0
        };
        (self.difference(i, u, from), secondary)
    }

    /// Whether agent `i` strictly prefers `a` to `b` (the order of [`key`](Self::key)).
    #[inline]
    pub fn prefers(&self, i: usize, a: u32, b: u32) -> bool {
        let d = self.difference(i, a, b);
        if d != 0.0 {
            d < 0.0
        } else if self.value.is_empty() || self.ties == Ties::Snap {
            self.distance(i, a) < self.distance(i, b)
        } else {
            false
        }
    }

    /// Share of (agent, vertex, neighbour) pairs of the goal's component where the harmonic
    /// value (without the distance term) changes by at most [`FLAT_TOLERANCE`] × the agent's
    /// largest value: there rounding, not the field, orders the two cells, and the tie rule
    /// decides. 0 for the distance guide. `O(N·V)`.
    pub fn flat_share(&self, inst: &Instance) -> f64 {
        if self.value.is_empty() {
            return 0.0;
        }
        let n = inst.agents();
        let (flat, total) = (0..n)
            .into_par_iter()
            .map(|i| {
                let (mut flat, mut total) = (0u64, 0u64);
                let c = inst.component(inst.goals[i]);
                let raw = |v: u32| {
                    let x = self.value(i, v);
                    if self.ties == Ties::Additive {
                        x - DISTANCE_WEIGHT * f64::from(self.distance(i, v))
                    } else {
                        x
                    }
                };
                for v in 0..inst.vertex_count() as u32 {
                    if inst.component(v) != c {
                        continue;
                    }
                    for &u in inst.neighbors(v) {
                        if u > v {
                            total += 1;
                            flat += u64::from((raw(u) - raw(v)).abs() <= self.tolerance[i]);
                        }
                    }
                }
                (flat, total)
            })
            .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        if total == 0 {
            0.0
        } else {
            flat as f64 / total as f64
        }
    }
}

/// One connected component as a graph of its own: its grid (vertices in cell order), the
/// instance vertex of each grid vertex, and the factored Laplacian.
struct ComponentField {
    grid: Grid,
    instance_vertex: Vec<u32>,
    solver: PairSolver,
}

impl ComponentField {
    /// The component's grid; with `reservoir`, one more vertex (the last, so the one the
    /// solver grounds) tied to every cell by a conductance of `RESERVOIR_CONDUCTANCE / V`.
    fn new(inst: &Instance, component: u32, reservoir: bool) -> Result<ComponentField, FieldError> {
        let open = |cell: usize| {
            inst.vertex(cell)
                .is_some_and(|v| inst.component(v) == component)
        };
        let grid = Grid::new(inst.rows(), inst.cols(), open, |_, _| 1.0)
            .map_err(|e| FieldError::Factorization(e.to_string()))?;
        let instance_vertex = (0..grid.graph.vertex_count())
            .map(|k| inst.vertex(grid.cell(k)).expect("open cell"))
            .collect();
        let solver = if reservoir {
            let n = grid.graph.vertex_count();
            let cost = n as f64 / RESERVOIR_CONDUCTANCE;
            let edges = grid
                .graph
                .edges()
                .iter()
                .map(|e| (e.u, e.v, e.cost))
                .chain((0..n).map(|k| (k, n, cost)));
            let g = crate::graph::Graph::from_edges(n + 1, edges)
                .map_err(|e| FieldError::Factorization(e.to_string()))?;
            PairSolver::new(&g)?
        } else {
            PairSolver::new(&grid.graph)?
        };
        Ok(ComponentField {
            grid,
            instance_vertex,
            solver,
        })
    }

    fn local(&self, inst: &Instance, v: u32) -> usize {
        self.grid.vertex(inst.cell(v)).expect("vertex in component")
    }

    /// Local potentials of the field with `source` at 1 and `sink` at 0.
    fn potentials(&self, source: usize, sink: usize) -> Result<(Vec<f64>, f64), FieldError> {
        let f = self.solver.field(source, sink)?;
        Ok((f.field.potentials, f.equivalent_cost))
    }
}

/// Field or Ceq values for every agent (agent-major, `N·V`; `+∞` outside the goal's component).
fn harmonic_values(
    inst: &Instance,
    kind: GuideKind,
    guides: &Guides,
) -> Result<Vec<f64>, FieldError> {
    let (n, nv) = (inst.agents(), inst.vertex_count());
    let mut by_component: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        let c = inst.component(inst.goals[i]) as usize;
        if by_component.len() <= c {
            by_component.resize(c + 1, Vec::new());
        }
        by_component[c].push(i);
    }
    let mut value = vec![f64::INFINITY; n * nv];
    for (c, agents) in by_component.iter().enumerate() {
        if agents.is_empty() {
            continue;
        }
        let comp = ComponentField::new(inst, c as u32, kind == GuideKind::FieldAll)?;
        let size = comp.instance_vertex.len();
        // Ceq: resistance from every vertex to the reference vertex 0 of the component.
        let to_reference: Vec<f64> = if kind == GuideKind::Ceq && size > 1 {
            (0..size)
                .into_par_iter()
                .map(|k| {
                    if k == 0 {
                        Ok(0.0)
                    } else {
                        comp.solver.equivalent_cost(k, 0)
                    }
                })
                .collect::<Result<_, _>>()?
        } else {
            vec![0.0; size]
        };
        let rows: Vec<(usize, Vec<f64>)> = agents
            .par_iter()
            .map(|&i| {
                let row = agent_values(inst, &comp, kind, i, guides.distances(i), &to_reference)?;
                Ok((i, row))
            })
            .collect::<Result<_, FieldError>>()?;
        for (i, row) in rows {
            for (k, x) in row.into_iter().enumerate() {
                value[i * nv + comp.instance_vertex[k] as usize] = x;
            }
        }
    }
    Ok(value)
}

/// One agent's field or Ceq values on its component's local vertices.
fn agent_values(
    inst: &Instance,
    comp: &ComponentField,
    kind: GuideKind,
    agent: usize,
    dist: DistRow<'_>,
    to_reference: &[f64],
) -> Result<Vec<f64>, FieldError> {
    let size = comp.instance_vertex.len();
    if size == 1 {
        return Ok(vec![0.0]);
    }
    let goal = comp.local(inst, inst.goals[agent]);
    match kind {
        GuideKind::Field => {
            let start = inst.starts[agent];
            let source = if start != inst.goals[agent]
                && inst.component(start) == inst.component(inst.goals[agent])
            {
                comp.local(inst, start)
            } else {
                // The farthest vertex of the component from the goal (lowest index on ties).
                comp.instance_vertex
                    .iter()
                    .enumerate()
                    .max_by_key(|&(k, &v)| (dist.get(v), std::cmp::Reverse(k)))
                    .map(|(k, _)| k)
                    .expect("non-empty component")
            };
            Ok(comp.potentials(source, goal)?.0)
        }
        GuideKind::FieldAll => {
            let mut v = comp.potentials(size, goal)?.0;
            v.truncate(size);
            Ok(v)
        }
        GuideKind::Ceq => {
            if goal == 0 {
                return Ok(to_reference.to_vec());
            }
            let (v, r) = comp.potentials(0, goal)?;
            let dt = to_reference[goal];
            let mut out: Vec<f64> = (0..size)
                .map(|k| (to_reference[k] - dt + 2.0 * v[k] * r).max(0.0))
                .collect();
            out[goal] = 0.0;
            Ok(out)
        }
        GuideKind::Distance => unreachable!("distance guides store no values"),
    }
    .map(|mut row: Vec<f64>| {
        debug_assert_eq!(row.len(), size);
        row.shrink_to_fit();
        row
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::movingai::{Agents, read_map};
    use proptest::prelude::*;

    fn map_text(rows: usize, cols: usize, open: &[bool]) -> String {
        let mut text = format!("type octile\nheight {rows}\nwidth {cols}\nmap\n");
        for r in 0..rows {
            for c in 0..cols {
                text.push(if open[r * cols + c] { '.' } else { '@' });
            }
            text.push('\n');
        }
        text
    }

    proptest! {
        #[test]
        fn packed_rows_hold_the_same_distances_as_u16_rows(
            rows in 1usize..9, cols in 1usize..9,
            open in proptest::collection::vec(proptest::bool::weighted(0.75), 64),
            picks in proptest::collection::vec(0usize..64, 1..6),
        ) {
            let open = &open[..rows * cols];
            let cells: Vec<usize> = (0..rows * cols).filter(|&c| open[c]).collect();
            prop_assume!(!cells.is_empty());
            let map = read_map(&map_text(rows, cols, open), "m").unwrap();
            // Agents on distinct open cells (goals anywhere open: unreachable cells too).
            let mut goals: Vec<usize> = picks.iter().map(|&k| cells[k % cells.len()]).collect();
            goals.sort_unstable();
            goals.dedup();
            let agents = Agents { starts: goals.clone(), goals };
            let inst = Instance::new(&map, &agents);
            let packed = Guides::build(&inst, GuideKind::Distance, Ties::Additive, None, 0).unwrap();
            let short =
                Guides::build(&inst, GuideKind::Distance, Ties::Additive, None, usize::MAX).unwrap();
            let is_packed = matches!(packed.dist, DistTable::Packed { .. });
            prop_assert!(is_packed);
            prop_assert!(matches!(short.dist, DistTable::Short(_)));
            for i in 0..inst.agents() {
                for v in 0..inst.vertex_count() as u32 {
                    prop_assert_eq!(packed.distance(i, v), short.distance(i, v));
                    prop_assert_eq!(packed.distances(i).get(v), short.distance(i, v));
                }
            }
        }
    }

    #[test]
    fn distances_beyond_twelve_bits_stay_in_u16_slots() {
        // A corridor of 5 000 cells: the far end is 4 999 steps from the goal.
        let open = vec![true; 5000];
        let map = read_map(&map_text(1, 5000, &open), "m").unwrap();
        let agents = Agents {
            starts: vec![4999],
            goals: vec![0],
        };
        let inst = Instance::new(&map, &agents);
        let g = Guides::build(&inst, GuideKind::Distance, Ties::Additive, None, 0).unwrap();
        assert!(matches!(g.dist, DistTable::Short(_)));
        assert_eq!(g.distance(0, inst.vertex(4999).unwrap()), 4999);
    }

    fn corridor_with_pocket() -> (crate::puzzle::Board, Agents) {
        // Row 0: a corridor; row 1: a pocket below column 2.
        let map = read_map("type octile\nheight 2\nwidth 5\nmap\n.....\n@@.@@\n", "m").unwrap();
        let agents = Agents {
            starts: vec![0],
            goals: vec![4],
        };
        (map, agents)
    }

    #[test]
    fn field_is_harmonic_and_flat_in_the_pocket() {
        let (map, agents) = corridor_with_pocket();
        let inst = Instance::new(&map, &agents);
        let raw = Guides::with_ties(&inst, GuideKind::Field, Ties::Raw).unwrap();
        let v = |cell| raw.value(0, inst.vertex(cell).unwrap());
        assert_eq!(v(0), 1.0);
        assert_eq!(v(4), 0.0);
        assert!((v(2) - 0.5).abs() < 1e-12);
        // The pocket cell 7 carries no flow: the same potential as its entrance 2.
        assert!((v(7) - v(2)).abs() < 1e-12);
        assert!(raw.flat_share(&inst) > 0.0);
        // Both tie rules send an agent in the pocket back out (shorter distance).
        let (pocket, entrance) = (inst.vertex(7).unwrap(), inst.vertex(2).unwrap());
        for ties in [Ties::Additive, Ties::Snap] {
            let g = Guides::with_ties(&inst, GuideKind::Field, ties).unwrap();
            assert!(g.prefers(0, entrance, pocket), "{ties:?}");
            assert!(!g.prefers(0, pocket, entrance), "{ties:?}");
            assert_eq!(g.flat_share(&inst), raw.flat_share(&inst));
        }
    }

    #[test]
    fn ceq_matches_pairwise_effective_resistance() {
        let map = read_map("type octile\nheight 3\nwidth 3\nmap\n...\n.@.\n...\n", "m").unwrap();
        let agents = Agents {
            starts: vec![0],
            goals: vec![8],
        };
        let inst = Instance::new(&map, &agents);
        let g = Guides::with_ties(&inst, GuideKind::Ceq, Ties::Raw).unwrap();
        let grid = Grid::new(3, 3, |c| c != 4, |_, _| 1.0).unwrap();
        let solver = PairSolver::new(&grid.graph).unwrap();
        for cell in [0, 1, 2, 3, 5, 6, 7] {
            let want = solver
                .equivalent_cost(grid.vertex(cell).unwrap(), grid.vertex(8).unwrap())
                .unwrap();
            let got = g.value(0, inst.vertex(cell).unwrap());
            assert!((want - got).abs() < 1e-12, "cell {cell}: {got} vs {want}");
        }
        assert_eq!(g.value(0, inst.goals[0]), 0.0);
    }

    #[test]
    fn distance_guide_ranks_by_distance() {
        let (map, agents) = corridor_with_pocket();
        let inst = Instance::new(&map, &agents);
        let g = Guides::new(&inst, GuideKind::Distance).unwrap();
        let (a, b) = (inst.vertex(3).unwrap(), inst.vertex(2).unwrap());
        assert!(g.prefers(0, a, b));
        assert_eq!(g.flat_share(&inst), 0.0);
        assert_eq!(g.distance(0, inst.starts[0]), 4);
    }
}
