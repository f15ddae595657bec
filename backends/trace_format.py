"""The trace JSON of docs/design.md (`--trace`, `trace.json`): data classes, writer, reader, checks.

```
{ "robot", "time_model": "unit|model|physics", "makespan",
  "motions": [{ "id", "component", "kind", "line", "col", "joints", "target_joints",
                "target_pose", "reached_pose", "start", "end", "after",
                "planned_start", "planned_end", "calls"?, "master"?, "step"?,
                "via_poses"?, "samples"? }],
  "syncs":   [{ "line", "components", "time", "after"? }],
  "objects"?: [{ "name", "shape": "box|cylinder", "size", "fixed", "initial_pose",
                 "final_pose" }],
  "events":  [{ "time", "kind", "line", ...kind-specific fields: "links", "message",
                "component", "object", "text" (print), "point" and "force" (contact) }],
  "failure"?: { "component", "line", "col", "calls", "time", "after", "code", "message" } }
```
Poses are `[x, y, z, roll, pitch, yaw]` in metres and radians; joint values radians/metres.
Keys marked `?` are optional (the C++ trace executor writes neither, and traces without
them stay valid): a motion's `calls` are the source lines of the calls it was issued in,
innermost first (absent: issued at the top level); `failure` is the motion a run-time error
stopped the run at (absent: the run did not fail at a motion). Part B (docs/language.md B7)
adds, each only where it applies, so a Part A trace is unchanged: a follow motion's `master`,
a `together` motion's `step` (from 1), a `moveVia`'s `via_poses`, a chain motion's
measured `samples` (`physics` only: `[t, x, y, z, roll, pitch, yaw]` rows, at least every
50 ms from its start to its end), a one-way sync's `after`,
the world's `objects` (absent: the program declares none) and the event fields above.
`parse_trace` checks every field and reports the first problem with its JSON path.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs

TIME_MODELS = ("unit", "model", "physics")


class TraceFormatError(ValueError):
    """A trace document does not follow the format; the message starts with the JSON path."""


@attrs.frozen
class TraceMotion:
    id: int
    component: str
    kind: str
    line: int
    col: int
    joints: tuple[str, ...]
    target_joints: tuple[float, ...] | None
    target_pose: tuple[float, ...] | None
    reached_pose: tuple[float, ...] | None
    start: float
    end: float
    after: tuple[int, ...]
    planned_start: float
    planned_end: float
    calls: tuple[int, ...] = ()  # lines of the calls it was issued in, innermost first
    master: int | None = None  # a `follows` derived motion (kind "follow"): its master's id
    step: int | None = None  # a `together` motion: its step, from 1
    via_poses: tuple[tuple[float, ...], ...] | None = None  # `moveVia`: the mapped vias, SI
    # `physics`: the measured TCP pose of a chain's motion, (t, x, y, z, roll, pitch, yaw) rows
    samples: tuple[tuple[float, ...], ...] | None = None


@attrs.frozen
class TraceSync:
    line: int
    components: tuple[str, ...]
    time: float
    after: tuple[str, ...] | None = None  # a one-way sync: the components waited for


@attrs.frozen
class TraceObject:
    """A world object (B5): `size` as declared (box: sx, sy, sz; cylinder: radius, height),
    poses SI; `final_pose` where it is when the run ends."""

    name: str
    shape: str
    size: tuple[float, ...]
    fixed: bool
    initial_pose: tuple[float, ...]
    final_pose: tuple[float, ...]


@attrs.frozen
class TraceEvent:
    """Something that happened at `time` (a collision, the time limit, ...); `links` for
    collisions, `message` for a human-readable note."""

    time: float
    kind: str
    line: int
    links: tuple[str, ...] | None = None
    message: str | None = None
    component: str | None = None  # Part B events: the component, the object it concerns
    object: str | None = None
    text: str | None = None  # `print`: the line without the clock prefix
    point: tuple[float, ...] | None = None  # `contact`: where (base frame, metres)
    force: float | None = None  # `contact`: newtons where measured (null in the trace model)


@attrs.frozen
class TraceFailure:
    """The motion a run-time error stopped the run at (an unreachable pose, a collision
    under `--on-collision stop`), so a timeline can show it where it failed.

    `time`: seconds, when it failed: when it would have started (a motion that could not be
    planned; it waited for the motions in `after`) or when it was stopped while running;
    `calls`: as `TraceMotion.calls`; `code` and `message`: the error's diagnostic."""

    component: str
    line: int
    col: int
    time: float
    code: str
    message: str
    calls: tuple[int, ...] = ()
    after: tuple[int, ...] = ()


