//! Large tables backed by huge pages: the pattern databases of `optimal` and the per-agent
//! distance rows of `mapf`, both read at random, one read per node or per agent step.
//!
//! With 4 KiB pages nearly every such read also misses the TLB (10 000 agents' rows on a
//! 256×257 map take 0.9 GB, 230 000 pages); with 2 MiB pages the TLB covers the table.

/// An empty vector with room for `len` elements, whose memory the kernel is asked to back
/// with huge pages (Linux transparent huge pages, `madvise(MADV_HUGEPAGE)`; elsewhere a plain
/// allocation). `O(1)`: nothing is touched.
pub fn table_vec<T>(len: usize) -> Vec<T> {
    let v = Vec::with_capacity(len);
    #[cfg(target_os = "linux")]
    advise_huge_pages(v.as_ptr() as usize, len * std::mem::size_of::<T>());
    v
}

/// A type whose all-zero bit pattern is a valid value (the unsigned integers a table holds).
///
/// # Safety
/// Implementors promise that zeroed memory is a valid value of the type.
pub unsafe trait ZeroBits: Copy {}

// SAFETY: zero bits are the integer 0.
unsafe impl ZeroBits for u16 {}
// SAFETY: as above.
unsafe impl ZeroBits for u32 {}

/// A vector of `len` zeros over memory advised as [`table_vec`]'s, nothing written by the
/// caller: the allocator hands large blocks over as fresh zero pages, and the kernel zeroes
/// each (huge) page when the table's user first writes it. So the user's first pass over the
/// table (one breadth-first search per row) is the only one; a table written with zeros
/// first is passed over twice more, which at 10 000 agents' rows (0.9 GB) cost 0.3 s.
/// `O(1)` here; the pages' cost is paid on their first touch.
///
/// # Panics
/// When `len` values of `T` exceed `isize::MAX` bytes (the allocator's limit).
pub fn zeroed_table<T: ZeroBits>(len: usize) -> Vec<T> {
    let layout = std::alloc::Layout::array::<T>(len).expect("table size overflows");
    if layout.size() == 0 {
        return Vec::new();
    }
    // SAFETY: the layout has a non-zero size.
    let ptr = unsafe { std::alloc::alloc_zeroed(layout) }.cast::<T>();
    if ptr.is_null() {
        std::alloc::handle_alloc_error(layout);
    }
    #[cfg(target_os = "linux")]
    advise_huge_pages(ptr as usize, layout.size());
    // SAFETY: `ptr` comes from the global allocator with the layout of `[T; len]`, and every
    // value is zero bits, a valid `T` by `ZeroBits`.
    unsafe { Box::from_raw(std::ptr::slice_from_raw_parts_mut(ptr, len)) }.into_vec()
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
    fn a_zeroed_table_is_zero_everywhere_and_writable() {
        for len in [0, 1, 5, (2 << 20) + 3, 3 << 20] {
            let mut t = zeroed_table::<u16>(len);
            assert_eq!(t.len(), len);
            assert!(t.iter().all(|&x| x == 0));
            t.fill(7);
            t.push(9);
            assert_eq!(t.len(), len + 1);
            assert!(t[..len].iter().all(|&x| x == 7));
        }
        let wide = zeroed_table::<u32>(1 << 21);
        assert!(wide.iter().all(|&x| x == 0));
    }

    #[test]
    fn a_table_vec_is_empty_with_its_room() {
        let t: Vec<u32> = table_vec(1 << 22);
        assert!(t.is_empty());
        assert!(t.capacity() >= 1 << 22);
    }
}
