"""Run a controller over the protocol on stdin/stdout (docs/protocol.md).

``serve(controller)`` answers ``hello`` with ``ready``, calls the controller once
per ``cycle`` and writes its ``plan`` (one line, flushed), and exits 0 on
``end``. An exception in the controller is sent as an ``error`` message (the
traceback goes to stderr) and the process exits 1.

Only protocol lines reach the real stdout: at start, ``serve`` keeps a private
duplicate of file descriptor 1 for them and points fd 1 (and ``sys.stdout``) at
stderr, so a ``print`` in the controller, or a C library writing to fd 1 (IPOPT's
banner, for one), lands in the run's ``controller.stderr`` instead of breaking
the protocol.
"""

from __future__ import annotations

import io
import json
import os
import sys
import traceback
from typing import IO, Any, Optional, Union

from . import protocol as P


class _Controller:
    """A function ``plan(hello, cycle)`` or an object with ``start(hello)``
    (optional) and ``plan(cycle)``, behind one interface."""

    def __init__(self, c: Any):
        self.c = c
        self.is_object = hasattr(c, "plan") and callable(getattr(c, "plan")) and not _is_plain_function(c)
        if not self.is_object and not callable(c):
            raise TypeError("controller: expected a function plan(hello, cycle) or an object with plan(cycle)")
        self.hello: Optional[P.Hello] = None

    def start(self, hello: P.Hello) -> None:
        self.hello = hello
        if self.is_object and hasattr(self.c, "start"):
            self.c.start(hello)

    def plan(self, cycle: P.Cycle) -> P.Plan:
        out = self.c.plan(cycle) if self.is_object else self.c(self.hello, cycle)
        if isinstance(out, dict):
            d = dict(out)
            d.setdefault("cycle", cycle.cycle)
            d.setdefault("status", "optimal")
            out = P.Plan.from_dict(d)
        if not isinstance(out, P.Plan):
            raise TypeError(f"controller returned {type(out).__name__}, expected ecoshift.Plan")
        return out


def _is_plain_function(c: Any) -> bool:
    import types

    return isinstance(c, (types.FunctionType, types.BuiltinFunctionType, types.MethodType))


def _default_name(c: Any) -> str:
    main = sys.modules.get("__main__")
    f = getattr(main, "__file__", None)
    if f:
        return os.path.splitext(os.path.basename(f))[0]
    return getattr(c, "__name__", type(c).__name__)


class _Wire:
    def __init__(self, out: IO[str]):
        self.out = out

    def send(self, msg: Union[P.Plan, P.Ready, P.Error]) -> None:
        self.out.write(P.dumps(msg) + "\n")
        self.out.flush()


def _checked(plan: P.Plan, cycle: P.Cycle, log: IO[str]) -> P.Plan:
    """The plan to send: ``cycle`` filled in; a plan with a value JSON cannot
    carry (NaN, infinity) goes out with empty arrays, which the harness replaces
    by its fallback (docs/protocol.md: an unusable plan), and a note on stderr."""
    if plan.cycle is None:
        plan.cycle = cycle.cycle
    if not plan.is_finite():
        log.write(f"ecoshift.serve: cycle {cycle.cycle}: the plan has non-finite values; sent empty (harness fallback)\n")
        log.flush()
        stats = plan.stats or P.SolveStats()
        stats.extra = dict(stats.extra)
        stats.extra["nonfinite_plan"] = 1.0
        plan = P.Plan(
            cycle=plan.cycle,
            dt_s=plan.dt_s if plan.dt_s == plan.dt_s and abs(plan.dt_s) != float("inf") else 1.0,
            accel_m_s2=[],
            status=plan.status,
            stats=stats,
        )
    return plan


