//! The tractor-semitrailer's tilt table (docs/model.md section 11.3): section 3's quasi-static
//! model on a plane tilted by th, the fixed point th = atan(A(th)). Checked against the rigid
//! vehicle's T / (2 h) computed here, against the tilted plane's equations written here from the
//! forces (g sin th along the plane, g cos th normal to it; independent of the scaling the core
//! uses), and against section 3's steady-turn threshold by the bounds the scaling implies.

use tanker_slosh::quasi_static::{Equilibrium, Method, PathEnd, Scenario, SemitrailerParams};
use tanker_slosh::rollover::tilt_table::{
    semitrailer_tilt_table, tilted_scenario, SemitrailerTilt, FIXED_POINT_TOL,
};
use tanker_slosh::{CentroidMethod, TankPreset, G};

fn scenario(fill: f64, method: Method) -> Scenario {
    Scenario::new(SemitrailerParams::default(), TankPreset::T3, fill, method)
}

/// The load-weighted centre-of-gravity height at rest [m], from the masses and heights of
/// docs/model.md section 3 (independent of `rigid_track_and_cg_height`).
fn cg_height_by_hand(sc: &Scenario) -> f64 {
    let v = &sc.vehicle;
    let ld = sc.loads().unwrap();
    let sec = sc.tank.section();
    let mut m = v.m_u1 + v.m_u2 + v.m_u3 + v.m_f + v.m_r + v.m_t;
    let mut mh = v.m_u1 * v.r_t1
        + v.m_u2 * v.r_t2
        + v.m_u3 * v.r_t3
        + v.m_f * (v.r_t1 + v.z_u1 + v.z_r1)
        + v.m_r * (v.r_t2 + v.z_u2 + v.z_r2)
        + v.m_t * (v.r_t3 + v.z_u3 + v.z_r3);
    for c in 0..4 {
        let ml = ld.w_liquid[c] / G;
        m += ml;
        mh += ml * (v.tank_bottom + sec.level(sc.fills[c]).unwrap().h_cg0);
    }
    mh / m
}

