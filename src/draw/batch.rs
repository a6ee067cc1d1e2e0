//! Batch results as chart series: one series per (planner, blanks, CRF weight) group of a
//! batch, with the board side `n = √(rows·cols)` on the x axis.
//!
//! Series names carry the planner always, and the blank count and weight only when the batch
//! has more than one of them; what all series share goes into the caption.

use std::collections::{BTreeMap, BTreeSet};

use super::chart::{
    MovesChart, MovesPoint, MovesSeries, PowerLaw, RateChart, RatePoint, RateSeries,
};
use crate::experiment::{GroupStats, Record};

/// The series key of a group: planner name, blanks, CRF weight (as bits, for ordering).
type Key = (&'static str, usize, u64);

fn key(s: &GroupStats) -> Key {
    (s.planner.name(), s.blanks, s.crf_weight.to_bits())
}

fn blanks_name(b: usize) -> String {
    format!("{b} blank{}", if b == 1 { "" } else { "s" })
}

/// What varies across the groups, and the words for what does not.
struct Naming {
    blanks_vary: bool,
    weights_vary: bool,
    shared: Vec<String>,
}

impl Naming {
    fn of(stats: &[GroupStats]) -> Naming {
        let blanks: BTreeSet<usize> = stats.iter().map(|s| s.blanks).collect();
        let weights: BTreeSet<u64> = stats.iter().map(|s| s.crf_weight.to_bits()).collect();
        let mut shared = Vec::new();
        if let (1, Some(&b)) = (blanks.len(), blanks.first()) {
            shared.push(blanks_name(b));
        }
        if let (1, Some(&w)) = (weights.len(), weights.first()) {
            shared.push(format!("crf weight {}", f64::from_bits(w)));
        }
        Naming {
            blanks_vary: blanks.len() > 1,
            weights_vary: weights.len() > 1,
            shared,
        }
    }

    fn name(&self, (planner, blanks, w): Key) -> String {
        let mut parts = vec![planner.to_string()];
        if self.blanks_vary {
            parts.push(blanks_name(blanks));
        }
        if self.weights_vary {
            parts.push(format!("crf {}", f64::from_bits(w)));
        }
        parts.join(", ")
    }

    fn title(&self, what: &str) -> String {
        if self.shared.is_empty() {
            what.to_string()
        } else {
            format!("{what} ({})", self.shared.join(", "))
        }
    }
}

/// The board side `√(rows·cols)` (`n` on an n×n board).
pub fn side(rows: usize, cols: usize) -> f64 {
    ((rows * cols) as f64).sqrt()
}

fn x_label(stats: &[GroupStats]) -> String {
    if stats.iter().all(|s| s.rows == s.cols) {
        "board side n (n×n boards)".into()
    } else {
        "board side √(rows·cols)".into()
    }
}

/// Groups by series key, in key order, each group's stats in increasing board side.
fn by_series(stats: &[GroupStats]) -> BTreeMap<Key, Vec<&GroupStats>> {
    let mut m: BTreeMap<Key, Vec<&GroupStats>> = BTreeMap::new();
    for s in stats {
        m.entry(key(s)).or_default().push(s);
    }
    for v in m.values_mut() {
        v.sort_by(|a, b| side(a.rows, a.cols).total_cmp(&side(b.rows, b.cols)));
    }
    m
}

/// Success rate against board side, one series per (planner, blanks, weight); groups without
/// a solvable instance (no rate) are left out.
pub fn rate_chart(stats: &[GroupStats]) -> RateChart {
    let naming = Naming::of(stats);
    let series = by_series(stats)
        .into_iter()
        .map(|(k, groups)| RateSeries {
            name: naming.name(k),
            points: groups
                .iter()
                .filter_map(|s| {
                    let rate = s.success_rate?;
                    let [lo, hi] = s.success_ci95?;
                    Some(RatePoint {
                        x: side(s.rows, s.cols),
                        rate,
                        ci_low: lo.min(rate),
                        ci_high: hi.max(rate),
                    })
                })
                .collect(),
        })
        .collect();
    RateChart {
        title: naming.title("success rate"),
        x_label: x_label(stats),
        series,
    }
}

/// Mean moves of the solved instances against board side, one series per (planner, blanks,
/// weight), with the mean Manhattan lower bound (and the mean known optimum, for inputs such as
/// Korf's that carry one) of each blank count's instances as dashed lines, and an `n³`
/// reference line. Bounds are means over every instance of a size, solved or not; each
/// instance counts once however many configurations ran it.
pub fn moves_chart(stats: &[GroupStats], records: &[Record]) -> MovesChart {
    let naming = Naming::of(stats);
    let series = by_series(stats)
        .into_iter()
        .map(|(k, groups)| MovesSeries {
            name: naming.name(k),
            points: groups
                .iter()
                .filter_map(|s| {
                    Some(MovesPoint {
                        x: side(s.rows, s.cols),
                        moves: s.moves_mean?,
                    })
                })
                .collect(),
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    let mut bounds = bound_series(records, naming.blanks_vary, "Manhattan bound", |r| {
        Some(r.manhattan)
    });
    bounds.extend(bound_series(records, naming.blanks_vary, "optimum", |r| {
        r.optimal
    }));
    MovesChart {
        title: naming.title("moves of solved instances"),
        x_label: x_label(stats),
        y_label: "mean moves".into(),
        series,
        bounds,
        reference: Some(PowerLaw {
            exponent: 3.0,
            name: "∝ n³".into(),
        }),
    }
}

/// Mean solution length over the solve's proven lower bound against board side, one series
/// per (planner, blanks, weight), with the bound itself (ratio 1) dashed: how far each planner
/// is from what is proven.
pub fn ratio_chart(stats: &[GroupStats]) -> MovesChart {
    ratio_chart_of(
        stats,
        |s| s.moves_over_lower_bound,
        "solution length over the proven lower bound",
        "mean moves / lower bound",
        "lower bound",
    )
}

/// Mean solution length over the Manhattan lower bound against board side, one series per
/// (planner, blanks, weight), the bound (ratio 1) dashed: unlike [`ratio_chart`], every
/// planner is measured against the same bound of each instance. `O(groups)`.
pub fn manhattan_ratio_chart(stats: &[GroupStats]) -> MovesChart {
    ratio_chart_of(
        stats,
        |s| s.moves_over_manhattan,
        "solution length over the Manhattan bound",
        "mean moves / Manhattan bound",
        "Manhattan bound",
    )
}

/// The ratio chart of `value` per group (see [`ratio_chart`]).
fn ratio_chart_of(
    stats: &[GroupStats],
    value: impl Fn(&GroupStats) -> Option<f64>,
    title: &str,
    y_label: &str,
    bound: &str,
) -> MovesChart {
    let naming = Naming::of(stats);
    let series: Vec<MovesSeries> = by_series(stats)
        .into_iter()
        .map(|(k, groups)| MovesSeries {
            name: naming.name(k),
            points: groups
                .iter()
                .filter_map(|s| {
                    Some(MovesPoint {
                        x: side(s.rows, s.cols),
                        moves: value(s)?,
                    })
                })
                .collect(),
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    let mut sides: Vec<f64> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.x))
        .collect();
    sides.sort_by(f64::total_cmp);
    sides.dedup();
    MovesChart {
        title: naming.title(title),
        x_label: x_label(stats),
        y_label: y_label.into(),
        series,
        bounds: vec![MovesSeries {
            name: bound.into(),
            points: sides
                .into_iter()
                .map(|x| MovesPoint { x, moves: 1.0 })
                .collect(),
        }],
        reference: None,
    }
}

/// Per blank count, the mean of `value` over the distinct instances of each size.
fn bound_series(
    records: &[Record],
    blanks_vary: bool,
    name: &str,
    value: impl Fn(&Record) -> Option<usize>,
) -> Vec<MovesSeries> {
    // Per blank count, per (rows, cols): the sum and count of the value over distinct
    // instances.
    type Sums = BTreeMap<(usize, usize), (f64, usize)>;
    let mut seen: BTreeSet<(usize, usize, usize, usize, &str, usize)> = BTreeSet::new();
    let mut sums: BTreeMap<usize, Sums> = BTreeMap::new();
    for r in records {
        let Some(v) = value(r) else { continue };
        if v == 0 || !seen.insert((r.blanks, r.rows, r.cols, r.index, r.source.as_str(), v)) {
            continue;
        }
        let e = sums
            .entry(r.blanks)
            .or_default()
            .entry((r.rows, r.cols))
            .or_insert((0.0, 0));
        e.0 += v as f64;
        e.1 += 1;
    }
    sums.into_iter()
        .map(|(b, sizes)| {
            let mut points: Vec<MovesPoint> = sizes
                .into_iter()
                .map(|((rows, cols), (sum, n))| MovesPoint {
                    x: side(rows, cols),
                    moves: sum / n as f64,
                })
                .collect();
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            MovesSeries {
                name: if blanks_vary {
                    format!("{name}, {}", blanks_name(b))
                } else {
                    name.to_string()
                },
                points,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::summarize;
    use crate::solution::{Planner, Status};

    fn record(index: usize, n: usize, blanks: usize, planner: Planner, solved: bool) -> Record {
        Record {
            index,
            source: format!("gen:{n}x{n}:b{blanks}:#{index}"),
            rows: n,
            cols: n,
            blanks,
            planner,
            crf_weight: 2.0,
            status: if solved {
                Status::Solved
            } else {
                Status::Failed
            },
            moves: 10 * n * n + index,
            stepper_moves: 0,
            manhattan: n * n + index,
            optimal: None,
            lower_bound: n * n + index,
            proven_optimal: false,
            time_ms: 1.0,
            reason: None,
            walls: 0,
            group: String::new(),
            makespan: None,
            soc: None,
            failure: None,
            seed: index as u64,
        }
    }

    fn records() -> Vec<Record> {
        let mut v = Vec::new();
        for n in [3, 4] {
            for b in [1, 2] {
                for i in 0..4 {
                    v.push(record(i, n, b, Planner::Hybrid, true));
                    v.push(record(i, n, b, Planner::Field, i < n - 2));
                }
            }
        }
        v
    }

    #[test]
    fn one_rate_series_per_planner_and_blank_count() {
        let stats = summarize(&records());
        let chart = rate_chart(&stats);
        let names: Vec<&str> = chart.series.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            vec![
                "field, 1 blank",
                "field, 2 blanks",
                "hybrid, 1 blank",
                "hybrid, 2 blanks"
            ]
        );
        assert_eq!(chart.title, "success rate (crf weight 2)");
        let field = &chart.series[0].points;
        assert_eq!(field.len(), 2);
        assert_eq!((field[0].x, field[0].rate), (3.0, 0.25));
        assert_eq!((field[1].x, field[1].rate), (4.0, 0.5));
        assert!(field[0].ci_low < 0.25 && field[0].ci_high > 0.25);
    }

    #[test]
    fn moves_series_and_bounds_count_each_instance_once() {
        let stats = summarize(&records());
        let chart = moves_chart(&stats, &records());
        assert_eq!(chart.series.len(), 4);
        let hybrid = &chart.series[2];
        assert_eq!(hybrid.points[0].moves, 90.0 + 1.5);
        assert_eq!(chart.bounds.len(), 2);
        assert_eq!(chart.bounds[0].name, "Manhattan bound, 1 blank");
        // Manhattan 9 + i over i = 0..4, each instance once although two planners ran it.
        assert_eq!(chart.bounds[0].points[0].moves, 10.5);
        assert_eq!(chart.bounds[0].points[1].moves, 17.5);
        assert_eq!(chart.reference.as_ref().unwrap().exponent, 3.0);
    }

    #[test]
    fn manhattan_ratios_use_each_instance_s_manhattan_bound() {
        let mut recs = records();
        // A planner whose proven bound is twice the Manhattan bound: the two ratio charts
        // differ exactly by that factor.
        for r in &mut recs {
            r.lower_bound = 2 * r.manhattan;
        }
        let stats = summarize(&recs);
        let over_m = manhattan_ratio_chart(&stats);
        let over_lb = ratio_chart(&stats);
        assert_eq!(
            over_m.title,
            "solution length over the Manhattan bound (crf weight 2)"
        );
        assert_eq!(over_m.bounds[0].name, "Manhattan bound");
        let hybrid = &over_m.series[2];
        assert_eq!(hybrid.name, "hybrid, 1 blank");
        // 3×3, one blank: moves 90 + i over Manhattan 9 + i, i = 0..4.
        let want = (0..4)
            .map(|i| f64::from(90 + i) / f64::from(9 + i))
            .sum::<f64>()
            / 4.0;
        assert!((hybrid.points[0].moves - want).abs() < 1e-12);
        let lb = &over_lb.series[2];
        assert!((lb.points[0].moves * 2.0 - want).abs() < 1e-12);
    }
}
