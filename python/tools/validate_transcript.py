#!/usr/bin/env python3
"""Validate protocol transcripts against docs/protocol.schema.json.

    python3 python/tools/validate_transcript.py RUN_DIR/protocol.jsonl [...]

A transcript (`protocol.jsonl` in a run's folder when the strategy's settings say
`transcript = true`) has one JSON object per line:
`{"dir": "to-controller" | "from-controller", "msg": {...}}`. Every line is
checked: that it is JSON, its shape, that `msg` validates against the schema,
and that the message goes the right way (hello, cycle, end to the controller;
ready, plan, error from it). Exit status 0 when every file is clean, 1 when any
line is not (each problem printed as FILE:LINE: error), 2 on bad usage.
Needs `jsonschema` (>= 4.18, draft 2020-12): pip install jsonschema.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

TO_CONTROLLER = {"hello", "cycle", "end"}
FROM_CONTROLLER = {"ready", "plan", "error"}
DIRS = {"to-controller": TO_CONTROLLER, "from-controller": FROM_CONTROLLER}


def default_schema() -> Path:
    return Path(__file__).resolve().parents[2] / "docs" / "protocol.schema.json"


def _where(err) -> str:
    path = "/".join(str(p) for p in err.absolute_path)
    return f"msg/{path}" if path else "msg"


def _best(err):
    """The most specific error of a oneOf failure (the branch of the message's own type)."""
    import jsonschema

    if err.context:
        return jsonschema.exceptions.best_match(err.context) or err
    return err


def validate_file(path: Path, validator, max_errors: int = 20, by_type=None) -> list:
    """Problems of one transcript, as FILE:LINE: text. ``by_type`` maps a message
    type to the validator of its own ``$defs`` entry (precise errors instead of
    the top-level oneOf's)."""
    by_type = by_type or {}
    problems = []
    try:
        f = open(path, encoding="utf-8")
    except OSError as e:
        return [f"{path}: cannot read: {e}"]
    with f:
        for n, line in enumerate(f, 1):
            if len(problems) >= max_errors:
                problems.append(f"{path}: stopping after {max_errors} problems")
                break
            if not line.strip():
                problems.append(f"{path}:{n}: empty line")
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError as e:
                problems.append(f"{path}:{n}: not JSON: {e.msg} (column {e.colno})")
                continue
            if not isinstance(rec, dict) or set(rec) != {"dir", "msg"}:
                keys = sorted(rec) if isinstance(rec, dict) else type(rec).__name__
                problems.append(f'{path}:{n}: expected {{"dir": ..., "msg": ...}}, found {keys}')
                continue
            d, msg = rec["dir"], rec["msg"]
            if d not in DIRS:
                problems.append(f"{path}:{n}: dir {d!r}: expected \"to-controller\" or \"from-controller\"")
                continue
            t = msg.get("type") if isinstance(msg, dict) else None
            if isinstance(t, str) and t in TO_CONTROLLER | FROM_CONTROLLER and t not in DIRS[d]:
                problems.append(f"{path}:{n}: a `{t}` message cannot go {d}")
            v = by_type.get(t, validator) if isinstance(t, str) else validator
            errs = sorted(v.iter_errors(msg), key=lambda e: list(e.absolute_path))
            for e in errs[:3]:
                e = _best(e)
                problems.append(f"{path}:{n}: {t or '?'}: {_where(e)}: {e.message}")
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Validate protocol.jsonl transcripts against the protocol's JSON Schema.")
    ap.add_argument("files", nargs="+", type=Path, metavar="FILE.jsonl")
    ap.add_argument("--schema", type=Path, default=default_schema(), help="default: docs/protocol.schema.json")
    args = ap.parse_args(argv)
    try:
        import jsonschema
    except ImportError:
        print("validate_transcript: needs jsonschema (pip install jsonschema)", file=sys.stderr)
        return 2
    try:
        schema = json.loads(args.schema.read_text(encoding="utf-8"))
        jsonschema.Draft202012Validator.check_schema(schema)
    except (OSError, ValueError, jsonschema.exceptions.SchemaError) as e:
        print(f"{args.schema}: not a usable schema: {e}", file=sys.stderr)
        return 2
    validator = jsonschema.Draft202012Validator(schema)
    by_type = {
        t: jsonschema.Draft202012Validator({"$ref": f"#/$defs/{t}", "$defs": schema.get("$defs", {})})
        for t in TO_CONTROLLER | FROM_CONTROLLER
        if t in schema.get("$defs", {})
    }
    bad = 0
    for p in args.files:
        problems = validate_file(p, validator, by_type=by_type)
        for line in problems:
            print(line)
        if problems:
            bad += 1
        else:
            print(f"{p}: ok")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
