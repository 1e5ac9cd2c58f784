use tanker_slosh::maneuver::{Maneuver, ManeuverKind};
use tanker_slosh::rollover::dynamic::*;
use tanker_slosh::*;
fn main() {
    let cfg = ModelConfig { tank: TankPreset::T1.section(), liquid: LiquidModel::Rigid, speed: 22.0, steering_ratio: 20.0, ..ModelConfig::default() };
    let model = Model::with_inputs(cfg, Inputs { fill: 0.8, ..Inputs::default() }).unwrap();
    let mut v = SingleUnit::new(model).unwrap();
    let m = Maneuver { ramp_time: 60.0, ..Maneuver::new(ManeuverKind::RampSteer, 1.4) };
    let r = simulate(&mut v, &m, &ThresholdSettings { output_step: 0.02, ..Default::default() }).unwrap();
    println!("{r:?}");
}
