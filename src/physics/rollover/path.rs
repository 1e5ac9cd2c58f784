//! Path tracing of the quasi-static roll-plane equilibrium (docs/model.md section 3): at a given
//! trailer roll th_s3 the five equations other than the trailer's are linear in the other angles
//! for fixed a_y and are eliminated exactly (5x5 per lift-off state), leaving Newton in a_y alone;
//! the path is continued in th_s3 through lift-offs and landings (located by root finding), folds
//! and peaks of a_y, up to the point where axles 2 and 3 have both lifted.

use super::amplification::{amplification_raw, tank_index, AMPLIFICATION_FITS};
use super::quasi_static::*;
use super::semitrailer::{compute_loads, N_COMPARTMENTS};
use crate::tank::{height_fraction, CentroidMethod};
use crate::G;

/// Liquid with one fill (compartments of equal fill are merged).
#[derive(Clone, Copy)]
struct Group {
    w: f64,
    bcg: f64,
    hcg0: f64,
    d_h: f64,
}

/// Affine solution of the five linear rows for one lift-off state:
/// [s1, s2, u1, u2, u3] = r0 + ra a + rp p.
#[derive(Clone, Copy)]
struct Branch {
    set: [bool; 3],
    r0: [f64; 5],
    ra: [f64; 5],
    rp: [f64; 5],
}

#[derive(Clone, Copy, Default)]
struct LiquidFlags {
    capped: bool,
    clamped: bool,
}

/// f (trailer equation with the other rows eliminated) and its partials at (a, p).
#[derive(Clone, Copy)]
struct Eval {
    f: f64,
    fa: f64,
    fp: f64,
}

/// A converged point on the current branch.
#[derive(Clone, Copy)]
struct PathPoint {
    /// Trailer roll th_s3 [rad]: the path parameter.
    th_s3: f64,
    /// Lateral acceleration a_y [g].
    a_y: f64,
    /// Slope of the path da_y/dth_s3 [g/rad].
    slope: f64,
}

/// The roll-plane equations (10)-(11) of one scenario, assembled once: stiffnesses, loads times
/// heights, lift-off limits and the liquid groups; it solves and traces the equilibrium path.
pub(super) struct RollPlane {
    method: Method,
    centroid: CentroidMethod,
    fits: &'static [[f64; 6]; 4],
    ratio: f64,
    b: f64,
    groups: [Group; N_COMPARTMENTS],
    n_groups: usize,
    z0: f64,
    a1: f64,
    a2: f64,
    a3: f64,
    kf: [f64; 3],
    kt: [f64; 3],
    ktr: f64,
    kc: f64,
    bu: [f64; 3],
    cu: [f64; 3],
    lim: [f64; 3],
}

const NEWTON_TOL: f64 = 1e-12;
const MAX_EVENTS: usize = 32;

impl RollPlane {
    pub(super) fn new(sc: &Scenario) -> Self {
        let v = &sc.vehicle;
        let sec = sc.tank.section();
        let ld = compute_loads(v, &sec, &sc.fills);
        let hrc = v.roll_centre_heights();
        let (z_fr, z_52, z_53) = (v.h_5 - hrc[0], v.h_5 - hrc[1], v.h_5 - hrc[2]);
        let mut groups = [Group {
            w: 0.0,
            bcg: 0.0,
            hcg0: 0.0,
            d_h: 0.0,
        }; N_COMPARTMENTS];
        let mut n_groups = 0;
        for c in 0..N_COMPARTMENTS {
            if ld.w_liquid[c] == 0.0 {
                continue;
            }
            if let Some(g) = groups[..n_groups]
                .iter_mut()
                .find(|g| g.d_h == height_fraction(sc.fills[c]))
            {
                g.w += ld.w_liquid[c];
                continue;
            }
            let lv = sec.level_at_height(height_fraction(sc.fills[c]));
            groups[n_groups] = Group {
                w: ld.w_liquid[c],
                bcg: lv.b_cg,
                hcg0: lv.h_cg0,
                d_h: lv.height_fraction,
            };
            n_groups += 1;
        }
        let zu = v.z_u();
        let rt = v.r_t();
        let tr = v.track();
        Self {
            method: sc.method,
            centroid: sc.centroid,
            fits: &AMPLIFICATION_FITS[tank_index(sc.tank)],
            ratio: sec.aspect_ratio(),
            b: sec.b,
            groups,
            n_groups,
            z0: v.tank_bottom - hrc[2],
            a1: G * v.m_f * v.z_r1 + ld.w_fr * z_fr,
            a2: G * v.m_r * v.z_r2 + (ld.w_5 - ld.w_fr) * z_52,
            a3: G * v.m_t * v.z_r3 - ld.w_5 * z_53,
            kf: v.k_f(),
            kt: v.k_t(),
            ktr: v.k_tr,
            kc: v.k_c,
            bu: std::array::from_fn(|i| ld.w_s[i] * zu[i]),
            cu: std::array::from_fn(|i| ld.w[i] * rt[i]),
            lim: std::array::from_fn(|i| ld.w[i] * tr[i] / 2.0),
        }
    }

