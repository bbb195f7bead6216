#!/usr/bin/env python3
"""The paper's single-speed baseline NMPC (He & Sun), CasADi + IPOPT, as an
external controller: the same NLP as the in-process strategy `nmpc`
(strategies/src/nmpc/problem.rs on the data of strategies/src/mpc/builder),
solved by IPOPT as the paper did.

    ecoshift run --scenario paper-sumo/run-01 --vehicle single-speed --predictor ukf-pw \
        --strategy external --settings python/examples/casadi_nmpc.toml

Offline, on recorded cycles (cold start, regeneration-cutoff set fixed at the
start point, as the Rust SQP-vs-IPOPT comparison solves them):

    python3 python/examples/casadi_nmpc.py --offline benches/instances [--vehicle single-speed]

Per cycle, on the MPC grid k = 0..N (N = horizon / dt, Euler):
* variables d_k, v_k (k = 0..N), a_k, F_b,k [kN], P_b,k [kW] (k < N), slacks
  s_max,k, s_min,k (k = 1..N); the ratio r is the fixed gear's (`gear`,
  clamped to the vehicle), a constant;
* d_0 = 0, v_0 = the ego's speed; v_k within the speeds reachable under the
  acceleration and jerk limits; a_0 within the jerk link of the ego's measured
  acceleration (moved toward 0 when it would make v >= 0 unreachable: mpc/reach.rs);
* d_{k+1} = d_k + v_k dt, v_{k+1} = v_k + a_k dt, jerk rows on a_k - a_{k-1};
* F_r = m a + F_b + f_phi + C v^2, P_drv = p00 + p10 r v + p01 F_r / r + p11 v F_r;
* eta on the correct side (`eta = "split"`): P_b >= P_aux + P_drv / eta,
  P_b >= P_aux + eta P_drv, P_drv >= (P_min - P_aux) / eta; or the paper's
  P_b = P_aux + P_drv / eta (`"paper"`); P_min <= P_b <= P_max from the pack's
  current limits at the cycle's SOC;
* torque envelope r T_min(r v) <= F_r <= r T_max(r v), max regeneration
  F_r >= -m a_reg, motor speed r v <= w_max;
* low-speed cutoff F_r >= 0 at the steps whose speed at the start point is below
  v_lscp (the Rust SQP follows the iterate for `cutoff_freeze_iter` = 3
  iterations; IPOPT cannot, so the set is fixed at the start point and, with
  `cutoff_passes` > 1, solved again from the solution when the solution's set
  differs);
* spacing: d_k + s_max,k >= l_k + beta sigma_k - (d_max + d_max_headway_s v_lead,k),
  d_k + h_min v_k - s_min,k <= l_k - beta sigma_k - d_min (the lead resampled on the
  grid, its speed and sigma clamped at 0);
* cost: w0 (d_N - d_z)^2 + sum_k w1 P_b,k dt + w2 a_k^2 dt + sum_k w_max s_max,k^2
  + w_min s_min,k^2 (+ w_terminal_speed (v_N - v_lead,N)^2), d_z = l_N - 2 h_min v_lead,N.

Signals are not modelled (as in `nmpc`: the lead prediction and the harness's
safety filter handle red lights). Warm start: the previous solution's a and F_b
shifted by the elapsed time (last value held), re-integrated; P_b and slacks at
their smallest feasible values (NmpcNlp::guess).
"""

from __future__ import annotations

import os

# One thread for the linear algebra (set before casadi loads its libraries).
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Dict, List, Optional, Tuple  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

import ecoshift  # noqa: E402
from ecoshift import Cycle, Hello, Plan, SolveStats  # noqa: E402

KW = 1000.0
INF = math.inf

__version__ = "1.0.0"


