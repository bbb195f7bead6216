//! The terminal kinetic credit (`MpcSettings::terminal_kinetic_value`) is one
//! cost term in both formulations: the MIQP builder's and the NLP's linear cost
//! on v_N move by the same −w1 · η · m · v₀, on top of the optional terminal
//! speed term, which it must not replace.

use ecoshift_models::recorded::read;
use ecoshift_strategies::mpc::build;
use ecoshift_strategies::nmpc::sqp::Nlp;
use ecoshift_strategies::nmpc::{fixed_nlp, NmpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::{repo, vehicle};

#[test]
fn the_terminal_kinetic_credit_is_the_same_term_in_the_miqp_and_the_nlp() {
    let veh = vehicle("single-speed");
    let rec = read(&repo().join("benches/instances/paper-sumo-run-01-c0085.json")).unwrap();
    let input = rec.plan_input(&veh);
    // (MIQP, NLP) linear cost of v_N, and v₀.
    let cost_of_v_n = |credit: bool| {
        let mut s = NmpcSettings::default();
        s.mpc.w_terminal_speed = 0.5;
        s.mpc.terminal_kinetic_value = credit;
        let s = s.on_paper_loop().unwrap();
        let mp = build(&input, s.part(|s| &s.mpc)).unwrap();
        let n = mp.layout.n;
        let (nlp, _, _) = fixed_nlp(&mp, &input, s.as_ref(), &[veh.ratio(0)], None);
        let (_, c, _) = nlp.objective();
        (mp.problem.c[mp.layout.v[n]], c[nlp.v(n)], mp.data.v0_m_s)
    };
    let (miqp_off, nlp_off, v0) = cost_of_v_n(false);
    let (miqp_on, nlp_on, _) = cost_of_v_n(true);
    let credit = 1e-3 * veh.efficiency() * veh.mass() * v0;
    assert!(v0 > 1.0 && credit > 0.0);
    assert!((miqp_off - nlp_off).abs() < 1e-9, "{miqp_off} vs {nlp_off}");
    for (name, on, off) in [("MIQP", miqp_on, miqp_off), ("NLP", nlp_on, nlp_off)] {
        assert!(
            (on - off + credit).abs() < 1e-9,
            "{name}: {on} against {off} − {credit}"
        );
    }
}