    fn branch(&self, set: [bool; 3]) -> Branch {
        let (kf, ktr, kc) = (self.kf, self.ktr, self.kc);
        let kt = |i: usize| if set[i] { 0.0 } else { self.kt[i] };
        // Rows E1, E2, E4, E5, E6 (docs/model.md (10) rows 1-2 and (11)); columns s1, s2, u1, u2, u3.
        let mut k = [
            [self.a1 - kf[0] - ktr, ktr, kf[0], 0.0, 0.0],
            [ktr, self.a2 - kf[1] - ktr - kc, 0.0, kf[1], 0.0],
            [kf[0], 0.0, -kf[0] + self.bu[0] - kt(0), 0.0, 0.0],
            [0.0, kf[1], 0.0, -kf[1] + self.bu[1] - kt(1), 0.0],
            [0.0, 0.0, 0.0, 0.0, -kf[2] + self.bu[2] - kt(2)],
        ];
        // Right-hand sides: K r = -(c + Ka a + Kp p).
        let lifted = |i: usize| if set[i] { self.lim[i] } else { 0.0 };
        let mut rhs = [
            [0.0, -self.a1, 0.0],
            [0.0, -self.a2, -kc],
            [lifted(0), -(self.bu[0] + self.cu[0]), 0.0],
            [lifted(1), -(self.bu[1] + self.cu[1]), 0.0],
            [lifted(2), -(self.bu[2] + self.cu[2]), -kf[2]],
        ];
        solve5(&mut k, &mut rhs);
        Branch {
            set,
            r0: std::array::from_fn(|j| rhs[j][0]),
            ra: std::array::from_fn(|j| rhs[j][1]),
            rp: std::array::from_fn(|j| rhs[j][2]),
        }
    }

    /// Liquid roll moment M_L and its partials in a and p.
    #[inline]
    fn liquid(&self, a: f64, p: f64, sp: f64, cp: f64) -> (f64, f64, f64, LiquidFlags) {
        let mut m = 0.0;
        let mut ma = 0.0;
        let mut mp = 0.0;
        let mut flags = LiquidFlags::default();
        if self.n_groups == 0 {
            return (m, ma, mp, flags);
        }
        if self.method == Method::Ordinary {
            // Same association as the quasi-static terms with Y = 0, so that the two agree to the
            // last bit where the free surface cannot move (fill 0 and 1).
            for g in &self.groups[..self.n_groups] {
                let z = self.z0 + g.hcg0;
                m += g.w * (z * (a + p));
                ma += g.w * z;
                mp += g.w * z;
            }
            return (m, ma, mp, flags);
        }
        let q2 = 1.0 / (1.0 + a * a);
        let q = q2.sqrt();
        // theta_s = atan(a) + p.
        let st = (sp + a * cp) * q;
        let ct = (cp - a * sp) * q;
        let r = self.ratio;
        let (sn, cn, dth) = match self.centroid {
            CentroidMethod::Exact => {
                let s = r * st;
                let n2 = s * s + ct * ct;
                let n = n2.sqrt();
                (s / n, ct / n, r / n2)
            }
            CentroidMethod::PaperEq8 => (st, ct, 1.0),
        };
        for g in &self.groups[..self.n_groups] {
            let y1 = r * g.bcg * sn;
            let z1 = self.b - g.bcg * cn;
            let y1t = r * g.bcg * cn * dth;
            let z1t = g.bcg * sn * dth;
            if self.method == Method::QuasiStatic {
                let z = self.z0 + z1;
                let h = a + p;
                let vv = 1.0 - a * p;
                m += g.w * (z * h + y1 * vv);
                ma += g.w * (z1t * q2 * h + z + y1t * q2 * vv - y1 * p);
                mp += g.w * (z1t * h + z + y1t * vv - y1 * a);
                continue;
            }
            // Improved (eqs 16-22).
            let (c, dc, clamped) = amplification_raw(self.fits, g.d_h, a);
            if g.d_h < 1.0 {
                flags.clamped |= clamped;
            }
            let [ch, cv, fh, fv] = c;
            let [dch, dcv, dfh, dfv] = dc;
            let y8 = r * g.bcg * a * q;
            let y8a = r * g.bcg * q2 * q;
            let mut y = y1 + (ch - 1.0) * y8;
            let mut ya = y1t * q2 + dch * y8 + (ch - 1.0) * y8a;
            let mut yp = y1t;
            let cap = r * g.bcg;
            if y.abs() > cap {
                y = cap.copysign(y);
                ya = 0.0;
                yp = 0.0;
                flags.capped = true;
            }
            let z = self.z0 + g.hcg0 + cv * (z1 - g.hcg0);
            let za = dcv * (z1 - g.hcg0) + cv * z1t * q2;
            let zp = cv * z1t;
            let h = fh * a + fv * p;
            let ha = dfh * a + fh + dfv * p;
            let hp = fv;
            let vv = fv - fh * a * p;
            let va = dfv - dfh * a * p - fh * p;
            let vp = -fh * a;
            m += g.w * (z * h + y * vv);
            ma += g.w * (za * h + z * ha + ya * vv + y * va);
            mp += g.w * (zp * h + z * hp + yp * vv + y * vp);
        }
        (m, ma, mp, flags)
    }

