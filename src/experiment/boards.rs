//! Batch instances beyond open rectangles: random walled boards drawn as `sbp gen` draws them,
//! and the agents of MovingAI scenarios on their maps.

use std::path::{Path, PathBuf};

use rand::RngExt;

use super::BatchInstance;
use crate::generate::{instance_rng, random_walls, scrambled, solved, uniform};
use crate::puzzle::movingai::{ScenarioError, read_map_file, read_scen_file};
use crate::text::ReadError;

/// A count given absolutely (`12`) or as a share (`25%`) of some total.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Amount {
    /// Exactly this many.
    Count(usize),
    /// This percentage of the total, rounded, at least 1 when positive.
    Percent(f64),
}

impl Amount {
    /// Parses `N` or `P%`.
    ///
    /// # Errors
    /// A message naming the bad text.
    pub fn parse(s: &str) -> Result<Amount, String> {
        let s = s.trim();
        if let Some(p) = s.strip_suffix('%') {
            let v: f64 = p
                .trim()
                .parse()
                .map_err(|_| format!("`{s}` is not a percentage"))?;
            if !(0.0..=100.0).contains(&v) {
                return Err(format!("`{s}` is not between 0% and 100%"));
            }
            return Ok(Amount::Percent(v));
        }
        s.parse()
            .map(Amount::Count)
            .map_err(|_| format!("`{s}` is neither a count nor a percentage like 25%"))
    }

    /// The amount out of `total`.
    pub fn of(&self, total: usize) -> usize {
        match *self {
            Amount::Count(n) => n,
            Amount::Percent(p) if p <= 0.0 => 0,
            Amount::Percent(p) => ((p / 100.0 * total as f64).round() as usize).max(1),
        }
    }

    /// A stable number for seeding (distinct amounts give distinct seeds).
    fn seed_part(&self) -> u64 {
        match *self {
            Amount::Count(n) => n as u64,
            Amount::Percent(p) => (1 << 40) | (p * 1000.0).round() as u64,
        }
    }
}

impl std::fmt::Display for Amount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Amount::Count(n) => write!(f, "{n}"),
            Amount::Percent(p) => write!(f, "{p}%"),
        }
    }
}

/// Random walled boards: for every size, wall amount (of the cells), blank amount (of the open
/// cells, capped so that a tile remains) and `0..count`, walls placed as `sbp gen --walls`
/// places them (random cells, the open cells kept connected) and the start drawn from the
/// goal — uniformly on open rectangles, a random walk of 50 moves per open cell otherwise, or a
/// `scramble`-move walk. Deterministic in all arguments. `O(total cells)` per board plus the
/// walk.
pub fn walled(
    sizes: &[(usize, usize)],
    blanks: &[Amount],
    walls: &[Amount],
    count: usize,
    seed: u64,
    scramble: Option<usize>,
) -> Vec<BatchInstance> {
    let mut out = Vec::new();
    for &(rows, cols) in sizes {
        for w in walls {
            for b in blanks {
                for i in 0..count {
                    let parts = [
                        rows as u64,
                        cols as u64,
                        w.seed_part(),
                        b.seed_part(),
                        i as u64,
                        scramble.map_or(0, |k| k as u64 + 1),
                    ];
                    let mut rng = instance_rng(seed, &parts);
                    let wanted = w.of(rows * cols).min(rows * cols - 2);
                    let cells = random_walls(rows, cols, wanted, &mut rng);
                    let open = rows * cols - cells.len();
                    let nb = b.of(open).clamp(1, open - 1);
                    let goal = solved(rows, cols, nb, &cells);
                    let puzzle = match scramble {
                        Some(k) => scrambled(&goal, k, &mut rng),
                        None => uniform(&goal, &mut rng),
                    };
                    out.push(BatchInstance {
                        index: out.len(),
                        source: format!("gen:{rows}x{cols}:w{}:b{nb}:#{i}", cells.len()),
                        puzzle,
                        optimal: None,
                        seed: rng.random_range(0..u64::MAX),
                        group: String::new(),
                        parallel: false,
                    });
                }
            }
        }
    }
    out
}

/// Why scenario instances could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ScenInputError {
    /// A file could not be read or parsed.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The agents do not fit the map.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The map a scenario names was not found.
    #[error("{scen}: cannot find its map `{map}` (looked in {looked})")]
    MissingMap {
        /// The scenario file.
        scen: String,
        /// The map file it names.
        map: String,
        /// Where it was looked for.
        looked: String,
    },
}

