"""An SRDF's `disable_collisions`, computed the way the MoveIt Setup Assistant computes them.

    python -m rdsl.robots.collision_matrix URDF SRDF [--samples 5000] [--seed 0] [--check]

rewrites only the `disable_collisions` elements of SRDF (every other byte stays as it is):
the link pairs that never need collision checking, found with PyBullet's collision
detection on the URDF's collision shapes, the checker `rdsl run` uses (same loading, same
criterion: a pair collides when its shapes penetrate deeper than `CONTACT_DEPTH`). Only
links with a collision shape form pairs. In MoveIt's order (moveit_setup_assistant,
`compute_default_collisions.cpp`), each pair keeps the first reason that applies:

1. `Adjacent`: the links are joined by a joint, or through links without a shape (the Panda's
   `panda_link7` and `panda_hand`, joined through the shapeless `panda_link8`);
2. `Default`: in collision in a default state. MoveIt has one, every joint at 0 (or at the
   middle of its limits when 0 is outside them); here they are the states rdsl's programs
   start in and are driven to: the robot's start state (as `rdsl run` starts; `--start-state`
   for another) and every SRDF group state set over it, the joints they leave out at MoveIt's
   default values. The Panda's closed fingers touch by design (its `close` state); the
   YuMi's all-zero state, which no program starts in, has the two wrists inside each other,
   and MoveIt's rule would stop checking the two grippers against each other;
3. `Always`: in collision in at least 95 % of a batch of 200 random states, batch after
   batch until a batch finds no such pair;
4. `Never`: in none of `--samples` further random states closer than `NEVER_MARGIN` (5 cm;
   MoveIt asks only for no collision, see `NEVER_MARGIN`).

A random state sets every actuated joint uniformly within its URDF limits (continuous joints
within [-pi, pi]) and every mimic joint from the joint it mimics. The states come from
`numpy.random.default_rng(seed)` in URDF tree order, so the result depends only on the URDF,
the sample count and the seed. Pairs the SRDF already disables with another reason
(`User`: disabled by hand, for example because the simple collision shapes overlap where
the real links do not) are kept with their reason and are not computed again.

`--check` writes nothing and exits 1 if the SRDF is not what the generator would write.
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import re
import sys
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path

import attrs
import numpy as np

from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import load_robot_files
from rdsl.robots.model import Joint, RobotModel
from rdsl.robots.srdf import read_srdf
from rdsl.robots.urdf import read_urdf

CONTACT_DEPTH = 1e-4
"""Metres: two links collide when their collision shapes penetrate deeper than this (the
criterion of the generator and of the PyBullet back end's collision checker)."""

GENERATED_REASONS: tuple[str, ...] = ("Adjacent", "Default", "Always", "Never")
"""The reasons this generator computes; a pair with any other reason is kept as it is."""

DEFAULT_SAMPLES = 5000
"""Random states of the `Never` step (the Setup Assistant's default is 10,000). Another count
or seed changes only pairs at the edge of `NEVER_MARGIN`: for the YuMi none (5,000 to 20,000
states, three seeds); for the Panda, `panda_link0`/`panda_link4` and the fingers with
`panda_link3`, which come within 5 cm in some of 10,000 states but not in these 5,000 (and
stayed 2.7 cm or more apart in 50,000)."""

NEVER_MARGIN = 0.05
"""Metres: a pair is `Never` only if its shapes stayed farther apart than this in every
random state. MoveIt asks for no collision; but sampling finds the closest approach of two
small links only roughly: the fingers of the YuMi's two grippers came within 6 mm in 5,000
states and never touched, so MoveIt's rule disables them, yet two random joint targets of
tests/backends/pybullet/test_properties.py make them collide. A pair that comes close is
kept checked; checking a pair that never collides costs only time."""

ALWAYS_BATCH = 200
ALWAYS_FRACTION = 0.95

MARKER = "<!-- disable_collisions: computed by python -m rdsl.robots.collision_matrix"
"""How the comment before the computed elements starts (the generator rewrites it too)."""


@attrs.frozen(order=True)
class DisabledPair:
    """One `disable_collisions` element; `link1` < `link2` by name."""

    link1: str
    link2: str
    reason: str

    @staticmethod
    def of(a: str, b: str, reason: str) -> DisabledPair:
        first, second = sorted((a, b))
        return DisabledPair(first, second, reason)

    def element(self) -> str:
        reason = f' reason="{_escape(self.reason)}"' if self.reason else ""
        return (f'<disable_collisions link1="{_escape(self.link1)}" '
                f'link2="{_escape(self.link2)}"{reason}/>')


def _escape(text: str) -> str:
    return (text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
            .replace(">", "&gt;"))


Pair = tuple[str, str]


@contextmanager
def _quiet_stderr() -> Iterator[None]:
    """PyBullet prints a build-time banner on stderr when it is imported; hide it."""
    sys.stderr.flush()
    try:
        saved = os.dup(2)
        devnull = os.open(os.devnull, os.O_WRONLY)
    except OSError:
        yield
        return
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


class _Twin:
    """The robot in a PyBullet DIRECT client with self-collision on, never stepped."""

    def __init__(self, urdf: Path, root: str, joints: dict[str, Joint]) -> None:
        with _quiet_stderr():
            import pybullet
        self._pb = pybullet
        self.client = int(pybullet.connect(pybullet.DIRECT))
        try:
            with _quiet_stderr():
                self.body = int(pybullet.loadURDF(
                    str(urdf), useFixedBase=True, flags=pybullet.URDF_USE_SELF_COLLISION,
                    physicsClientId=self.client))
        except pybullet.error as err:
            pybullet.disconnect(physicsClientId=self.client)
            raise ValueError(f"{urdf}: PyBullet cannot load the URDF ({err})") from None
        self.names: dict[int, str] = {-1: root}
        self.joint_index: dict[str, int] = {}
        for i in range(pybullet.getNumJoints(self.body, physicsClientId=self.client)):
            info = pybullet.getJointInfo(self.body, i, physicsClientId=self.client)
            self.joint_index[info[1].decode()] = i
            self.names[i] = info[12].decode()
        self.index = {name: i for i, name in self.names.items()}
        self.shaped = frozenset(
            name for i, name in self.names.items()
            if pybullet.getCollisionShapeData(self.body, i, physicsClientId=self.client))
        self.moving = [(self.joint_index[n], n) for n, j in joints.items()
                       if j.type != "fixed" and n in self.joint_index]

    def disable(self, pair: Pair) -> None:
        """Leave this pair out of collision detection (MoveIt's allowed collision matrix)."""
        self._pb.setCollisionFilterPair(self.body, self.body, self.index[pair[0]],
                                        self.index[pair[1]], 0, physicsClientId=self.client)

    def _set(self, values: dict[str, float]) -> None:
        self._pb.resetJointStatesMultiDof(self.body, [i for i, _ in self.moving],
                                          [[values.get(n, 0.0)] for _, n in self.moving],
                                          physicsClientId=self.client)

    def colliding(self, values: dict[str, float]) -> set[Pair]:
        """The pairs (sorted by name) in collision with the joints at `values`."""
        pb, c = self._pb, self.client
        self._set(values)
        pb.performCollisionDetection(physicsClientId=c)
        found: set[Pair] = set()
        for point in pb.getContactPoints(self.body, self.body, physicsClientId=c):
            if point[8] < -CONTACT_DEPTH and point[3] != point[4]:
                a, b = sorted((self.names[point[3]], self.names[point[4]]))
                found.add((a, b))
        return found

    def near(self, values: dict[str, float], pairs: Iterable[Pair], margin: float) -> set[Pair]:
        """The `pairs` whose shapes are closer than `margin` metres with the joints at
        `values` (in collision or not)."""
        pb, c = self._pb, self.client
        self._set(values)
        return {(a, b) for a, b in pairs
                if pb.getClosestPoints(self.body, self.body, margin, self.index[a],
                                       self.index[b], physicsClientId=c)}

    def close(self) -> None:
        self._pb.disconnect(physicsClientId=self.client)


def adjacent_pairs(joints: Iterable[Joint], shaped: frozenset[str]) -> set[Pair]:
    """Pairs of shaped links joined by a joint or through links without a shape (MoveIt's
    connection graph with the shapeless links contracted)."""
    graph: dict[str, set[str]] = {}
    for j in joints:
        graph.setdefault(j.parent_link, set()).add(j.child_link)
        graph.setdefault(j.child_link, set()).add(j.parent_link)
    pairs: set[Pair] = set()
    for link in sorted(shaped & graph.keys()):
        seen, todo = {link}, list(graph[link])
        while todo:  # walk through shapeless links to the shaped ones beyond them
            other = todo.pop()
            if other in seen:
                continue
            seen.add(other)
            if other in shaped:
                pairs.add((min(link, other), max(link, other)))
            else:
                todo.extend(graph.get(other, ()))
    return pairs


def default_state(joints: Sequence[Joint]) -> dict[str, float]:
    """MoveIt's default values: 0, or the middle of the limits when 0 is outside them."""
    values: dict[str, float] = {}
    for j in joints:
        if j.type == "fixed" or j.mimic is not None:
            continue
        inside = j.lower <= 0.0 <= j.upper or math.isinf(j.lower) or math.isinf(j.upper)
        values[j.name] = 0.0 if inside else (j.lower + j.upper) / 2.0
    return _with_mimics(joints, values)


def _with_mimics(joints: Sequence[Joint], values: dict[str, float]) -> dict[str, float]:
    for j in joints:
        if j.mimic is not None and j.mimic in values:
            values[j.name] = j.mimic_multiplier * values[j.mimic] + j.mimic_offset
    return values


class _Sampler:
    """Random valid states: actuated joints uniform in their limits, mimics following."""

    def __init__(self, joints: Sequence[Joint], seed: int) -> None:
        self.joints = joints
        free = [j for j in joints if j.type in ("revolute", "prismatic", "continuous")
                and j.mimic is None]
        self.names = [j.name for j in free]
        self.lower = np.array([-math.pi if j.type == "continuous" or math.isinf(j.lower)
                               else j.lower for j in free])
        self.upper = np.array([math.pi if j.type == "continuous" or math.isinf(j.upper)
                               else j.upper for j in free])
        self.rng = np.random.default_rng(seed)

    def __call__(self) -> dict[str, float]:
        q = self.rng.uniform(self.lower, self.upper)
        return _with_mimics(self.joints, dict(zip(self.names, q.tolist(), strict=True)))


def compute_pairs(urdf: Path, defaults: Iterable[Mapping[str, float]] = ({},),
                  samples: int = DEFAULT_SAMPLES, seed: int = 0,
                  keep: Iterable[DisabledPair] = ()) -> list[DisabledPair]:
    """Every disabled pair of the robot in `urdf`, sorted: the `keep` pairs (reasons outside
    `GENERATED_REASONS`) and the computed ones (the module docstring gives the steps).
    `defaults` are the default states, each setting joints (name -> SI value) over MoveIt's
    default values."""
    doc = read_urdf(urdf)
    joints = list(doc.joints.values())
    twin = _Twin(urdf, doc.root_link, doc.joints)
    try:
        reasons: dict[Pair, str] = {}

        def disable(pair: Pair, reason: str) -> None:
            if pair not in reasons:
                reasons[pair] = reason
                if pair[0] in twin.index and pair[1] in twin.index:
                    twin.disable(pair)

        for kept in keep:
            disable((kept.link1, kept.link2), kept.reason)
        for pair in sorted(adjacent_pairs(joints, twin.shaped)):
            disable(pair, "Adjacent")
        found: set[Pair] = set()
        for values in defaults:
            state = default_state(joints)
            state.update(values)
            found |= twin.colliding(_with_mimics(joints, state))
        for pair in sorted(found):
            disable(pair, "Default")
        sample = _Sampler(joints, seed)
        while True:
            counts: dict[Pair, int] = {}
            for _ in range(ALWAYS_BATCH):
                for pair in twin.colliding(sample()):
                    counts[pair] = counts.get(pair, 0) + 1
            always = sorted(p for p, n in counts.items()
                            if n >= int(ALWAYS_BATCH * ALWAYS_FRACTION) and p not in reasons)
            for pair in always:
                disable(pair, "Always")
            if not always:
                break
        candidates = [p for p in itertools.combinations(sorted(twin.shaped), 2)
                      if p not in reasons]
        for _ in range(samples):
            if not candidates:
                break
            near = twin.near(sample(), candidates, NEVER_MARGIN)
            candidates = [p for p in candidates if p not in near]
        for pair in candidates:
            disable(pair, "Never")
    finally:
        twin.close()
    return sorted(DisabledPair(a, b, r) for (a, b), r in reasons.items())


# --- the SRDF text ----------------------------------------------------------------------

_COMMENT = re.compile(r"<!--.*?-->", re.S)
_ELEMENT = re.compile(r"<disable_collisions\b[^>]*?(?:/>|>.*?</disable_collisions\s*>)", re.S)
_END = re.compile(r"</robot\s*>")


def _line_span(text: str, start: int, end: int) -> tuple[int, int, str]:
    """(start, end) grown to whole lines when only blanks share the lines, and the indent."""
    line_start = text.rfind("\n", 0, start) + 1
    line_end = text.find("\n", end)
    line_end = len(text) if line_end < 0 else line_end + 1
    before, after = text[line_start:start], text[end:line_end]
    if before.strip() or after.strip():
        return start, end, before if not before.strip() else ""
    return line_start, line_end, before


def rewrite_srdf(text: str, pairs: Sequence[DisabledPair], note: str) -> str:
    """`text` with its `disable_collisions` elements (and a previous generator comment)
    replaced by `pairs`, after a comment `MARKER note -->` (a line break in `note` continues
    it on the next line; `--`, which XML forbids in comments, becomes `- -`), where the first
    of them was (else before `</robot>`). Everything else stays byte for byte."""
    comments = [(m.start(), m.end()) for m in _COMMENT.finditer(text)]

    def in_comment(pos: int) -> bool:
        return any(a <= pos < b for a, b in comments)

    spans = [(m.start(), m.end()) for m in _ELEMENT.finditer(text) if not in_comment(m.start())]
    spans += [(a, b) for a, b in comments if text.startswith(MARKER, a)]
    spans.sort()
    if spans:
        grown = [_line_span(text, a, b) for a, b in spans]
        at, indent = 0, grown[0][2] or "  "
    else:
        ends = [m for m in _END.finditer(text) if not in_comment(m.start())]
        if not ends:
            raise ValueError("the SRDF has no </robot> end tag")
        at, _, robot_indent = _line_span(text, ends[-1].start(), ends[-1].end())
        grown, indent = [], robot_indent + "  "
    body = f"{MARKER.removeprefix('<!-- ')} {note}".replace("--", "- -")
    lines = f"<!-- {body} -->".split("\n")
    lines[1:] = [f"     {line}" for line in lines[1:]]  # under the comment's first word
    block = "".join(f"{indent}{line}\n" for line in [*lines, *(p.element() for p in pairs)])
    if not grown:
        return text[:at] + block + text[at:]
    out, last = [], 0
    for k, (start, end, _) in enumerate(grown):
        out.append(text[last:start])
        if k == 0:
            out.append(block)
        last = end
    out.append(text[last:])
    return "".join(out)


def kept_pairs(srdf: Path) -> list[DisabledPair]:
    """The SRDF's disabled pairs whose reason this generator does not compute."""
    return [DisabledPair.of(d.link1, d.link2, d.reason)
            for d in read_srdf(srdf).disabled_collisions if d.reason not in GENERATED_REASONS]


def default_states(model: RobotModel, start_state: str | None = None
                   ) -> list[dict[str, float]]:
    """The states of the `Default` step: the start state, and every SRDF state of every
    group set over it (in SRDF order). KeyError for an unknown `start_state`."""
    start = model.start_configuration(start_state)
    states = [start]
    for group in model.groups.values():
        for values in group.states.values():
            states.append(start | values)
    return states


def generated_srdf(urdf: Path, srdf: Path, samples: int = DEFAULT_SAMPLES, seed: int = 0,
                   start_state: str | None = None) -> str:
    """The text the generator writes for `srdf` (nothing is written here). RobotLoadError
    if the files do not load; KeyError for an unknown `start_state`."""
    model = load_robot_files(urdf, srdf)
    pairs = compute_pairs(urdf, default_states(model, start_state), samples, seed,
                          kept_pairs(srdf))
    state = f", start state {start_state}" if start_state else ""
    note = (f"from {urdf.name},\n{samples} random states, seed {seed}{state}; reasons other "
            f"than {', '.join(GENERATED_REASONS[:-1])} and {GENERATED_REASONS[-1]} are kept")
    return rewrite_srdf(srdf.read_text(encoding="utf-8"), pairs, note)


def _write(path: Path, text: str) -> None:
    """Write atomically (a temporary file beside it, then a rename)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m rdsl.robots.collision_matrix",
        description="Rewrite the disable_collisions of an SRDF as the MoveIt Setup Assistant "
                    "computes them (Adjacent, Default, Always, Never).")
    parser.add_argument("urdf", type=Path)
    parser.add_argument("srdf", type=Path)
    parser.add_argument("--samples", type=int, default=DEFAULT_SAMPLES,
                        help=f"random states of the Never step (default {DEFAULT_SAMPLES})")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--start-state", metavar="NAME",
                        help="the start state of the Default step (default: the robot's, as "
                        "rdsl run starts)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if the SRDF differs from the result")
    args = parser.parse_args(argv)
    if args.samples < 0:
        parser.error("--samples must be 0 or more")
    try:
        text = generated_srdf(args.urdf, args.srdf, args.samples, args.seed,
                              args.start_state)
    except RobotLoadError as err:
        for d in err.diagnostics:
            print(f"{d.span.file}:{d.span.line}:{d.span.col}: error: {d.message} [{d.code}]",
                  file=sys.stderr)
        return 2
    except KeyError as err:
        print(f"error: {err.args[0]}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    current = args.srdf.read_text(encoding="utf-8")
    if args.check:
        if text != current:
            print(f"{args.srdf}: its disable_collisions are not the computed ones; run "
                  f"without --check to rewrite them", file=sys.stderr)
            return 1
        return 0
    if text != current:
        _write(args.srdf, text)
    pairs = text.count("<disable_collisions")
    print(f"{args.srdf}: {pairs} disabled pairs", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
