"""Offline testing: recorded control cycles (``benches/instances/*.json``) as
:class:`~ecoshift.protocol.Cycle` objects, and the ``hello`` to go with them.

A recorded instance holds exactly the fields of a ``cycle`` message (Rust
``models/src/recorded.rs``: ``ego``, ``lead``, ``signals``, ``time_limit_s``)
plus where it came from. Typical use::

    from ecoshift import instances
    hello = instances.hello_for("single-speed")          # or hello_from_transcript(...)
    ctl.start(hello)
    for inst in instances.load_dir("benches/instances"):
        plan = ctl.plan(inst.cycle)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, List, Optional, Union

from .protocol import Cycle, EgoState, Hello, LeadPrediction, ProtocolError, SignalObs
from .vehicle_files import find_root, hello_for, load_vehicle  # noqa: F401  (re-exported)

FORMAT_VERSION = 1


@dataclass
class RecordedInstance:
    """One recorded control cycle (Rust ``RecordedCycle``)."""

    id: str
    scenario: str
    #: Control-cycle index in that run.
    index: int
    situation: str
    captured_with: str
    cycle: Cycle
    path: Optional[Path] = None


def read_instance(path: Union[str, Path]) -> RecordedInstance:
    """Read and check one instance file; errors name the file."""
    path = Path(path)
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise ProtocolError(f"{path}:{e.lineno}: {e.msg}") from None
    try:
        if d.get("format_version") != FORMAT_VERSION:
            raise ProtocolError(f"format_version {d.get('format_version')!r} (expected {FORMAT_VERSION})")
        cyc = Cycle(
            cycle=int(d["cycle"]),
            ego=EgoState.from_dict(d["ego"]),
            lead=LeadPrediction.from_dict(d["lead"]),
            signals=[SignalObs.from_dict(s, f"signals[{i}]") for i, s in enumerate(d["signals"])],
            time_limit_s=float(d["time_limit_s"]),
        )
        lead = cyc.lead
        if len(lead) < 2 or not (len(lead.speed_m_s) == len(lead) == len(lead.sigma_pos_m)):
            raise ProtocolError("lead: pos_m, speed_m_s and sigma_pos_m of equal length >= 2 expected")
        return RecordedInstance(
            id=str(d["id"]),
            scenario=str(d["scenario"]),
            index=int(d["cycle"]),
            situation=str(d["situation"]),
            captured_with=str(d["captured_with"]),
            cycle=cyc,
            path=path,
        )
    except KeyError as e:
        raise ProtocolError(f"{path}: missing field {e}") from None
    except ProtocolError as e:
        raise ProtocolError(f"{path}: {e}") from None


def load_dir(directory: Union[str, Path, None] = None) -> List[RecordedInstance]:
    """Every ``*.json`` in ``directory`` (default: the repository's
    ``benches/instances``), sorted by file name."""
    d = Path(directory) if directory is not None else find_root() / "benches" / "instances"
    return [read_instance(p) for p in sorted(d.glob("*.json"))]


def iter_cycles(directory: Union[str, Path, None] = None) -> Iterator[Cycle]:
    for inst in load_dir(directory):
        yield inst.cycle


def read_transcript(path: Union[str, Path]) -> Iterator[dict]:
    """The lines of a run's ``protocol.jsonl``: ``{"dir": ..., "msg": {...}}``."""
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.strip():
                yield json.loads(line)


def hello_from_transcript(path: Union[str, Path]) -> Hello:
    """The ``hello`` a real run sent (first to-controller hello of ``protocol.jsonl``)."""
    for rec in read_transcript(path):
        m = rec.get("msg", {})
        if rec.get("dir") == "to-controller" and m.get("type") == "hello":
            return Hello.from_dict(m)
    raise ProtocolError(f"{path}: no hello in the transcript")


def cycles_from_transcript(path: Union[str, Path]) -> List[Cycle]:
    """Every ``cycle`` a real run sent, in order (to replay a run offline)."""
    return [
        Cycle.from_dict(r["msg"])
        for r in read_transcript(path)
        if r.get("dir") == "to-controller" and r.get("msg", {}).get("type") == "cycle"
    ]


__all__ = [
    "RecordedInstance",
    "read_instance",
    "load_dir",
    "iter_cycles",
    "read_transcript",
    "hello_from_transcript",
    "cycles_from_transcript",
    "hello_for",
    "load_vehicle",
    "find_root",
]