/// The six roll equations of docs/model.md section 3 written for the vehicle at rest on a plane
/// tilted by `th`: each weight W has W sin(th) along the plane and W cos(th) normal to it, the
/// stiffnesses as given, the tyre moment saturating at the normal axle load W_k cos(th) T_k / 2,
/// the liquid's free surface at th + th_s3 to the tank. Returns max over the equations of
/// |residual| / largest term.
fn tilted_residual(sc: &Scenario, th: f64, x: &[f64; 6]) -> f64 {
    let v = &sc.vehicle;
    let ld = sc.loads().unwrap();
    let sec = sc.tank.section();
    let (gs, gc) = th.sin_cos();
    let [s1, s2, s3, u1, u2, u3] = *x;
    let hrc = [v.r_t1 + v.z_u1, v.r_t2 + v.z_u2, v.r_t3 + v.z_u3];
    let (z_fr, z_52, z_53) = (v.h_5 - hrc[0], v.h_5 - hrc[1], v.h_5 - hrc[2]);
    let z0 = v.tank_bottom - hrc[2];
    // A weight W at height z above its roll centre on a body rolled by s (small angle): moment
    // W sin(th) z + W cos(th) z s.
    let wz = |w: f64, z: f64, s: f64| w * z * (gs + gc * s);
    let mut e3 = vec![
        wz(v.m_t * G, v.z_r3, s3),
        -wz(ld.w_5, z_53, s3),
        -v.k_f3 * (s3 - u3),
        -v.k_c * (s3 - s2),
    ];
    for c in 0..4 {
        let wl = ld.w_liquid[c];
        if wl == 0.0 {
            continue;
        }
        let lv = sec.level(sc.fills[c]).unwrap();
        let (y, z1) = match sc.method {
            Method::Ordinary => (0.0, lv.h_cg0),
            _ => sec.centroid(&lv, th + s3, CentroidMethod::Exact),
        };
        let z = z0 + z1;
        // The centroid in the plane's frame: across y + z s3, up z - y s3.
        e3.push(wl * gs * (z - y * s3));
        e3.push(wl * gc * (y + z * s3));
    }
    let eqs: Vec<Vec<f64>> = vec![
        vec![
            wz(v.m_f * G, v.z_r1, s1),
            wz(ld.w_fr, z_fr, s1),
            -v.k_f1 * (s1 - u1),
            v.k_tr * (s2 - s1),
        ],
        vec![
            wz(v.m_r * G, v.z_r2, s2),
            wz(ld.w_5 - ld.w_fr, z_52, s2),
            -v.k_f2 * (s2 - u2),
            -v.k_tr * (s2 - s1),
            v.k_c * (s3 - s2),
        ],
        e3,
    ];
    let kf = [v.k_f1, v.k_f2, v.k_f3];
    let kt = [v.k_t1, v.k_t2, v.k_t3];
    let zu = [v.z_u1, v.z_u2, v.z_u3];
    let rt = [v.r_t1, v.r_t2, v.r_t3];
    let tr = [v.t_1, v.t_2, v.t_3];
    let (s, u) = ([s1, s2, s3], [u1, u2, u3]);
    let unsprung: Vec<Vec<f64>> = (0..3)
        .map(|i| {
            vec![
                kf[i] * (s[i] - u[i]),
                wz(ld.w_s[i], zu[i], u[i]),
                -(kt[i] * u[i]).min(ld.w[i] * gc * tr[i] / 2.0),
                ld.w[i] * gs * rt[i],
            ]
        })
        .collect();
    eqs.iter()
        .chain(&unsprung)
        .map(|terms| {
            let sum: f64 = terms.iter().sum();
            let big = terms.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
            sum.abs() / big
        })
        .fold(0.0, f64::max)
}

/// The equilibrium on the table at `th` below the tip: the point of `tilted_scenario(sc, th)`'s
/// path with a_y = tan(th), found here by bisection on the trailer roll.
fn on_the_table(sc: &Scenario, th: f64) -> Equilibrium {
    let tilted = tilted_scenario(sc, th);
    let tip = tilted.threshold().unwrap();
    assert!(th.tan() < tip.a_y && !tip.peaked);
    let (mut lo, mut hi) = (0.0, tip.at.roll[2]);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let e = tilted.equilibrium_at(mid).unwrap().unwrap();
        if e.a_y < th.tan() {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 {
            break;
        }
    }
    tilted.equilibrium_at(hi).unwrap().unwrap()
}

fn tilt(sc: &Scenario) -> SemitrailerTilt {
    semitrailer_tilt_table(sc).unwrap()
}

/// Section 3's threshold of `sc` with every roll stiffness scaled by `s` (written here with the
/// parameters' own scaling, not through `tilted_scenario`).
fn threshold_scaled(sc: &Scenario, s: f64) -> f64 {
    Scenario {
        vehicle: sc.vehicle.with_stiffness_scaled(s),
        ..*sc
    }
    .threshold()
    .unwrap()
    .a_y
}

/// The cases: both liquids at an empty, a partial and a full tank, and an uneven loading.
fn cases() -> Vec<Scenario> {
    let mut v = Vec::new();
    for method in [Method::QuasiStatic, Method::Ordinary] {
        for fill in [0.0, 0.3, 0.6, 0.9, 1.0] {
            v.push(scenario(fill, method));
        }
    }
    v.push(Scenario {
        fills: [0.8, 0.0, 0.8, 0.5],
        ..scenario(0.8, Method::QuasiStatic)
    });
    v
}

