//! Pattern databases on disk: one file per pattern, with a header naming the board geometry,
//! the walls, the pattern's goal cells and the format version, and a checksum of everything.
//! A file whose header does not match, whose size is wrong or whose checksum fails is rebuilt
//! and rewritten, never trusted. Loaded tables are shared in memory for the life of the
//! process, so a batch builds or reads each table once.
//!
//! Layout: `SBP-PDB\n`, format version (u32 LE), header length `H` (u32 LE), `H` bytes of
//! header (JSON), the table (one byte per placement, in rank order), and a 64-bit checksum
//! (LE) of all bytes before it.

use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, LazyLock, Mutex};
use std::time::Instant;

use super::geometry::Geometry;
use super::pdb::{PatternDb, placements};
use crate::solution::{Abstraction, TableReport};

/// Version of the file layout and of the table's meaning; a file of another version is
/// rebuilt.
pub const FORMAT_VERSION: u32 = 2;

const MAGIC: &[u8; 8] = b"SBP-PDB\n";

/// The directory tables are cached in by default: `$XDG_CACHE_HOME/sbp`, else
/// `$HOME/.cache/sbp`; `None` when neither variable is set.
pub fn default_dir() -> Option<PathBuf> {
    let nonempty = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    nonempty("XDG_CACHE_HOME")
        .map(|d| PathBuf::from(d).join("sbp"))
        .or_else(|| nonempty("HOME").map(|h| PathBuf::from(h).join(".cache").join("sbp")))
}

/// The header text of a pattern's table: every fact the table depends on. (The free-cell
/// header is the one format 2 always had, so existing cache files stay valid.)
pub fn header(geometry: &Geometry, goal: &[u8], abstraction: Abstraction) -> String {
    let goal_cells: Vec<usize> = goal
        .iter()
        .map(|&g| geometry.board_cell(g as usize))
        .collect();
    let text = serde_json::json!({
        "format": FORMAT_VERSION,
        "abstraction": abstraction.describe(),
        "rows": geometry.rows(),
        "cols": geometry.cols(),
        "walls": geometry.walls(),
        "goal_cells": goal_cells,
        "entries": placements(geometry.len(), goal.len()),
        "value": "u8 moves, 255 unreachable",
    })
    .to_string();
    // Pad with spaces so that the table starts on an 8-byte boundary of the file (the
    // checksum then runs over the prefix and the table in two parts, without a copy).
    let pad = (8 - (16 + text.len()) % 8) % 8;
    format!("{text}{}", " ".repeat(pad))
}

/// 64-bit checksum (FNV-1a style over 8-byte words, then the tail and the length): any change
/// of a single word changes it.
pub fn checksum(bytes: &[u8]) -> u64 {
    checksum_parts(&[bytes])
}

/// [`checksum`] of the concatenation of `parts`, each but the last a multiple of 8 bytes long.
fn checksum_parts(parts: &[&[u8]]) -> u64 {
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut len = 0u64;
    for (i, part) in parts.iter().enumerate() {
        debug_assert!(i + 1 == parts.len() || part.len() % 8 == 0);
        let mut words = part.chunks_exact(8);
        for w in &mut words {
            h = (h ^ u64::from_le_bytes(w.try_into().expect("8 bytes"))).wrapping_mul(PRIME);
        }
        for &b in words.remainder() {
            h = (h ^ u64::from(b)).wrapping_mul(PRIME);
        }
        len += part.len() as u64;
    }
    (h ^ len).wrapping_mul(PRIME)
}

/// The cache file name of a header: board size, pattern size and a hash of the header.
pub fn file_name(geometry: &Geometry, goal: &[u8], header: &str) -> String {
    format!(
        "pdb-{}x{}-k{}-{:016x}.bin",
        geometry.rows(),
        geometry.cols(),
        goal.len(),
        checksum(header.as_bytes())
    )
}

