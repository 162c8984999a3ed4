//! The design loop allocates nothing (docs/models.md, "Design optimisation"): after a
//! thread's first evaluation, `Design::cost` of a layout of up to 8 contacts under least
//! squares (over every heading or sampled headings) makes no heap allocation. Counted by a global allocator that
//! counts this thread's allocations.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use rand::{Rng, SeedableRng};
use spheredrive::problem;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is passed to the system allocator unchanged; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above, that is from the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        // SAFETY: as for `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|a| a.get())
}

/// Free templates of 3 and 8 contacts of every kind, exact and tangent drive, fixed spin,
/// a spin list and free spin (tangent), every heading and sampled headings, with holding and
/// separation constraints.
#[test]
fn the_design_cost_allocates_nothing_after_the_first_call() {
    let roller =
        |kind: &str| format!("    - {{azimuth: [0, 360], elevation: [-60, 70], tilt: [-90, 90], kind: {kind}}}\n");
    let kinds = ["roller", "omni", "support", "roller", "roller", "omni", "roller", "roller"];
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    for (count, drive, spin, headings) in [
        (3, "exact", "0", "all"),
        (8, "exact", "0", "all"),
        (3, "tangent", "2", "all"),
        (8, "exact", "[-4, 0, 4]", "all"),
        // Free spin under `exact` is chosen per command (the least peak slip, not linear in the
        // command), so that design goes through the evaluation: free spin here under `tangent`.
        (3, "tangent", "free", "all"),
        (3, "exact", "1", "{count: 72}"),
        (8, "tangent", "0", "{from: 0, to: 180, count: 30}"),
    ] {
        let rollers: String = kinds[..count].iter().map(|k| roller(k)).collect();
        let text = format!(
            "sphere: {{radius: 0.1}}\nmodel: {{slip: least-squares, drive: {drive}}}\ncommands: {{speed: 1.0, headings: {headings}, spin: {spin}}}\ndesign:\n  rollers:\n{rollers}  constraints: {{holding: [-50, 60], min_separation: 20}}\n"
        );
        let design = problem::parse(&text).unwrap().design().cloned().unwrap();
        let points: Vec<Vec<f64>> =
            (0..200).map(|_| design.bounds().iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect()).collect();
        let first = design.cost(&points[0]);
        assert!(first.is_finite());
        let before = allocations();
        let total: f64 = points.iter().map(|p| design.cost(p)).sum();
        let made = allocations() - before;
        assert!(total.is_finite());
        assert_eq!(
            made, 0,
            "{count} contacts, {drive}, spin {spin}, headings {headings}: {made} allocations in 200 costs"
        );
    }
}
