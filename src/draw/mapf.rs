//! `sbp batch mapf` results as the series the charts take: success rate against the number of
//! agents, and the first solution's sum of costs against the number of agents with the lower
//! bound dashed — one line per (map, guide).

use std::collections::BTreeMap;

use super::chart::{MovesChart, MovesPoint, MovesSeries, RateChart, RatePoint, RateSeries};
use crate::experiment::mapf::{MapfGroup, MapfRecord};
use crate::mapf::MapfStatus;

/// The map's name without its `.map` extension.
fn stem(map: &str) -> &str {
    map.strip_suffix(".map").unwrap_or(map)
}

/// Names a line by its map and guide; the map is left out (and put in the title) when the
/// experiment has one map only.
fn namer<'a>(maps: impl Iterator<Item = &'a str>) -> (impl Fn(&str, &str) -> String, String) {
    let distinct: std::collections::BTreeSet<&str> = maps.map(stem).collect();
    let one = distinct.len() == 1;
    let title = match distinct.iter().next() {
        Some(m) if one => format!(" on {m}"),
        _ => String::new(),
    };
    (
        move |map: &str, guide: &str| {
            if one {
                guide.to_string()
            } else {
                format!("{}, {guide}", stem(map))
            }
        },
        title,
    )
}

/// Success rate with its 95% Wilson interval against the number of agents, one series per
/// (map, guide) in the groups' order. `O(groups)`.
pub fn rate_chart(groups: &[MapfGroup]) -> RateChart {
    let (name, where_) = namer(groups.iter().map(|g| g.map.as_str()));
    let mut series: BTreeMap<(String, &str), Vec<RatePoint>> = BTreeMap::new();
    for g in groups {
        let (Some(rate), Some([lo, hi])) = (g.success_rate, g.success_ci95) else {
            continue;
        };
        series
            .entry((g.map.clone(), g.guide.name()))
            .or_default()
            .push(RatePoint {
                x: g.agents as f64,
                rate,
                ci_low: lo.min(rate),
                ci_high: hi.max(rate),
            });
    }
    RateChart {
        title: format!("MAPF success rate{where_}"),
        x_label: "agents".into(),
        series: series
            .into_iter()
            .map(|((map, guide), mut points)| {
                points.sort_by(|a, b| a.x.total_cmp(&b.x));
                RateSeries {
                    name: name(&map, guide),
                    points,
                }
            })
            .collect(),
    }
}

