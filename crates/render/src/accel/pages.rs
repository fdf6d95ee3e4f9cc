//! Large arrays on transparent huge pages (Linux), for the BVH's nodes and packets.
//!
//! At a million triangles the BVH is tens of megabytes and an incoherent ray touches a few dozen
//! scattered cache lines of it: with 4 KiB pages nearly every one of those loads also misses the TLB.
//! Backing the arrays with 2 MiB pages (as Embree does) removes most of those misses. Where the system
//! offers transparent huge pages only on request (`madvise` mode, the common default), the request is
//! `madvise(MADV_HUGEPAGE)` on the untouched allocation before it is filled. It is advice only: the
//! contents, and so every result, are the same with or without it.

/// An empty vector with room for `capacity` elements, its untouched allocation advised to use huge
/// pages (allocations below 2 MiB, and systems other than Linux, get no advice).
pub(crate) fn huge_vec<T>(capacity: usize) -> Vec<T> {
    let mut v: Vec<T> = Vec::with_capacity(capacity);
    advise_huge(v.as_mut_ptr().cast::<u8>(), capacity * size_of::<T>());
    v
}

#[cfg(target_os = "linux")]
fn advise_huge(p: *mut u8, bytes: usize) {
    const HUGE: usize = 2 << 20;
    // Only whole 2 MiB-aligned ranges can be huge pages.
    let start = (p as usize).next_multiple_of(HUGE);
    let end = (p as usize + bytes) & !(HUGE - 1);
    if end > start {
        // SAFETY: the range lies inside an allocation this function's caller owns and has not yet
        // written; MADV_HUGEPAGE changes only how the kernel backs it, never its contents. A failure
        // (a kernel without THP) is ignored: the advice is optional.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_p: *mut u8, _bytes: usize) {}