/// Rigid limit: suspensions, tyres, frame and fifth wheel 1e6 times stiffer, equal track widths,
/// a rigid liquid or a tank with nothing to slosh (empty, full): tan(tilt) is T / (2 h) of the
/// whole combination within 1%, T / (2 h) and h computed here; the compliant vehicle lies well
/// below it (so the limit is not met by chance).
#[test]
fn rigid_vehicle_tilts_at_t_over_2h() {
    let equal = SemitrailerParams {
        t_1: 1.83,
        t_2: 1.83,
        t_3: 1.83,
        ..SemitrailerParams::default()
    };
    for (tank, fill, method) in [
        (TankPreset::T3, 0.6, Method::Ordinary),
        (TankPreset::T1, 0.3, Method::Ordinary),
        (TankPreset::T3, 1.0, Method::QuasiStatic),
        (TankPreset::T5, 0.0, Method::QuasiStatic),
    ] {
        let soft = Scenario::new(equal, tank, fill, method);
        let stiff = Scenario::new(equal.with_stiffness_scaled(1e6), tank, fill, method);
        let h = cg_height_by_hand(&stiff);
        let by_hand = 1.83 / (2.0 * h);
        let t = tilt(&stiff);
        assert!(
            (t.tan_tilt() / by_hand - 1.0).abs() < 0.01,
            "{tank:?} {fill} {method:?}: tan {} against T/(2h) {by_hand}",
            t.tan_tilt()
        );
        assert!((t.cg_height / h - 1.0).abs() < 1e-12, "{} {h}", t.cg_height);
        assert!((t.rigid_t_over_2h / by_hand - 1.0).abs() < 1e-12);
        let s = tilt(&soft);
        assert!(
            s.tan_tilt() < 0.97 * by_hand,
            "{tank:?} {fill}: compliant {} against {by_hand}",
            s.tan_tilt()
        );
    }
}

/// The equilibrium the core finds on the table satisfies the tilted plane's equations written
/// here from the forces: at the tilt angle, at half of it and at 0.01 rad; section 3's level-road
/// equilibrium at a_y = tan(th) (stiffnesses not divided by cos th) does not, from the half angle
/// on (so the residual tells the two apart). At th = 0 the tilted scenario is section 3's own.
#[test]
fn tilted_equilibrium_satisfies_the_tilted_plane() {
    for sc in cases() {
        let t = tilt(&sc);
        let r = tilted_residual(&sc, t.angle, &t.threshold.at.roll);
        assert!(r < 1e-8, "{:?} at the tilt angle: {r:e}", sc.fills);
        assert!((t.threshold.at.a_y.atan() - t.angle).abs() <= FIXED_POINT_TOL);
        for th in [0.5 * t.angle, 0.01] {
            let e = on_the_table(&sc, th);
            let r = tilted_residual(&sc, th, &e.roll);
            assert!(r < 1e-9, "{:?} at {th}: {r:e}", sc.fills);
        }
        let th = 0.5 * t.angle;
        let level = {
            let tip = sc.threshold().unwrap();
            let (mut lo, mut hi) = (0.0, tip.at.roll[2]);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if sc.equilibrium_at(mid).unwrap().unwrap().a_y < th.tan() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            sc.equilibrium_at(hi).unwrap().unwrap()
        };
        let r = tilted_residual(&sc, th, &level.roll);
        assert!(
            r > 1e-3,
            "{:?}: the level road's equilibrium gives {r:e}",
            sc.fills
        );
        assert_eq!(tilted_scenario(&sc, 0.0), sc);
    }
}

