//! The spacing rows and the cost. For k = 1..=N: d_k + s_max ≥ lead_k + βσ_k −
//! d_max and d_k + h_min v_k − s_min ≤ lead_k − βσ_k − d_min, the slack written
//! with + s_min on the upper row so it softens that row, and priced
//! quadratically, so the problem is always feasible unless `slack_cap_m` caps
//! s_min. The cost is w0 (d_N − d_z)² + Σ (w1 P_b + w2 a²) dt, plus the optional
//! terminal speed term. The braking-safe rows ([`crate::mpc::braking`]), when
//! set, share the step's s_min.

use super::{Ctx, INF, KW};
use crate::mpc::layout::{CycleData, Layout};
use crate::mpc::settings::MpcOn;

/// The rows and cost on the cycle's lead (`data`: its relative position, speed
/// and σ on the grid k = 0..=N, the terminal target, the braking-safe rows and
/// d_max floors, the terminal speed credit).
pub(super) fn rows(cx: &mut Ctx, lay: &mut Layout, s: MpcOn<'_>, data: &CycleData) {
    let (lp, ls, lsig) = (&data.lead_pos_m, &data.lead_speed_m_s, &data.lead_sigma_m);
    let d_z = data.d_z_m;
    let (n, dt, spacing) = (lay.n, s.grid().dt_s(), s.grid().spacing);
    for k in 1..=n {
        let dmax = data.d_max_m(&s, k);
        let smax = cx.var(format!("smax_{k}"), 0.0, INF);
        let smin = cx.var(format!("smin_{k}"), 0.0, s.slack_cap_m.unwrap_or(INF));
        lay.smax.push(smax);
        lay.smin.push(smin);
        let bs = s.beta * lsig[k];
        cx.p.add_row(
            format!("gap_max_{k}"),
            vec![(lay.d[k], 1.0), (smax, 1.0)],
            lp[k] + bs - dmax,
            INF,
        );
        cx.p.add_row(
            format!("gap_min_{k}"),
            vec![(lay.d[k], 1.0), (lay.v[k], spacing.h_min_s), (smin, -1.0)],
            -INF,
            lp[k] - bs - spacing.d_min_m,
        );
        cx.p.add_quad(smax, smax, s.w_max);
        cx.p.add_quad(smin, smin, s.w_min);
    }
    for b in &data.braking {
        cx.p.add_row(
            format!("brake_safe_{}", b.k),
            vec![
                (lay.d[b.k], 1.0),
                (lay.v[b.k], b.v_coef),
                (lay.a[b.k - 1], b.a_coef),
                (lay.smin[b.k - 1], -1.0),
            ],
            -INF,
            b.hi,
        );
    }
    let dn = lay.d[n];
    cx.p.add_quad(dn, dn, s.w0);
    cx.p.c[dn] += -2.0 * s.w0 * d_z;
    cx.p.c0 += s.w0 * d_z * d_z;
    for k in 0..n {
        cx.p.c[lay.pb[k]] += s.w1 * dt * KW;
        cx.p.add_quad(lay.a[k], lay.a[k], s.w2 * dt);
    }
    cx.p.c[lay.v[n]] -= data.terminal_speed_credit;
    if s.w_terminal_speed > 0.0 {
        let vn = lay.v[n];
        cx.p.add_quad(vn, vn, s.w_terminal_speed);
        cx.p.c[vn] += -2.0 * s.w_terminal_speed * ls[n];
        cx.p.c0 += s.w_terminal_speed * ls[n] * ls[n];
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixture::row;
    use super::*;
    use crate::milp::Problem;

    #[test]
    fn one_slack_pair_and_two_rows_per_state_step_and_the_terminal_cost() {
        let mut cx = Ctx {
            p: Problem::new("t"),
        };
        let n = 2;
        let mut lay = Layout {
            n,
            ..Default::default()
        };
        lay.d = (0..=n)
            .map(|k| cx.var(format!("d_{k}"), -INF, INF))
            .collect();
        lay.v = (0..=n)
            .map(|k| cx.var(format!("v_{k}"), 0.0, 30.0))
            .collect();
        lay.a = (0..n)
            .map(|k| cx.var(format!("a_{k}"), -3.0, 2.0))
            .collect();
        lay.pb = (0..n)
            .map(|k| cx.var(format!("Pb_{k}"), -INF, INF))
            .collect();
        let s = crate::settings::paper_defaults::<crate::mpc::MpcSettings>();
        let data = CycleData {
            lead_pos_m: vec![30.0, 32.0, 34.0],
            lead_speed_m_s: vec![10.0; 3],
            lead_sigma_m: vec![0.0, 1.0, 2.0],
            d_z_m: 4.0,
            ..Default::default()
        };
        rows(&mut cx, &mut lay, s.as_ref(), &data);
        assert_eq!((lay.smax.len(), lay.smin.len(), cx.p.rows.len()), (2, 2, 4));
        // d_2 + 1.5 v_2 − s_min ≤ 34 − 2 − 5.
        let r = row(&cx.p, "gap_min_2");
        assert_eq!(
            r.coefs,
            [(lay.d[2], 1.0), (lay.v[2], 1.5), (lay.smin[1], -1.0)]
        );
        assert_eq!(r.hi, 27.0);
        // w0 (d_N − 4)²: the constant and the linear term.
        assert_eq!(cx.p.c0, s.w0 * 16.0);
        assert_eq!(cx.p.c[lay.d[2]], -8.0 * s.w0);
        assert_eq!(cx.p.c[lay.pb[1]], s.w1 * s.grid().dt_s() * KW);
    }
}
