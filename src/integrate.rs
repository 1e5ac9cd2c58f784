//! Embedded Runge-Kutta integrator with error control: Dormand-Prince 5(4) (no paper equation; it
//! integrates the equations of motion of MODEL.md sections 4 and 5).
//!
//! Fixed-size state vectors (`SVector<f64, N>`): no heap allocation per step. The next step-size
//! proposal is part of the integrator's state so that a saved and restored model continues
//! bit-for-bit. Inputs are held constant over one [`Dopri5::advance`] call (as an FMU does over a
//! communication step), so the first-same-as-last stage is reused only inside one call.

use nalgebra::SVector;

/// Why an integration failed. The caller's state is left untouched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegrationError {
    /// The right-hand side produced NaN or infinity at time `t`.
    NonFinite { t: f64 },
    /// The step size fell below the smallest representable progress at time `t`.
    StepTooSmall { t: f64, h: f64 },
}

impl std::fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NonFinite { t } => write!(f, "the equations of motion became non-finite at t = {t} s"),
            Self::StepTooSmall { t, h } => {
                write!(f, "the integrator step fell to h = {h:e} s at t = {t} s (stiff or singular)")
            }
        }
    }
}

impl std::error::Error for IntegrationError {}

/// Work done by one [`Dopri5::advance`] call.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    pub accepted: u32,
    pub rejected: u32,
    pub evaluations: u32,
}

// Dormand-Prince 5(4) coefficients.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: b - b_hat.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Dormand-Prince 5(4) with a relative tolerance, an absolute floor and a maximum step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step [s].
    pub max_step: f64,
    /// Proposed size of the next step [s] (0: choose an initial step).
    pub h_next: f64,
}

impl Dopri5 {
    /// A fresh integrator; the absolute tolerance is `rtol * atol_scale`.
    pub fn new(rtol: f64, atol: f64, max_step: f64) -> Self {
        Self { rtol, atol, max_step, h_next: 0.0 }
    }

    /// Forgets the step-size history (as after a reset).
    pub fn restart(&mut self) {
        self.h_next = 0.0;
    }

    fn error_norm<const N: usize>(&self, x0: &SVector<f64, N>, x1: &SVector<f64, N>, e: &SVector<f64, N>) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.atol + self.rtol * x0[i].abs().max(x1[i].abs());
            let r = e[i] / sc;
            s += r * r;
        }
        (s / N as f64).sqrt()
    }

    /// Integrates x' = f(t, x) from `*t` to `t_end` (> `*t`), updating `t` and `x` only on success.
    pub fn advance<const N: usize, F>(
        &mut self,
        mut f: F,
        t: &mut f64,
        x: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<StepStats, IntegrationError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let mut stats = StepStats::default();
        let mut tc = *t;
        let mut xc = *x;
        let mut k1 = f(tc, &xc);
        stats.evaluations += 1;
        if !k1.iter().all(|v| v.is_finite()) {
            return Err(IntegrationError::NonFinite { t: tc });
        }
        let mut h = if self.h_next > 0.0 { self.h_next } else { self.initial_step(&xc, &k1) };
        h = h.min(self.max_step);
        let mut last_rejected = false;
        loop {
            let remaining = t_end - tc;
            // Finish exactly at t_end: stretch a step by up to 1% rather than leave a sliver.
            let hs = if h * 1.01 >= remaining { remaining } else { h };
            if hs < remaining && hs <= 1e-14 * tc.abs().max(1.0) {
                return Err(IntegrationError::StepTooSmall { t: tc, h: hs });
            }
            let k2 = f(tc + C2 * hs, &(xc + k1 * (hs * A21)));
            let k3 = f(tc + C3 * hs, &(xc + (k1 * A31 + k2 * A32) * hs));
            let k4 = f(tc + C4 * hs, &(xc + (k1 * A41 + k2 * A42 + k3 * A43) * hs));
            let k5 = f(tc + C5 * hs, &(xc + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * hs));
            let k6 = f(tc + hs, &(xc + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * hs));
            let xn = xc + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * hs;
            let k7 = f(tc + hs, &xn);
            stats.evaluations += 6;
            let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * hs;
            let err = self.error_norm(&xc, &xn, &e);
            if !err.is_finite() || !xn.iter().all(|v| v.is_finite()) {
                // Treat as a rejected step with a strong cut; give up if it cannot recover.
                stats.rejected += 1;
                h = hs * 0.1;
                last_rejected = true;
                if h <= 1e-12 * tc.abs().max(1.0) {
                    return Err(IntegrationError::NonFinite { t: tc });
                }
                continue;
            }
            // Step-size proposal (standard controller, safety 0.9, factor bounds [0.2, 5]).
            let fac = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            if err <= 1.0 {
                stats.accepted += 1;
                tc = if hs == remaining { t_end } else { tc + hs };
                xc = xn;
                k1 = k7;
                let fac = if last_rejected { fac.min(1.0) } else { fac };
                last_rejected = false;
                // Keep the proposal of the last full step (not the shortened final one).
                let proposal = (hs * fac).min(self.max_step);
                if hs == remaining {
                    self.h_next = if hs < h { h } else { proposal };
                    break;
                }
                h = proposal;
            } else {
                stats.rejected += 1;
                last_rejected = true;
                h = hs * fac.min(1.0);
            }
        }
        *t = tc;
        *x = xc;
        Ok(stats)
    }

    fn initial_step<const N: usize>(&self, x: &SVector<f64, N>, k1: &SVector<f64, N>) -> f64 {
        // Hairer-Norsett-Wanner style estimate, order 5.
        let mut d0 = 0.0;
        let mut d1 = 0.0;
        for i in 0..N {
            let sc = self.atol + self.rtol * x[i].abs();
            d0 += (x[i] / sc).powi(2);
            d1 += (k1[i] / sc).powi(2);
        }
        let (d0, d1) = ((d0 / N as f64).sqrt(), (d1 / N as f64).sqrt());
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-4 } else { 0.01 * d0 / d1 };
        let h1 = if d1 <= 1e-15 { 1e-3 } else { (0.01 / d1).powf(0.2) };
        h0.max(1e-6).min(h1.max(1e-6)).min(self.max_step)
    }
}