@attrs.frozen
class Trace:
    robot: str
    time_model: str
    makespan: float
    motions: tuple[TraceMotion, ...] = ()
    syncs: tuple[TraceSync, ...] = ()
    events: tuple[TraceEvent, ...] = ()
    failure: TraceFailure | None = None
    objects: tuple[TraceObject, ...] = ()


# --- writing -------------------------------------------------------------------------------


def _opt_list(values: Sequence[Any] | None) -> list[Any] | None:
    return None if values is None else list(values)


def trace_to_json(trace: Trace) -> dict[str, Any]:
    """The JSON object of a trace, keys in the documented order."""
    return {
        "robot": trace.robot,
        "time_model": trace.time_model,
        "makespan": trace.makespan,
        "motions": [
            {
                "id": m.id, "component": m.component, "kind": m.kind, "line": m.line,
                "col": m.col, "joints": list(m.joints), "target_joints": _opt_list(m.target_joints),
                "target_pose": _opt_list(m.target_pose), "reached_pose": _opt_list(m.reached_pose),
                "start": m.start, "end": m.end, "after": list(m.after),
                "planned_start": m.planned_start, "planned_end": m.planned_end,
                **({"calls": list(m.calls)} if m.calls else {}),
                **({} if m.master is None else {"master": m.master}),
                **({} if m.step is None else {"step": m.step}),
                **({} if m.via_poses is None else {"via_poses": [list(p) for p in m.via_poses]}),
                **({} if m.samples is None else {"samples": [list(p) for p in m.samples]}),
            }
            for m in trace.motions
        ],
        "syncs": [
            {"line": s.line, "components": list(s.components), "time": s.time,
             **({} if s.after is None else {"after": list(s.after)})}
            for s in trace.syncs
        ],
        **({"objects": [_object_to_json(o) for o in trace.objects]} if trace.objects else {}),
        "events": [_event_to_json(e) for e in trace.events],
        **({} if trace.failure is None else {"failure": _failure_to_json(trace.failure)}),
    }


def _object_to_json(o: TraceObject) -> dict[str, Any]:
    return {"name": o.name, "shape": o.shape, "size": list(o.size), "fixed": o.fixed,
            "initial_pose": list(o.initial_pose), "final_pose": list(o.final_pose)}


def _event_to_json(e: TraceEvent) -> dict[str, Any]:
    """An event: the fields every event has, then those of its kind (a contact always has
    `force`, null where it is not measured)."""
    out: dict[str, Any] = {"time": e.time, "kind": e.kind, "line": e.line}
    for key in ("links", "message", "component", "object", "text", "point"):
        value = getattr(e, key)
        if value is not None:
            out[key] = list(value) if isinstance(value, tuple) else value
    if e.kind == "contact" or e.force is not None:
        out["force"] = e.force
    return out


def _failure_to_json(f: TraceFailure) -> dict[str, Any]:
    return {"component": f.component, "line": f.line, "col": f.col, "calls": list(f.calls),
            "time": f.time, "after": list(f.after), "code": f.code, "message": f.message}


def dumps(trace: Trace) -> str:
    """The trace as JSON text (no NaN or infinity: JSON has none)."""
    return json.dumps(trace_to_json(trace), indent=2, allow_nan=False) + "\n"


def write_trace(trace: Trace, path: str | Path) -> None:
    Path(path).write_text(dumps(trace), encoding="utf-8")


# --- reading and checking ------------------------------------------------------------------


def _fail(path: str, expected: str, got: object) -> TraceFormatError:
    return TraceFormatError(f"{path}: expected {expected}, got {json.dumps(got)[:60]}")


def _obj(data: object, path: str, keys: Sequence[str], optional: Sequence[str] = ()
         ) -> Mapping[str, Any]:
    if not isinstance(data, dict):
        raise _fail(path, "an object", data)
    missing = [k for k in keys if k not in data]
    if missing:
        raise TraceFormatError(f"{path}: missing field '{missing[0]}'")
    unknown = sorted(set(data) - set(keys) - set(optional))
    if unknown:
        raise TraceFormatError(f"{path}: unknown field '{unknown[0]}'")
    return data


