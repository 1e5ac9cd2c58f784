//! The report's study 10: the tractor tank-semitrailer (docs/model.md section 8) in a single-sine
//! lane change at 88 km/h, sloshing against rigid cargo at three fills. The module's conventions
//! are the parent's ([`super`]).

use super::*;

/// Speed of the articulated lane change: 88 km/h [m/s].
pub const ARTICULATED_SPEED: f64 = 88.0 / 3.6;
/// Steering-wheel amplitude of the articulated lane change [rad]: with ratio 20 a road-wheel
/// amplitude of 0.035 rad, a tractor peak lateral acceleration of about 0.2 g.
pub const ARTICULATED_STEER: f64 = 0.7;
/// Volume fills of the articulated lane change (every compartment the same).
pub const ARTICULATED_FILLS: [f64; 3] = [0.4, 0.6, 0.8];
/// Output interval and input hold of the articulated runs [s] (`tanker simulate --dt 0.001`).
pub const ARTICULATED_DT: f64 = 1e-3;
/// Duration of the articulated runs: the 2 s sine period of the 0.5 Hz lane change and 3 s after.
pub const ARTICULATED_DURATION: f64 = 5.0;
/// Every how many output points an articulated series keeps for the plots.
pub const ARTICULATED_PLOT_EVERY: usize = 10;

/// One articulated lane change: thinned series for the plots and the peaks over every output point.
#[derive(Debug, Clone, Serialize)]
pub struct ArticulatedRun {
    pub volume_fill: f64,
    /// "sloshing" or "rigid".
    pub liquid: &'static str,
    #[serde(skip)]
    pub time: Vec<f64>,
    /// Channels by name (see [`ArticulatedRun::CHANNELS`]).
    #[serde(skip)]
    pub channels: Vec<Vec<f64>>,
    /// Largest |semitrailer sprung roll| [rad].
    pub peak_trailer_roll: f64,
    /// Largest |LTR| of each axle group (steer, drive, semitrailer).
    pub peak_ltr: [f64; 3],
    /// Largest |a_y| of the tractor and of the semitrailer [m/s^2].
    pub peak_tractor_ay: f64,
    pub peak_trailer_ay: f64,
    /// peak_trailer_ay / peak_tractor_ay.
    pub rearward_amplification: f64,
    pub wheel_lift: bool,
    /// The first time the model was outside its range of validity (output `valid` false) [s].
    pub invalid_from: Option<f64>,
}

impl ArticulatedRun {
    /// Channel names (rows of the articulated outputs table), in the order of `channels`.
    pub const CHANNELS: [&'static str; 6] = [
        "roll_angle",
        "load_transfer_ratio_1",
        "load_transfer_ratio_2",
        "load_transfer_ratio_3",
        "lateral_acceleration",
        "trailer_lateral_acceleration",
    ];

    /// The thinned series of one channel.
    pub fn channel(&self, name: &str) -> &[f64] {
        let i = Self::CHANNELS
            .iter()
            .position(|c| *c == name)
            .expect("known channel");
        &self.channels[i]
    }
}

/// Study 10: the tractor tank-semitrailer (paper preset, T3) in a lane change.
#[derive(Debug, Clone, Serialize)]
pub struct ArticulatedStudy {
    pub tank: &'static str,
    pub speed: f64,
    pub steer: f64,
    pub steering_ratio: f64,
    pub frequency: f64,
    pub runs: Vec<ArticulatedRun>,
}

impl ArticulatedStudy {
    pub fn run(&self, fill: f64, liquid: &str) -> &ArticulatedRun {
        self.runs
            .iter()
            .find(|r| r.volume_fill == fill && r.liquid == liquid)
            .expect("known run")
    }
}

/// One articulated lane change, stepped as `tanker simulate --vehicle tractor-semitrailer` steps
/// it: the steer at the start of each output interval, held over it.
fn articulated_run(fill: f64, liquid: LiquidModel) -> Result<ArticulatedRun, Error> {
    use tanker_slosh::articulated::{self as art, ArticulatedConfig};
    let cfg = ArticulatedConfig {
        tank: ROLLOVER_TANK.section(),
        liquid,
        speed: ARTICULATED_SPEED,
        steering_ratio: PAPER_STEERING_RATIO,
        ..ArticulatedConfig::default()
    };
    let mut model = art::Model::with_inputs(
        cfg,
        art::Inputs {
            fills: [fill; 4],
            ..art::Inputs::default()
        },
    )?;
    let man = Maneuver::new(ManeuverKind::LaneChange, ARTICULATED_STEER);
    let channels =
        ArticulatedRun::CHANNELS.map(|n| art::output(n).expect("a channel is an output"));
    let mut run = ArticulatedRun {
        volume_fill: fill,
        liquid: liquid.name(),
        time: Vec::new(),
        channels: vec![Vec::new(); channels.len()],
        peak_trailer_roll: 0.0,
        peak_ltr: [0.0; 3],
        peak_tractor_ay: 0.0,
        peak_trailer_ay: 0.0,
        rearward_amplification: 0.0,
        wheel_lift: false,
        invalid_from: None,
    };
    let n = (ARTICULATED_DURATION / ARTICULATED_DT).round() as usize;
    for k in 0..=n {
        let t = model.time();
        let mut u = model.inputs();
        u.steer = man.value(t);
        model.set_inputs(u)?;
        let o = model.outputs();
        run.peak_trailer_roll = run.peak_trailer_roll.max(o.roll_angle.abs());
        for (p, l) in run.peak_ltr.iter_mut().zip(o.load_transfer_ratios) {
            *p = p.max(l.abs());
        }
        run.peak_tractor_ay = run.peak_tractor_ay.max(o.lateral_acceleration.abs());
        run.peak_trailer_ay = run
            .peak_trailer_ay
            .max(o.trailer_lateral_acceleration.abs());
        run.wheel_lift |= o.wheel_lift;
        if !o.valid && run.invalid_from.is_none() {
            run.invalid_from = Some(t);
        }
        if k.is_multiple_of(ARTICULATED_PLOT_EVERY) {
            run.time.push(t);
            for (c, spec) in run.channels.iter_mut().zip(&channels) {
                c.push(spec.value(&o));
            }
        }
        if k < n {
            model.step(ARTICULATED_DT)?;
        }
    }
    run.rearward_amplification = run.peak_trailer_ay / run.peak_tractor_ay;
    Ok(run)
}

/// Study 10.
pub fn articulated_study(tick: Tick) -> Result<ArticulatedStudy, Error> {
    let cases: Vec<(f64, LiquidModel)> = ARTICULATED_FILLS
        .iter()
        .flat_map(|&f| [(f, LiquidModel::Sloshing), (f, LiquidModel::Rigid)])
        .collect();
    let runs: Result<Vec<ArticulatedRun>, Error> = cases
        .par_iter()
        .map(|&(f, l)| {
            let r = articulated_run(f, l);
            tick();
            r
        })
        .collect();
    Ok(ArticulatedStudy {
        tank: ROLLOVER_TANK.name(),
        speed: ARTICULATED_SPEED,
        steer: ARTICULATED_STEER,
        steering_ratio: PAPER_STEERING_RATIO,
        frequency: maneuver::LANE_CHANGE_FREQUENCY,
        runs: runs?,
    })
}
