//! The machine's memory latency, the floor under a single table lookup
//! that misses the caches: a pointer chase over random 64-byte lines of a
//! buffer (each load's address is the previous load's value, so nothing
//! overlaps), at sizes inside L2, the size of the Jakob 2019 node table
//! (50 MB) and far beyond, on 2 MiB pages where the kernel grants them (as
//! the table asks for).  `cargo run --release --example memory_latency`.
#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

fn main() {
    for mb in [2usize, 50, 400] {
        let lines = mb * 1024 * 1024 / 64;
        let mut next: Vec<usize> = Vec::with_capacity(lines * 8);
        #[cfg(target_os = "linux")]
        {
            const HUGE: usize = 2 << 20;
            let start = next.as_mut_ptr() as usize;
            let end = start + next.capacity() * std::mem::size_of::<usize>();
            let (a, b) = (start.div_ceil(HUGE) * HUGE, end / HUGE * HUGE);
            if a < b {
                // SAFETY: [a, b) is inside next's allocation; the hint only
                // changes how it is backed.
                unsafe { libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_HUGEPAGE) };
            }
        }
        next.resize(lines * 8, 0);
        // One random cycle through all lines (Fisher-Yates, xorshift).
        let mut order: Vec<usize> = (0..lines).collect();
        let mut rng = Rng::xorshift64(0x9e37_79b9_7f4a_7c15);
        for i in (1..lines).rev() {
            order.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        for w in 0..lines {
            next[order[w] * 8] = order[(w + 1) % lines] * 8;
        }
        let steps = 2_000_000;
        let mut p = 0usize;
        let start = std::time::Instant::now();
        for _ in 0..steps {
            p = next[p];
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
        println!("{mb:>4} MB: {ns:6.1} ns per dependent load");
        std::hint::black_box(p);
    }
}
