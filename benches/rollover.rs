//! Speed of the dynamic rollover thresholds (docs/model.md section 9): one threshold (T3, fill 0.5,
//! lane change at 0.5 Hz, 22 m/s, sloshing and rigid cargo; about 6-12 simulations of 5 s each) on
//! one core (single unit and tractor-semitrailer), and the map of 3 tanks x 9 fills x 15 steer frequencies x 2 cargoes (810 thresholds)
//! on two threads, as `tanker rollover --tanks T1,T3,T5 --fills 0.1:0.9:0.1 --frequencies
//! 0.1:1.5:0.1 --liquid sloshing,rigid` computes it (models built once per tank and cargo).

use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

use criterion::{criterion_group, criterion_main, Criterion};
use tanker_slosh::articulated::{self as art, ArticulatedConfig};
use tanker_slosh::maneuver::{Maneuver, ManeuverKind};
use tanker_slosh::rollover::articulated::Articulated;
use tanker_slosh::rollover::dynamic::{dynamic_threshold, SingleUnit, ThresholdSettings};
use tanker_slosh::{Inputs, LiquidModel, Model, ModelConfig, TankPreset};

fn model(tank: TankPreset, liquid: LiquidModel, fill: f64) -> Model {
    let cfg = ModelConfig {
        tank: tank.section(),
        liquid,
        speed: 22.0,
        steering_ratio: 20.0,
        ..ModelConfig::default()
    };
    Model::with_inputs(
        cfg,
        Inputs {
            fill,
            ..Inputs::default()
        },
    )
    .unwrap()
}

fn lane_change(f: f64) -> Maneuver {
    Maneuver {
        frequency: f,
        ..Maneuver::new(ManeuverKind::LaneChange, 1.0)
    }
}

fn one_threshold(c: &mut Criterion) {
    let mut g = c.benchmark_group("rollover");
    g.sample_size(30);
    let s = ThresholdSettings::default();
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        let base = model(TankPreset::T3, liquid, 0.5);
        let name = format!(
            "threshold_lane_change_T3_0.5_{}",
            if liquid == LiquidModel::Rigid {
                "rigid"
            } else {
                "sloshing"
            }
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut v = SingleUnit::new(base.clone()).unwrap();
                black_box(
                    dynamic_threshold(&mut v, &lane_change(0.5), &s)
                        .unwrap()
                        .critical_steer,
                )
            })
        });
    }
    // The tractor-semitrailer (docs/model.md section 8), same case, steer held per 1 ms.
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        let cfg = ArticulatedConfig {
            tank: TankPreset::T3.section(),
            liquid,
            speed: 22.0,
            steering_ratio: 20.0,
            ..ArticulatedConfig::default()
        };
        let base = art::Model::with_inputs(
            cfg,
            art::Inputs {
                fills: [0.5; 4],
                ..art::Inputs::default()
            },
        )
        .unwrap();
        let name = format!(
            "semitrailer_threshold_lane_change_T3_0.5_{}",
            if liquid == LiquidModel::Rigid {
                "rigid"
            } else {
                "sloshing"
            }
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut v = Articulated::new(base.clone()).unwrap();
                black_box(
                    dynamic_threshold(&mut v, &lane_change(0.5), &s)
                        .unwrap()
                        .critical_steer,
                )
            })
        });
    }
    g.finish();
}

fn map(c: &mut Criterion) {
    let tanks = [TankPreset::T1, TankPreset::T3, TankPreset::T5];
    let mut cases = Vec::new();
    for tank in tanks {
        for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
            let base = model(tank, liquid, 0.5);
            for i in 1..=9 {
                for j in 1..=15 {
                    cases.push((base.clone(), i as f64 / 10.0, j as f64 / 10.0));
                }
            }
        }
    }
    assert_eq!(cases.len(), 810);
    let s = ThresholdSettings::default();
    let run_all = |threads: usize| {
        let next = AtomicUsize::new(0);
        let sum = std::sync::Mutex::new(0.0);
        std::thread::scope(|sc| {
            for _ in 0..threads {
                sc.spawn(|| {
                    let mut local = 0.0;
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some((base, fill, f)) = cases.get(k) else {
                            break;
                        };
                        let mut m = base.clone();
                        m.set_inputs(Inputs {
                            fill: *fill,
                            ..Inputs::default()
                        })
                        .unwrap();
                        let mut v = SingleUnit::new(m).unwrap();
                        local += dynamic_threshold(&mut v, &lane_change(*f), &s)
                            .unwrap()
                            .threshold_g;
                    }
                    *sum.lock().unwrap() += local;
                });
            }
        });
        sum.into_inner().unwrap()
    };
    let mut g = c.benchmark_group("rollover");
    g.sample_size(10);
    g.bench_function("map_810_two_threads", |b| b.iter(|| black_box(run_all(2))));
    g.finish();
}

criterion_group!(benches, one_threshold, map);
criterion_main!(benches);