def run(
    controller: Any,
    stdin: IO[bytes],
    stdout: IO[str],
    stderr: IO[str],
    name: Optional[str] = None,
    version: str = "0",
) -> int:
    """The protocol loop on the given streams; returns the exit status (0 after
    ``end``, 1 after an error). :func:`serve` is this on the process's streams."""
    wire = _Wire(stdout)
    ctl = _Controller(controller)
    name = name or _default_name(controller)
    started = False

    def fail(message: str) -> int:
        stderr.write(f"ecoshift.serve: {message}\n")
        stderr.flush()
        try:
            wire.send(P.Error(message=message))
        except (BrokenPipeError, OSError):
            pass
        return 1

    n = 0
    while True:
        raw = stdin.readline()
        if not raw:
            stderr.write("ecoshift.serve: stdin closed before `end`\n")
            stderr.flush()
            return 1
        n += 1
        line = raw.decode("utf-8") if isinstance(raw, bytes) else raw
        if not line.strip():
            continue
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as e:
            return fail(f"line {n} from the harness is not JSON: {e}")
        if isinstance(obj, dict) and obj.get("type") == "hello" and obj.get("protocol") != P.PROTOCOL_VERSION:
            return fail(
                f"protocol {obj.get('protocol')!r} is not supported (this controller speaks {P.PROTOCOL_VERSION})"
            )
        try:
            msg = P.from_dict(obj)
        except P.ProtocolError as e:
            return fail(f"line {n} from the harness is not a protocol message: {e}")
        except Exception as e:  # noqa: BLE001  (a malformed field)
            return fail(f"line {n} from the harness: {type(e).__name__}: {e}")
        if isinstance(msg, P.Hello):
            try:
                ctl.start(msg)
            except Exception as e:  # noqa: BLE001
                traceback.print_exc(file=stderr)
                return fail(f"controller start failed: {type(e).__name__}: {e}")
            wire.send(P.Ready(name=name, version=str(version)))
            started = True
        elif isinstance(msg, P.Cycle):
            if not started:
                return fail(f"cycle {msg.cycle} before hello")
            try:
                plan = ctl.plan(msg)
            except Exception as e:  # noqa: BLE001
                traceback.print_exc(file=stderr)
                return fail(f"controller failed at cycle {msg.cycle}: {type(e).__name__}: {e}")
            try:
                wire.send(_checked(plan, msg, stderr))
            except P.ProtocolError as e:
                return fail(f"cycle {msg.cycle}: the controller's plan is not a protocol message: {e}")
        elif isinstance(msg, P.End):
            return 0
        else:
            return fail(f"line {n}: a `{msg.type}` message is sent by controllers, not to them")


def serve(
    controller: Any,
    name: Optional[str] = None,
    version: str = "0",
    exit: bool = True,  # noqa: A002
) -> int:
    """Run ``controller`` on this process's stdin/stdout until ``end``.

    ``controller``: a function ``plan(hello, cycle) -> Plan`` or an object with
    ``start(hello)`` (optional) and ``plan(cycle) -> Plan``. ``name`` and
    ``version`` go into ``ready`` (default: the script's name, "0"). Exits the
    process with the status (0 after ``end``, 1 after an error) unless ``exit``
    is false, when it returns it.
    """
    # Keep a private copy of the real stdout for protocol lines, then point fd 1
    # and sys.stdout at stderr: nothing else can write to the protocol stream.
    try:
        sys.stdout.flush()
    except Exception:  # noqa: BLE001
        pass
    proto_fd = os.dup(1)
    os.dup2(2, 1)
    proto = io.TextIOWrapper(os.fdopen(proto_fd, "wb", buffering=0), encoding="utf-8", newline="\n", write_through=True)
    saved = sys.stdout
    sys.stdout = sys.stderr
    try:
        code = run(controller, sys.stdin.buffer, proto, sys.stderr, name=name, version=version)
    except BrokenPipeError:  # the harness went away (it kills the child after a fault)
        code = 1
    finally:
        sys.stdout = saved
        try:
            proto.flush()
            os.dup2(proto.fileno(), 1)  # fd 1 is the real stdout again
        except Exception:  # noqa: BLE001
            pass
    if exit:
        sys.stderr.flush()
        sys.exit(code)
    return code


__all__ = ["serve", "run"]
