//! `sbp graph ...`: fields and planners on graph files.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Subcommand, ValueEnum};
use serde_json::{Map, Value, json};

use super::{EXIT_OK, Format};
use sbp::field;
use sbp::graph::{LabeledGraph, read_graph_file};
use sbp::plan::astar::{AStarBound, AStarError, astar};
use sbp::plan::mstar::{MStarError, Realization, mstar};
use sbp::plan::study::{BoundSummary, Family, StudyOptions, study};
use sbp::plan::{Route, shortest_path};
use sbp::text::source_name;

#[derive(Debug, Subcommand)]
pub enum GraphCommand {
    /// Potentials, flows and equivalent cost of the field with SOURCE at 1 and TARGET at 0.
    Field {
        /// Graph file: edge list `u v cost` or DIMACS `.gr` (or give a grid with --grid).
        #[arg(required_unless_present = "grid", conflicts_with = "grid")]
        graph: Option<PathBuf>,
        /// A four-neighbour grid with unit costs instead of a graph file: `RxC` (open), a
        /// MovingAI `.map` file or a puzzle file (its walls). Vertices are the open cells
        /// connected to the source, named `row,col` (0-based), e.g. `--source 0,0`.
        #[arg(long, value_name = "RxC|FILE")]
        grid: Option<String>,
        /// Vertex held at potential 1.
        #[arg(long, allow_hyphen_values = true)]
        source: String,
        /// Vertex held at potential 0.
        #[arg(long, allow_hyphen_values = true)]
        target: String,
        /// Solver.
        #[arg(long, value_enum, default_value_t = MethodArg::Cholesky)]
        method: MethodArg,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// With --grid: draw the field as SVG — cells shaded by potential, positive flows as
        /// arrows (width by flow), source and target marked, walls as walls.
        #[arg(long, value_name = "FILE.svg")]
        svg: Option<PathBuf>,
        /// With --grid: the same picture as a PNG (rendered at 2 pixels per unit with the
        /// embedded font).
        #[arg(long, value_name = "FILE.png")]
        png: Option<PathBuf>,
        /// Stop after this many seconds (exit 1, nothing printed but the reason).
        #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
        time_limit: Option<std::time::Duration>,
    },
    /// M*: the cheapest path through the harmonic flow tree (paper §4). Optimal on many graphs,
    /// not on all (Prop. 6 is false; see puzzles/graphs/prop6-counterexample.txt).
    Mstar {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
        /// Start vertex.
        #[arg(long, allow_hyphen_values = true)]
        source: String,
        /// Goal vertex.
        #[arg(long, allow_hyphen_values = true)]
        target: String,
        /// How the path is extracted from the flow.
        #[arg(long, value_enum, default_value_t = RealizationArg::Dag)]
        realization: RealizationArg,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Stop after this many seconds (exit 1, nothing printed but the reason).
        #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
        time_limit: Option<std::time::Duration>,
    },
    /// A* with the equivalent cost as the lower bound (paper §5).
    Astar {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
        /// Start vertex.
        #[arg(long, allow_hyphen_values = true)]
        source: String,
        /// Goal vertex.
        #[arg(long, allow_hyphen_values = true)]
        target: String,
        /// Lower bound on the cost to the target.
        #[arg(long, value_enum, default_value_t = BoundArg::Ceq)]
        bound: BoundArg,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Stop after this many seconds (exit 1, nothing printed but the reason).
        #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
        time_limit: Option<std::time::Duration>,
    },
    /// Dijkstra's least-cost path, the reference.
    Shortest {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
        /// Start vertex.
        #[arg(long, allow_hyphen_values = true)]
        source: String,
        /// Goal vertex.
        #[arg(long, allow_hyphen_values = true)]
        target: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Stop after this many seconds (exit 1, nothing printed but the reason).
        #[arg(long, allow_negative_numbers = true, value_parser = super::parse_time_limit)]
        time_limit: Option<std::time::Duration>,
    },
    /// On random graphs: how often M* is optimal, its mean excess cost, and A* node expansions
    /// per bound against Dijkstra's order (parallel).
    Study {
        /// Random graph family.
        #[arg(long, value_enum, default_value_t = FamilyArg::Random)]
        family: FamilyArg,
        /// About this many vertices per graph (at most 10^6).
        #[arg(long, default_value_t = 100, value_parser = super::at_most::<1_000_000>)]
        nodes: usize,
        /// Number of graphs (one random source/target pair each; at most 10^6).
        #[arg(long, default_value_t = 100, value_parser = super::at_most::<1_000_000>)]
        count: usize,
        /// Master seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Run A* with the ceq-pruned bound (one factorization per generated path) only on
        /// graphs with at most this many vertices.
        #[arg(long, default_value_t = 2000)]
        pruned_limit: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum RealizationArg {
    /// Dynamic programming over the downhill flow DAG.
    Dag,
    /// Explicit harmonic flow tree with branch removal (small graphs only).
    Tree,
    /// The paper's PFI/NFI successive relaxation (§4.2).
    Relax,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum BoundArg {
    /// Ceq(x, T) on the whole graph.
    Ceq,
    /// Ceq(x, T) on the graph with the path's earlier vertices removed (eq. 21).
    CeqPruned,
    /// No bound (Dijkstra's order).
    Zero,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum FamilyArg {
    /// Square grids with random costs.
    Grid,
    /// Random trees plus random chords.
    Random,
    /// Random geometric graphs.
    Geometric,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Sparse Cholesky factorization (faer).
    Cholesky,
    /// The paper's Gauss–Seidel update (18).
    GaussSeidel,
}

pub fn run(cmd: GraphCommand) -> anyhow::Result<u8> {
    match cmd {
        GraphCommand::Field {
            graph,
            grid,
            source,
            target,
            method,
            format,
            svg,
            png,
            time_limit,
        } => {
            let pictures = super::pictures::Pictures::of(svg.as_ref(), png.as_ref());
            pictures.check()?;
            let input = field_input(graph, grid.as_deref(), &source, &target, pictures)?;
            super::with_time_limit(time_limit, "graph field", move || {
                let pictures = super::pictures::Pictures::of(svg.as_ref(), png.as_ref());
                let request = FieldRequest {
                    source: &source,
                    target: &target,
                    method,
                    format,
                    pictures,
                    time_limit,
                };
                field_command(&input, &request)
            })
        }
        GraphCommand::Mstar {
            graph,
            source,
            target,
            realization,
            format,
            time_limit,
        } => super::with_time_limit(time_limit, "M*", move || {
            mstar_command(&graph, &source, &target, realization, format)
        }),
        GraphCommand::Astar {
            graph,
            source,
            target,
            bound,
            format,
            time_limit,
        } => super::with_time_limit(time_limit, "A*", move || {
            astar_command(&graph, &source, &target, bound, format)
        }),
        GraphCommand::Shortest {
            graph,
            source,
            target,
            format,
            time_limit,
        } => super::with_time_limit(time_limit, "Dijkstra", move || {
            shortest_command(&graph, &source, &target, format)
        }),
        GraphCommand::Study {
            family,
            nodes,
            count,
            seed,
            pruned_limit,
            format,
        } => {
            let options = StudyOptions {
                family: family.into(),
                nodes,
                count,
                seed,
                pruned_limit,
            };
            study_command(&options, format)
        }
    }
}

impl From<FamilyArg> for Family {
    fn from(family: FamilyArg) -> Family {
        match family {
            FamilyArg::Grid => Family::Grid,
            FamilyArg::Random => Family::Random,
            FamilyArg::Geometric => Family::Geometric,
        }
    }
}

/// The graph `sbp graph field` works on: the grid of `--grid` (required with `--svg` and
/// `--png`), else
/// the graph file.
fn field_input(
    graph: Option<PathBuf>,
    grid: Option<&str>,
    source: &str,
    target: &str,
    pictures: super::pictures::Pictures<'_>,
) -> anyhow::Result<FieldInput> {
    let flag = match (pictures.svg, pictures.png) {
        (Some(_), _) => Some("--svg"),
        (None, Some(_)) => Some("--png"),
        (None, None) => None,
    };
    if let (Some(flag), None) = (flag, grid) {
        bail!(
            "{flag} draws fields on grids: give the grid with --grid (RxC, a .map file or a puzzle file)"
        );
    }
    Ok(match (graph, grid) {
        (_, Some(spec)) => {
            FieldInput::Grid(Box::new(super::pictures::load_grid(spec, source, target)?))
        }
        (Some(path), None) => FieldInput::File(path),
        (None, None) => bail!("give a graph file or --grid"),
    })
}

/// Reads a graph file with its errors reported as they are (`file:line:column: reason`).
pub fn load(path: &Path) -> anyhow::Result<LabeledGraph> {
    Ok(read_graph_file(path)?)
}

/// The vertex called `label`, or an error naming the graph.
pub fn vertex(g: &LabeledGraph, label: &str, role: &str, path: &Path) -> anyhow::Result<usize> {
    match g.vertex(label) {
        Some(v) => Ok(v),
        None => bail!(
            "{}: unknown {role} vertex `{label}` (the graph has {} vertices)",
            source_name(path),
            g.graph.vertex_count()
        ),
    }
}

/// The graph of `sbp graph field`: a graph file, or a grid (which can also be drawn).
enum FieldInput {
    File(PathBuf),
    Grid(Box<super::pictures::GridGraph>),
}

/// What `sbp graph field` is asked besides its graph.
struct FieldRequest<'a> {
    source: &'a str,
    target: &'a str,
    method: MethodArg,
    format: Format,
    pictures: super::pictures::Pictures<'a>,
    time_limit: Option<std::time::Duration>,
}

fn field_command(input: &FieldInput, request: &FieldRequest) -> anyhow::Result<u8> {
    let &FieldRequest {
        source,
        target,
        method,
        format,
        pictures,
        time_limit,
    } = request;
    let (loaded, grid_name);
    let (g, path): (&LabeledGraph, &Path) = match input {
        FieldInput::File(path) => {
            loaded = load(path)?;
            (&loaded, path)
        }
        FieldInput::Grid(grid) => {
            grid_name = PathBuf::from(&grid.name);
            (&grid.labeled, &grid_name)
        }
    };
    let (s, t) = endpoints(g, source, target, path)?;
    let solved = match method {
        MethodArg::Cholesky => {
            field::PairSolver::new(&g.graph).and_then(|solver| solver.flow_field(s, t))
        }
        MethodArg::GaussSeidel => {
            let options = field::GaussSeidel {
                deadline: time_limit.map(|d| std::time::Instant::now() + d),
                ..field::GaussSeidel::default()
            };
            field::gauss_seidel_pair(&g.graph, s, t, options)
        }
    };
    let f = solved
        .and_then(|f| f.check(&g.graph).map(|()| f))
        .map_err(|e| anyhow::anyhow!(describe_field_error(g, &e)))
        .with_context(|| format!("{}: cannot solve the field", source_name(path)))?;
    let ceq = f.pair.equivalent_cost;
    // Rayleigh: the equivalent cost never exceeds the cost of a path.
    let shortest = shortest_path(&g.graph, s, t).map_or(f64::INFINITY, |r| r.cost);
    if ceq.is_nan() || ceq > shortest * (1.0 + 1e-9) {
        bail!(
            "{}: internal check failed: equivalent cost {ceq:e} exceeds the shortest path {shortest:e}",
            source_name(path)
        );
    }
    let drawn = pictures.svg.is_some() || pictures.png.is_some();
    if let (true, FieldInput::Grid(grid)) = (drawn, input) {
        let title = format!(
            "{}: field with source {source} at 1, target {target} at 0 (Ceq {ceq:.3})",
            grid.name
        );
        super::pictures::write_grid_field(pictures, grid, &f.pair.field.potentials, s, t, title)?;
    }
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match format {
        Format::Json => write_field_json(&mut out, g, &f)?,
        Format::Text => write_field_text(&mut out, g, &f, path, source, target)?,
    }
    out.flush()?;
    Ok(EXIT_OK)
}

/// Each edge once, oriented so that its flow is non-negative: `(from, to, flow)`.
fn oriented_flows(
    g: &LabeledGraph,
    f: &field::FlowField,
) -> impl Iterator<Item = (usize, usize, f64)> {
    g.graph.edges().iter().zip(&f.flows).map(|(e, &x)| {
        if x >= 0.0 {
            (e.u, e.v, x)
        } else {
            (e.v, e.u, -x)
        }
    })
}

/// Streams the field as JSON, `{"potentials": {label: value}, "flows": [{from, to, flow}],
/// "equivalent_cost": x}`, one entry a line, in `O(1)` memory beyond the field.
fn write_field_json(
    out: &mut impl Write,
    g: &LabeledGraph,
    f: &field::FlowField,
) -> anyhow::Result<()> {
    let label = |v: usize| serde_json::to_string(g.label(v));
    writeln!(out, "{{\n  \"potentials\": {{")?;
    let n = g.graph.vertex_count();
    for v in 0..n {
        let sep = if v + 1 < n { "," } else { "" };
        let x = serde_json::to_string(&f.pair.field.potentials[v])?;
        writeln!(out, "    {}: {x}{sep}", label(v)?)?;
    }
    writeln!(out, "  }},\n  \"flows\": [")?;
    let m = g.graph.edge_count();
    for (k, (a, b, x)) in oriented_flows(g, f).enumerate() {
        let sep = if k + 1 < m { "," } else { "" };
        writeln!(
            out,
            "    {{\"from\": {}, \"to\": {}, \"flow\": {}}}{sep}",
            label(a)?,
            label(b)?,
            serde_json::to_string(&x)?
        )?;
    }
    let ceq = serde_json::to_string(&f.pair.equivalent_cost)?;
    writeln!(out, "  ],\n  \"equivalent_cost\": {ceq}\n}}")?;
    Ok(())
}

fn write_field_text(
    out: &mut impl Write,
    g: &LabeledGraph,
    f: &field::FlowField,
    path: &Path,
    source: &str,
    target: &str,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "field on {}: {} vertices, {} edges; source {source} at 1, target {target} at 0",
        source_name(path),
        g.graph.vertex_count(),
        g.graph.edge_count()
    )?;
    let width = g
        .labels()
        .iter()
        .map(std::string::String::len)
        .max()
        .unwrap_or(1)
        .max(6);
    writeln!(out, "\n{:<width$}  potential", "vertex")?;
    for v in 0..g.graph.vertex_count() {
        writeln!(
            out,
            "{:<width$}  {:.6}",
            g.label(v),
            f.pair.field.potentials[v]
        )?;
    }
    writeln!(out, "\n{:<width$}  {:<width$}  flow", "from", "to")?;
    for (a, b, x) in oriented_flows(g, f) {
        writeln!(
            out,
            "{:<width$}  {:<width$}  {}",
            g.label(a),
            g.label(b),
            fmt_num(x)
        )?;
    }
    let ceq = f.pair.equivalent_cost;
    writeln!(
        out,
        "\nequivalent cost {} (total flow {})",
        fmt_num(ceq),
        fmt_num(1.0 / ceq)
    )?;
    Ok(())
}

/// Six decimals, or six significant digits in scientific notation for numbers that six
/// decimals would show as 0 or as a long run of digits.
fn fmt_num(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e12).contains(&x.abs()) {
        format!("{x:.6e}")
    } else {
        format!("{x:.6}")
    }
}

/// The source and target vertices: both known, distinct and connected.
pub fn endpoints(
    g: &LabeledGraph,
    source: &str,
    target: &str,
    path: &Path,
) -> anyhow::Result<(usize, usize)> {
    let s = vertex(g, source, "source", path)?;
    let t = vertex(g, target, "target", path)?;
    if s == t {
        bail!("source and target are the same vertex `{source}`");
    }
    let (comp, _) = g.graph.components();
    if comp[s] != comp[t] {
        bail!(
            "{}: source `{source}` and target `{target}` are not connected, so no flow can pass",
            source_name(path)
        );
    }
    Ok((s, t))
}

/// Prints a route as `{"path": [labels], "cost": x}` (plus `"expanded"` when given) or as text.
fn print_route(
    g: &LabeledGraph,
    title: &str,
    route: &Route,
    expanded: Option<usize>,
    format: Format,
) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    let labels: Vec<&str> = route.path.iter().map(|&v| g.label(v)).collect();
    match format {
        Format::Json => {
            let mut doc = json!({"path": labels, "cost": route.cost});
            if let Some(e) = expanded {
                doc["expanded"] = json!(e);
            }
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => {
            writeln!(out, "{title}")?;
            writeln!(out, "path {}", labels.join(" → "))?;
            writeln!(out, "cost {}", route.cost)?;
            if let Some(e) = expanded {
                writeln!(out, "expanded {e}")?;
            }
        }
    }
    Ok(())
}

fn mstar_command(
    path: &Path,
    source: &str,
    target: &str,
    realization: RealizationArg,
    format: Format,
) -> anyhow::Result<u8> {
    let g = load(path)?;
    let (s, t) = endpoints(&g, source, target, path)?;
    let (realization, name) = match realization {
        RealizationArg::Dag => (Realization::Dag, "dag"),
        RealizationArg::Tree => (Realization::Tree, "tree"),
        RealizationArg::Relax => (Realization::Relax, "relax"),
    };
    let route = mstar(&g.graph, s, t, realization)
        .map_err(|e| match e {
            MStarError::Field(f) => anyhow::anyhow!(describe_field_error(&g, &f)),
            other => anyhow::anyhow!(other),
        })
        .with_context(|| format!("{}: M* failed", source_name(path)))?;
    let title = format!(
        "M* ({name}) from {source} to {target} on {}",
        source_name(path)
    );
    print_route(&g, &title, &route, None, format)?;
    Ok(EXIT_OK)
}

fn astar_command(
    path: &Path,
    source: &str,
    target: &str,
    bound: BoundArg,
    format: Format,
) -> anyhow::Result<u8> {
    let g = load(path)?;
    let (s, t) = endpoints(&g, source, target, path)?;
    let (bound, name) = match bound {
        BoundArg::Ceq => (AStarBound::Ceq, "ceq"),
        BoundArg::CeqPruned => (AStarBound::CeqPruned, "ceq-pruned"),
        BoundArg::Zero => (AStarBound::Zero, "zero"),
    };
    let r = astar(&g.graph, s, t, bound)
        .map_err(|e| match e {
            AStarError::Field(f) => anyhow::anyhow!(describe_field_error(&g, &f)),
            other => anyhow::anyhow!(other),
        })
        .with_context(|| format!("{}: A* failed", source_name(path)))?;
    let title = format!(
        "A* (bound {name}) from {source} to {target} on {}",
        source_name(path)
    );
    print_route(&g, &title, &r.route, Some(r.expanded), format)?;
    Ok(EXIT_OK)
}

fn shortest_command(path: &Path, source: &str, target: &str, format: Format) -> anyhow::Result<u8> {
    let g = load(path)?;
    let (s, t) = endpoints(&g, source, target, path)?;
    let Some(route) = shortest_path(&g.graph, s, t) else {
        bail!(
            "{}: no path from `{source}` to `{target}`",
            source_name(path)
        );
    };
    let title = format!(
        "Dijkstra from {source} to {target} on {}",
        source_name(path)
    );
    print_route(&g, &title, &route, None, format)?;
    Ok(EXIT_OK)
}

fn study_command(options: &StudyOptions, format: Format) -> anyhow::Result<u8> {
    let report = study(options)?;
    let n = report.instances.len();
    let optimal = report.mstar_optimal();
    let (same_path, same_cost) = report.dag_relax_agreement();
    let mean_vertices =
        report.instances.iter().map(|i| i.vertices).sum::<usize>() as f64 / n as f64;
    let mean_edges = report.instances.iter().map(|i| i.edges).sum::<usize>() as f64 / n as f64;
    let names = ["zero", "ceq", "ceq-pruned"];
    let bounds: Vec<_> = (0..3).map(|k| report.bound_summary(k)).collect();
    let mut out = std::io::stdout().lock();
    match format {
        Format::Json => {
            let astar = astar_json(&names, &bounds);
            let doc = json!({
                "family": options.family.name(),
                "nodes": options.nodes,
                "count": n,
                "seed": options.seed,
                "mean_vertices": mean_vertices,
                "mean_edges": mean_edges,
                "mstar": {
                    "optimal": optimal,
                    "optimal_rate": optimal as f64 / n as f64,
                    "mean_excess": report.mean_excess(),
                    "mean_excess_when_suboptimal": report.mean_excess_when_suboptimal(),
                    "max_excess": report.max_excess(),
                    "dag_relax_same_path": same_path,
                    "dag_relax_same_cost": same_cost,
                },
                "astar": astar,
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => {
            writeln!(
                out,
                "study: {n} {} graphs, ~{} nodes (mean {mean_vertices:.0} vertices, {mean_edges:.0} edges), seed {}",
                options.family.name(),
                options.nodes,
                options.seed
            )?;
            writeln!(
                out,
                "M* optimal on {optimal} / {n} ({:.1}%); mean excess cost {:.3}% (max {:.3}%{})",
                100.0 * optimal as f64 / n as f64,
                100.0 * report.mean_excess(),
                100.0 * report.max_excess(),
                match report.mean_excess_when_suboptimal() {
                    Some(x) => format!(", {:.3}% when suboptimal", 100.0 * x),
                    None => String::new(),
                }
            )?;
            writeln!(
                out,
                "M* dag vs relax: same path on {same_path} / {n}, same cost on {same_cost} / {n}"
            )?;
            writeln!(out, "A* expansions (mean per graph, and against zero):")?;
            for (name, b) in names.iter().zip(&bounds) {
                if b.runs == 0 {
                    writeln!(out, "  {name:<11} not run (graphs above --pruned-limit)")?;
                } else {
                    writeln!(
                        out,
                        "  {name:<11} {:>10.1}  ×{:.3}  optimal on {} / {}",
                        b.mean_expanded, b.ratio_to_zero, b.optimal, b.runs
                    )?;
                }
            }
        }
    }
    Ok(EXIT_OK)
}

/// The `astar` object of `sbp graph study --format json`: one summary per bound, `null` for a
/// bound that was not run.
fn astar_json(names: &[&str], bounds: &[BoundSummary]) -> Map<String, Value> {
    let mut astar = Map::new();
    for (name, b) in names.iter().zip(bounds) {
        let v = if b.runs == 0 {
            Value::Null
        } else {
            json!({
                "runs": b.runs,
                "optimal": b.optimal,
                "mean_expanded": b.mean_expanded,
                "ratio_to_zero": b.ratio_to_zero,
            })
        };
        astar.insert((*name).to_string(), v);
    }
    astar
}

/// A field error with vertex numbers replaced by labels.
pub fn describe_field_error(g: &LabeledGraph, e: &field::FieldError) -> String {
    match e {
        field::FieldError::FloatingComponent { vertex } => format!(
            "vertex `{}` lies in a connected component with neither source nor target, so its potential is undetermined",
            g.label(*vertex)
        ),
        field::FieldError::NotConnected(s, t) => {
            format!("`{}` and `{}` are not connected", g.label(*s), g.label(*t))
        }
        field::FieldError::CostRange { cheap, dear, ratio } => format!(
            "edge `{}`–`{}` costs {:e} but edge `{}`–`{}` costs {:e}, a ratio of {ratio:.1e}: fields are solved in f64 for cost ratios up to {:.0e} (once edges of negligible cost are merged), so this graph's field cannot be resolved",
            g.label(cheap.0),
            g.label(cheap.1),
            cheap.2,
            g.label(dear.0),
            g.label(dear.1),
            dear.2,
            field::MAX_COST_RATIO
        ),
        field::FieldError::NegligibleEdge { edge } => format!(
            "edge `{}`–`{}` costs {:e}, negligible next to the other costs: its endpoints get the same potential in f64, so descending the field is undefined on this graph (A* and Dijkstra handle it)",
            g.label(edge.0),
            g.label(edge.1),
            edge.2
        ),
        other => other.to_string(),
    }
}