/// Mean first-solution sum of costs of the solved runs against the number of agents, one
/// series per (map, guide), on log–log axes; each map's mean lower bound (the sum of the
/// agents' distances, over every run of that map and agent count, each scenario once) dashed.
/// `O(R log R)`.
pub fn cost_chart(records: &[MapfRecord]) -> MovesChart {
    let (name, where_) = namer(records.iter().map(|r| r.map.as_str()));
    let mut costs: BTreeMap<(String, &str, usize), Vec<f64>> = BTreeMap::new();
    let mut bounds: BTreeMap<(String, usize), BTreeMap<&str, f64>> = BTreeMap::new();
    for r in records {
        bounds
            .entry((r.map.clone(), r.agents))
            .or_default()
            .insert(r.scen.as_str(), r.soc_lb as f64);
        if let (MapfStatus::Solved, Some(soc)) = (r.status, r.first_soc) {
            costs
                .entry((r.map.clone(), r.guide.name(), r.agents))
                .or_default()
                .push(soc as f64);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let mut series: BTreeMap<(String, &str), Vec<MovesPoint>> = BTreeMap::new();
    for ((map, guide, agents), v) in &costs {
        series
            .entry((map.clone(), guide))
            .or_default()
            .push(MovesPoint {
                x: *agents as f64,
                moves: mean(v),
            });
    }
    let mut lower: BTreeMap<String, Vec<MovesPoint>> = BTreeMap::new();
    for ((map, agents), by_scen) in &bounds {
        let v: Vec<f64> = by_scen.values().copied().filter(|&b| b > 0.0).collect();
        if !v.is_empty() {
            lower.entry(map.clone()).or_default().push(MovesPoint {
                x: *agents as f64,
                moves: mean(&v),
            });
        }
    }
    let single = lower.len() == 1;
    MovesChart {
        title: format!("MAPF first-solution sum of costs{where_}"),
        x_label: "agents".into(),
        y_label: "sum of costs".into(),
        series: series
            .into_iter()
            .map(|((map, guide), points)| MovesSeries {
                name: name(&map, guide),
                points,
            })
            .collect(),
        bounds: lower
            .into_iter()
            .map(|(map, points)| MovesSeries {
                name: if single {
                    "lower bound".into()
                } else {
                    format!("{}, lower bound", stem(&map))
                },
                points,
            })
            .collect(),
        reference: None,
    }
}

/// One run of another solver (read from a CSV file) for [`ratio_chart`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalRun {
    /// The legend entry the run belongs to (e.g. `lacam3 first`).
    pub series: String,
    /// Number of agents.
    pub agents: usize,
    /// Its sum of costs.
    pub soc: usize,
    /// The instance's lower bound.
    pub soc_lb: usize,
}

/// Mean SOC/LB of the solved runs against the number of agents on log–log axes: per guide
/// `sbp GUIDE first` (first solutions) and, over the refined records, `sbp GUIDE REFINER`
/// (best plans), then one series per name of `external`; the lower bound (1) dashed.
/// `O(R log R)`.
pub fn ratio_chart(records: &[MapfRecord], external: &[ExternalRun]) -> MovesChart {
    let (_, where_) = namer(records.iter().map(|r| r.map.as_str()));
    let mut ratios: BTreeMap<String, BTreeMap<usize, Vec<f64>>> = BTreeMap::new();
    let mut add = |name: String, agents: usize, soc: usize, lb: usize| {
        if lb > 0 {
            ratios
                .entry(name)
                .or_default()
                .entry(agents)
                .or_default()
                .push(soc as f64 / lb as f64);
        }
    };
    for r in records.iter().filter(|r| r.status == MapfStatus::Solved) {
        if let Some(first) = r.first_soc {
            add(
                format!("sbp {} first", r.guide.name()),
                r.agents,
                first,
                r.soc_lb,
            );
        }
        if let (Some(best), true) = (r.soc, r.refine != crate::mapf::Refine::None) {
            let name = format!("sbp {} {}", r.guide.name(), r.refine.name());
            add(name, r.agents, best, r.soc_lb);
        }
    }
    for e in external {
        add(e.series.clone(), e.agents, e.soc, e.soc_lb);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let series: Vec<MovesSeries> = ratios
        .into_iter()
        .map(|(name, by_agents)| MovesSeries {
            name,
            points: by_agents
                .iter()
                .map(|(&agents, v)| MovesPoint {
                    x: agents as f64,
                    moves: mean(v),
                })
                .collect(),
        })
        .collect();
    let xs: std::collections::BTreeSet<usize> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.x as usize))
        .collect();
    let bound = MovesSeries {
        name: "lower bound".into(),
        points: xs
            .into_iter()
            .map(|x| MovesPoint {
                x: x as f64,
                moves: 1.0,
            })
            .collect(),
    };
    MovesChart {
        title: format!("MAPF sum of costs / lower bound{where_}"),
        x_label: "agents".into(),
        y_label: "SOC / lower bound".into(),
        series,
        bounds: vec![bound],
        reference: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::mapf::{RunKey, summarize_mapf};
    use crate::mapf::{GuideKind, Objective};

    fn record(
        map: &str,
        scen: &str,
        agents: usize,
        guide: GuideKind,
        soc: Option<usize>,
    ) -> MapfRecord {
        let key = RunKey {
            index: 0,
            map: map.into(),
            scen: scen.into(),
            agents,
            guide,
            objective: Objective::Soc,
            rotations: true,
            seed: 0,
            refine: crate::mapf::Refine::None,
        };
        let mut r = MapfRecord::failed(key, "time limit".into(), 1.0);
        r.soc_lb = 10 * agents;
        if let Some(s) = soc {
            r.status = MapfStatus::Solved;
            r.first_soc = Some(s);
            r.soc = Some(s);
        }
        r
    }

    fn records() -> Vec<MapfRecord> {
        let mut v = Vec::new();
        for (k, scen) in ["a-1.scen", "a-2.scen"].into_iter().enumerate() {
            for n in [10, 20, 40] {
                v.push(record(
                    "a.map",
                    scen,
                    n,
                    GuideKind::Distance,
                    Some(15 * n + k),
                ));
                let solved = n < 40 || k == 0;
                v.push(record(
                    "a.map",
                    scen,
                    n,
                    GuideKind::FieldAll,
                    solved.then_some(12 * n),
                ));
            }
        }
        v
    }

    #[test]
    fn one_rate_line_per_guide_with_the_rates_of_its_groups() {
        let chart = rate_chart(&summarize_mapf(&records()));
        assert_eq!(chart.title, "MAPF success rate on a");
        let names: Vec<&str> = chart.series.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["distance", "field-all"]);
        let field_all = &chart.series[1].points;
        assert_eq!(
            field_all.iter().map(|p| p.x).collect::<Vec<_>>(),
            [10.0, 20.0, 40.0]
        );
        assert_eq!(field_all[2].rate, 0.5);
        assert!(
            field_all
                .iter()
                .all(|p| p.ci_low <= p.rate && p.rate <= p.ci_high)
        );
    }

    #[test]
    fn costs_are_means_of_solved_runs_and_the_bound_counts_each_scenario_once() {
        let chart = cost_chart(&records());
        let distance = &chart.series[0];
        assert_eq!(distance.points[0].moves, 150.5);
        let field_all = &chart.series[1];
        assert_eq!(field_all.points[2].moves, 480.0);
        assert_eq!(chart.bounds.len(), 1);
        assert_eq!(chart.bounds[0].points[1].moves, 200.0);
        let svg = super::super::chart::moves_svg(&chart).unwrap();
        assert!(svg.contains("lower bound"));
    }

    #[test]
    fn ratios_have_first_refined_and_external_series() {
        let mut v = records();
        v[0].refine = crate::mapf::Refine::Lns;
        v[0].soc = Some(120);
        let external = [ExternalRun {
            series: "lacam3 first".into(),
            agents: 10,
            soc: 110,
            soc_lb: 100,
        }];
        let chart = ratio_chart(&v, &external);
        let names: Vec<&str> = chart.series.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "lacam3 first",
                "sbp distance first",
                "sbp distance lns",
                "sbp field-all first"
            ]
        );
        assert_eq!(chart.series[0].points[0].moves, 1.1);
        assert_eq!(chart.series[2].points[0].moves, 1.2);
        assert_eq!(chart.series[1].points[0].moves, f64::midpoint(1.5, 1.51));
        assert!(chart.bounds[0].points.iter().all(|p| p.moves == 1.0));
        let svg = super::super::chart::moves_svg(&chart).unwrap();
        assert!(svg.contains("lacam3 first"));
    }

    #[test]
    fn several_maps_name_their_lines() {
        let mut v = records();
        v.push(record(
            "b.map",
            "b-1.scen",
            10,
            GuideKind::Distance,
            Some(100),
        ));
        let chart = rate_chart(&summarize_mapf(&v));
        assert_eq!(chart.title, "MAPF success rate");
        assert!(chart.series.iter().any(|s| s.name == "b, distance"));
        assert_eq!(cost_chart(&v).bounds.len(), 2);
    }
}
