//! A digest of every problem the builder writes (every formulation combination,
//! every recorded instance of `benches/instances/`, every vehicle), from the
//! `Debug` text (shortest round-trip floats, names, order). A change meant as
//! pure structure prints the same digest before and after; `VERBOSE=1` prints
//! one line per problem to find the first that differs.
//!
//! `cargo run --release -p ecoshift-strategies --example builder_digest`
use ecoshift_models::recorded::read_dir;
use ecoshift_strategies::mpc::settings::*;
use ecoshift_strategies::mpc::{build, MpcSettings};
use ecoshift_testkit::{repo, vehicle, vehicle_variant};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

fn main() {
    let set = read_dir(&repo().join("benches/instances")).unwrap();
    let mut all = DefaultHasher::new();
    let mut count = 0;
    // The third is the paper experiment's eta ablation, `three-speed@eta=0.93`.
    let vehicles = [
        vehicle("three-speed"),
        vehicle("single-speed"),
        vehicle_variant("three-speed", "transmission.efficiency", 0.93),
    ];
    for veh in &vehicles {
        let vehicle_name = veh.name();
        for rec in &set {
            let input = rec.plan_input(&veh);
            for gear in [GearForm::BigM, GearForm::Hull] {
                for big_m in [BigMRule::Paper, BigMRule::Tight] {
                    for cutoff in [CutoffForm::Sos2, CutoffForm::SharedSos2, CutoffForm::Binary] {
                        for eta in [EtaPlacement::Paper, EtaPlacement::Split] {
                            for mccormick in [
                                McCormickForm::MotorBox,
                                McCormickForm::SpeedForce,
                                McCormickForm::Piecewise,
                            ] {
                                let f = Formulation {
                                    gear,
                                    big_m,
                                    cutoff,
                                    eta,
                                    mccormick,
                                };
                                let s = MpcSettings::builder().formulation(f).build().unwrap();
                                let text = match build(&input, s.as_ref()) {
                                    Ok(mp) => format!("{:?}", mp),
                                    Err(e) => format!("ERR {e:?}"),
                                };
                                let mut h = DefaultHasher::new();
                                text.hash(&mut h);
                                let d = h.finish();
                                d.hash(&mut all);
                                count += 1;
                                if std::env::var("VERBOSE").is_ok() {
                                    println!("{vehicle_name} {} {} {d:016x}", rec.id, f.label());
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    println!("{count} problems, digest {:016x}", all.finish());
}