def _str(data: object, path: str) -> str:
    if not isinstance(data, str):
        raise _fail(path, "a string", data)
    return data


def _int(data: object, path: str) -> int:
    if not isinstance(data, int) or isinstance(data, bool):
        raise _fail(path, "an integer", data)
    return data


def _num(data: object, path: str) -> float:
    if not isinstance(data, int | float) or isinstance(data, bool) or not math.isfinite(data):
        raise _fail(path, "a finite number", data)
    return float(data)


def _list(data: object, path: str) -> list[Any]:
    if not isinstance(data, list):
        raise _fail(path, "a list", data)
    return data


def _nums(data: object, path: str, size: int | None = None) -> tuple[float, ...] | None:
    if data is None:
        return None
    values = tuple(_num(v, f"{path}[{i}]") for i, v in enumerate(_list(data, path)))
    if size is not None and len(values) != size:
        raise _fail(path, f"{size} numbers", data)
    return values


_MOTION_KEYS = ("id", "component", "kind", "line", "col", "joints", "target_joints",
                "target_pose", "reached_pose", "start", "end", "after", "planned_start",
                "planned_end")


def _ints(data: object, path: str) -> tuple[int, ...]:
    return tuple(_int(v, f"{path}[{i}]") for i, v in enumerate(_list(data, path)))


def _motion(data: object, path: str, earlier: set[int]) -> TraceMotion:
    d = _obj(data, path, _MOTION_KEYS, ("calls", "master", "step", "via_poses", "samples"))
    joints = tuple(_str(j, f"{path}.joints[{i}]") for i, j in enumerate(_list(d["joints"],
                                                                              f"{path}.joints")))
    m = TraceMotion(
        id=_int(d["id"], f"{path}.id"), component=_str(d["component"], f"{path}.component"),
        kind=_str(d["kind"], f"{path}.kind"), line=_int(d["line"], f"{path}.line"),
        col=_int(d["col"], f"{path}.col"), joints=joints,
        target_joints=_nums(d["target_joints"], f"{path}.target_joints", len(joints)),
        target_pose=_nums(d["target_pose"], f"{path}.target_pose", 6),
        reached_pose=_nums(d["reached_pose"], f"{path}.reached_pose", 6),
        start=_num(d["start"], f"{path}.start"), end=_num(d["end"], f"{path}.end"),
        after=tuple(_int(a, f"{path}.after[{i}]") for i, a in enumerate(_list(d["after"],
                                                                           f"{path}.after"))),
        planned_start=_num(d["planned_start"], f"{path}.planned_start"),
        planned_end=_num(d["planned_end"], f"{path}.planned_end"),
        calls=_ints(d.get("calls", []), f"{path}.calls"),
        master=None if d.get("master") is None else _int(d["master"], f"{path}.master"),
        step=None if d.get("step") is None else _int(d["step"], f"{path}.step"),
        via_poses=None if d.get("via_poses") is None else tuple(
            _nums(v, f"{path}.via_poses[{i}]", 6) or ()
            for i, v in enumerate(_list(d["via_poses"], f"{path}.via_poses"))),
        samples=None if d.get("samples") is None else tuple(
            _nums(v, f"{path}.samples[{i}]", 7) or ()
            for i, v in enumerate(_list(d["samples"], f"{path}.samples"))),
    )
    if m.id in earlier:
        raise TraceFormatError(f"{path}.id: motion id {m.id} appears twice")
    for i, a in enumerate(m.after):
        if a not in earlier:
            raise TraceFormatError(f"{path}.after[{i}]: {a} is not the id of an earlier motion")
    if m.end < m.start or m.planned_end < m.planned_start:
        raise TraceFormatError(f"{path}: a motion cannot end before it starts")
    return m