/// The first lift is its own fixed point: at its angle th1 the first lift-off of the tilted
/// scenario's path lies at a_y = tan(th1), on the same axle, where that axle's tyre moment k_t
/// th_u reaches the normal load's W cos(th1) T / 2 (computed here) and the tilted plane's
/// equations hold; it comes before the tilt angle. The last lift is the last event there, and
/// axles 2 and 3 are both lifted at the tilt angle.
#[test]
fn first_lift_is_its_own_fixed_point() {
    for sc in cases() {
        let t = tilt(&sc);
        let (axle, th1) = t.first_lift.expect("a first lift");
        assert!(th1 < t.angle - 1e-3, "{:?}: {th1} {}", sc.fills, t.angle);
        let tilted = tilted_scenario(&sc, th1);
        let first = tilted.threshold().unwrap().lift_sequence[0];
        assert!(first.lift && first.axle == axle);
        assert!((first.a_y.atan() - th1).abs() <= 1e-9, "{:?}", sc.fills);
        let e = tilted.equilibrium_at(first.th_s3).unwrap().unwrap();
        let r = tilted_residual(&sc, th1, &e.roll);
        assert!(r < 1e-8, "{:?}: {r:e}", sc.fills);
        let v = &sc.vehicle;
        let ld = sc.loads().unwrap();
        let kt = [v.k_t1, v.k_t2, v.k_t3][axle - 1];
        let track = [v.t_1, v.t_2, v.t_3][axle - 1];
        let limit = ld.w[axle - 1] * th1.cos() * track / 2.0;
        assert!(
            (kt * e.roll[2 + axle] / limit - 1.0).abs() < 1e-8,
            "{:?}: axle {axle} tyre moment {} against {limit}",
            sc.fills,
            kt * e.roll[2 + axle]
        );
        assert_eq!(t.threshold.end, PathEnd::BothLifted);
        assert!(t.threshold.at.lifted[1] && t.threshold.at.lifted[2]);
        let last = t.threshold.lift_sequence.last().unwrap();
        assert_eq!(t.last_lift_axle(), Some(last.axle));
        assert_eq!(t.lifted_axles().last(), Some(&last.axle));
        assert_eq!(t.lifted_axles()[0], axle, "{:?}", sc.fills);
    }
    // The paper's vehicle at the default fill: axle 2 (the tractor's drive axle) first, axle 3
    // (the trailer's) last; empty, axle 1 lifts first and the trailer's axle last.
    let t = tilt(&scenario(0.6, Method::QuasiStatic));
    assert_eq!((t.first_lift.unwrap().0, t.last_lift_axle()), (2, Some(3)));
    assert_eq!(t.lifted_axles(), vec![2, 3]);
    let t = tilt(&scenario(0.0, Method::QuasiStatic));
    assert_eq!(t.lifted_axles(), vec![1, 2, 3]);
}

/// Section 3's steady-turn threshold A(1) and the tilt table: on the table every stiffness counts
/// 1 / cos(th) times, so tan(tilt) = A(sec th*) (checked with the parameters' own scaling), above
/// A(1). Bounds, with S = sec th*: A is concave in the stiffness scale s (checked here by its
/// second difference), so tan(tilt) - A(1) <= A'(1) (S - 1); and concave in the compliance 1/s
/// with A(1/s -> 0) = A_stiff (the threshold 1e6 times stiffer: T / (2 h) for a rigid liquid), so
/// tan(tilt) - A(1) >= (1 - cos th*) (A_stiff - A(1)). For one rigid body on springs, A = T/(2h) -
/// c / s and the lower bound is an equality.
#[test]
fn tilt_exceeds_section_3_threshold_by_the_scaling() {
    for sc in cases() {
        let t = tilt(&sc);
        let a1 = sc.threshold().unwrap().a_y;
        assert_eq!(t.steady_turn, a1);
        let s = 1.0 / t.angle.cos();
        let a_s = threshold_scaled(&sc, s);
        assert!(
            (a_s - t.tan_tilt()).abs() <= 2.0 * FIXED_POINT_TOL,
            "{:?}: A(sec) {a_s} tan {}",
            sc.fills,
            t.tan_tilt()
        );
        let diff = t.tan_tilt() - a1;
        assert!(diff > 0.0, "{:?}", sc.fills);
        let h = 1e-3;
        let (ap, am) = (
            threshold_scaled(&sc, 1.0 + h),
            threshold_scaled(&sc, 1.0 - h),
        );
        assert!(
            ap - 2.0 * a1 + am < 0.0,
            "{:?}: A not concave in s here",
            sc.fills
        );
        let slope = (a1 - am) / h; // >= A'(1) for a concave A
        let upper = slope * (s - 1.0);
        let stiff = threshold_scaled(&sc, 1e6);
        let lower = (1.0 - t.angle.cos()) * (stiff - a1);
        assert!(
            lower <= diff && diff <= upper,
            "{:?} {:?}: {lower} <= {diff} <= {upper}",
            sc.method,
            sc.fills
        );
    }
    // The paper's vehicle at the default fill: 4.1 % above section 3's threshold.
    let t = tilt(&scenario(0.6, Method::QuasiStatic));
    let above = t.tan_tilt() / t.steady_turn - 1.0;
    assert!((0.040..0.042).contains(&above), "{above}");
}

