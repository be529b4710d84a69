//! No allocation in the per-step hot path: a counting global allocator watches
//! `World::step` on warmed-up walking worlds.
#![allow(unsafe_code)] // A global allocator cannot be written without `unsafe`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

use footwork_bench::{pool, scenes};

/// Counts allocations made by threads that opted in (so the test harness's own threads
/// do not disturb the count), and by rayon workers while `COUNT_ALL` is set.
struct Counting;

static ALLOCS: AtomicU64 = AtomicU64::new(0);
static COUNT_ALL: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

thread_local! {
    static COUNT_HERE: Cell<bool> = const { Cell::new(false) };
}

fn counting() -> bool {
    COUNT_ALL.load(Ordering::Relaxed) || COUNT_HERE.try_with(|c| c.get()).unwrap_or(false)
}

// SAFETY: forwards every call to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if counting() {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if counting() {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counting() {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = ALLOCS.load(Ordering::SeqCst);
    COUNT_HERE.with(|c| c.set(true));
    f();
    COUNT_HERE.with(|c| c.set(false));
    ALLOCS.load(Ordering::SeqCst) - before
}

// One test function, so no other test thread allocates while COUNT_ALL is set.
#[test]
fn stepping_a_walking_world_allocates_nothing() {
    // Sequential worlds (below the core's parallel threshold): every leg model, and the
    // bridge (feet on planks hand impulses back to the world).
    for (name, world) in [
        (
            "impulse, 1",
            scenes::walking_crowd(1, scenes::Legs::Impulse),
        ),
        (
            "impulse, 50",
            scenes::walking_crowd(50, scenes::Legs::Impulse),
        ),
        (
            "spring, 50",
            scenes::walking_crowd(50, scenes::Legs::SpringDamper),
        ),
        (
            "point mass, 50",
            scenes::walking_crowd(50, scenes::Legs::ImpulsePointMass),
        ),
        ("bridge", scenes::bridge_walk(40)),
    ] {
        let mut w = world;
        w.step_n(50).unwrap();
        let steps_before = w.characters().iter().map(|c| c.state.steps).sum::<u32>();
        let n = allocations_during(|| w.step_n(300).unwrap());
        assert_eq!(n, 0, "{name}: {n} allocations in 300 steps");
        let steps_after = w.characters().iter().map(|c| c.state.steps).sum::<u32>();
        assert!(steps_after > steps_before, "{name}: nobody stepped");
    }

    // A parallel crowd stepped by a rayon pool from inside the pool (as a host does with
    // `install`): the core's own work allocates nothing; rayon's scheduler may, so count
    // every thread and allow nothing either, after a warm-up that lets rayon size its queues.
    let p = pool(2);
    let mut w = scenes::walking_crowd(256, scenes::Legs::Impulse);
    p.install(|| w.step_n(100).unwrap());
    COUNT_ALL.store(true, Ordering::SeqCst);
    let before = ALLOCS.load(Ordering::SeqCst);
    p.install(|| w.step_n(200).unwrap());
    let n = ALLOCS.load(Ordering::SeqCst) - before;
    COUNT_ALL.store(false, Ordering::SeqCst);
    assert_eq!(n, 0, "parallel crowd: {n} allocations in 200 steps");
}
