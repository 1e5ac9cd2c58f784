//! The steer sweep of the tests that compare a steer change at a kept state with a fresh
//! evaluation (tests/core.rs for the single unit, tests/articulated.rs for the
//! tractor-semitrailer): the steers, and what a refusal must look like.

use tanker_slosh::Error;

/// Steers +-10^e rad for e = 0..=308 with their exponent: through the bound that shows the outputs
/// finite without computing them, past it, and into overflow.
pub fn steers_to_overflow() -> impl Iterator<Item = (i32, f64)> {
    (0..=308).flat_map(|e| [1.0, -1.0].map(move |sign| (e, sign * 10f64.powi(e))))
}

/// A steer change the kept model refused: refused as an output overflow, and refused by a fresh
/// evaluation of the same state and inputs too (`fresh`); `case` names it.
pub fn assert_refused_as_fresh(err: &Error, fresh: &Result<(), Error>, case: &str) {
    assert!(
        matches!(err, Error::NonFiniteOutput { .. }),
        "{case}: {err:?}"
    );
    assert!(fresh.is_err(), "{case}: a fresh evaluation accepts it");
}
