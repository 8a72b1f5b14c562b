//! Ticks never touch the heap: a counting global allocator around the tick calls, both
//! for the core `Controller::tick` (every controller, f32 and f64, 1 to 32 neighbours)
//! and for the simulator's call path (`AgentController::tick`, which also fills the
//! reused `TickRecord` buffers).

#[path = "../benches/support/mod.rs"]
mod support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use formation_core::{Controller, Real};
use formation_sim::agent::TickRecord;
use formation_sim::kinds::build_controller;
use support::{Case, DT, NEIGHBOURS, c};

/// The system allocator, counting the allocations of the current thread (tests run on
/// several threads; only the measured thread's count matters).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

#[allow(unsafe_code)]
// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

fn core_ticks_do_not_allocate<T: Real, C: Controller<T>>(name: &str, build: fn() -> C, obstacles: &[usize]) {
    for (m, n) in obstacles.iter().flat_map(|&m| NEIGHBOURS.map(|n| (m, n))) {
        let case = Case::<T>::new(n, m);
        let mut ctrl = build();
        let dt = c::<T>(DT);
        let count = allocations_during(|| {
            for _ in 0..100 {
                std::hint::black_box(ctrl.tick(&case.observation(), dt));
            }
        });
        assert_eq!(count, 0, "{name} with {n} neighbours and {m} obstacles allocated {count} times in 100 ticks");
    }
}

#[test]
fn counting_allocator_sees_allocations() {
    assert!(allocations_during(|| drop(std::hint::black_box(vec![1_u8; 64]))) >= 1);
}

#[test]
fn core_ticks_never_allocate() {
    macro_rules! check {
        ($name:ident, $obstacles:expr) => {
            core_ticks_do_not_allocate::<f32, _>(
                concat!(stringify!($name), " f32"),
                support::$name::<f32>,
                &$obstacles,
            );
            core_ticks_do_not_allocate::<f64, _>(
                concat!(stringify!($name), " f64"),
                support::$name::<f64>,
                &$obstacles,
            );
        };
    }
    for_each_controller!(check);
}

#[test]
fn simulator_ticks_never_allocate_once_their_buffers_exist() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/p0_collision_free_formation.toml");
    let scenario = formation_sim::Scenario::from_file(path).unwrap_or_else(|e| panic!("{e}"));
    for i in 0..scenario.agents.len() {
        let mut ctrl = build_controller(&scenario, i).unwrap_or_else(|e| panic!("{e}"));
        let case = Case::<f64>::new(9, 0);
        let mut record = TickRecord::default();
        // the first tick sizes the record's term buffers, once per run
        ctrl.tick(&case.observation(), DT, &mut record);
        let count = allocations_during(|| {
            for _ in 0..100 {
                ctrl.tick(&case.observation(), DT, &mut record);
            }
        });
        assert_eq!(count, 0, "agent {i}: the simulator's tick path allocated {count} times in 100 ticks");
    }
}
