//! `sbp graph ...`: fields and planners on graph files.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Subcommand, ValueEnum};
use serde_json::{Map, Value, json};

use super::{EXIT_OK, Format};
use sbp::field::{self, Method};
use sbp::graph::{LabeledGraph, read_graph_file};

#[derive(Debug, Subcommand)]
pub enum GraphCommand {
    /// Potentials, flows and equivalent cost of the field with SOURCE at 1 and TARGET at 0.
    Field {
        /// Graph file: edge list `u v cost` or DIMACS `.gr`.
        graph: PathBuf,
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
    },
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
            source,
            target,
            method,
            format,
        } => field_command(&graph, &source, &target, method, format),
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
            path.display(),
            g.graph.vertex_count()
        ),
    }
}

fn field_command(
    path: &Path,
    source: &str,
    target: &str,
    method: MethodArg,
    format: Format,
) -> anyhow::Result<u8> {
    let g = load(path)?;
    let s = vertex(&g, source, "source", path)?;
    let t = vertex(&g, target, "target", path)?;
    if s == t {
        bail!("source and target are the same vertex `{source}`");
    }
    let (comp, _) = g.graph.components();
    if comp[s] != comp[t] {
        bail!(
            "{}: source `{source}` and target `{target}` are not connected, so no flow can pass",
            path.display()
        );
    }
    let method = match method {
        MethodArg::Cholesky => Method::Cholesky,
        MethodArg::GaussSeidel => Method::GaussSeidel,
    };
    let f = field::solve(&g.graph, &[(s, 1.0), (t, 0.0)], method)
        .map_err(|e| anyhow::anyhow!(describe_field_error(&g, &e)))
        .with_context(|| format!("{}: cannot solve the field", path.display()))?;
    let outflow = field::net_outflow(&g.graph, &f, s);
    let ceq = 1.0 / outflow;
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
                path.display(),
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
