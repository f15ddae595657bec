"""The analysed state of one open document: its text, robot, diagnostics and tree.

`analyse_document` is a pure function of the text, the settings and the file name: it
checks the text exactly as `rdsl check` does (`rdsl.api.check_source`) against the robot
`settings.choose` picks (under dependency recording, and incrementally after an edit the
previous tree can take: `incremental`). The server keeps the latest `Analysis` of every open
document and, for features that need a tree while the text does not parse (completion after
`left_arm.`), the last tree that did (`Analysis.tree`).
"""

from __future__ import annotations

import traceback
from urllib.parse import unquote, urlparse

import attrs

from rdsl.api import MAX_SOURCE_BYTES
from rdsl.aspects import Recorder, recording
from rdsl.ast_spec.gc_pause import collector_paused
from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.ast_spec.source import Diagnostic, Span, error, sort_diagnostics
from rdsl.lsp import incremental
from rdsl.lsp import settings as settings_
from rdsl.robots.model import RobotModel


@attrs.frozen
class Analysis:
    """One checked version of a document. `root` is None when the text did not parse (or the
    robot could not be loaded); `last_root` is then the newest tree that did, for features
    that can work from a slightly stale tree. `robot_problem` says why there is no model."""

    uri: str
    filename: str
    version: int | None
    text: str
    diagnostics: tuple[Diagnostic, ...]
    model: RobotModel | None
    root: Compilation | None
    last_root: Compilation | None = None
    robot_problem: settings_.RobotProblem | None = None
    fault: str | None = None
    """Why the incremental re-analysis of this version failed, if it did (an internal error:
    the version was then checked afresh; the server logs it)."""
    recorder: Recorder | None = attrs.field(default=None, eq=False)
    """The dependencies recorded while `root` was evaluated, when its text parsed without a
    diagnostic: an edit can then be re-analysed incrementally (`incremental.reanalyse`).
    Every evaluation on `root` must run inside `resumed(recorder)` (the server's handlers
    do), or a later edit would not flush what it computed."""

    @property
    def tree(self) -> Compilation | None:
        """The current tree, else the last one that parsed."""
        return self.root if self.root is not None else self.last_root

    @property
    def lines(self) -> list[str]:
        return self.text.split("\n")


def filename_of(uri: str) -> str:
    """The file name diagnostics carry: the path of a `file:` URI, else the URI itself."""
    parsed = urlparse(uri)
    return unquote(parsed.path) if parsed.scheme == "file" and parsed.path else uri


def _robot_problem_here(problem: settings_.RobotProblem, filename: str,
                        text: str) -> list[Diagnostic]:
    """A robot problem shown on the document: at the `// robot:` comment when that chose
    the robot, else at the start; the original location (a URDF line) stays a note."""
    named = settings_.comment_robot(text)
    if named is not None:
        span = Span(filename, 1, named[1], 1, named[1] + len(named[0]))
    else:
        span = Span(filename, 1, 1, 1, max(2, 1 + len(text.split("\n", 1)[0])))
    shown = []
    for d in problem.diagnostics:
        where = (f"{d.span.file}:{d.span.line}:{d.span.col}"
                 if d.span.file not in ("<command line>", "<settings>") else None)
        notes = (*d.notes, f"at {where}") if where else d.notes
        shown.append(error(span, d.code, f"the robot cannot be loaded: {d.message}", *notes))
    return shown


def analyse_document(uri: str, text: str, version: int | None,
                     settings: settings_.Settings,
                     previous: Analysis | None = None) -> Analysis:
    """Check `text` against the robot chosen for it; never raises for bad programs."""
    filename = filename_of(uri)
    last_root = previous.tree if previous is not None else None
    size = len(text.encode("utf-8", errors="replace"))
    if size > MAX_SOURCE_BYTES:
        too_big = error(Span.point(filename, 1, 1), "file-too-large",
                        f"the file is {size:,} bytes; at most {MAX_SOURCE_BYTES:,} are "
                        "accepted")
        return Analysis(uri, filename, version, text, (too_big,), None, None, last_root)
    loaded = settings_.load(settings_.choose(text, settings))
    if isinstance(loaded, settings_.RobotProblem):
        return Analysis(uri, filename, version, text,
                        tuple(_robot_problem_here(loaded, filename, text)), None, None,
                        last_root, loaded)
    if previous is not None and previous.recorder is not None and previous.root is not None \
            and previous.model is loaded and previous.filename == filename:
        try:
            found = incremental.reanalyse(previous.root, previous.recorder, previous.text,
                                          text)
        except Exception as exc:  # noqa: BLE001 - a fault of the incremental path
            # checked afresh (the old tree may be half edited: it is dropped)
            fresh = _checked(uri, filename, version, text, loaded, None)
            return attrs.evolve(fresh, fault="".join(traceback.format_exception(exc)))
        if found is not None:
            return Analysis(uri, filename, version, text, tuple(found), loaded, previous.root,
                            previous.root, recorder=previous.recorder)
    return _checked(uri, filename, version, text, loaded, last_root)


def _checked(uri: str, filename: str, version: int | None, text: str, model: RobotModel,
             last_root: Compilation | None) -> Analysis:
    """A full check, as `rdsl.api.check_source` does it (the collector paused, the same
    diagnostics in the same order), with the dependencies recorded."""
    from rdsl.analysis.language import analyse, diagnostics
    from rdsl.syntax.parse import parse_program

    with collector_paused(tenure_after=True):
        parsed = parse_program(text, filename)
        if parsed.program is None:
            return Analysis(uri, filename, version, text,
                            tuple(sort_diagnostics(parsed.diagnostics)), model, None, last_root)
        with recording() as recorder:
            root = analyse(parsed.program, model, filename)
            found = sort_diagnostics([*parsed.diagnostics, *diagnostics(root)])
    return Analysis(uri, filename, version, text, tuple(found), model, root, root,
                    recorder=None if parsed.diagnostics else recorder)