/// Refused by name: the improved method, a fill outside [0, 1], a vehicle that does not stand
/// upright on a level table.
#[test]
fn refusals() {
    let e = semitrailer_tilt_table(&scenario(0.6, Method::Improved)).unwrap_err();
    assert!(e.to_string().contains("method"), "{e}");
    let e = semitrailer_tilt_table(&scenario(1.5, Method::QuasiStatic)).unwrap_err();
    assert!(e.to_string().contains("fill[0] = 1.5"), "{e}");
    let top_heavy = Scenario {
        vehicle: SemitrailerParams {
            z_r3: 8.0,
            k_f3: 1e4,
            k_c: 1e4,
            ..SemitrailerParams::default()
        },
        ..scenario(0.0, Method::Ordinary)
    };
    let e = semitrailer_tilt_table(&top_heavy).unwrap_err();
    assert!(e.to_string().contains("section 3 threshold"), "{e}");
}

/// docs/model.md 11.3's table of the paper's vehicle is this core's, row by row.
#[test]
fn docs_table_is_the_cores() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/model.md")).unwrap();
    let start = doc
        .find("**The tractor-semitrailer's tilt table**")
        .unwrap();
    let section = &doc[start..];
    let rows = [
        (
            Method::QuasiStatic,
            "sloshing",
            vec![0.0, 0.3, 0.6, 0.9, 1.0],
        ),
        (Method::Ordinary, "rigid", vec![0.3, 0.6, 0.9]),
    ];
    for (method, liquid, fills) in rows {
        for fill in fills {
            let t = tilt(&scenario(fill, method));
            let (a, th1) = t.first_lift.unwrap();
            let axles: Vec<String> = t.lifted_axles().iter().map(|a| a.to_string()).collect();
            let row = format!(
                "| {liquid} | {fill} | {:.3} | {:.4} | {:.4} | {:+.1}% | {a} at {:.3} | {} | {:.3} | {:.4} |",
                t.angle.to_degrees(),
                t.tan_tilt(),
                t.steady_turn,
                100.0 * (t.tan_tilt() / t.steady_turn - 1.0),
                th1.to_degrees(),
                axles.join(", "),
                t.threshold.at.roll[2],
                t.rigid_t_over_2h
            );
            assert!(section.contains(&row), "docs/model.md lacks\n{row}");
        }
    }
}

