"""The messages of the external-controller protocol (docs/protocol.md), version 1.

Every message is a dataclass with ``from_dict`` (the parsed JSON object of one
line) and ``to_dict`` (what goes on the wire); :func:`parse_message` and
:func:`dumps` work on whole lines. Field names are the wire's, which are the
Rust serde names of the harness's types (``models/src``).

Standard library only: no numpy needed to speak the protocol.
"""

from __future__ import annotations

import bisect
import json
import math
from dataclasses import MISSING, dataclass, field, fields
from typing import Any, Dict, List, Optional, Union

PROTOCOL_VERSION = 1

#: Plan statuses (Rust ``SolveStatus``, kebab-case).
STATUSES = (
    "optimal",
    "gap-reached",
    "time-limit",
    "infeasible",
    "numerical-failure",
    "not-converged",
    "fallback",
    "rule",
)

#: Signal phases as this package names them (lower case, as docs/protocol.md
#: writes them) and as the harness serialises them (Rust ``Phase``: no serde
#: rename, so ``"Green"``, ``"Yellow"``, ``"Red"``; the recorded instances agree).
PHASES = ("green", "yellow", "red")
_PHASE_WIRE = {"green": "Green", "yellow": "Yellow", "red": "Red"}


class ProtocolError(ValueError):
    """A line that is not a message of this protocol (the text says why)."""


# ---------------------------------------------------------------- helpers


def _num(v: Any, what: str) -> float:
    """A JSON number as float; ``null`` (serde_json's NaN/inf) is NaN."""
    if v is None:
        return math.nan
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ProtocolError(f"{what}: expected a number, found {v!r}")
    return float(v)


def _opt_num(v: Any, what: str) -> Optional[float]:
    return None if v is None else _num(v, what)


