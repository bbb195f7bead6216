"""ecoshift: write eco-driving controllers for the ecoshift harness in Python.

The harness's strategy ``external`` runs a program as a controller over a
line-delimited JSON protocol on stdin/stdout (docs/protocol.md). This package
speaks it: :func:`serve` runs a controller, :mod:`ecoshift.protocol` holds the
messages, :mod:`ecoshift.instances` replays recorded control cycles offline.
"""

from .protocol import (
    PAPER_GRID,
    PHASES,
    PROTOCOL_VERSION,
    STATUSES,
    Battery,
    Cycle,
    EgoState,
    End,
    Error,
    Grid,
    Hello,
    LeadPrediction,
    LoopGrid,
    Plan,
    PowerFit,
    ProtocolError,
    Ready,
    SignalObs,
    SolveStats,
    SpacingLimits,
    Table1,
    TorqueEnvelope,
    Vehicle,
    VehicleConfig,
    dumps,
    parse_message,
)
from .serve import serve

__version__ = "0.1.0"

__all__ = [
    "PAPER_GRID",
    "PHASES",
    "PROTOCOL_VERSION",
    "STATUSES",
    "Battery",
    "Cycle",
    "EgoState",
    "End",
    "Error",
    "Grid",
    "Hello",
    "LeadPrediction",
    "LoopGrid",
    "Plan",
    "PowerFit",
    "ProtocolError",
    "Ready",
    "SignalObs",
    "SolveStats",
    "SpacingLimits",
    "Table1",
    "TorqueEnvelope",
    "Vehicle",
    "VehicleConfig",
    "dumps",
    "parse_message",
    "serve",
]