    #[inline]
    fn eval(&self, br: &Branch, a: f64, p: f64, sp: f64, cp: f64) -> Eval {
        let u3 = br.r0[4] + br.ra[4] * a + br.rp[4] * p;
        let s2 = br.r0[1] + br.ra[1] * a + br.rp[1] * p;
        let (m, ma, mp, _) = self.liquid(a, p, sp, cp);
        let (kf3, kc) = (self.kf[2], self.kc);
        Eval {
            f: self.a3 * (a + p) - kf3 * (p - u3) - kc * (p - s2) + m,
            fa: self.a3 + kf3 * br.ra[4] + kc * br.ra[1] + ma,
            fp: self.a3 - kf3 * (1.0 - br.rp[4]) - kc * (1.0 - br.rp[1]) + mp,
        }
    }

    /// Newton in a at fixed p, from `a0`. Returns the point with its tangent.
    fn solve(&self, br: &Branch, p: f64, a0: f64) -> Option<PathPoint> {
        let (sp, cp) = p.sin_cos();
        let mut a = a0;
        for _ in 0..60 {
            let e = self.eval(br, a, p, sp, cp);
            if !(e.fa.is_finite() && e.fa != 0.0 && e.f.is_finite()) {
                return None;
            }
            let step = -e.f / e.fa;
            a += step;
            if step.abs() <= NEWTON_TOL * a.abs() || step == 0.0 {
                // Tangent at the converged point.
                let e = self.eval(br, a, p, sp, cp);
                return Some(PathPoint {
                    th_s3: p,
                    a_y: a,
                    slope: -e.fp / e.fa,
                });
            }
        }
        None
    }

    fn rest(&self, br: &Branch, a: f64, p: f64) -> [f64; 5] {
        std::array::from_fn(|j| br.r0[j] + br.ra[j] * a + br.rp[j] * p)
    }

    /// Lift function g_i = k_ti th_ui - W_i T_i / 2 on branch `br`, and its p-derivative.
    fn g(&self, br: &Branch, i: usize, pt: &PathPoint) -> (f64, f64) {
        let j = 2 + i;
        let u = br.r0[j] + br.ra[j] * pt.a_y + br.rp[j] * pt.th_s3;
        (
            self.kt[i] * u - self.lim[i],
            self.kt[i] * (br.ra[j] * pt.slope + br.rp[j]),
        )
    }

    /// True when axle i's lift state changes between on branch `br` at `pt`.
    fn crossed(&self, br: &Branch, i: usize, pt: &PathPoint) -> bool {
        let (g, _) = self.g(br, i, pt);
        if br.set[i] {
            g < -1e-12 * self.lim[i]
        } else {
            g > 0.0
        }
    }