/// The map a scenario names: `map` when given, else the named file next to the scenario or
/// in its parent directory (the layout of the MovingAI downloads: `maps/X.map`,
/// `maps/scen/X-random-1.scen`).
fn find_map(scen: &Path, named: &str, map: Option<&Path>) -> Result<PathBuf, ScenInputError> {
    if let Some(m) = map {
        return Ok(m.to_path_buf());
    }
    let dir = scen.parent().unwrap_or(Path::new("."));
    let candidates = [dir.join(named), dir.join("..").join(named)];
    candidates
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| ScenInputError::MissingMap {
            scen: scen.display().to_string(),
            map: named.to_string(),
            looked: candidates
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(" and "),
        })
}

/// Instances from MovingAI scenarios: `path` is a `.scen` file or a directory of them (sorted);
/// for each scenario and each `n` in `agents` (all of its agents when empty), the puzzle of its
/// first `n` agents on its map. Instances are grouped as `MAP N=n` and carry a parallel plan.
///
/// # Errors
/// Unreadable files, a missing map, agents that do not fit.
pub fn from_scenarios(
    path: &Path,
    agents: &[usize],
    map: Option<&Path>,
    seed: u64,
) -> Result<Vec<BatchInstance>, ScenInputError> {
    let files: Vec<PathBuf> = if path.is_dir() {
        let mut f: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|source| ReadError::Io {
                path: path.to_path_buf(),
                source,
            })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "scen"))
            .collect();
        f.sort();
        f
    } else {
        vec![path.to_path_buf()]
    };
    let mut out = Vec::new();
    for file in files {
        let scen = read_scen_file(&file)?;
        let map_path = find_map(&file, &scen.map_file, map)?;
        let board = read_map_file(&map_path)?;
        let stem = Path::new(&scen.map_file)
            .file_stem()
            .map_or_else(|| scen.map_file.clone(), |s| s.to_string_lossy().into());
        // Counts above the scenario's size are skipped for it (as `sbp batch mapf` does);
        // when none fits, the smallest is asked for and its error reported.
        let fitting: Vec<usize> = agents
            .iter()
            .copied()
            .filter(|&n| n <= scen.agents.len())
            .collect();
        let counts: Vec<usize> = match (agents.iter().min(), fitting.is_empty()) {
            (None, _) => vec![scen.agents.len()],
            (Some(&smallest), true) => vec![smallest],
            (Some(_), false) => fitting,
        };
        for &n in &counts {
            let puzzle = scen.agents(&board, n)?.puzzle(&board)?;
            let index = out.len();
            out.push(BatchInstance {
                index,
                source: format!("{}:{n}", file.display()),
                puzzle,
                optimal: None,
                seed: instance_rng(seed, &[index as u64]).random_range(0..u64::MAX),
                group: format!("{stem} N={n}"),
                parallel: true,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amounts_parse_and_scale() {
        assert_eq!(Amount::parse("12"), Ok(Amount::Count(12)));
        assert_eq!(Amount::parse("25%"), Ok(Amount::Percent(25.0)));
        assert!(Amount::parse("x").is_err());
        assert!(Amount::parse("120%").is_err());
        assert_eq!(Amount::Percent(25.0).of(10), 3);
        assert_eq!(Amount::Percent(1.0).of(10), 1);
        assert_eq!(Amount::Percent(0.0).of(10), 0);
        assert_eq!(Amount::Count(4).of(10), 4);
    }

    #[test]
    fn walled_instances_are_deterministic_and_walled() {
        let a = walled(
            &[(5, 6)],
            &[Amount::Count(2)],
            &[Amount::Percent(20.0)],
            3,
            7,
            None,
        );
        let b = walled(
            &[(5, 6)],
            &[Amount::Count(2)],
            &[Amount::Percent(20.0)],
            3,
            7,
            None,
        );
        assert_eq!(a.len(), 3);
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.puzzle, y.puzzle);
            assert_eq!(x.puzzle.wall_count(), 6);
            assert_eq!(x.puzzle.blank_count(), 2);
        }
    }

    #[test]
    fn scenarios_give_one_instance_per_agent_count() {
        let dir = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/maps/scen/random-32-32-10-random-1.scen"
        );
        let v = from_scenarios(Path::new(dir), &[10, 20], None, 1).unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[1].puzzle.tile_count(), 20);
        assert_eq!(v[0].group, "random-32-32-10 N=10");
    }

    #[test]
    fn counts_above_a_scenarios_size_are_skipped_unless_none_fits() {
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/maps/scen/maze-32-32-2-random-1.scen"
        );
        let v = from_scenarios(Path::new(file), &[100, 400], None, 1).unwrap();
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].group, "maze-32-32-2 N=100");
        let err = from_scenarios(Path::new(file), &[400, 500], None, 1).unwrap_err();
        assert!(err.to_string().contains("400 agents"), "{err}");
    }
}