@dataclass
class Settings:
    """`[controller]` of casadi_nmpc.toml; defaults = the Rust `NmpcSettings` /
    `MpcSettings` defaults (strategies/src/mpc/settings.rs, nmpc/mod.rs,
    nmpc/ipopt.rs). horizon_s, dt_s, d_min_m, h_min_s default to the loop's
    (hello.grid), as every built-in strategy's do (loop_grid.rs)."""

    horizon_s: Optional[float] = None
    dt_s: Optional[float] = None
    d_min_m: Optional[float] = None
    h_min_s: Optional[float] = None
    w0: float = 0.05
    w1: float = 1e-3
    w2: float = 0.5
    w_max: float = 1.0
    w_min: float = 10.0
    w_terminal_speed: float = 0.0
    beta: float = 1.0
    d_max_m: float = 40.0
    d_max_headway_s: float = 0.0
    slack_cap_m: Optional[float] = None
    eta: str = "split"
    gear: int = 1
    warm_start: bool = True
    warm_multipliers: bool = False
    cutoff_passes: int = 2
    # IPOPT (the Rust IpoptSettings preset)
    tol: float = 1e-8
    constr_viol_tol: float = 1e-6
    acceptable_tol: float = 1e-6
    max_iter: int = 200
    mu_strategy: str = "adaptive"
    accept_viol: float = 1e-3
    #: IPOPT's wall-clock limit = the cycle's time limit minus this [s]
    #: (the harness times the round trip; a late plan is not used).
    time_margin_s: float = 0.1
    extra_ipopt: Dict[str, object] = field(default_factory=dict)

    @classmethod
    def from_table(cls, t: dict) -> "Settings":
        s = cls()
        for k, v in t.items():
            if k == "ipopt":
                s.extra_ipopt = dict(v)
            elif hasattr(s, k):
                setattr(s, k, v)
            else:
                raise ValueError(f"[controller] unknown setting `{k}`")
        if s.eta not in ("split", "paper"):
            raise ValueError(f"[controller] eta: expected \"split\" or \"paper\", found {s.eta!r}")
        if s.cutoff_passes < 1:
            raise ValueError("[controller] cutoff_passes: expected >= 1")
        return s


# ------------------------------------------------------------------ data


def reach(v0, a_measured, v_max, a_min, a_max, j_min, j_max, dt, n):
    """mpc/reach.rs: reachable speeds per state 0..N and the jerk link used."""

    def min_speed_when_raising(a_prev):
        v, a, vmin = v0, a_prev, v0
        while a < 0.0:
            a = min(a + j_max * dt, a_max)
            v += a * dt
            vmin = min(vmin, v)
        return vmin

    def max_speed_when_lowering(a_prev):
        v, a, vmax = v0, a_prev, v0
        while a > 0.0:
            a = max(a + j_min * dt, a_min)
            v += a * dt
            vmax = max(vmax, v)
        return vmax

    a_prev = min(max(a_measured, a_min), a_max)
    relaxed = a_prev != a_measured
    if a_prev < 0.0 and min_speed_when_raising(a_prev) < 0.0:
        lo, hi = a_prev, 0.0
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            if min_speed_when_raising(mid) < 0.0:
                lo = mid
            else:
                hi = mid
        a_prev, relaxed = hi, True
    if a_prev > 0.0 and max_speed_when_lowering(a_prev) > v_max:
        lo, hi = 0.0, a_prev
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            if max_speed_when_lowering(mid) > v_max:
                hi = mid
            else:
                lo = mid
        a_prev, relaxed = lo, True
    v_lb = [v0] * (n + 1)
    v_ub = [v0] * (n + 1)
    a_up = a_dn = a_prev
    for k in range(n):
        a_up = min(a_up + j_max * dt, a_max)
        a_dn = max(a_dn + j_min * dt, a_min)
        v_ub[k + 1] = min(v_ub[k] + a_up * dt, v_max)
        v_lb[k + 1] = max(v_lb[k] + a_dn * dt, 0.0)
    return a_prev, relaxed, v_lb, v_ub


@dataclass
class CycleData:
    """What mpc::build prepares for the NLP (layout.rs CycleData)."""

    t0_s: float
    v0: float
    a_prev: float
    v_lb: List[float]
    v_ub: List[float]
    lead_pos: List[float]
    lead_speed: List[float]
    lead_sigma: List[float]
    d_z: float
    p_min: float
    p_max: float


def check_input(c: Cycle) -> Optional[str]:
    """mpc/builder/input.rs: finite numbers, a consistent lead."""
    e = c.ego
    for name, v in (("time_s", e.time_s), ("pos_m", e.pos_m), ("speed_m_s", e.speed_m_s),
                    ("accel_m_s2", e.accel_m_s2), ("soc", e.soc)):
        if not math.isfinite(v):
            return f"ego.{name} is {v}"
    if e.speed_m_s < 0.0:
        return f"ego.speed_m_s is negative ({e.speed_m_s})"
    lead = c.lead
    n = len(lead.pos_m)
    if n == 0 or len(lead.speed_m_s) != n or len(lead.sigma_pos_m) != n:
        return "lead prediction: positions, speeds and sigmas differ in length"
    if not (math.isfinite(lead.dt_s) and lead.dt_s > 0 and math.isfinite(lead.t0_s)):
        return f"lead prediction: t0 {lead.t0_s} dt {lead.dt_s}"
    if not all(math.isfinite(v) for v in (*lead.pos_m, *lead.speed_m_s, *lead.sigma_pos_m)):
        return "lead prediction has a non-finite value"
    return None


