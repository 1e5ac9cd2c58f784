//! fmi2DoStep allocates nothing: a counting global allocator watches 500 steps of a turn that
//! lifts a wheel (so the event is logged through the host's logger, too) with debug logging on,
//! then 2,000 steps of a master's loop (fmi2SetReal of the steer, fmi2DoStep of 1 ms, fmi2GetReal
//! of two outputs). One test, because the counter is global to the process.

use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{c_char, c_void, CString};
use std::ptr;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::by_name;

struct Counting;
static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::SeqCst) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if COUNTING.load(Ordering::SeqCst) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

static LOGGED: AtomicUsize = AtomicUsize::new(0);

/// Six-argument stand-in for the variadic logger (format "%s" + one char*; see tests/fmi2_api.rs).
unsafe extern "C" fn logger(
    _: *mut c_void,
    _: *const c_char,
    _: Fmi2Status,
    _: *const c_char,
    _: *const c_char,
    _: *const c_char,
) {
    LOGGED.fetch_add(1, Ordering::SeqCst);
}

#[test]
fn do_step_does_not_allocate() {
    // The counter sees allocations at all.
    COUNTING.store(true, Ordering::SeqCst);
    let probe = std::hint::black_box(vec![1u8; 16]);
    COUNTING.store(false, Ordering::SeqCst);
    drop(probe);
    assert_eq!(ALLOCATIONS.swap(0, Ordering::SeqCst), 1);
    type Six = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        Fmi2Status,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    let f: Six = logger;
    let cb = Fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Six, Fmi2CallbackLogger>(f) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: ptr::null_mut(),
    };
    let name = CString::new("alloc").unwrap();
    let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            c"file:///tmp/TankerSlosh/resources".as_ptr(),
            &cb,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        let steer = by_name("steer").unwrap().vr;
        assert_eq!(fmi2SetReal(c, &steer, 1, &0.1), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let before = LOGGED.load(Ordering::SeqCst);
        let mut t = 0.0;
        COUNTING.store(true, Ordering::SeqCst);
        let mut warnings = 0;
        for _ in 0..500 {
            let s = fmi2DoStep(c, t, 0.01, 1);
            assert!(s == Fmi2Status::Ok || s == Fmi2Status::Warning);
            warnings += (s == Fmi2Status::Warning) as usize;
            t += 0.01;
        }
        COUNTING.store(false, Ordering::SeqCst);
        assert_eq!(
            ALLOCATIONS.load(Ordering::SeqCst),
            0,
            "fmi2DoStep allocated"
        );
        assert_eq!(warnings, 1, "the wheel lift happened and was reported");
        assert_eq!(LOGGED.load(Ordering::SeqCst) - before, 1);

        // A master's loop: the steer changes every step.
        let outs = [
            by_name("roll_angle").unwrap().vr,
            by_name("load_transfer_ratio").unwrap().vr,
        ];
        let mut y = [0.0; 2];
        COUNTING.store(true, Ordering::SeqCst);
        for k in 0..2000 {
            let u = 0.05 * (k as f64 * 1e-3).sin();
            assert_eq!(fmi2SetReal(c, &steer, 1, &u), Fmi2Status::Ok);
            assert!(matches!(
                fmi2DoStep(c, t, 1e-3, 1),
                Fmi2Status::Ok | Fmi2Status::Warning
            ));
            assert_eq!(
                fmi2GetReal(c, outs.as_ptr(), 2, y.as_mut_ptr()),
                Fmi2Status::Ok
            );
            t += 1e-3;
        }
        COUNTING.store(false, Ordering::SeqCst);
        assert_eq!(
            ALLOCATIONS.load(Ordering::SeqCst),
            0,
            "the SetReal/DoStep/GetReal loop allocated"
        );
        assert!(y.iter().all(|v| v.is_finite()));
        fmi2FreeInstance(c);
    }
}