    fn equilibrium(&self, br: &Branch, pt: &PathPoint) -> Equilibrium {
        let r = self.rest(br, pt.a_y, pt.th_s3);
        let u = [r[2], r[3], r[4]];
        Equilibrium {
            a_y: pt.a_y,
            roll: [r[0], r[1], pt.th_s3, r[2], r[3], r[4]],
            lifted: br.set,
            tyre_moments: std::array::from_fn(|i| {
                if br.set[i] {
                    self.lim[i]
                } else {
                    self.kt[i] * u[i]
                }
            }),
        }
    }

    /// Root of g_i on branch `br` between `ok` (state unchanged) and `bad` (state changed); the two
    /// may lie in either order of p.
    fn locate_event(
        &self,
        br: &Branch,
        i: usize,
        mut ok: PathPoint,
        mut bad: PathPoint,
    ) -> PathPoint {
        let crossed = |g: f64| if br.set[i] { g < 0.0 } else { g > 0.0 };
        let (mut g_ok, _) = self.g(br, i, &ok);
        let (mut g_bad, _) = self.g(br, i, &bad);
        let mut best = bad;
        for _ in 0..80 {
            let (lo, hi) = (ok.th_s3.min(bad.th_s3), ok.th_s3.max(bad.th_s3));
            // Secant on the bracket, then one Newton step on g (quadratic for smooth g).
            let mut p = ok.th_s3 - g_ok * (bad.th_s3 - ok.th_s3) / (g_bad - g_ok);
            if !(p > lo && p < hi) {
                p = 0.5 * (lo + hi);
            }
            let a0 = ok.a_y + (bad.a_y - ok.a_y) * (p - ok.th_s3) / (bad.th_s3 - ok.th_s3);
            // Stay on this stretch of the branch (not another root of the same th_s3).
            let span = (ok.a_y - bad.a_y).abs() + 1e-9 * ok.a_y.abs();
            let inside = |q: &PathPoint| {
                q.a_y >= ok.a_y.min(bad.a_y) - span && q.a_y <= ok.a_y.max(bad.a_y) + span
            };
            let Some(mut pt) = self.solve(br, p, a0).filter(inside) else {
                break;
            };
            let (mut gv, dg) = self.g(br, i, &pt);
            if dg != 0.0 {
                let pn = pt.th_s3 - gv / dg;
                if pn > lo && pn < hi {
                    if let Some(q) = self
                        .solve(br, pn, pt.a_y + pt.slope * (pn - pt.th_s3))
                        .filter(inside)
                    {
                        pt = q;
                        gv = self.g(br, i, &pt).0;
                    }
                }
            }
            best = pt;
            if gv.abs() <= 1e-13 * self.lim[i] || (hi - lo) <= 1e-15 * hi {
                break;
            }
            if crossed(gv) {
                bad = pt;
                g_bad = gv;
            } else {
                ok = pt;
                g_ok = gv;
            }
        }
        best
    }

    /// Zero of da/dp on branch `br` between two points where it has opposite signs (Illinois); returns
    /// the point of largest a_y met.
    fn locate_peak(&self, br: &Branch, x: PathPoint, y: PathPoint) -> PathPoint {
        let (mut lo, mut hi) = if x.th_s3 < y.th_s3 { (x, y) } else { (y, x) };
        let mut best = if lo.a_y >= hi.a_y { lo } else { hi };
        let (mut flo, mut fhi) = (lo.slope, hi.slope);
        let mut side = 0;
        for _ in 0..100 {
            let mut p = (lo.th_s3 * fhi - hi.th_s3 * flo) / (fhi - flo);
            if !(p > lo.th_s3 && p < hi.th_s3) {
                p = 0.5 * (lo.th_s3 + hi.th_s3);
            }
            let a0 = lo.a_y + (hi.a_y - lo.a_y) * (p - lo.th_s3) / (hi.th_s3 - lo.th_s3);
            let Some(pt) = self.solve(br, p, a0) else {
                break;
            };
            if pt.a_y > best.a_y {
                best = pt;
            }
            if (hi.th_s3 - lo.th_s3) <= 1e-13 * hi.th_s3 || pt.slope == 0.0 {
                break;
            }
            if (pt.slope > 0.0) == (flo > 0.0) {
                lo = pt;
                flo = pt.slope;
                if side == -1 {
                    fhi *= 0.5;
                }
                side = -1;
            } else {
                hi = pt;
                fhi = pt.slope;
                if side == 1 {
                    flo *= 0.5;
                }
                side = 1;
            }
        }
        best
    }

