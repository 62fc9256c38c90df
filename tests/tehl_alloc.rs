//! The line solver allocates nothing per solve: every buffer is made in `LineSolver::new`
//! (the chain calls it thousands of times per operating point). A counting global allocator
//! that counts only on the thread that switched counting on (the test harness's own threads
//! allocate at any time).

use gearsweep::config::{LubricantConfig, SolidsConfig, TehlConfig};
use gearsweep::tehl::reference::study_point_cases;
use gearsweep::tehl::{LineContact, LineSolver, Lubricant, PointSolver, Temperature};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(|c| c.get()) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solves_allocate_nothing() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut s = LineSolver::new(&TehlConfig::default());
    let a = LineContact {
        load_n_per_m: 531e3,
        radius_m: 0.0279,
        u_e: 2.6502,
        u_s: 1.1992,
    };
    let b = LineContact {
        load_n_per_m: 471.6e3,
        radius_m: 0.0395,
        u_e: 3.1268,
        u_s: 1.1362,
    };
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let f1 = s.solve(&a, &lub, Temperature::Isothermal).unwrap();
    let f2 = s.solve(&a, &lub, Temperature::Thermal).unwrap();
    let f3 = s.solve_warm(&b, &lub, Temperature::Thermal).unwrap();
    let (f4, k) = s
        .solve_with_tangent(&b, &lub, Temperature::Isothermal)
        .unwrap();
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations during the solves");
    // each solve converged to the configured tolerance, and the warm start changed the contact
    for f in [&f1, &f2, &f3, &f4] {
        assert!(f.step_p < 1e-6 && f.residual_load.abs() < 1e-6, "{f:?}");
    }
    assert!(f3.contact == b && f1.contact == a && k > 0.0);
}

/// The point solver neither: its levels, FFT plans and scratch, thermal work space and
/// convergence history are made in `PointSolver::new` (a coarse grid keeps the test short).
#[test]
fn point_solves_allocate_nothing() {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut cfg = TehlConfig::default();
    cfg.point.nodes = 33;
    cfg.point.levels = Some(2);
    let mut s = PointSolver::new(&cfg);
    let [(_, a), (_, b)] = study_point_cases(10.0);
    s.solve(&a, &lub, Temperature::Thermal).unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let r1 = s.solve(&b, &lub, Temperature::Isothermal);
    let r2 = s.solve(&a, &lub, Temperature::Thermal);
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    r1.unwrap();
    r2.unwrap();
    assert_eq!(after - before, 0, "allocations during point solves");
}