def fallback_plan(c: Cycle, veh, n, dt, h_min, d_min, status, stats) -> Plan:
    """mpc/solution.rs fallback_plan: a gentle follower on the predicted lead."""
    lim = veh.config.limits
    ego = c.ego
    fin = lambda x, d=0.0: x if math.isfinite(x) else d  # noqa: E731
    v, d = max(fin(ego.speed_m_s), 0.0), 0.0
    a_prev = min(max(fin(ego.accel_m_s2), lim.accel_min_m_s2), lim.accel_max_m_s2)
    acc, gear = [], []
    wmax = veh.config.motor.max_speed_rad_s
    for k in range(n):
        t = fin(ego.time_s) + k * dt
        lp, lv, _ = c.lead.at(t) if len(c.lead) else (math.nan, math.nan, 0.0)
        gap = lp - fin(ego.pos_m)
        if math.isfinite(gap) and math.isfinite(lv):
            want = 0.3 * (gap - d - d_min - h_min * v) + 0.8 * (lv - v)
        else:
            want = lim.accel_min_m_s2 * 0.5
        a = min(max(want, lim.accel_min_m_s2), lim.accel_max_m_s2)
        a = min(max(a, a_prev + lim.jerk_min_m_s3 * dt), a_prev + lim.jerk_max_m_s3 * dt)
        a = max(a, -v / dt)
        gear.append(next((g for g in range(veh.n_gears()) if veh.ratio(g) * v <= wmax), veh.n_gears() - 1))
        acc.append(a)
        d += v * dt
        v = max(v + a * dt, 0.0)
        a_prev = a
    return Plan(dt_s=dt, accel_m_s2=acc, gear=gear, friction_brake_n=[0.0] * n, status=status, stats=stats)


# ------------------------------------------------------------------ the NLP


def _piecewise_linear(w, xs, ys):
    """Table1::eval as an SX expression: y_0 + sum of slope changes * max(w - x_i, 0),
    held beyond both ends (w >= 0 here)."""
    expr = ys[0]
    prev = 0.0
    for i in range(len(xs) - 1):
        s = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i])
        if s != prev:
            expr = expr + (s - prev) * ca.fmax(w - xs[i], 0.0)
        prev = s
    if prev != 0.0:
        expr = expr - prev * ca.fmax(w - xs[-1], 0.0)
    return expr


