//! `sbp graph ...`: fields and planners on graph files.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Subcommand, ValueEnum};
use serde_json::{Map, Value, json};

use super::{EXIT_OK, Format};
use sbp::field::{self, Method};
use sbp::graph::{LabeledGraph, read_graph_file};
use sbp::plan::astar::{AStarError, Bound, astar};
use sbp::plan::mstar::{MStarError, Realization, mstar};
use sbp::plan::study::{Family, StudyOptions, study};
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
        #[arg(long)]
        source: String,
        /// Vertex held at potential 0.
        #[arg(long)]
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
    },
    /// M*: the cheapest path through the harmonic flow tree (paper §4). Optimal on many graphs,
    /// not on all (Prop. 6 is false; see puzzles/graphs/prop6-counterexample.txt).
    Mstar {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
        /// Start vertex.
        #[arg(long)]
        source: String,
        /// Goal vertex.
        #[arg(long)]
        target: String,
        /// How the path is extracted from the flow.
        #[arg(long, value_enum, default_value_t = RealizationArg::Dag)]
        realization: RealizationArg,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// A* with the equivalent cost as the lower bound (paper §5).
    Astar {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
        /// Start vertex.
        #[arg(long)]
        source: String,
        /// Goal vertex.
        #[arg(long)]
        target: String,
        /// Lower bound on the cost to the target.
        #[arg(long, value_enum, default_value_t = BoundArg::Ceq)]
        bound: BoundArg,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Dijkstra's least-cost path, the reference.
    Shortest {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
        /// Start vertex.
        #[arg(long)]
        source: String,
        /// Goal vertex.
        #[arg(long)]
        target: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// On random graphs: how often M* is optimal, its mean excess cost, and A* node expansions
    /// per bound against Dijkstra's order (parallel).
    Study {
        /// Random graph family.
        #[arg(long, value_enum, default_value_t = FamilyArg::Random)]
        family: FamilyArg,
        /// About this many vertices per graph.
        #[arg(long, default_value_t = 100)]
        nodes: usize,
        /// Number of graphs (one random source/target pair each).
        #[arg(long, default_value_t = 100)]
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
        } => {
            if svg.is_some() && grid.is_none() {
                bail!(
                    "--svg draws fields on grids: give the grid with --grid (RxC, a .map file or a puzzle file)"
                );
            }
            let input = match (&graph, &grid) {
                (_, Some(spec)) => FieldInput::Grid(Box::new(super::pictures::load_grid(
                    spec, &source, &target,
                )?)),
                (Some(path), None) => FieldInput::File(path),
                (None, None) => bail!("give a graph file or --grid"),
            };
            field_command(&input, &source, &target, method, format, svg.as_deref())
        }
        GraphCommand::Mstar {
            graph,
            source,
            target,
            realization,
            format,
        } => mstar_command(&graph, &source, &target, realization, format),
        GraphCommand::Astar {
            graph,
            source,
            target,
            bound,
            format,
        } => astar_command(&graph, &source, &target, bound, format),
        GraphCommand::Shortest {
            graph,
            source,
            target,
            format,
        } => shortest_command(&graph, &source, &target, format),
        GraphCommand::Study {
            family,
            nodes,
            count,
            seed,
            pruned_limit,
            format,
        } => {
            let family = match family {
                FamilyArg::Grid => Family::Grid,
                FamilyArg::Random => Family::Random,
                FamilyArg::Geometric => Family::Geometric,
            };
            let options = StudyOptions {
                family,
                nodes,
                count,
                seed,
                pruned_limit,
            };
            study_command(&options, format)
        }
    }
}

/// Reads a graph file with its errors reported as they are (file:line:column: reason).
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
enum FieldInput<'a> {
    File(&'a Path),
    Grid(Box<super::pictures::GridGraph>),
}

fn field_command(
    input: &FieldInput,
    source: &str,
    target: &str,
    method: MethodArg,
    format: Format,
    svg: Option<&Path>,
) -> anyhow::Result<u8> {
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
    let method = match method {
        MethodArg::Cholesky => Method::Cholesky,
        MethodArg::GaussSeidel => Method::GaussSeidel,
    };
    let f = field::solve(&g.graph, &[(s, 1.0), (t, 0.0)], method)
        .map_err(|e| anyhow::anyhow!(describe_field_error(g, &e)))
        .with_context(|| format!("{}: cannot solve the field", source_name(path)))?;
    let outflow = field::net_outflow(&g.graph, &f, s);
    let ceq = 1.0 / outflow;
    if let (Some(out), FieldInput::Grid(grid)) = (svg, input) {
        let title = format!(
            "{}: field with source {source} at 1, target {target} at 0 (Ceq {ceq:.3})",
            grid.name
        );
        super::pictures::write_grid_field(out, grid, &f.potentials, s, t, title)?;
    }
    // Each edge once, oriented so that the flow is non-negative.
    let flows: Vec<(usize, usize, f64)> = g
        .graph
        .edges()
        .iter()
        .enumerate()
        .map(|(id, e)| {
            let x = field::edge_flow(&g.graph, &f, id);
            if x >= 0.0 {
                (e.u, e.v, x)
            } else {
                (e.v, e.u, -x)
            }
        })
        .collect();
    let mut out = std::io::stdout().lock();
    match format {
        Format::Json => {
            let mut potentials = Map::new();
            for v in 0..g.graph.vertex_count() {
                potentials.insert(g.label(v).to_string(), json!(f.potentials[v]));
            }
            let flows: Vec<Value> = flows
                .iter()
                .map(|&(a, b, x)| json!({"from": g.label(a), "to": g.label(b), "flow": x}))
                .collect();
            let doc = json!({
                "potentials": potentials,
                "flows": flows,
                "equivalent_cost": ceq,
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => {
            writeln!(
                out,
                "field on {}: {} vertices, {} edges; source {source} at 1, target {target} at 0",
                source_name(path),
                g.graph.vertex_count(),
                g.graph.edge_count()
            )?;
            let width = g.labels().iter().map(|l| l.len()).max().unwrap_or(1).max(6);
            writeln!(out, "\n{:<width$}  potential", "vertex")?;
            for v in 0..g.graph.vertex_count() {
                writeln!(out, "{:<width$}  {:.6}", g.label(v), f.potentials[v])?;
            }
            writeln!(out, "\n{:<width$}  {:<width$}  flow", "from", "to")?;
            for &(a, b, x) in &flows {
                writeln!(
                    out,
                    "{:<width$}  {:<width$}  {:.6}",
                    g.label(a),
                    g.label(b),
                    x
                )?;
            }
            writeln!(out, "\nequivalent cost {ceq:.6} (total flow {outflow:.6})")?;
        }
    }
    Ok(EXIT_OK)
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
        BoundArg::Ceq => (Bound::Ceq, "ceq"),
        BoundArg::CeqPruned => (Bound::CeqPruned, "ceq-pruned"),
        BoundArg::Zero => (Bound::Zero, "zero"),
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
    let route = shortest_path(&g.graph, s, t).expect("endpoints checked they are connected");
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
            let mut astar = Map::new();
            for (name, b) in names.iter().zip(&bounds) {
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
                astar.insert(name.to_string(), v);
            }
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
        other => other.to_string(),
    }
}
