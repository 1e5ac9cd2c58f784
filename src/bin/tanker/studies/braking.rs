//! The report's study 11: braking (docs/model.md section 13), the load element's longitudinal force
//! after a 0.3 g braking step, unbaffled and with 1-3 baffles, against the rigid load. The module's
//! conventions are the parent's ([`super`]).

use super::*;

/// The braking step of study 11 [g].
pub const BRAKING_G: f64 = 0.3;
/// Volume fills of study 11.
pub const BRAKING_FILLS: [f64; 13] = [
    0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9,
];
/// Baffles per compartment of study 11.
pub const BRAKING_BAFFLES: [usize; 4] = [0, 1, 2, 3];
/// Step of study 11's runs [s].
pub const BRAKING_DT: f64 = 1e-3;
/// Study 11 runs over this many periods of the surge.
pub const BRAKING_PERIODS: f64 = 2.0;

/// One braking step: the load element in "full" mode, undamped, from rest.
#[derive(Debug, Clone, Serialize)]
pub struct BrakingRow {
    pub volume_fill: f64,
    pub baffles: usize,
    /// Linear surge frequency of one bay [Hz].
    pub surge_frequency: f64,
    /// The bays' surge masses together over the liquid's mass, m_x / m.
    pub surge_mass_fraction: f64,
    /// Liquid mass m [kg].
    pub liquid_mass: f64,
    /// The rigid load's longitudinal force m |f_x| [N].
    pub rigid_force: f64,
    /// The largest force_x over the run [N].
    pub peak_force: f64,
    pub peak_over_rigid: f64,
    /// Section 13's closed form of an undamped spring-mass, 1 + m_x / m.
    pub closed_form: f64,
    /// The largest surge displacement (the bays' mean) [m].
    pub peak_surge_displacement: f64,
    /// When the element left its range of validity (a bay's surge pendulum angle past 0.5 rad,
    /// docs/limits.md) [s]; None when it stayed inside. Undamped at 0.3 g the angle peaks at
    /// 2 x 0.3 = 0.6 rad, so every row loses validity, at cos(omega_x t) = -2/3, before the peak.
    pub invalid_time: Option<f64>,
}

/// Study 11: braking with longitudinal slosh.
#[derive(Debug, Clone, Serialize)]
pub struct BrakingStudy {
    pub tank: &'static str,
    pub tank_length: f64,
    pub braking_g: f64,
    pub dt: f64,
    pub rows: Vec<BrakingRow>,
}

impl BrakingStudy {
    pub fn row(&self, fill: f64, baffles: usize) -> &BrakingRow {
        self.rows
            .iter()
            .find(|r| r.volume_fill == fill && r.baffles == baffles)
            .expect("known row")
    }
}

/// The load element of study 11: one compartment (T3, 5.3 m, water), "full", longitudinal slosh
/// with `baffles`, undamped.
pub fn braking_config(baffles: usize) -> tanker_slosh::liquid::LoadConfig {
    use tanker_slosh::liquid::{LoadConfig, LoadMode};
    LoadConfig {
        load_mode: LoadMode::Full,
        tank_preset: Some(ROLLOVER_TANK),
        tank: ROLLOVER_TANK.section(),
        tank_length: TRUCK_TANK_LENGTH,
        longitudinal_slosh: true,
        baffles_per_compartment: baffles,
        ..LoadConfig::default()
    }
}

/// One braking step: from rest, f_x = -0.3 g held, over [`BRAKING_PERIODS`] surge periods.
fn braking_row(fill: f64, baffles: usize) -> Result<BrakingRow, Error> {
    use tanker_slosh::liquid::{LiquidLoad, LoadInputs};
    let rest = LoadInputs {
        fills: [fill; 4],
        ..LoadInputs::default()
    };
    let mut e = LiquidLoad::new(braking_config(baffles), rest)?;
    let s = *e.surge(0);
    let m = e.payload(0).mass;
    let mut u = e.inputs();
    u.motion.specific_force[0] = -BRAKING_G * G;
    e.set_inputs(u)?;
    let period = 2.0 * std::f64::consts::PI / s.omega;
    let (mut peak, mut u_peak) = (e.outputs().wrench.force[0], 0.0f64);
    let mut invalid_time = None;
    for _ in 0..(BRAKING_PERIODS * period / BRAKING_DT).ceil() as usize {
        e.step(BRAKING_DT)?;
        let o = e.outputs();
        peak = peak.max(o.wrench.force[0]);
        u_peak = u_peak.max(o.surge_displacements[0]);
        if !o.valid() {
            invalid_time.get_or_insert(e.time());
        }
    }
    let mx = s.m_x * s.bays as f64;
    let rigid = m * BRAKING_G * G;
    Ok(BrakingRow {
        volume_fill: fill,
        baffles,
        surge_frequency: e.outputs().surge_frequencies[0],
        surge_mass_fraction: mx / m,
        liquid_mass: m,
        rigid_force: rigid,
        peak_force: peak,
        peak_over_rigid: peak / rigid,
        closed_form: 1.0 + mx / m,
        peak_surge_displacement: u_peak,
        invalid_time,
    })
}

/// Study 11.
pub fn braking_study(tick: Tick) -> Result<BrakingStudy, Error> {
    let cases: Vec<(f64, usize)> = BRAKING_FILLS
        .iter()
        .flat_map(|&f| BRAKING_BAFFLES.map(|b| (f, b)))
        .collect();
    let rows: Result<Vec<BrakingRow>, Error> = cases
        .par_iter()
        .map(|&(f, b)| {
            let r = braking_row(f, b);
            tick();
            r
        })
        .collect();
    Ok(BrakingStudy {
        tank: ROLLOVER_TANK.name(),
        tank_length: TRUCK_TANK_LENGTH,
        braking_g: BRAKING_G,
        dt: BRAKING_DT,
        rows: rows?,
    })
}
