#!/usr/bin/env python3
"""The constant-time-gap controller of docs/protocol.md: follow the predicted
lead at d_min + (h_min + 0.3 s) v, within the vehicle's acceleration limits.

    ecoshift run --scenario paper-sumo/run-01 --vehicle single-speed \
        --strategy external --settings python/examples/hello_time_gap.toml
"""
import ecoshift


def plan(hello, cycle):
    lim, sp = hello.vehicle.config.limits, hello.grid.spacing
    gap = cycle.lead.pos_m[0] - cycle.ego.pos_m
    want = sp.d_min_m + (sp.h_min_s + 0.3) * cycle.ego.speed_m_s
    a = 0.3 * (gap - want) + 0.6 * (cycle.lead.speed_m_s[0] - cycle.ego.speed_m_s)
    a = max(lim.accel_min_m_s2, min(lim.accel_max_m_s2, a))
    return ecoshift.Plan(dt_s=1.0, accel_m_s2=[a], status="rule")


if __name__ == "__main__":
    ecoshift.serve(plan, name="hello-time-gap", version="1")
