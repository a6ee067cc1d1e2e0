//! Large tables backed by huge pages: the pattern databases of `optimal` and the per-agent
//! distance rows of `mapf`, both read at random, one read per node or per agent step.
//!
//! With 4 KiB pages nearly every such read also misses the TLB (10 000 agents' rows on a
//! 256×257 map take 0.9 GB, 230 000 pages); with 2 MiB pages the TLB covers the table.

use std::mem::MaybeUninit;

use rayon::prelude::*;

/// An empty vector with room for `len` elements, whose memory the kernel is asked to back
/// with huge pages (Linux transparent huge pages, `madvise(MADV_HUGEPAGE)`; elsewhere a plain
/// allocation). `O(1)`: nothing is touched.
pub fn table_vec<T>(len: usize) -> Vec<T> {
    let v = Vec::with_capacity(len);
    #[cfg(target_os = "linux")]
    advise_huge_pages(v.as_ptr() as usize, len * std::mem::size_of::<T>());
    v
}

/// A vector of `len` copies of `value` over memory advised as [`table_vec`]'s, written in
/// parallel (rayon; the page faults, which zero the pages, are taken by both cores rather
/// than by the caller alone). `O(len)` work.
pub fn filled_table<T: Copy + Send + Sync>(len: usize, value: T) -> Vec<T> {
    let mut v = table_vec(len);
    let per_task = ((2usize << 20) / std::mem::size_of::<T>().max(1)).max(1);
    v.spare_capacity_mut()[..len]
        .par_chunks_mut(per_task)
        .for_each(|chunk| chunk.fill(MaybeUninit::new(value)));
    // SAFETY: the capacity is at least `len`, and the first `len` elements were written above.
    unsafe { v.set_len(len) };
    v
}

#[cfg(target_os = "linux")]
fn advise_huge_pages(addr: usize, bytes: usize) {
    const PAGE: usize = 4096;
    const HUGE: usize = 2 << 20;
    const MADV_HUGEPAGE: i32 = 14;
    unsafe extern "C" {
        fn madvise(addr: *mut std::ffi::c_void, len: usize, advice: i32) -> i32;
    }
    if bytes < 2 * HUGE {
        return;
    }
    let start = addr.next_multiple_of(PAGE);
    let end = (addr + bytes) & !(PAGE - 1);
    // SAFETY: the range lies inside an allocation this process owns and has not touched yet;
    // MADV_HUGEPAGE only advises the kernel how to back it (a failure changes nothing).
    unsafe {
        madvise(start as *mut std::ffi::c_void, end - start, MADV_HUGEPAGE);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_filled_table_holds_the_value_everywhere() {
        for len in [0, 1, 5, (2 << 20) + 3, 3 << 20] {
            let t = filled_table(len, 0xbeef_u16);
            assert_eq!(t.len(), len);
            assert!(t.iter().all(|&x| x == 0xbeef));
        }
    }

    #[test]
    fn a_table_vec_is_empty_with_its_room() {
        let t: Vec<u32> = table_vec(1 << 22);
        assert!(t.is_empty());
        assert!(t.capacity() >= 1 << 22);
    }
}