    pub(super) fn threshold(&self) -> Threshold {
        let tr = self.trace(None);
        let best_br = self.branch(tr.best_set);
        let at = self.equilibrium(&best_br, &tr.best);
        let mut warnings = Warnings {
            large_roll: at.roll.iter().any(|r| r.abs() > ROLL_WARNING),
            ..Warnings::default()
        };
        if self.method == Method::Improved {
            let (sp, cp) = tr.best.th_s3.sin_cos();
            let (_, _, _, flags) = self.liquid(tr.best.a_y, tr.best.th_s3, sp, cp);
            warnings.y_cap_active = flags.capped;
            warnings.amplification_clamped = flags.clamped;
        }
        let both = tr.end == PathEnd::BothLifted;
        Threshold {
            a_y: tr.best.a_y,
            at,
            lift_sequence: tr.events,
            a_y_both_lifted: if both { Some(tr.last.a_y) } else { None },
            peaked: tr.best.a_y > tr.last.a_y + 1e-12 * tr.best.a_y.abs(),
            end: tr.end,
            trailer_roll_reversals: tr.reversals,
            warnings,
        }
    }

    pub(super) fn equilibrium_at(&self, p: f64) -> Option<Equilibrium> {
        let tr = self.trace(Some(p));
        if tr.reached {
            Some(self.equilibrium(&self.branch(tr.last_set), &tr.last))
        } else {
            None
        }
    }