/// Reads and verifies a cache file against the expected header. `Err` says why the file cannot
/// be used.
pub fn read(
    path: &Path,
    geometry: &Geometry,
    goal: &[u8],
    abstraction: Abstraction,
) -> Result<PatternDb, String> {
    let expected = header(geometry, goal, abstraction);
    let entries = placements(geometry.len(), goal.len()).ok_or("pattern too large")?;
    let mut file = std::fs::File::open(path).map_err(|e| format!("cannot open: {e}"))?;
    let len = file.metadata().map_err(|e| e.to_string())?.len();
    let want = 16 + expected.len() as u64 + entries + 8;
    if len != want {
        return Err(format!(
            "size {len} bytes, expected {want} (truncated or stale)"
        ));
    }
    let mut prefix = vec![0u8; 16 + expected.len()];
    file.read_exact(&mut prefix)
        .map_err(|e| format!("cannot read: {e}"))?;
    if &prefix[..8] != MAGIC {
        return Err("not a pattern database file".into());
    }
    let version = u32::from_le_bytes(prefix[8..12].try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, expected {FORMAT_VERSION}"
        ));
    }
    let hlen = u32::from_le_bytes(prefix[12..16].try_into().expect("4 bytes")) as usize;
    if hlen != expected.len() || &prefix[16..] != expected.as_bytes() {
        return Err("header does not match this board, goal and pattern".into());
    }
    // Straight into its final (huge-page) buffer: no copy of a large table.
    let mut table = super::pdb::table_vec(entries as usize);
    (&mut file)
        .take(entries)
        .read_to_end(&mut table)
        .map_err(|e| format!("cannot read: {e}"))?;
    let mut sum = [0u8; 8];
    file.read_exact(&mut sum)
        .map_err(|e| format!("cannot read: {e}"))?;
    if table.len() as u64 != entries
        || u64::from_le_bytes(sum) != checksum_parts(&[&prefix, &table])
    {
        return Err("checksum mismatch (corrupt file)".into());
    }
    PatternDb::from_table(geometry.len(), abstraction, goal.to_vec(), table)
        .map_err(|e| e.to_string())
}