class NmpcNlp:
    """The fixed-ratio NLP (nmpc/problem.rs), built once; per cycle only bounds
    and two parameters (d_z, v_lead,N) change."""

    def __init__(self, hello: Hello, s: Settings, wall_s: float = 1e6):
        veh = hello.vehicle
        cfg = veh.config
        g = hello.grid
        self.s = s
        self.veh = veh
        self.dt = s.dt_s if s.dt_s is not None else g.prediction.dt_s
        horizon = s.horizon_s if s.horizon_s is not None else g.prediction.horizon_s
        n_real = horizon / self.dt
        if abs(n_real - round(n_real)) > 1e-6 or round(n_real) < 1:
            raise ValueError(f"horizon_s {horizon} is not a whole number of dt_s = {self.dt} steps")
        self.n = n = int(round(n_real))
        self.d_min = s.d_min_m if s.d_min_m is not None else g.spacing.d_min_m
        self.h_min = s.h_min_s if s.h_min_s is not None else g.spacing.h_min_s
        self.gear = min(max(int(s.gear), 0), veh.n_gears() - 1)
        self.r = r = veh.ratio(self.gear)
        self.m = m = veh.mass()
        self.c_wind = cw = cfg.body.c_wind
        self.f_phi = fphi = veh.f_phi_n()
        self.eta = eta = veh.efficiency()
        self.aux = cfg.auxiliary.power_w
        self.a_reg = -cfg.brakes.regen_max_decel_m_s2
        self.v_lscp = cfg.brakes.regen_cutoff_speed_m_s
        self.w_max = cfg.motor.max_speed_rad_s
        self.lim = cfg.limits
        pf = veh.power_fit
        self.pf = (pf.p00, pf.p10, pf.p01, pf.p11)
        self.split = s.eta == "split"

        d = ca.SX.sym("d", n + 1)
        v = ca.SX.sym("v", n + 1)
        a = ca.SX.sym("a", n)
        fb = ca.SX.sym("fb", n)
        pb = ca.SX.sym("pb", n)
        smax = ca.SX.sym("smax", n)  # state k = 1..N at index k-1
        smin = ca.SX.sym("smin", n)
        x = ca.vertcat(d, v, a, fb, pb, smax, smin)
        self.nx = x.shape[0]
        self.i_d = 0
        self.i_v = n + 1
        self.i_a = 2 * n + 2
        self.i_fb = 3 * n + 2
        self.i_pb = 4 * n + 2
        self.i_smax = 5 * n + 2
        self.i_smin = 6 * n + 2
        par = ca.SX.sym("p", 2)  # d_z, v_lead,N

        dt = self.dt
        rows = []
        keys = []  # (row family, step) per row, to shift multipliers in time
        # Linear rows, in problem.rs's order: dynamics and jerk per step, then spacing.
        self.row_jerk = []
        for k in range(n):
            rows.append(d[k + 1] - d[k] - v[k] * dt)
            rows.append(v[k + 1] - v[k] - a[k] * dt)
            keys += [(0, k), (1, k)]
            if k > 0:
                self.row_jerk.append(len(rows))
                rows.append(a[k] - a[k - 1])
                keys.append((2, k))
        self.row_space = len(rows)
        for k in range(1, n + 1):
            rows.append(d[k] + smax[k - 1])
            rows.append(d[k] + self.h_min * v[k] - smin[k - 1])
            keys += [(3, k), (4, k)]
        self.row_nl = len(rows)
        p00, p10, p01, p11 = self.pf
        env = veh.envelope
        tmax_x, tmax_y = env.max.x, env.max.y
        tmin_x, tmin_y = env.min.x, env.min.y
        for k in range(n):
            f = m * a[k] + KW * fb[k] + fphi + cw * v[k] * v[k]
            pd = p00 + p10 * r * v[k] + p01 * f / r + p11 * v[k] * f
            w = r * v[k]
            rows.append(pb[k] - (self.aux + pd / eta) / KW)
            rows.append(pb[k] - (self.aux + eta * pd) / KW)
            rows.append(pd / KW)
            rows.append((r * _piecewise_linear(w, tmax_x, tmax_y) - f) / KW)
            rows.append((f - r * _piecewise_linear(w, tmin_x, tmin_y)) / KW)
            rows.append((f - m * self.a_reg) / KW)
            rows.append(f / KW)
            rows.append(w / 100.0)
            keys += [(8 + q, k) for q in range(8)]
        gexpr = ca.vertcat(*rows)
        self.ng = gexpr.shape[0]
        self.row_key = keys
        self.var_key = ([(0, k) for k in range(n + 1)] + [(1, k) for k in range(n + 1)]
                        + [(b, k) for b in range(2, 7) for k in range(n)])

        cost = s.w0 * (d[n] - par[0]) ** 2
        for k in range(n):
            cost += s.w1 * dt * KW * pb[k] + s.w2 * dt * a[k] ** 2
        for k in range(n):
            cost += s.w_max * smax[k] ** 2 + s.w_min * smin[k] ** 2
        if s.w_terminal_speed > 0.0:
            cost += s.w_terminal_speed * (v[n] - par[1]) ** 2

        self.g_fun = ca.Function("g", [x], [gexpr])
        self.f_fun = ca.Function("f", [x, par], [cost])
        opts = {
            "print_time": False,
            "verbose": False,
            "error_on_fail": False,
            "ipopt": {
                "print_level": 0,
                "sb": "yes",
                "tol": s.tol,
                "constr_viol_tol": s.constr_viol_tol,
                "acceptable_tol": s.acceptable_tol,
                "max_iter": int(s.max_iter),
                "mu_strategy": s.mu_strategy,
                "linear_solver": "mumps",
                "hessian_approximation": "exact",
                # IPOPT's own wall-clock stop at the cycle's budget (less a margin
                # for the round trip); the harness's budget is the same every cycle.
                "max_wall_time": float(wall_s),
                **({"warm_start_init_point": "yes"} if s.warm_multipliers else {}),
                **s.extra_ipopt,
            },
        }
        self.solver = ca.nlpsol("nmpc", "ipopt", {"x": x, "p": par, "f": cost, "g": gexpr}, opts)
        self.opts = opts

    # -------------------------------------------------------------- per cycle

    def data(self, c: Cycle) -> CycleData:
        lim = self.lim
        n, dt = self.n, self.dt
        ego = c.ego
        v0 = min(ego.speed_m_s, lim.speed_max_m_s)
        a_prev, _, v_lb, v_ub = reach(v0, ego.accel_m_s2, lim.speed_max_m_s, lim.accel_min_m_s2,
                                      lim.accel_max_m_s2, lim.jerk_min_m_s3, lim.jerk_max_m_s3, dt, n)
        p_min, p_max = self.veh.battery.power_limits(min(max(ego.soc, 0.0), 1.0))
        lp, ls, lsig = [], [], []
        for k in range(n + 1):
            p, vv, sg = c.lead.at(ego.time_s + k * dt)
            lp.append(p - ego.pos_m)
            ls.append(max(vv, 0.0))
            lsig.append(max(sg, 0.0))
        d_z = lp[n] - 2.0 * self.h_min * ls[n]
        return CycleData(ego.time_s, v0, a_prev, v_lb, v_ub, lp, ls, lsig, d_z, p_min, p_max)

    def bounds(self, cd: CycleData):
        n, dt, s, lim = self.n, self.dt, self.s, self.lim
        lbx = np.full(self.nx, -INF)
        ubx = np.full(self.nx, INF)
        lbx[self.i_d] = ubx[self.i_d] = 0.0
        lbx[self.i_v] = ubx[self.i_v] = cd.v0
        for k in range(1, n + 1):
            lbx[self.i_v + k] = cd.v_lb[k]
            ubx[self.i_v + k] = cd.v_ub[k]
        for k in range(n):
            lo, hi = lim.accel_min_m_s2, lim.accel_max_m_s2
            if k == 0:
                lo = max(lo, cd.a_prev + lim.jerk_min_m_s3 * dt)
                hi = min(hi, cd.a_prev + lim.jerk_max_m_s3 * dt)
            lbx[self.i_a + k], ubx[self.i_a + k] = lo, hi
            lbx[self.i_fb + k], ubx[self.i_fb + k] = 0.0, self.veh.config.brakes.friction_max_n / KW
            lbx[self.i_pb + k], ubx[self.i_pb + k] = cd.p_min / KW, cd.p_max / KW
        lbx[self.i_smax:self.i_smax + n] = 0.0
        lbx[self.i_smin:self.i_smin + n] = 0.0
        if s.slack_cap_m is not None:
            ubx[self.i_smin:self.i_smin + n] = s.slack_cap_m
        lbg = np.zeros(self.ng)
        ubg = np.zeros(self.ng)
        for i in self.row_jerk:
            lbg[i], ubg[i] = lim.jerk_min_m_s3 * dt, lim.jerk_max_m_s3 * dt
        for k in range(1, n + 1):
            i = self.row_space + 2 * (k - 1)
            dmax = s.d_max_m + s.d_max_headway_s * cd.lead_speed[k]
            bs = s.beta * cd.lead_sigma[k]
            lbg[i], ubg[i] = cd.lead_pos[k] + bs - dmax, INF
            lbg[i + 1], ubg[i + 1] = -INF, cd.lead_pos[k] - bs - self.d_min
        chg = (cd.p_min - self.aux) / self.eta / KW
        for k in range(n):
            i = self.row_nl + 8 * k
            if self.split:
                lbg[i:i + 3] = (0.0, 0.0, chg)
                ubg[i:i + 3] = INF
            else:
                lbg[i], ubg[i] = 0.0, 0.0
                lbg[i + 1:i + 3], ubg[i + 1:i + 3] = -INF, INF
            lbg[i + 3:i + 6], ubg[i + 3:i + 6] = 0.0, INF
            lbg[i + 6], ubg[i + 6] = -INF, INF  # cutoff: set per solve
            wmax = max(self.w_max, self.r * cd.v0 + 1e-6) if k == 0 else self.w_max
            lbg[i + 7], ubg[i + 7] = -INF, wmax / 100.0
        return lbx, ubx, lbg, ubg

    def set_cutoff(self, lbg, x) -> List[bool]:
        act = [bool(x[self.i_v + k] < self.v_lscp) for k in range(self.n)]
        for k, on in enumerate(act):
            lbg[self.row_nl + 8 * k + 6] = 0.0 if on else -INF
        return act

    def battery_power_w(self, v, a, fb) -> float:
        """aux + battery_side_power_w(P_drv, eta, Split) at one step."""
        p00, p10, p01, p11 = self.pf
        f = self.m * a + KW * fb + self.f_phi + self.c_wind * v * v
        pd = p00 + p10 * self.r * v + p01 * f / self.r + p11 * v * f
        return self.aux + (pd * self.eta if pd < 0.0 else pd / self.eta)

    def guess(self, lbx, ubx, lbg, ubg, acc=(), fb=()) -> np.ndarray:
        """NmpcNlp::guess: accelerations clamped to the limits and the jerk link,
        speeds and positions integrated, P_b and slacks at their smallest values."""
        n, dt, lim = self.n, self.dt, self.lim
        x = np.zeros(self.nx)
        v, d = lbx[self.i_v], 0.0
        a_prev = math.nan
        for k in range(n):
            a = acc[k] if k < len(acc) else 0.0
            if math.isfinite(a_prev):
                a = min(max(a, a_prev + lim.jerk_min_m_s3 * dt), a_prev + lim.jerk_max_m_s3 * dt)
            a = min(max(a, lbx[self.i_a + k]), ubx[self.i_a + k])
            vn = min(max(v + a * dt, lbx[self.i_v + k + 1]), ubx[self.i_v + k + 1])
            a = (vn - v) / dt
            x[self.i_d + k] = d
            x[self.i_v + k] = v
            x[self.i_a + k] = a
            f = fb[k] if k < len(fb) else 0.0
            x[self.i_fb + k] = min(max(f, lbx[self.i_fb + k]), ubx[self.i_fb + k])
            d += v * dt
            v = vn
            a_prev = a
        x[self.i_d + n] = d
        x[self.i_v + n] = v
        for k in range(n):
            pb = self.battery_power_w(x[self.i_v + k], x[self.i_a + k], x[self.i_fb + k]) / KW
            x[self.i_pb + k] = min(max(pb, lbx[self.i_pb + k]), ubx[self.i_pb + k])
        for k in range(1, n + 1):
            i = self.row_space + 2 * (k - 1)
            x[self.i_smax + k - 1] = max(lbg[i] - x[self.i_d + k], 0.0)
            act = x[self.i_d + k] + self.h_min * x[self.i_v + k]
            cap = ubx[self.i_smin + k - 1]
            x[self.i_smin + k - 1] = min(max(act - ubg[i + 1], 0.0), cap)
        return x

    @staticmethod
    def shift_index(keys, steps: int) -> np.ndarray:
        """Per entry, the entry of the same family `steps` later (the last held):
        NmpcNlp::shift_multipliers, for rows and for variable bounds."""
        index = {key: i for i, key in enumerate(keys)}
        last: Dict[int, int] = {}
        for fam, k in keys:
            last[fam] = max(last.get(fam, k), k)
        return np.array([index[(fam, min(k + steps, last[fam]))] for fam, k in keys])

    def shifted_multipliers(self, lam, steps: int):
        cache = self.__dict__.setdefault("_shift_cache", {})
        if steps not in cache:
            cache[steps] = (self.shift_index(self.row_key, steps), self.shift_index(self.var_key, steps))
        ig, ix = cache[steps]
        return lam[0][ig], lam[1][ix]

    def violation(self, x, lbg, ubg) -> float:
        """Summed row violation (as the Rust SQP's and IPOPT's)."""
        g = np.asarray(self.g_fun(x)).ravel()
        return float(np.sum(np.maximum(lbg - g, 0.0) + np.maximum(g - ubg, 0.0)))

    def cutoff_violations(self, x) -> int:
        n = self.n
        cnt = 0
        for k in range(n):
            v = x[self.i_v + k]
            f = self.m * x[self.i_a + k] + KW * x[self.i_fb + k] + self.f_phi + self.c_wind * v * v
            if v < self.v_lscp and f < -1.0:
                cnt += 1
        return cnt

    def solve(self, x0, lbx, ubx, lbg, ubg, par, lam0=None):
        """One IPOPT solve; returns (x, f, status, iterations, violation, lam_g, lam_x, return_status)."""
        args = dict(x0=np.clip(x0, lbx, ubx), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, p=par)
        if lam0 is not None:
            args["lam_g0"], args["lam_x0"] = lam0
        res = self.solver(**args)
        st = self.solver.stats()
        x = np.asarray(res["x"]).ravel()
        return (x, float(res["f"]), st.get("return_status", "?"), int(st.get("iter_count", 0)),
                self.violation(x, lbg, ubg), np.asarray(res["lam_g"]).ravel(), np.asarray(res["lam_x"]).ravel())