/// The full typical tractor-semitrailer (docs/model.md 8.10) rolls over at a peak of section 3's
/// a_y: as its trailer axle (3) lifts, before the drive axle (2) does, so no last lift is reported
/// and the first lift is at the tilt angle; the tilted plane's equations hold there.
#[test]
fn typical_vehicle_rolls_over_at_a_peak() {
    use tanker_slosh::articulated::ArticulatedParams;
    use tanker_slosh::params::Preset;
    let sc = Scenario::new(
        ArticulatedParams::preset(Preset::Typical).roll,
        TankPreset::T3,
        1.0,
        Method::QuasiStatic,
    );
    let t = tilt(&sc);
    assert!(t.threshold.peaked);
    assert_eq!(t.lifted_axles(), vec![3]);
    assert_eq!(t.last_lift_axle(), None);
    let (axle, th1) = t.first_lift.unwrap();
    assert_eq!(axle, 3);
    assert!((th1 - t.angle).abs() < 1e-9, "{th1} {}", t.angle);
    let later = &t.threshold.lift_sequence;
    assert!(later
        .iter()
        .any(|e| e.axle == 2 && e.lift && e.a_y < t.tan_tilt()));
    let r = tilted_residual(&sc, t.angle, &t.threshold.at.roll);
    assert!(r < 1e-8, "{r:e}");
    assert!(t.tan_tilt() > t.steady_turn);
}

/// `lifted_axles` and `last_lift_axle` on lift sequences written here: the axles lifted at the
/// tilt angle, ordered by their last lift-off at or below the angle's trailer roll p (within
/// 1e-12 relative), an axle without such a lift-off by its last lift-off anywhere, one without
/// any lift-off last; the last one's axle is the tipping axle only when the path ended with axles
/// 2 and 3 both lifted and a_y did not peak earlier.
#[test]
fn lifted_axles_follow_their_last_lift_off_up_to_the_angle() {
    use tanker_slosh::quasi_static::LiftEvent;
    let base = tilt(&scenario(0.6, Method::QuasiStatic));
    let p = base.threshold.at.roll[2];
    assert!(p > 0.0);
    let ev = |axle: usize, th: f64, lift: bool| LiftEvent {
        axle,
        a_y: 0.0,
        th_s3: th,
        lift,
    };
    let with = |lifted: [bool; 3], seq: Vec<LiftEvent>| {
        let mut t = base.clone();
        t.threshold.at.lifted = lifted;
        t.threshold.lift_sequence = seq;
        t
    };
    // Axle 1 lifts exactly at the tolerance's edge p (1 + 1e-12), lands and lifts again past p;
    // axle 3 lifts between, axle 2 first. Up to p the order is 2, 1, 3.
    let t = with(
        [true, true, true],
        vec![
            ev(2, 0.2 * p, true),
            ev(1, p * (1.0 + 1e-12), true),
            ev(3, 0.9 * p, true),
            ev(1, 1.2 * p, false),
            ev(1, 1.5 * p, true),
        ],
    );
    assert_eq!(t.lifted_axles(), vec![2, 1, 3]);
    // Axle 3 lifted and landed before axle 2 lifted; at the angle axle 2 and axle 1 (no lift-off
    // recorded) are up: 2 first, 1 last.
    let t = with(
        [true, true, false],
        vec![
            ev(3, 0.1 * p, true),
            ev(3, 0.2 * p, false),
            ev(2, 0.5 * p, true),
        ],
    );
    assert_eq!(t.lifted_axles(), vec![2, 1]);
    // Only past p: an axle whose lift-offs all lie past the angle's roll is ordered by its last.
    let t = with(
        [false, true, true],
        vec![
            ev(2, 1.1 * p, true),
            ev(3, 0.5 * p, true),
            ev(2, 1.3 * p, false),
            ev(2, 1.4 * p, true),
        ],
    );
    assert_eq!(t.lifted_axles(), vec![3, 2]);
    // The tipping axle: the last lifted, when the path ended with axles 2 and 3 both lifted.
    let mut t = with(
        [false, true, true],
        vec![ev(3, 0.4 * p, true), ev(2, 0.8 * p, true)],
    );
    t.threshold.end = PathEnd::BothLifted;
    t.threshold.peaked = false;
    assert_eq!(t.last_lift_axle(), Some(2));
    t.threshold.peaked = true;
    assert_eq!(t.last_lift_axle(), None);
    t.threshold.peaked = false;
    t.threshold.end = PathEnd::RollLimit;
    assert_eq!(t.last_lift_axle(), None);
}
