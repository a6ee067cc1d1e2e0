//! Breadth-first distances in 12 bits: the per-agent tables of MAPF in three quarters of the
//! memory of `u16` slots (at 10 000 agents on a map of 47 000 open cells, 705 MB instead of
//! 940 MB), read in `O(1)` with one two-byte load.
//!
//! A row holds its vertices in pairs, three bytes a pair: the first distance in the low 12
//! bits of bytes `3j, 3j+1`, the second in the high 12 bits of bytes `3j+1, 3j+2`. Vertex `v`
//! is read from the two bytes at `⌊3v/2⌋`, shifted by 4 when `v` is odd. Every row starts on
//! a byte (its length in slots is rounded up to even), so rows can be written in parallel.
//! The value `0xFFF` marks an unreachable vertex; distances above [`MAX_DISTANCE`] do not fit
//! (the guides then keep `u16` slots).

/// The largest distance a slot holds.
pub const MAX_DISTANCE: u32 = 0xFFE;

const UNREACHED: u16 = 0xFFF;

/// Bytes of one row of `vertices` slots. `O(1)`.
pub fn row_bytes(vertices: usize) -> usize {
    vertices.div_ceil(2) * 3
}

/// Packs the `u16` distances of `row` (`u16::MAX`: unreachable) into `out`
/// ([`row_bytes`]`(row.len())` bytes); `false` when a distance exceeds [`MAX_DISTANCE`] (`out`
/// is then partly written). `O(row)`.
///
/// # Panics
/// If `out` is shorter than [`row_bytes`]`(row.len())`.
pub fn pack_row(row: &[u16], out: &mut [u8]) -> bool {
    let slot = |d: u16| -> Option<u16> {
        if d == u16::MAX {
            Some(UNREACHED)
        } else {
            (u32::from(d) <= MAX_DISTANCE).then_some(d)
        }
    };
    let pairs = row.chunks_exact(2);
    let last = pairs.remainder();
    let whole = pairs.len();
    for (pair, bytes) in pairs.zip(out.chunks_exact_mut(3)) {
        let (Some(a), Some(b)) = (slot(pair[0]), slot(pair[1])) else {
            return false;
        };
        bytes.copy_from_slice(&[a as u8, ((a >> 8) | (b << 4)) as u8, (b >> 4) as u8]);
    }
    if let [a] = *last {
        let Some(a) = slot(a) else { return false };
        let at = 3 * whole;
        out[at..at + 3].copy_from_slice(&[a as u8, (a >> 8) as u8, 0]);
    }
    true
}

/// The distance of vertex `v` in a packed row (or a table of rows of an even number of
/// slots, `v` then counted from the table's start); `u32::MAX` if unreachable. `O(1)`.
///
/// # Panics
/// If `v` lies beyond the row.
#[inline]
pub fn get(bytes: &[u8], v: usize) -> u32 {
    get_at(bytes, 0, v)
}

/// [`get`] on the row that starts at byte `row` of `bytes` (one bounds check). `O(1)`.
///
/// # Panics
/// If `v` lies beyond `bytes`.
#[inline]
pub fn get_at(bytes: &[u8], row: usize, v: usize) -> u32 {
    let at = row + byte_of(v);
    let Some(&[lo, hi]) = bytes.get(at..at + 2) else {
        panic!("vertex {v} beyond the packed table");
    };
    let x = (u16::from_le_bytes([lo, hi]) >> ((v & 1) * 4)) & 0xFFF;
    if x == UNREACHED {
        u32::MAX
    } else {
        u32::from(x)
    }
}

/// The byte where vertex `v`'s slot starts (for prefetching). `O(1)`.
#[inline]
pub fn byte_of(v: usize) -> usize {
    3 * v / 2
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn a_packed_row_reads_back_what_was_packed(
            row in proptest::collection::vec(
                prop_oneof![0u16..=MAX_DISTANCE as u16, Just(u16::MAX)], 0..200),
        ) {
            let mut bytes = vec![0xAB; row_bytes(row.len())];
            prop_assert!(pack_row(&row, &mut bytes));
            for (v, &d) in row.iter().enumerate() {
                let want = if d == u16::MAX { u32::MAX } else { u32::from(d) };
                prop_assert_eq!(get(&bytes, v), want);
            }
        }

        #[test]
        fn rows_side_by_side_read_as_one_table(
            rows in proptest::collection::vec(
                proptest::collection::vec(0u16..=MAX_DISTANCE as u16, 7), 1..6),
        ) {
            // Seven slots a row: each row is padded to eight, so table index = row · 8 + v.
            let stride = row_bytes(7);
            let mut table = vec![0u8; stride * rows.len()];
            for (row, out) in rows.iter().zip(table.chunks_exact_mut(stride)) {
                prop_assert!(pack_row(row, out));
            }
            for (i, row) in rows.iter().enumerate() {
                for (v, &d) in row.iter().enumerate() {
                    prop_assert_eq!(get(&table, i * 8 + v), u32::from(d));
                }
            }
        }
    }

    #[test]
    fn a_distance_too_long_for_twelve_bits_is_refused() {
        let mut bytes = vec![0; row_bytes(3)];
        assert!(pack_row(&[1, 4094, u16::MAX], &mut bytes));
        assert!(!pack_row(&[1, 4095, 2], &mut bytes));
        assert!(!pack_row(&[1, 2, 5000], &mut bytes));
    }
}