    /// Traces the path from the upright state. With `stop_at` the path runs to that trailer roll
    /// (through any lift-offs); without, it stops where axles 2 and 3 have both lifted.
    fn trace(&self, stop_at: Option<f64>) -> Trace {
        let mut br = self.branch([false; 3]);
        let e0 = self.eval(&br, 0.0, 0.0, 0.0, 1.0);
        let mut pt = PathPoint {
            th_s3: 0.0,
            a_y: 0.0,
            slope: -e0.fp / e0.fa,
        };
        let mut tr = Trace {
            events: Vec::new(),
            reversals: 0,
            best: pt,
            best_set: br.set,
            last: pt,
            last_set: br.set,
            end: PathEnd::AccelerationVanished,
            reached: stop_at == Some(0.0),
        };
        if tr.reached {
            return tr;
        }
        if !(pt.slope > 0.0) {
            // Unstable even upright: no positive acceleration is sustained.
            return tr;
        }
        let ordinary = self.method == Method::Ordinary;
        // Scale of the path: the first predicted lift-off from the upright tangent.
        let mut p_scale = f64::INFINITY;
        for i in 0..3 {
            let (g, dg) = self.g(&br, i, &pt);
            if dg > 0.0 {
                p_scale = p_scale.min(-g / dg);
            }
        }
        if !p_scale.is_finite() {
            p_scale = 0.05;
        }
        let p_end = stop_at.unwrap_or(MAX_TRAILER_ROLL).min(MAX_TRAILER_ROLL);
        let h_max = if ordinary {
            f64::INFINITY
        } else {
            0.5 * p_scale
        };
        let h_min = 1e-6 * p_scale;
        let mut h_fail = f64::INFINITY;
        // Direction of travel in th_s3: +1, or -1 after a fold at a lift-off or landing.
        let mut dir = 1.0_f64;
        loop {
            // Predicted distance to the next lift-off or landing along the tangent.
            let mut d = f64::INFINITY;
            for i in 0..3 {
                let (g, dg) = self.g(&br, i, &pt);
                let rate = dir * dg;
                if !br.set[i] && rate > 0.0 {
                    d = d.min((-g).max(0.0) / rate);
                } else if br.set[i] && rate < 0.0 {
                    d = d.min(g.max(0.0) / -rate);
                }
            }
            let mut h = (1.05 * d).max(h_min).min(h_max).min(h_fail);
            if !h.is_finite() {
                h = p_scale;
            }
            let p1 = if dir > 0.0 {
                (pt.th_s3 + h).min(p_end)
            } else {
                (pt.th_s3 - h).max(0.0)
            };
            let a_pred = pt.a_y + pt.slope * (p1 - pt.th_s3);
            // A converged a_y far from the tangent prediction is another root (near a fold): refuse it
            // and shorten the step.
            let near = |q: &PathPoint| {
                (q.a_y - a_pred).abs()
                    <= 0.05 * pt.a_y.abs().max(0.01) + 0.5 * (a_pred - pt.a_y).abs()
            };
            let Some(next) = self.solve(&br, p1, a_pred).filter(near) else {
                h_fail = 0.5 * (p1 - pt.th_s3).abs();
                if h_fail < 1e-12 * p_scale {
                    tr.end = PathEnd::SolveFailed;
                    return tr;
                }
                continue;
            };
            h_fail = f64::INFINITY;
            // Earliest lift-off / landing between pt and next.
            let mut event: Option<(usize, PathPoint)> = None;
            for i in 0..3 {
                if self.crossed(&br, i, &next) {
                    let e = self.locate_event(&br, i, pt, next);
                    if event.is_none_or(|(_, best)| dir * e.th_s3 < dir * best.th_s3) {
                        event = Some((i, e));
                    }
                }
            }
            let end_pt = event.map_or(next, |(_, e)| e);
            // An interior maximum of a_y on this branch (a_y rising, then falling along the path).
            if dir * pt.slope > 0.0 && dir * end_pt.slope < 0.0 {
                let pk = self.locate_peak(&br, pt, end_pt);
                if pk.a_y > tr.best.a_y {
                    tr.best = pk;
                    tr.best_set = br.set;
                }
            }
            if end_pt.a_y <= 0.0 {
                tr.last = end_pt;
                tr.last_set = br.set;
                tr.end = PathEnd::AccelerationVanished;
                return tr;
            }
            pt = end_pt;
            if let Some((i, _)) = event {
                let mut set = br.set;
                set[i] = !set[i];
                tr.events.push(LiftEvent {
                    axle: i + 1,
                    a_y: pt.a_y,
                    th_s3: pt.th_s3,
                    lift: set[i],
                });
                br = self.branch(set);
                let (sp, cp) = pt.th_s3.sin_cos();
                let e = self.eval(&br, pt.a_y, pt.th_s3, sp, cp);
                pt.slope = -e.fp / e.fa;
                // The new branch is valid on one side of the event only: a lifted axle needs
                // g_i >= 0, a landed one g_i <= 0. If that side lies behind, th_s3 folds back.
                let (_, dg) = self.g(&br, i, &pt);
                let new_dir = if set[i] { dg.signum() } else { -dg.signum() };
                if dg != 0.0 && new_dir != dir {
                    dir = new_dir;
                    tr.reversals += 1;
                }
            }
            if pt.a_y > tr.best.a_y {
                tr.best = pt;
                tr.best_set = br.set;
            }
            tr.last = pt;
            tr.last_set = br.set;
            if stop_at.is_none() && br.set[1] && br.set[2] {
                tr.end = PathEnd::BothLifted;
                return tr;
            }
            if tr.events.len() > MAX_EVENTS {
                tr.end = PathEnd::SolveFailed;
                return tr;
            }
            if dir > 0.0 && pt.th_s3 >= p_end {
                tr.reached = stop_at.is_some();
                tr.end = PathEnd::RollLimit;
                return tr;
            }
            if dir < 0.0 && pt.th_s3 <= 0.0 {
                tr.end = PathEnd::RollReturned;
                return tr;
            }
        }
    }
}

struct Trace {
    events: Vec<LiftEvent>,
    reversals: usize,
    best: PathPoint,
    best_set: [bool; 3],
    last: PathPoint,
    last_set: [bool; 3],
    end: PathEnd,
    reached: bool,
}

/// Gaussian elimination with partial pivoting, 5x5 with three right-hand sides (in place).
fn solve5(k: &mut [[f64; 5]; 5], rhs: &mut [[f64; 3]; 5]) {
    for col in 0..5 {
        let piv = (col..5)
            .max_by(|&i, &j| k[i][col].abs().total_cmp(&k[j][col].abs()))
            .unwrap_or(col);
        k.swap(col, piv);
        rhs.swap(col, piv);
        let d = k[col][col];
        for row in col + 1..5 {
            let f = k[row][col] / d;
            if f == 0.0 {
                continue;
            }
            for c in col..5 {
                k[row][c] -= f * k[col][c];
            }
            for c in 0..3 {
                rhs[row][c] -= f * rhs[col][c];
            }
        }
    }
    for row in (0..5).rev() {
        for c in 0..3 {
            let mut s = rhs[row][c];
            for j in row + 1..5 {
                s -= k[row][j] * rhs[j][c];
            }
            rhs[row][c] = s / k[row][row];
        }
    }
}
