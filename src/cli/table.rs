//! The shared table, number and progress helpers of the batch commands (a leaf).

use std::io::IsTerminal;

use clap::ValueEnum;

/// Output of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BatchFormat {
    /// An aligned plain-text table of the statistics.
    Table,
    /// `{"config": ..., "results": [...]}`.
    Json,
    /// One row of statistics per group.
    Csv,
    /// One JSON record per finished instance, streamed.
    Jsonl,
}

/// A progress bar on standard error counting `unit` (hidden when it is not a terminal).
pub fn progress_bar(total: u64, done: u64, unit: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {unit}  {{elapsed}} elapsed, {{eta}} left"
        ))
        .expect("valid template"),
    );
    bar.set_position(done);
    bar
}

/// `x` with `digits` decimals, or `-` when absent.
pub fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

/// Rows of cells as a plain table: columns two spaces apart, the columns in `left`
/// left-aligned and the rest right-aligned.
pub fn aligned(rows: &[Vec<String>], left: &[usize]) -> String {
    let columns = rows.first().map_or(0, Vec::len);
    let widths: Vec<usize> = (0..columns)
        .map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(k, c)| {
                if left.contains(&k) {
                    format!("{c:<w$}", w = widths[k])
                } else {
                    format!("{c:>w$}", w = widths[k])
                }
            })
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}