/// Writes a table to `path` through a temporary file and a rename, so that `path` never holds
/// a half-written table.
///
/// # Errors
/// I/O errors (the temporary file is removed).
pub fn write(path: &Path, geometry: &Geometry, db: &PatternDb) -> std::io::Result<()> {
    let head = header(geometry, db.goal(), db.abstraction());
    let mut prefix = Vec::with_capacity(16 + head.len());
    prefix.extend_from_slice(MAGIC);
    prefix.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    prefix.extend_from_slice(&(head.len() as u32).to_le_bytes());
    prefix.extend_from_slice(head.as_bytes());
    let sum = checksum_parts(&[&prefix, db.table()]);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        f.write_all(&prefix)?;
        f.write_all(db.table())?;
        f.write_all(&sum.to_le_bytes())?;
        let f = f
            .into_inner()
            .map_err(std::io::IntoInnerError::into_error)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
/// Loads the table of the pattern with goal cells `goal` from `dir` (verified), or builds it
/// and writes it there. Without a directory the table is built in memory only.
/// `progress(k)` reports placements settled while building.
pub fn load_or_build_in(
    dir: Option<&Path>,
    geometry: &Geometry,
    goal: &[u8],
    abstraction: Abstraction,
    progress: &(dyn Fn(u64) + Sync),
) -> (PatternDb, TableReport) {
    load_or_build_until(dir, geometry, goal, abstraction, progress, None).expect("no deadline")
}

/// [`load_or_build_in`], `None` when a build was needed and `deadline` passed before it
/// finished: nothing is written then (a table cut short is never cached).
pub fn load_or_build_until(
    dir: Option<&Path>,
    geometry: &Geometry,
    goal: &[u8],
    abstraction: Abstraction,
    progress: &(dyn Fn(u64) + Sync),
    deadline: Option<Instant>,
) -> Option<(PatternDb, TableReport)> {
    let started = Instant::now();
    let head = header(geometry, goal, abstraction);
    let path = dir.map(|d| d.join(file_name(geometry, goal, &head)));
    let mut report = TableReport {
        file: path.clone(),
        tiles: goal.len(),
        bytes: placements(geometry.len(), goal.len()).unwrap_or(0),
        abstraction,
        source: "built",
        rejected: None,
        write_error: None,
        seconds: 0.0,
    };
    if let Some(p) = &path
        && p.exists()
    {
        match read(p, geometry, goal, abstraction) {
            Ok(db) => {
                report.source = "disk";
                report.seconds = started.elapsed().as_secs_f64();
                return Some((db, report));
            }
            Err(why) => report.rejected = Some(why),
        }
    }
    let db = PatternDb::build_as(abstraction, geometry, goal, progress, deadline)?;
    if let Some(p) = &path
        && let Err(e) = write(p, geometry, &db)
    {
        report.write_error = Some(format!("cannot write {}: {e}", p.display()));
    }
    report.seconds = started.elapsed().as_secs_f64();
    Some((db, report))
}

/// True when the table of this pattern is loaded in this process or a file for it exists in
/// `dir` (not verified: [`read`] checks it when it is used).
pub fn available(
    dir: Option<&Path>,
    geometry: &Geometry,
    goal: &[u8],
    abstraction: Abstraction,
) -> bool {
    let head = header(geometry, goal, abstraction);
    let loaded = LOADED
        .lock()
        .expect("registry lock")
        .get(&head)
        // A slot being built is locked: not available yet (and never waited for here).
        .is_some_and(|slot| slot.try_lock().is_ok_and(|db| db.is_some()));
    loaded || dir.is_some_and(|d| d.join(file_name(geometry, goal, &head)).is_file())
}

type Slot = Arc<Mutex<Option<Arc<PatternDb>>>>;

static LOADED: LazyLock<Mutex<HashMap<String, Slot>>> = LazyLock::new(Default::default);

/// [`load_or_build_until`] through the process-wide table registry: a table already loaded
/// (for the same geometry and goal cells) is shared, and concurrent callers wait for one
/// build. `None` when the build was cut short by `deadline` (the next caller builds again).
///
/// # Panics
/// When another thread panicked while holding the registry lock.
pub fn shared(
    dir: Option<&Path>,
    geometry: &Geometry,
    goal: &[u8],
    abstraction: Abstraction,
    progress: &(dyn Fn(u64) + Sync),
    deadline: Option<Instant>,
) -> Option<(Arc<PatternDb>, TableReport)> {
    let head = header(geometry, goal, abstraction);
    let slot = LOADED
        .lock()
        .expect("registry lock")
        .entry(head)
        .or_default()
        .clone();
    let mut guard = slot.lock().expect("slot lock");
    let mut report = None;
    let db = if let Some(db) = guard.as_ref() {
        db.clone()
    } else {
        let (built, built_report) =
            load_or_build_until(dir, geometry, goal, abstraction, progress, deadline)?;
        report = Some(built_report);
        let built = Arc::new(built);
        *guard = Some(built.clone());
        built
    };
    drop(guard);
    let report = report.unwrap_or_else(|| TableReport {
        file: None,
        tiles: goal.len(),
        bytes: db.table().len() as u64,
        abstraction,
        source: "memory",
        rejected: None,
        write_error: None,
        seconds: 0.0,
    });
    Some((db, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puzzle::Puzzle;

    const FREE: Abstraction = Abstraction::FreeCells;

    fn setup(name: &str) -> (PathBuf, Geometry, Vec<u8>) {
        let dir = std::env::temp_dir().join(format!("sbp-pdb-test-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let p = Puzzle::parse("1 2 3\n4 5 6\n7 8 .\n", "c").unwrap();
        (dir, Geometry::of(&p.start).unwrap(), vec![0, 1, 2, 3])
    }

    #[test]
    fn written_tables_are_read_back_and_damage_is_rebuilt() {
        let (dir, g, goal) = setup("damage");
        let (built, r) = load_or_build_in(Some(&dir), &g, &goal, FREE, &|_| {});
        assert_eq!((r.source, r.rejected.as_deref()), ("built", None));
        let path = r.file.clone().unwrap();
        let (again, r) = load_or_build_in(Some(&dir), &g, &goal, FREE, &|_| {});
        assert_eq!(r.source, "disk");
        assert_eq!(again, built);

        let good = std::fs::read(&path).unwrap();
        let check = |bytes: &[u8], why: &str| {
            std::fs::write(&path, bytes).unwrap();
            assert!(
                read(&path, &g, &goal, FREE).unwrap_err().contains(why),
                "{why}"
            );
            let (db, r) = load_or_build_in(Some(&dir), &g, &goal, FREE, &|_| {});
            assert_eq!(r.source, "built");
            assert!(r.rejected.as_deref().unwrap().contains(why));
            assert_eq!(db, built);
            // The rebuilt file is whole again.
            assert_eq!(std::fs::read(&path).unwrap(), good);
        };
        // One table byte flipped.
        let mut bad = good.clone();
        let mid = bad.len() / 2;
        bad[mid] ^= 0x01;
        check(&bad, "checksum");
        // Truncated.
        check(&good[..good.len() - 100], "size");
        // Another version, checksum fixed up so only the version is wrong.
        let mut old = good.clone();
        old[8] = 0;
        let body = old.len() - 8;
        let sum = checksum(&old[..body]);
        old[body..].copy_from_slice(&sum.to_le_bytes());
        check(&old, "version");
        // A header for another goal, same size.
        let other = header(&g, &[1, 0, 2, 3], FREE);
        assert_eq!(other.len(), header(&g, &goal, FREE).len());
        let mut stale = good.clone();
        stale[16..16 + other.len()].copy_from_slice(other.as_bytes());
        check(&stale, "header");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_unwritable_directory_still_gives_a_table() {
        let (dir, g, goal) = setup("unwritable");
        std::fs::write(&dir, b"a file, not a directory").unwrap();
        let (db, r) = load_or_build_in(Some(&dir), &g, &goal, FREE, &|_| {});
        assert!(r.write_error.is_some());
        assert_eq!(db.at(db.rank(&goal)), 0);
        let _ = std::fs::remove_file(&dir);
    }

    #[test]
    fn checksum_sees_single_changes() {
        let a = vec![7u8; 1000];
        let base = checksum(&a);
        for i in [0, 7, 8, 500, 999] {
            let mut b = a.clone();
            b[i] ^= 0x80;
            assert_ne!(checksum(&b), base);
        }
        assert_ne!(checksum(&a[..999]), base);
        assert_eq!(checksum_parts(&[&a[..16], &a[16..]]), base);
    }
}