def _int(v: Any, what: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        if isinstance(v, float) and v.is_integer():
            return int(v)
        raise ProtocolError(f"{what}: expected an integer, found {v!r}")
    return v


def _str(v: Any, what: str) -> str:
    if not isinstance(v, str):
        raise ProtocolError(f"{what}: expected a string, found {v!r}")
    return v


def _nums(v: Any, what: str) -> List[float]:
    if not isinstance(v, list):
        raise ProtocolError(f"{what}: expected an array of numbers, found {type(v).__name__}")
    return [_num(x, f"{what}[{i}]") for i, x in enumerate(v)]


def _obj(v: Any, what: str) -> Dict[str, Any]:
    if not isinstance(v, dict):
        raise ProtocolError(f"{what}: expected an object, found {type(v).__name__}")
    return v


def _get(d: Dict[str, Any], key: str, what: str) -> Any:
    if key not in d:
        raise ProtocolError(f"{what}: missing field `{key}`")
    return d[key]


def _wire_num(x: float) -> Optional[float]:
    """JSON has no NaN or infinity: serde_json writes them as null, so do we."""
    x = float(x)
    return x if math.isfinite(x) else None


# ---------------------------------------------------------------- tables


@dataclass
class Table1:
    """A 1-D table (Rust ``Table1``): linear interpolation, held beyond the ends."""

    x: List[float]
    y: List[float]

    @classmethod
    def from_dict(cls, d: Any, what: str = "table") -> "Table1":
        d = _obj(d, what)
        t = cls(_nums(_get(d, "x", what), f"{what}.x"), _nums(_get(d, "y", what), f"{what}.y"))
        if len(t.x) != len(t.y) or len(t.x) < 2:
            raise ProtocolError(f"{what}: x and y of equal length >= 2 expected")
        return t

    def to_dict(self) -> Dict[str, Any]:
        return {"x": [_wire_num(v) for v in self.x], "y": [_wire_num(v) for v in self.y]}

    def eval(self, q: float) -> float:
        """Rust ``Table1::eval``: clamped to the end values outside the axis."""
        x, y = self.x, self.y
        if q <= x[0]:
            return y[0]
        if q >= x[-1]:
            return y[-1]
        i = bisect.bisect_right(x, q) - 1
        i = min(max(i, 0), len(x) - 2)
        return y[i] + (y[i + 1] - y[i]) * (q - x[i]) / (x[i + 1] - x[i])


# ---------------------------------------------------------------- vehicle


def _section(cls, d: Any, what: str):
    """A config section: every field of ``cls`` read from ``d`` (unknown keys kept in ``extra``)."""
    d = _obj(d, what)
    kw = {}
    names = set()
    for f in fields(cls):
        if f.name == "extra":
            continue
        names.add(f.name)
        if f.name in d:
            kw[f.name] = d[f.name]
        elif f.default is MISSING and f.default_factory is MISSING:
            raise ProtocolError(f"{what}: missing field `{f.name}`")
    obj = cls(**kw)
    obj.extra = {k: v for k, v in d.items() if k not in names}
    return obj


def _section_dict(obj) -> Dict[str, Any]:
    out = {}
    for f in fields(obj):
        if f.name == "extra":
            continue
        out[f.name] = getattr(obj, f.name)
    out.update(getattr(obj, "extra", {}) or {})
    return out


@dataclass
class BodyConfig:
    mass_kg: float
    c_wind: float
    rolling_coefficient: float
    gravity_m_s2: float
    grade_rad: float = 0.0
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass
class TransmissionConfig:
    ratios: List[float]
    efficiency: float
    upshift_speeds_m_s: List[float] = field(default_factory=list)
    downshift_speeds_m_s: List[float] = field(default_factory=list)
    shift_time_s: float = 0.0
    shift_energy_j: float = 0.0
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass
class MotorConfig:
    map: str
    envelope: str
    max_speed_rad_s: float
    format: str = "measured"
    map_extra: Optional[str] = None
    anchor_grid: Optional[str] = None
    scale_like: Optional[str] = None
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass
class BatteryConfig:
    ocv: str
    cells_series: float
    cells_parallel: float
    cell_capacity_ah: float
    #: One value [ohm] or a list of ``[soc, ohm]`` pairs (Rust ``Resistance``, untagged).
    cell_resistance_ohm: Union[float, List[List[float]]]
    max_discharge_current_a: float
    max_charge_current_a: float
    initial_soc: float
    soc_min: float
    soc_max: float
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass
class BrakeConfig:
    regen_cutoff_speed_m_s: float
    regen_max_decel_m_s2: float
    friction_max_n: float
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass
class LimitConfig:
    speed_max_m_s: float
    accel_min_m_s2: float
    accel_max_m_s2: float
    jerk_min_m_s3: float
    jerk_max_m_s3: float
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass
class AuxConfig:
    power_w: float
    extra: Dict[str, Any] = field(default_factory=dict, repr=False)


_SECTIONS = {
    "body": BodyConfig,
    "transmission": TransmissionConfig,
    "motor": MotorConfig,
    "battery": BatteryConfig,
    "brakes": BrakeConfig,
    "limits": LimitConfig,
    "auxiliary": AuxConfig,
}


@dataclass
class VehicleConfig:
    """The vehicle file as parsed (Rust ``VehicleConfig``, ``vehicles/*.toml``)."""

    name: str
    body: BodyConfig
    transmission: TransmissionConfig
    motor: MotorConfig
    battery: BatteryConfig
    brakes: BrakeConfig
    limits: LimitConfig
    auxiliary: AuxConfig

    @classmethod
    def from_dict(cls, d: Any, what: str = "vehicle.config") -> "VehicleConfig":
        d = _obj(d, what)
        kw = {k: _section(c, _get(d, k, what), f"{what}.{k}") for k, c in _SECTIONS.items()}
        return cls(name=_str(_get(d, "name", what), f"{what}.name"), **kw)

    def to_dict(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {"name": self.name}
        for k in _SECTIONS:
            out[k] = _section_dict(getattr(self, k))
        return out


@dataclass
class PowerFit:
    """``P_drv ≈ p00 + p10 ω + p01 T + p11 ω T`` [W, rad/s, Nm] (Rust ``PowerFit``)."""

    p00: float
    p10: float
    p01: float
    p11: float
    r2: float = math.nan
    median_pct_error: float = math.nan
    n_points: int = 0
    max_speed_rad_s: float = math.nan

    @classmethod
    def from_dict(cls, d: Any, what: str = "vehicle.power_fit") -> "PowerFit":
        d = _obj(d, what)
        return cls(
            p00=_num(_get(d, "p00", what), f"{what}.p00"),
            p10=_num(_get(d, "p10", what), f"{what}.p10"),
            p01=_num(_get(d, "p01", what), f"{what}.p01"),
            p11=_num(_get(d, "p11", what), f"{what}.p11"),
            r2=_num(d.get("r2"), f"{what}.r2"),
            median_pct_error=_num(d.get("median_pct_error"), f"{what}.median_pct_error"),
            n_points=_int(d.get("n_points", 0), f"{what}.n_points"),
            max_speed_rad_s=_num(d.get("max_speed_rad_s"), f"{what}.max_speed_rad_s"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "p00": _wire_num(self.p00),
            "p10": _wire_num(self.p10),
            "p01": _wire_num(self.p01),
            "p11": _wire_num(self.p11),
            "r2": _wire_num(self.r2),
            "median_pct_error": _wire_num(self.median_pct_error),
            "n_points": int(self.n_points),
            "max_speed_rad_s": _wire_num(self.max_speed_rad_s),
        }

    def eval(self, w: float, t: float) -> float:
        return self.p00 + self.p10 * w + self.p01 * t + self.p11 * w * t


@dataclass
class TorqueEnvelope:
    """Motor torque envelope (Rust ``TorqueEnvelope``): ``max``/``min`` over ω."""

    max: Table1
    min: Table1
    max_speed_rad_s: float

    @classmethod
    def from_dict(cls, d: Any, what: str = "vehicle.envelope") -> "TorqueEnvelope":
        d = _obj(d, what)
        return cls(
            max=Table1.from_dict(_get(d, "max", what), f"{what}.max"),
            min=Table1.from_dict(_get(d, "min", what), f"{what}.min"),
            max_speed_rad_s=_num(_get(d, "max_speed_rad_s", what), f"{what}.max_speed_rad_s"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "max": self.max.to_dict(),
            "min": self.min.to_dict(),
            "max_speed_rad_s": _wire_num(self.max_speed_rad_s),
        }

    def t_max(self, w: float) -> float:
        """Maximum (motoring) torque [Nm] at ω; zero beyond ``max_speed_rad_s``."""
        if abs(w) > self.max_speed_rad_s:
            return 0.0
        return self.max.eval(abs(w))

    def t_min(self, w: float) -> float:
        """Minimum (generating, negative) torque [Nm] at ω; zero beyond the limit."""
        if abs(w) > self.max_speed_rad_s:
            return 0.0
        return self.min.eval(abs(w))


@dataclass
class Battery:
    """The pack model (Rust ``Battery``)."""

    cells_series: float
    cells_parallel: float
    cell_capacity_ah: float
    ocv_cell: Table1
    r_cell: Table1
    max_discharge_a: float
    max_charge_a: float
    soc_min: float
    soc_max: float

    @classmethod
    def from_dict(cls, d: Any, what: str = "vehicle.battery") -> "Battery":
        d = _obj(d, what)
        n = lambda k: _num(_get(d, k, what), f"{what}.{k}")  # noqa: E731
        return cls(
            cells_series=n("cells_series"),
            cells_parallel=n("cells_parallel"),
            cell_capacity_ah=n("cell_capacity_ah"),
            ocv_cell=Table1.from_dict(_get(d, "ocv_cell", what), f"{what}.ocv_cell"),
            r_cell=Table1.from_dict(_get(d, "r_cell", what), f"{what}.r_cell"),
            max_discharge_a=n("max_discharge_a"),
            max_charge_a=n("max_charge_a"),
            soc_min=n("soc_min"),
            soc_max=n("soc_max"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "cells_series": self.cells_series,
            "cells_parallel": self.cells_parallel,
            "cell_capacity_ah": self.cell_capacity_ah,
            "ocv_cell": self.ocv_cell.to_dict(),
            "r_cell": self.r_cell.to_dict(),
            "max_discharge_a": self.max_discharge_a,
            "max_charge_a": self.max_charge_a,
            "soc_min": self.soc_min,
            "soc_max": self.soc_max,
        }

    def pack_ocv(self, soc: float) -> float:
        return self.cells_series * self.ocv_cell.eval(soc)

    def pack_resistance(self, soc: float) -> float:
        return self.cells_series / self.cells_parallel * self.r_cell.eval(soc)

    def power_for_current(self, soc: float, current_a: float) -> float:
        return self.pack_ocv(soc) * current_a - current_a * current_a * self.pack_resistance(soc)

    def power_limits(self, soc: float):
        """Terminal power bounds (min, max) [W] from the current limits at this SOC."""
        return (
            self.power_for_current(soc, -self.max_charge_a),
            self.power_for_current(soc, self.max_discharge_a),
        )


@dataclass
class Vehicle:
    """``hello.vehicle``: the config plus what the harness derived from it."""

    config: VehicleConfig
    power_fit: PowerFit
    envelope: TorqueEnvelope
    battery: Battery

    @classmethod
    def from_dict(cls, d: Any, what: str = "vehicle") -> "Vehicle":
        d = _obj(d, what)
        return cls(
            config=VehicleConfig.from_dict(_get(d, "config", what), f"{what}.config"),
            power_fit=PowerFit.from_dict(_get(d, "power_fit", what), f"{what}.power_fit"),
            envelope=TorqueEnvelope.from_dict(_get(d, "envelope", what), f"{what}.envelope"),
            battery=Battery.from_dict(_get(d, "battery", what), f"{what}.battery"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "config": self.config.to_dict(),
            "power_fit": self.power_fit.to_dict(),
            "envelope": self.envelope.to_dict(),
            "battery": self.battery.to_dict(),
        }

    # The helpers the Rust ``Vehicle`` has (models/src/vehicle.rs).
    @property
    def name(self) -> str:
        return self.config.name

    def n_gears(self) -> int:
        return len(self.config.transmission.ratios)

    def ratio(self, gear: int) -> float:
        r = self.config.transmission.ratios
        return r[min(gear, len(r) - 1)]

    def mass(self) -> float:
        return self.config.body.mass_kg

    def efficiency(self) -> float:
        return self.config.transmission.efficiency

    def f_phi_n(self) -> float:
        """Rolling + grade force [N] (constant over a horizon)."""
        b = self.config.body
        return b.mass_kg * b.gravity_m_s2 * (
            math.sin(b.grade_rad) + b.rolling_coefficient * math.cos(b.grade_rad)
        )


# ---------------------------------------------------------------- grid


@dataclass
class Grid:
    horizon_s: float
    dt_s: float

    def steps(self) -> int:
        return int(round(self.horizon_s / self.dt_s))


@dataclass
class SpacingLimits:
    """Keep ``gap >= d_min_m + h_min_s * v``."""

    d_min_m: float
    h_min_s: float


@dataclass
class LoopGrid:
    control_period_s: float
    plant_dt_s: float
    prediction: Grid
    spacing: SpacingLimits

    @classmethod
    def from_dict(cls, d: Any, what: str = "grid") -> "LoopGrid":
        d = _obj(d, what)
        p = _obj(_get(d, "prediction", what), f"{what}.prediction")
        s = _obj(_get(d, "spacing", what), f"{what}.spacing")
        return cls(
            control_period_s=_num(_get(d, "control_period_s", what), f"{what}.control_period_s"),
            plant_dt_s=_num(_get(d, "plant_dt_s", what), f"{what}.plant_dt_s"),
            prediction=Grid(
                _num(_get(p, "horizon_s", what), f"{what}.prediction.horizon_s"),
                _num(_get(p, "dt_s", what), f"{what}.prediction.dt_s"),
            ),
            spacing=SpacingLimits(
                _num(_get(s, "d_min_m", what), f"{what}.spacing.d_min_m"),
                _num(_get(s, "h_min_s", what), f"{what}.spacing.h_min_s"),
            ),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "control_period_s": self.control_period_s,
            "plant_dt_s": self.plant_dt_s,
            "prediction": {"horizon_s": self.prediction.horizon_s, "dt_s": self.prediction.dt_s},
            "spacing": {"d_min_m": self.spacing.d_min_m, "h_min_s": self.spacing.h_min_s},
        }


#: The paper's loop (Rust ``LoopGrid::PAPER``): 1 s period, 0.1 s plant step,
#: 10 s predicted at 0.2 s, d_min 5 m, h_min 1.5 s.
PAPER_GRID = LoopGrid(1.0, 0.1, Grid(10.0, 0.2), SpacingLimits(5.0, 1.5))


# ---------------------------------------------------------------- cycle


@dataclass
class EgoState:
    time_s: float
    pos_m: float
    speed_m_s: float
    accel_m_s2: float
    soc: float
    #: Engaged gear, 0-based.
    gear: int

    @classmethod
    def from_dict(cls, d: Any, what: str = "ego") -> "EgoState":
        d = _obj(d, what)
        n = lambda k: _num(_get(d, k, what), f"{what}.{k}")  # noqa: E731
        return cls(
            time_s=n("time_s"),
            pos_m=n("pos_m"),
            speed_m_s=n("speed_m_s"),
            accel_m_s2=n("accel_m_s2"),
            soc=n("soc"),
            gear=_int(_get(d, "gear", what), f"{what}.gear"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "time_s": _wire_num(self.time_s),
            "pos_m": _wire_num(self.pos_m),
            "speed_m_s": _wire_num(self.speed_m_s),
            "accel_m_s2": _wire_num(self.accel_m_s2),
            "soc": _wire_num(self.soc),
            "gear": int(self.gear),
        }


@dataclass
class LeadPrediction:
    """The predicted lead on a uniform grid: index k is time ``t0_s + k dt_s``."""

    t0_s: float
    dt_s: float
    pos_m: List[float]
    speed_m_s: List[float]
    sigma_pos_m: List[float]
    source: str = ""

    @classmethod
    def from_dict(cls, d: Any, what: str = "lead") -> "LeadPrediction":
        d = _obj(d, what)
        return cls(
            t0_s=_num(_get(d, "t0_s", what), f"{what}.t0_s"),
            dt_s=_num(_get(d, "dt_s", what), f"{what}.dt_s"),
            pos_m=_nums(_get(d, "pos_m", what), f"{what}.pos_m"),
            speed_m_s=_nums(_get(d, "speed_m_s", what), f"{what}.speed_m_s"),
            sigma_pos_m=_nums(_get(d, "sigma_pos_m", what), f"{what}.sigma_pos_m"),
            source=_str(_get(d, "source", what), f"{what}.source"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "t0_s": _wire_num(self.t0_s),
            "dt_s": _wire_num(self.dt_s),
            "pos_m": [_wire_num(v) for v in self.pos_m],
            "speed_m_s": [_wire_num(v) for v in self.speed_m_s],
            "sigma_pos_m": [_wire_num(v) for v in self.sigma_pos_m],
            "source": self.source,
        }

    def __len__(self) -> int:
        return len(self.pos_m)

    def at(self, t: float):
        """(position, speed, sigma) at time ``t``: Rust ``LeadPrediction::at``
        (linear interpolation, clamped to the grid)."""
        n = len(self.pos_m)
        x = min(max((t - self.t0_s) / self.dt_s, 0.0), float(n - 1))
        i = min(int(math.floor(x)), max(n - 2, 0))
        f = x - i
        j = min(i + 1, n - 1)

        def lerp(v):
            return v[i] + f * (v[j] - v[i])

        return lerp(self.pos_m), lerp(self.speed_m_s), lerp(self.sigma_pos_m)


@dataclass
class SignalObs:
    """One signal ahead (SPaT): stop line ``pos_m``, ``phase`` in :data:`PHASES`."""

    id: str
    pos_m: float
    phase: str
    time_to_change_s: Optional[float] = None

    @classmethod
    def from_dict(cls, d: Any, what: str = "signal") -> "SignalObs":
        d = _obj(d, what)
        ph = _str(_get(d, "phase", what), f"{what}.phase")
        if ph.lower() not in PHASES:
            raise ProtocolError(f"{what}.phase: expected one of Green, Yellow, Red, found {ph!r}")
        return cls(
            id=_str(_get(d, "id", what), f"{what}.id"),
            pos_m=_num(_get(d, "pos_m", what), f"{what}.pos_m"),
            phase=ph.lower(),
            time_to_change_s=_opt_num(d.get("time_to_change_s"), f"{what}.time_to_change_s"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "id": self.id,
            "pos_m": _wire_num(self.pos_m),
            "phase": _PHASE_WIRE[self.phase.lower()],
            "time_to_change_s": None if self.time_to_change_s is None else _wire_num(self.time_to_change_s),
        }


# ---------------------------------------------------------------- messages


@dataclass
class Hello:
    """Harness → controller, once: the vehicle, the loop, the budget, your settings."""

    vehicle: Vehicle
    grid: LoopGrid
    #: Wall-clock budget per cycle [s]; ``None`` if the harness did not send it
    #: (each cycle's ``time_limit_s`` is the budget of that cycle too).
    budget_s: Optional[float]
    settings: Dict[str, Any] = field(default_factory=dict)
    protocol: int = PROTOCOL_VERSION
    type: str = field(default="hello", init=False, repr=False)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Hello":
        what = "hello"
        s = d.get("settings", {})
        if s is None:
            s = {}
        return cls(
            protocol=_int(_get(d, "protocol", what), "hello.protocol"),
            vehicle=Vehicle.from_dict(_get(d, "vehicle", what)),
            grid=LoopGrid.from_dict(_get(d, "grid", what)),
            budget_s=_opt_num(d.get("budget_s"), "hello.budget_s"),
            settings=_obj(s, "hello.settings"),
        )

    def to_dict(self) -> Dict[str, Any]:
        out = {
            "type": "hello",
            "protocol": self.protocol,
            "vehicle": self.vehicle.to_dict(),
            "grid": self.grid.to_dict(),
            "budget_s": None if self.budget_s is None else _wire_num(self.budget_s),
            "settings": self.settings,
        }
        if self.budget_s is None:
            del out["budget_s"]
        return out


@dataclass
class Cycle:
    """Harness → controller, every control period: what a built-in ``plan`` gets."""

    cycle: int
    ego: EgoState
    lead: LeadPrediction
    signals: List[SignalObs] = field(default_factory=list)
    time_limit_s: float = 1.0
    type: str = field(default="cycle", init=False, repr=False)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Cycle":
        what = "cycle"
        sig = _get(d, "signals", what)
        if not isinstance(sig, list):
            raise ProtocolError("cycle.signals: expected an array")
        return cls(
            cycle=_int(_get(d, "cycle", what), "cycle.cycle"),
            ego=EgoState.from_dict(_get(d, "ego", what)),
            lead=LeadPrediction.from_dict(_get(d, "lead", what)),
            signals=[SignalObs.from_dict(s, f"cycle.signals[{i}]") for i, s in enumerate(sig)],
            time_limit_s=_num(_get(d, "time_limit_s", what), "cycle.time_limit_s"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {
            "type": "cycle",
            "cycle": int(self.cycle),
            "ego": self.ego.to_dict(),
            "lead": self.lead.to_dict(),
            "signals": [s.to_dict() for s in self.signals],
            "time_limit_s": _wire_num(self.time_limit_s),
        }


@dataclass
class End:
    """Harness → controller: the run is over; exit 0."""

    type: str = field(default="end", init=False, repr=False)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "End":
        return cls()

    def to_dict(self) -> Dict[str, Any]:
        return {"type": "end"}


@dataclass
class Ready:
    """Controller → harness, the reply to ``hello``."""

    name: str
    version: str = ""
    protocol: int = PROTOCOL_VERSION
    type: str = field(default="ready", init=False, repr=False)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Ready":
        return cls(
            protocol=_int(_get(d, "protocol", "ready"), "ready.protocol"),
            name=_str(_get(d, "name", "ready"), "ready.name"),
            version=_str(d.get("version", ""), "ready.version"),
        )

    def to_dict(self) -> Dict[str, Any]:
        return {"type": "ready", "protocol": self.protocol, "name": self.name, "version": self.version}


@dataclass
class SolveStats:
    """``plan.stats``: recorded in the run's cycle table."""

    objective: Optional[float] = None
    iterations: int = 0
    nodes: int = 0
    relaxations: int = 0
    mip_gap: Optional[float] = None
    extra: Dict[str, float] = field(default_factory=dict)

    @classmethod
    def from_dict(cls, d: Any, what: str = "plan.stats") -> "SolveStats":
        d = _obj(d, what)
        extra = _obj(d.get("extra", {}) or {}, f"{what}.extra")
        return cls(
            objective=_opt_num(d.get("objective"), f"{what}.objective"),
            iterations=_int(d.get("iterations") or 0, f"{what}.iterations"),
            nodes=_int(d.get("nodes") or 0, f"{what}.nodes"),
            relaxations=_int(d.get("relaxations") or 0, f"{what}.relaxations"),
            mip_gap=_opt_num(d.get("mip_gap"), f"{what}.mip_gap"),
            extra={k: _num(v, f"{what}.extra.{k}") for k, v in extra.items()},
        )

    def to_dict(self) -> Dict[str, Any]:
        obj = self.objective
        gap = self.mip_gap
        return {
            "objective": None if obj is None else _wire_num(obj),
            "iterations": int(self.iterations),
            "nodes": int(self.nodes),
            "relaxations": int(self.relaxations),
            "mip_gap": None if gap is None else _wire_num(gap),
            # A value JSON cannot carry (NaN, inf) is left out rather than sent as null.
            "extra": {str(k): float(v) for k, v in self.extra.items() if math.isfinite(float(v))},
        }


@dataclass
class Plan:
    """Controller → harness, the reply to ``cycle``.

    ``cycle`` is filled in by :func:`ecoshift.serve` when left ``None``.
    ``gear`` and ``friction_brake_n`` are optional (``None``: the engaged gear,
    no friction brake)."""

    dt_s: float
    accel_m_s2: List[float]
    status: str = "optimal"
    gear: Optional[List[int]] = None
    friction_brake_n: Optional[List[float]] = None
    stats: Optional[SolveStats] = None
    cycle: Optional[int] = None
    type: str = field(default="plan", init=False, repr=False)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Plan":
        what = "plan"
        status = _str(_get(d, "status", what), "plan.status")
        if status not in STATUSES:
            raise ProtocolError(f"plan.status: expected one of {', '.join(STATUSES)}, found {status!r}")
        gear = d.get("gear")
        fb = d.get("friction_brake_n")
        st = d.get("stats")
        return cls(
            cycle=_int(_get(d, "cycle", what), "plan.cycle"),
            dt_s=_num(_get(d, "dt_s", what), "plan.dt_s"),
            accel_m_s2=_nums(_get(d, "accel_m_s2", what), "plan.accel_m_s2"),
            status=status,
            gear=None if gear is None else [_int(g, f"plan.gear[{i}]") for i, g in enumerate(gear)],
            friction_brake_n=None if fb is None else _nums(fb, "plan.friction_brake_n"),
            stats=None if st is None else SolveStats.from_dict(st),
        )

    def to_dict(self) -> Dict[str, Any]:
        if self.status not in STATUSES:
            raise ProtocolError(f"plan.status: expected one of {', '.join(STATUSES)}, found {self.status!r}")
        if self.cycle is None:
            raise ProtocolError("plan.cycle: not set (serve() sets it to the cycle answered)")
        out: Dict[str, Any] = {
            "type": "plan",
            "cycle": int(self.cycle),
            "dt_s": _wire_num(self.dt_s),
            "accel_m_s2": [_wire_num(a) for a in self.accel_m_s2],
        }
        if self.gear is not None:
            out["gear"] = [int(g) for g in self.gear]
        if self.friction_brake_n is not None:
            out["friction_brake_n"] = [_wire_num(f) for f in self.friction_brake_n]
        out["status"] = self.status
        if self.stats is not None:
            out["stats"] = self.stats.to_dict()
        return out

    def is_finite(self) -> bool:
        vals = [self.dt_s, *self.accel_m_s2, *(self.friction_brake_n or [])]
        return all(math.isfinite(float(v)) for v in vals)


@dataclass
class Error:
    """Controller → harness: it cannot go on (the run is recorded as failed)."""

    message: str
    type: str = field(default="error", init=False, repr=False)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Error":
        return cls(message=_str(_get(d, "message", "error"), "error.message"))

    def to_dict(self) -> Dict[str, Any]:
        return {"type": "error", "message": self.message}


Message = Union[Hello, Cycle, End, Ready, Plan, Error]

MESSAGE_TYPES = {
    "hello": Hello,
    "cycle": Cycle,
    "end": End,
    "ready": Ready,
    "plan": Plan,
    "error": Error,
}


def from_dict(d: Any) -> Message:
    """A message from the parsed JSON object of one line."""
    if not isinstance(d, dict):
        raise ProtocolError(f"expected a JSON object, found {type(d).__name__}")
    t = d.get("type")
    cls = MESSAGE_TYPES.get(t) if isinstance(t, str) else None
    if cls is None:
        raise ProtocolError(f"unknown message type {t!r} (expected one of {', '.join(MESSAGE_TYPES)})")
    return cls.from_dict(d)


def parse_message(line: Union[str, bytes]) -> Message:
    """A message from one line of the wire."""
    if isinstance(line, bytes):
        line = line.decode("utf-8")
    try:
        d = json.loads(line)
    except json.JSONDecodeError as e:
        raise ProtocolError(f"not JSON: {e}") from None
    return from_dict(d)


def to_dict(msg: Message) -> Dict[str, Any]:
    return msg.to_dict()


def dumps(msg: Union[Message, Dict[str, Any]]) -> str:
    """One wire line (no trailing newline): compact JSON, UTF-8, no NaN."""
    d = msg if isinstance(msg, dict) else msg.to_dict()
    return json.dumps(d, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
