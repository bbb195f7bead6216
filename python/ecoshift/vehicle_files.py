"""Offline: a vehicle file (``vehicles/*.toml``) as the ``hello.vehicle`` the
harness would send, for testing a controller without the harness.

The harness derives ``power_fit``, ``envelope`` and ``battery`` from the file
and its CSVs (``models/src/vehicle.rs``, ``motor.rs``, ``power_fit.rs``); this
module repeats those steps in Python (measured motor maps without
``scale_like`` only: the repository's ``single-speed`` and ``three-speed``
vehicles). A real run's hello is the authority: prefer
:func:`ecoshift.instances.hello_from_transcript` when you have a transcript.
"""

from __future__ import annotations

import csv
import math
import sys
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

from .protocol import (
    PAPER_GRID,
    Battery,
    Hello,
    LoopGrid,
    PowerFit,
    Table1,
    TorqueEnvelope,
    Vehicle,
    VehicleConfig,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = None


def _columns(path: Path) -> Dict[str, List[Optional[float]]]:
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    head = [h.strip() for h in rows[0]]
    cols: Dict[str, List[Optional[float]]] = {h: [] for h in head}
    for r in rows[1:]:
        if not r:
            continue
        for h, v in zip(head, r):
            v = v.strip()
            try:
                cols[h].append(float(v) if v else None)
            except ValueError:
                cols[h].append(None)
    return cols


def _lerp_table(x: Sequence[float], y: Sequence[float], q: float) -> float:
    """Rust ``Table1::eval_extrapolated``."""
    n = len(x)
    # partition_point(xi <= q)
    p = 0
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if x[mid] <= q:
            lo = mid + 1
        else:
            hi = mid
    p = lo
    i = 0 if p == 0 else (n - 2 if p >= n else p - 1)
    return y[i] + (y[i + 1] - y[i]) * (q - x[i]) / (x[i + 1] - x[i])


class MotorMap:
    """The measured loss map with row-wise interpolation (``models/src/motor.rs``)."""

    def __init__(self, measured: Path, extra: Optional[Path], toolbox_grid: Path):
        main = _columns(measured)
        pts = list(zip(main["speed_rad_s"], main["torque_nm"], main["loss_w"]))
        tagged: List[Tuple[int, Tuple[float, float, float]]] = [
            (int(main["grid_row"][i]), p) for i, p in enumerate(pts) if main["toolbox_outlier"][i] == 0.0
        ]
        sums: Dict[int, List[float]] = {}
        for r, p in tagged:
            s = sums.setdefault(r, [0.0, 0])
            s[0] += p[0]
            s[1] += 1
        means = [(r, sums[r][0] / sums[r][1]) for r in sorted(sums)]
        if extra is not None:
            e = _columns(extra)
            for p in zip(e["speed_rad_s"], e["torque_nm"], e["loss_w"]):
                best = min(means, key=lambda m: abs(m[1] - p[0]))  # first minimum, like Rust min_by
                tagged.append((best[0], p))
        g = _columns(toolbox_grid)
        zt_w, zt_l, zs_t, zs_l = [], [], [], []
        for i in range(len(g["speed_rad_s"])):
            loss = g["loss_el_w"][i]
            if loss is None:
                continue
            if g["grid_col"][i] == 1.0:
                zt_w.append(g["speed_rad_s"][i])
                zt_l.append(loss + g["loss_mech_w"][i])
            if g["grid_row"][i] == 1.0:
                zs_t.append(g["torque_nm"][i])
                zs_l.append(loss + g["loss_mech_w"][i])
        zero_torque = Table1(zt_w, zt_l)
        self.levels: List[Tuple[float, List[float], List[float]]] = [(0.0, zs_t, zs_l)]
        for r, mean in means:
            lp = sorted(((p[1], p[2]) for rr, p in tagged if rr == r), key=lambda q: q[0])
            t = [0.0] + [q[0] for q in lp]
            loss = [zero_torque.eval(mean)] + [q[1] for q in lp]
            self.levels.append((mean, t, loss))

    def loss_w(self, w: float, t: float) -> float:
        w, t = abs(w), abs(t)

        def at(lvl):
            return max(_lerp_table(lvl[1], lvl[2], t), 0.0)

        lv = self.levels
        if w <= lv[0][0]:
            return at(lv[0])
        if w >= lv[-1][0]:
            return at(lv[-1])
        i = max(k for k in range(len(lv)) if lv[k][0] <= w)
        a, b = lv[i], lv[i + 1]
        f = (w - a[0]) / (b[0] - a[0])
        return at(a) * (1.0 - f) + at(b) * f

    def electrical_power_w(self, w: float, t: float) -> float:
        return w * t + self.loss_w(w, t)


def _least_squares(pts: List[Tuple[float, float, float]]) -> List[float]:
    """``power_fit::least_squares``: normal equations on column-scaled data,
    Gauss-Jordan with partial pivoting (the same arithmetic as the Rust)."""

    def basis(w, t):
        return [1.0, w, t, w * t]

    scale = [0.0] * 4
    for p in pts:
        for i, b in enumerate(basis(p[0], p[1])):
            scale[i] = max(scale[i], abs(b))
    a = [[0.0] * 5 for _ in range(4)]
    for p in pts:
        b = basis(p[0], p[1])
        for i in range(4):
            for j in range(4):
                a[i][j] += b[i] / scale[i] * b[j] / scale[j]
            a[i][4] += b[i] / scale[i] * p[2]
    for col in range(4):
        piv = col
        for r in range(col, 4):
            # max_by returns the last maximum
            if abs(a[r][col]) >= abs(a[piv][col]):
                piv = r
        a[col], a[piv] = a[piv], a[col]
        for row in range(4):
            if row != col and a[col][col] != 0.0:
                f = a[row][col] / a[col][col]
                for k in range(col, 5):
                    a[row][k] -= f * a[col][k]
    return [a[i][4] / a[i][i] / scale[i] for i in range(4)]


def fit_power(motor: MotorMap, env: TorqueEnvelope, cfg: VehicleConfig) -> PowerFit:
    """``power_fit::fit_power_model`` over the motoring region."""
    r_max = max(cfg.transmission.ratios)
    w_top = min(r_max * cfg.limits.speed_max_m_s, env.max_speed_rad_s)
    pts = []
    for i in range(41):
        w = w_top * i / 40
        hi, lo = env.t_max(w), 0.0
        for j in range(41):
            t = lo + (hi - lo) * j / 40
            pts.append((w, t, motor.electrical_power_w(w, t)))
    c = _least_squares(pts)

    def f(w, t):
        return c[0] + c[1] * w + c[2] * t + c[3] * w * t

    mean = sum(p[2] for p in pts) / len(pts)
    ss_tot = sum((p[2] - mean) ** 2 for p in pts)
    ss_res = sum((p[2] - f(p[0], p[1])) ** 2 for p in pts)
    pct = sorted(100.0 * abs(f(p[0], p[1]) - p[2]) / abs(p[2]) for p in pts if abs(p[2]) >= 1000.0)
    med = pct[len(pct) // 2] if pct else math.nan
    return PowerFit(
        p00=c[0],
        p10=c[1],
        p01=c[2],
        p11=c[3],
        r2=1.0 - ss_res / ss_tot,
        median_pct_error=med,
        n_points=len(pts),
        max_speed_rad_s=max(p[0] for p in pts),
    )


def _config_dict(raw: dict) -> dict:
    """The TOML table with serde's defaults filled in (as the harness serialises it)."""
    d = {k: (dict(v) if isinstance(v, dict) else v) for k, v in raw.items()}
    d["body"].setdefault("grade_rad", 0.0)
    t = d["transmission"]
    for k, v in (("upshift_speeds_m_s", []), ("downshift_speeds_m_s", []), ("shift_time_s", 0.0), ("shift_energy_j", 0.0)):
        t.setdefault(k, v)
    m = d["motor"]
    m.setdefault("format", "measured")
    for k in ("map_extra", "anchor_grid", "scale_like"):
        m.setdefault(k, None)
    return d


def load_vehicle(path: Union[str, Path]) -> Vehicle:
    """A vehicle file as ``hello.vehicle``."""
    if tomllib is None:  # pragma: no cover
        raise RuntimeError("load_vehicle needs Python >= 3.11 (tomllib)")
    path = Path(path)
    raw = tomllib.loads(path.read_text(encoding="utf-8"))
    cfg = VehicleConfig.from_dict(_config_dict(raw))
    base = path.parent
    mc = cfg.motor
    if mc.format != "measured" or mc.scale_like is not None:
        raise NotImplementedError(
            f"{path}: motor.format = {mc.format!r}, scale_like = {mc.scale_like!r}: only measured maps "
            "without scale_like are reproduced offline; take the hello from a run's transcript instead"
        )
    e = _columns(base / mc.envelope)
    env = TorqueEnvelope(
        max=Table1(e["speed_rad_s"], e["torque_max_nm"]),
        min=Table1(e["speed_rad_s"], e["torque_min_nm"]),
        max_speed_rad_s=mc.max_speed_rad_s,
    )
    motor = MotorMap(
        base / mc.map,
        base / mc.map_extra if mc.map_extra else None,
        base / mc.anchor_grid,
    )
    b = cfg.battery
    o = _columns(base / b.ocv)
    r = b.cell_resistance_ohm
    if isinstance(r, (int, float)):
        r_cell = Table1([0.0, 1.0], [float(r), float(r)])
    else:
        r_cell = Table1([float(p[0]) for p in r], [float(p[1]) for p in r])
    batt = Battery(
        cells_series=b.cells_series,
        cells_parallel=b.cells_parallel,
        cell_capacity_ah=b.cell_capacity_ah,
        ocv_cell=Table1(o["soc"], o["ocv_cell_v"]),
        r_cell=r_cell,
        max_discharge_a=b.max_discharge_current_a,
        max_charge_a=b.max_charge_current_a,
        soc_min=b.soc_min,
        soc_max=b.soc_max,
    )
    return Vehicle(config=cfg, power_fit=fit_power(motor, env, cfg), envelope=env, battery=batt)


def find_root(start: Union[str, Path, None] = None) -> Path:
    """The repository root (the first parent holding ``vehicles/``)."""
    p = Path(start or Path.cwd()).resolve()
    for q in (p, *p.parents):
        if (q / "vehicles").is_dir() and (q / "benches").is_dir():
            return q
    raise FileNotFoundError(f"no ecoshift repository (vehicles/, benches/) at or above {p}")


def hello_for(
    vehicle: Union[str, Path] = "single-speed",
    settings: Optional[dict] = None,
    grid: LoopGrid = PAPER_GRID,
    budget_s: float = 1.0,
    root: Union[str, Path, None] = None,
) -> Hello:
    """The hello a run with this vehicle would start with (the paper's loop by
    default). ``vehicle`` is a name in ``vehicles/`` or a path to a TOML file."""
    v = Path(vehicle)
    if not v.suffix:
        v = find_root(root) / "vehicles" / f"{vehicle}.toml"
    return Hello(vehicle=load_vehicle(v), grid=grid, budget_s=budget_s, settings=dict(settings or {}))