def parse_trace(data: object) -> Trace:
    """A trace from its JSON object, checked field by field (TraceFormatError otherwise)."""
    d = _obj(data, "trace", ("robot", "time_model", "makespan", "motions", "syncs", "events"),
             ("failure", "objects"))
    time_model = _str(d["time_model"], "trace.time_model")
    if time_model not in TIME_MODELS:
        raise _fail("trace.time_model", " or ".join(TIME_MODELS), time_model)
    earlier: set[int] = set()
    motions = []
    for i, raw in enumerate(_list(d["motions"], "trace.motions")):
        motions.append(_motion(raw, f"trace.motions[{i}]", earlier))
        earlier.add(motions[-1].id)
    syncs = []
    for i, raw in enumerate(_list(d["syncs"], "trace.syncs")):
        p = f"trace.syncs[{i}]"
        s = _obj(raw, p, ("line", "components", "time"), ("after",))
        syncs.append(TraceSync(
            _int(s["line"], f"{p}.line"), _strs(s["components"], f"{p}.components"),
            _num(s["time"], f"{p}.time"),
            None if "after" not in s else _strs(s["after"], f"{p}.after")))
    events = []
    for i, raw in enumerate(_list(d["events"], "trace.events")):
        p = f"trace.events[{i}]"
        events.append(_event(raw, p))
    makespan = _num(d["makespan"], "trace.makespan")
    if makespan < 0:
        raise _fail("trace.makespan", "a number >= 0", makespan)
    failure = None if "failure" not in d else _failure(d["failure"], "trace.failure", earlier)
    objects = tuple(_object(o, f"trace.objects[{i}]")
                    for i, o in enumerate(_list(d.get("objects", []), "trace.objects")))
    return Trace(_str(d["robot"], "trace.robot"), time_model, makespan, tuple(motions),
                 tuple(syncs), tuple(events), failure, objects)


def _strs(data: object, path: str) -> tuple[str, ...]:
    return tuple(_str(x, f"{path}[{i}]") for i, x in enumerate(_list(data, path)))


def _event(data: object, p: str) -> TraceEvent:
    e = _obj(data, p, ("time", "kind", "line"),
             ("links", "message", "component", "object", "text", "point", "force"))

    def text(key: str) -> str | None:
        return None if e.get(key) is None else _str(e[key], f"{p}.{key}")

    return TraceEvent(
        _num(e["time"], f"{p}.time"), _str(e["kind"], f"{p}.kind"), _int(e["line"], f"{p}.line"),
        None if "links" not in e else _strs(e["links"], f"{p}.links"), text("message"),
        text("component"), text("object"), text("text"),
        _nums(e.get("point"), f"{p}.point", 3),
        None if e.get("force") is None else _num(e["force"], f"{p}.force"))


def _object(data: object, p: str) -> TraceObject:
    o = _obj(data, p, ("name", "shape", "size", "fixed", "initial_pose", "final_pose"))
    shape = _str(o["shape"], f"{p}.shape")
    if shape not in ("box", "cylinder"):
        raise _fail(f"{p}.shape", "box or cylinder", shape)
    if not isinstance(o["fixed"], bool):
        raise _fail(f"{p}.fixed", "true or false", o["fixed"])
    return TraceObject(_str(o["name"], f"{p}.name"), shape, _nums(o["size"], f"{p}.size") or (),
                       o["fixed"], _nums(o["initial_pose"], f"{p}.initial_pose", 6) or (),
                       _nums(o["final_pose"], f"{p}.final_pose", 6) or ())


_FAILURE_KEYS = ("component", "line", "col", "calls", "time", "after", "code", "message")


def _failure(data: object, path: str, motions: set[int]) -> TraceFailure:
    d = _obj(data, path, _FAILURE_KEYS)
    after = _ints(d["after"], f"{path}.after")
    for i, a in enumerate(after):
        if a not in motions:
            raise TraceFormatError(f"{path}.after[{i}]: {a} is not the id of a motion")
    return TraceFailure(
        component=_str(d["component"], f"{path}.component"), line=_int(d["line"], f"{path}.line"),
        col=_int(d["col"], f"{path}.col"), time=_num(d["time"], f"{path}.time"),
        code=_str(d["code"], f"{path}.code"), message=_str(d["message"], f"{path}.message"),
        calls=_ints(d["calls"], f"{path}.calls"), after=after)


def loads(text: str) -> Trace:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise TraceFormatError(f"trace: not JSON ({err})") from None
    return parse_trace(data)


def read_trace(path: str | Path) -> Trace:
    """Read and check a trace file; TraceFormatError names the file and the problem."""
    try:
        return loads(Path(path).read_text(encoding="utf-8"))
    except TraceFormatError as err:
        raise TraceFormatError(f"{path}: {err}") from None
    except (OSError, UnicodeDecodeError) as err:
        raise TraceFormatError(f"{path}: cannot read ({err})") from None
