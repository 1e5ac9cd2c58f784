//! fmi2DoStep allocates nothing: a counting global allocator watches 500 steps of a turn that
//! lifts a wheel (so the event is logged through the host's logger, too) with debug logging on,
//! then 2,000 steps of a master's loop (fmi2SetReal of the steer, fmi2DoStep of 1 ms, fmi2GetReal
//! of two outputs). Allocations are counted on the test's own thread only.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_void, CString};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::structure::{N_EVENT_INDICATORS, N_STATES};
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::by_name;

struct Counting;

thread_local! {
    /// Counting is per thread: the test harness's own threads (and the other test) may allocate
    /// at any time.
    static ON: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// The calling thread's count of allocations made while counting was on.
struct Allocations;
impl Allocations {
    fn fetch_add(&self, n: usize, _: Ordering) {
        let _ = COUNT.try_with(|c| c.set(c.get() + n));
    }
    fn load(&self, _: Ordering) -> usize {
        COUNT.with(|c| c.get())
    }
    fn swap(&self, v: usize, _: Ordering) -> usize {
        COUNT.with(|c| c.replace(v))
    }
}
static ALLOCATIONS: Allocations = Allocations;

/// Turns counting on or off for the calling thread.
struct Counter;
impl Counter {
    fn store(&self, on: bool, _: Ordering) {
        ON.with(|c| c.set(on));
    }
}
static COUNTING: Counter = Counter;

/// `n` master steps of 1 ms of instance `c` from time `*t`, each after `set(k)`, reading `outs`
/// after each: the allocations counted so far and the outputs read last.
unsafe fn counted_steps<const N: usize>(
    c: Fmi2Component,
    t: &mut f64,
    outs: &[u32; N],
    n: usize,
    set: &dyn Fn(usize),
) -> (usize, [f64; N]) {
    let mut y = [0.0; N];
    COUNTING.store(true, Ordering::SeqCst);
    for k in 0..n {
        set(k);
        assert!(matches!(
            fmi2DoStep(c, *t, 1e-3, 1),
            Fmi2Status::Ok | Fmi2Status::Warning
        ));
        assert_eq!(
            fmi2GetReal(c, outs.as_ptr(), N, y.as_mut_ptr()),
            Fmi2Status::Ok
        );
        *t += 1e-3;
    }
    COUNTING.store(false, Ordering::SeqCst);
    (ALLOCATIONS.load(Ordering::SeqCst), y)
}

fn counting() -> bool {
    ON.try_with(|c| c.get()).unwrap_or(false)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if counting() {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if counting() {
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
        // The wheel lift, and the loss of validity once per limit it breaks (docs/limits.md: tyre
        // slip, roll angle, wheel lift; the pendulum may stay inside its range).
        let logged = LOGGED.load(Ordering::SeqCst) - before;
        assert!((2..=5).contains(&logged), "{logged} messages");

        // A master's loop: the steer changes every step.
        let outs = [
            by_name("roll_angle").unwrap().vr,
            by_name("load_transfer_ratio").unwrap().vr,
        ];
        let (n, mut y) = counted_steps(c, &mut t, &outs, 2000, &|k| {
            let u = 0.05 * (k as f64 * 1e-3).sin();
            assert_eq!(fmi2SetReal(c, &steer, 1, &u), Fmi2Status::Ok);
        });
        assert_eq!(n, 0, "the SetReal/DoStep/GetReal loop allocated");
        assert!(y.iter().all(|v| v.is_finite()));
        fmi2FreeInstance(c);

        // Model Exchange: a host's explicit Euler loop (time, states, derivatives, event
        // indicators, outputs, one directional derivative per step) allocates nothing either.
        let c = fmi2Instantiate(
            name.as_ptr(),
            FMI2_MODEL_EXCHANGE,
            guid.as_ptr(),
            c"file:///tmp".as_ptr(),
            &cb,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2SetReal(c, &steer, 1, &0.05), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2EnterContinuousTimeMode(c), Fmi2Status::Ok);
        let (mut x, mut dx, mut z, mut dd) = (
            [0.0; N_STATES],
            [0.0; N_STATES],
            [0.0; N_EVENT_INDICATORS],
            [0.0; 2],
        );
        let der_r = by_name("der(yaw_rate)").unwrap().vr;
        let unknowns = [der_r, outs[1]];
        let mut t = 0.0;
        COUNTING.store(true, Ordering::SeqCst);
        for _ in 0..2000 {
            assert_eq!(
                fmi2GetDerivatives(c, dx.as_mut_ptr(), N_STATES),
                Fmi2Status::Ok
            );
            for (xi, di) in x.iter_mut().zip(dx) {
                *xi += 1e-4 * di;
            }
            t += 1e-4;
            assert_eq!(fmi2SetTime(c, t), Fmi2Status::Ok);
            assert_eq!(
                fmi2SetContinuousStates(c, x.as_ptr(), N_STATES),
                Fmi2Status::Ok
            );
            assert_eq!(
                fmi2GetEventIndicators(c, z.as_mut_ptr(), N_EVENT_INDICATORS),
                Fmi2Status::Ok
            );
            assert_eq!(
                fmi2GetReal(c, outs.as_ptr(), 2, y.as_mut_ptr()),
                Fmi2Status::Ok
            );
            assert_eq!(
                fmi2GetDirectionalDerivative(
                    c,
                    unknowns.as_ptr(),
                    2,
                    &steer,
                    1,
                    &1.0,
                    dd.as_mut_ptr()
                ),
                Fmi2Status::Ok
            );
        }
        COUNTING.store(false, Ordering::SeqCst);
        assert_eq!(
            ALLOCATIONS.load(Ordering::SeqCst),
            0,
            "the Model Exchange loop allocated"
        );
        assert!(x.iter().chain(&z).chain(&dd).all(|v| v.is_finite()) && x[1] != 0.0);
        fmi2FreeInstance(c);
    }
}

/// The tractor tank-semitrailer (`vehicle = tractor_semitrailer`, four individual fills) in a
/// master's loop allocates nothing either: fmi2SetReal of the steer, fmi2DoStep of 1 ms,
/// fmi2GetReal of three outputs, 1,999 times after a first step of the same length; and then with
/// `fill_1` changed before each of 500 steps (a tank being drained).
#[test]
fn tractor_semitrailer_do_step_does_not_allocate() {
    let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
    let cb = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: ptr::null_mut(),
    };
    let vr = |n: &str| by_name(n).unwrap().vr;
    unsafe {
        let c = fmi2Instantiate(
            c"alloc".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(
            fmi2SetInteger(
                c,
                [vr("vehicle"), vr("compartment_fills")].as_ptr(),
                2,
                [2, 2].as_ptr()
            ),
            Fmi2Status::Ok
        );
        let fills = [vr("fill_1"), vr("fill_2"), vr("fill_3"), vr("fill_4")];
        assert_eq!(
            fmi2SetReal(c, fills.as_ptr(), 4, [0.8, 0.0, 0.8, 0.5].as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let steer = vr("steer");
        let outs = [
            vr("roll_angle_3"),
            vr("load_transfer_ratio"),
            vr("articulation_angle"),
        ];
        // The exponential stepper builds its matrices on the first step (docs/model.md section
        // 8.8): that step allocates, once; later rebuilds (a new fill) reuse that storage. The
        // master's loop after it must not allocate.
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), Fmi2Status::Ok);
        let mut t = 1e-3;
        let (n, y) = counted_steps(c, &mut t, &outs, 1999, &|k| {
            let u = 0.05 * ((k + 1) as f64 * 1e-3).sin();
            assert_eq!(fmi2SetReal(c, &steer, 1, &u), Fmi2Status::Ok);
        });
        assert!(y.iter().all(|v| v.is_finite()));
        assert!(y[2].abs() > 0.0, "the semitrailer articulates");
        assert_eq!(
            n, 0,
            "the tractor-semitrailer's SetReal/DoStep/GetReal loop allocated"
        );
        // A tank drained at every step: each step rebuilds the stepper's matrices, in place.
        let (n, y) = counted_steps(c, &mut t, &outs, 500, &|k| {
            let fill = 0.8 - 1e-4 * k as f64;
            assert_eq!(fmi2SetReal(c, &fills[0], 1, &fill), Fmi2Status::Ok);
        });
        assert!(y.iter().all(|v| v.is_finite()));
        fmi2FreeInstance(c);
        assert_eq!(
            n, 0,
            "a fill change at every step (a drained tank) allocated"
        );
    }
}