_IPOPT_STATUS = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "not-converged",
    "Maximum_Iterations_Exceeded": "not-converged",
    "Maximum_CpuTime_Exceeded": "time-limit",
    "Maximum_WallTime_Exceeded": "time-limit",
    "Infeasible_Problem_Detected": "infeasible",
    "Restoration_Failed": "infeasible",
}


@dataclass
class Warm:
    t0_s: float
    accel: List[float]
    fb_kn: List[float]
    lam: Optional[Tuple[np.ndarray, np.ndarray]] = None


class CasadiNmpc:
    """The controller: start(hello) builds the NLP, plan(cycle) solves a cycle."""

    def __init__(self):
        self.nlp: Optional[NmpcNlp] = None
        self.warm: Optional[Warm] = None
        self.solve_times: List[float] = []

    def start(self, hello: Hello) -> None:
        self.s = Settings.from_table(hello.settings or {})
        self.hello = hello
        # Without budget_s in hello, assume the harness's default 1 s (rebuilt at the
        # first cycle if its time_limit_s is shorter: IPOPT's wall limit is fixed per solver).
        self._build(hello.budget_s if hello.budget_s is not None else 1.0)

    def _build(self, budget_s: float) -> None:
        hello = self.hello
        self._budget_s = budget_s
        t = time.perf_counter()
        self.nlp = NmpcNlp(hello, self.s, wall_s=max(budget_s - self.s.time_margin_s, 0.05))
        print(
            f"casadi_nmpc {__version__}: casadi {ca.__version__}, N = {self.nlp.n}, dt = {self.nlp.dt} s, "
            f"gear {self.nlp.gear} (r = {self.nlp.r} rad/m), eta {self.s.eta}, NLP built in "
            f"{1e3 * (time.perf_counter() - t):.0f} ms",
            file=sys.stderr,
        )

    def plan(self, c: Cycle, cold: bool = False, cutoff_passes: Optional[int] = None) -> Plan:
        t_start = time.perf_counter()
        if c.time_limit_s < self._budget_s - 1e-9:
            self._build(c.time_limit_s)
        nlp, s = self.nlp, self.s
        n, dt = nlp.n, nlp.dt
        bad = check_input(c)
        if bad is not None:
            self.warm = None
            st = SolveStats(extra={"bad_input": 1.0})
            return fallback_plan(c, nlp.veh, n, dt, nlp.h_min, nlp.d_min, "fallback", st)
        cd = nlp.data(c)
        lbx, ubx, lbg, ubg = nlp.bounds(cd)
        par = [cd.d_z, cd.lead_speed[n]]
        warm = None if (cold or not s.warm_start) else self.warm
        if warm is not None:
            sh = max(int(round((c.ego.time_s - warm.t0_s) / dt)), 0)
            shift = lambda v: [v[min(k + sh, len(v) - 1)] for k in range(len(v))]  # noqa: E731
            x0 = nlp.guess(lbx, ubx, lbg, ubg, shift(warm.accel), shift(warm.fb_kn))
        else:
            x0 = nlp.guess(lbx, ubx, lbg, ubg)
        lam0 = nlp.shifted_multipliers(warm.lam, sh) if (warm is not None and s.warm_multipliers) else None
        x_start = np.clip(x0, lbx, ubx)
        act = nlp.set_cutoff(lbg, x_start)
        passes = s.cutoff_passes if cutoff_passes is None else cutoff_passes
        iters = 0
        deadline = t_start + max(c.time_limit_s - s.time_margin_s, 0.05)
        for p in range(passes):
            x, f, rs, it, viol, lam_g, lam_x = nlp.solve(x0, lbx, ubx, lbg, ubg, par, lam0)
            iters += it
            if p + 1 == passes or not np.all(np.isfinite(x)):
                break
            # Another pass only while it can still finish inside the budget.
            spent = time.perf_counter() - t_start
            if time.perf_counter() + spent / (p + 1) > deadline:
                break
            new = [bool(x[nlp.i_v + k] < nlp.v_lscp) for k in range(n)]
            if new == act:
                break
            act = nlp.set_cutoff(lbg, x)
            x0, lam0 = x, (lam_g, lam_x)
        status = _IPOPT_STATUS.get(rs, "numerical-failure")
        usable = np.all(np.isfinite(x)) and math.isfinite(f) and (
            rs == "Solve_Succeeded" or (viol <= s.accept_viol and rs != "Invalid_Number_Detected")
        )
        stats = SolveStats(objective=f if usable else None, iterations=iters)
        stats.extra.update({
            "ipopt_ok": 1.0 if rs == "Solve_Succeeded" else 0.0,
            "nlp_violation": viol,
            "cutoff_steps": float(sum(act)),
            "cutoff_passes": float(p + 1),
        })
        self.solve_times.append(time.perf_counter() - t_start)
        if not usable:
            self.warm = None
            stats.extra["fallback"] = 1.0
            return fallback_plan(c, nlp.veh, n, dt, nlp.h_min, nlp.d_min, status, stats)
        self.warm = Warm(
            t0_s=c.ego.time_s,
            accel=[float(x[nlp.i_a + k]) for k in range(n)],
            fb_kn=[float(x[nlp.i_fb + k]) for k in range(n)],
            lam=(lam_g, lam_x),
        )
        smin = x[nlp.i_smin:nlp.i_smin + n]
        smax = x[nlp.i_smax:nlp.i_smax + n]
        stats.extra.update({
            "slack_active_steps": float(np.sum((smin > 1e-3) | (smax > 1e-3))),
            "slack_min_m": float(max(0.0, smin.max())),
            "slack_max_m": float(max(0.0, smax.max())),
            "cutoff_violation_steps": float(nlp.cutoff_violations(x)),
            "model_energy_j": float(np.sum(x[nlp.i_pb:nlp.i_pb + n]) * KW * dt),
        })
        return Plan(
            dt_s=dt,
            accel_m_s2=[float(x[nlp.i_a + k]) for k in range(n)],
            gear=[nlp.gear] * n,
            friction_brake_n=[max(float(x[nlp.i_fb + k]) * KW, 0.0) for k in range(n)],
            status=status,
            stats=stats,
        )


# ------------------------------------------------------------------ offline


def offline(args) -> int:
    from ecoshift import instances

    hello = instances.hello_for(args.vehicle, settings={"gear": args.gear})
    ctl = CasadiNmpc()
    ctl.start(hello)
    ref = {}
    if args.ref:
        for line in open(args.ref, encoding="utf-8"):
            p = line.split()
            if len(p) > 4 and p[2] in ("1-spd", "3-spd1"):
                try:
                    ref[(p[0], p[2])] = float(p[4])  # the IPOPT objective column
                except ValueError:
                    pass
    tag = "1-spd" if args.vehicle == "single-speed" else "3-spd1"
    rows, times = [], []
    for inst in instances.load_dir(args.offline):
        t = time.perf_counter()
        plan = ctl.plan(inst.cycle, cold=True, cutoff_passes=1)
        dt_ms = 1e3 * (time.perf_counter() - t)
        times.append(dt_ms)
        obj = plan.stats.objective if plan.stats else None
        r = ref.get((inst.id, tag))
        rel = abs(obj - r) / max(1.0, abs(obj), abs(r)) if (obj is not None and r is not None) else math.nan
        rows.append(rel)
        print(f"{inst.id:30} {inst.situation:18} {plan.status:14} obj {obj if obj is not None else math.nan:15.8f}"
              f" ref {r if r is not None else math.nan:15.8f} rel {rel:9.2e} a0 {plan.accel_m_s2[0]:+8.4f}"
              f" it {plan.stats.iterations:3d} {dt_ms:7.1f} ms")
    times.sort()
    good = [x for x in rows if x == x]
    print(f"summary: {len(rows)} instances, max rel diff {max(good) if good else math.nan:.2e}, "
          f"solve ms p50 {times[len(times) // 2]:.1f} p95 {times[int(round(0.95 * (len(times) - 1)))]:.1f}")
    return 0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--offline", metavar="DIR", help="solve recorded instances in DIR instead of serving")
    ap.add_argument("--vehicle", default="single-speed")
    ap.add_argument("--gear", type=int, default=1)
    ap.add_argument("--ref", help="nmpc_ipopt_compare output to compare objectives with")
    args = ap.parse_args()
    if args.offline:
        # IPOPT prints nothing at print_level 0 / sb yes, and offline we own stdout.
        sys.exit(offline(args))
    ctl = CasadiNmpc()
    code = ecoshift.serve(ctl, name="casadi-nmpc", version=__version__, exit=False)
    if ctl.solve_times:
        ts = sorted(ctl.solve_times)
        print(f"casadi_nmpc: {len(ts)} cycles, solve p50 {1e3 * ts[len(ts) // 2]:.1f} ms, "
              f"max {1e3 * ts[-1]:.1f} ms", file=sys.stderr)
    sys.exit(code)


if __name__ == "__main__":
    main()
