"""Editor-server benchmark: time to publish diagnostics after a one-line edit (issue 14).

It generates a clean program of `--lines` lines (default 5,000) with `check_bench.generate`,
starts `rdsl lsp` as a real client would (a subprocess on stdio, pygls's client), opens the
program, then `--repeat` times changes one number on one line in the middle (an incremental
`didChange`) and times from sending the change to receiving its `publishDiagnostics`; then
`--repeat` times inserts a new line (a declaration) between two top-level statements in the
middle, timed the same way. In the same run it times a full `rdsl.api.check_source` of the
same text in this process. It prints the medians and the ratio of each edit to the check;
the goal is a ratio of at most 0.25 for both (exit status 1 otherwise). Each edit is sent
`--pause` seconds (0.5) after the previous one's diagnostics arrived: a single edit is what
is timed, not a burst, and after publishing the server folds the dependencies it recorded
into its indexes (idle work, a tenth of a second after a spliced edit), which an edit
typed at once would wait for.

The server re-analyses both incrementally (`rdsl.lsp.incremental`: a token assigned in
place; a splice of the re-parsed statements with re-evaluation with cut-off); a full
re-check of every change had a ratio of about 1. Both halves run this checkout's `rdsl` (the
in-process check once imported whatever `rdsl` was installed, the server the working
directory's: two different programs when run from a worktree).

Run: `python bench/lsp_bench.py [--lines 5000] [--repeat 5] [--seed 1] [--pause 0.5]`.
"""

from __future__ import annotations

import argparse
import asyncio
import re
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from lsprotocol import types
from pygls.lsp.client import LanguageClient

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT / "bench"), str(ROOT)]  # this checkout's rdsl, as the server's
from check_bench import generate  # noqa: E402

from rdsl.api import check_source, resolve_robot  # noqa: E402

GOAL = 0.25
URI = "file:///bench/generated.rdsl"
NUMBER = re.compile(r"\b\d+\.\d+\b")


def statement_start(lines: list[str]) -> int:
    """The index of a line near the middle where a top-level statement starts (a new line
    goes before it: between two statements, as a programmer adds one)."""
    middle = len(lines) // 2
    for index in list(range(middle, len(lines))) + list(range(middle)):
        line = lines[index]
        if line and not line[0].isspace() and not line.startswith(("//", "/*", "else")) \
                and index > 0 and not lines[index - 1].rstrip().endswith("*/"):
            return index
    raise ValueError("the generated program has no top-level statement")


def edit_line(lines: list[str]) -> int:
    """The index of a line near the middle with a decimal number to change."""
    middle = len(lines) // 2
    for index in list(range(middle, len(lines))) + list(range(middle)):
        if NUMBER.search(lines[index]) and not lines[index].lstrip().startswith("//"):
            return index
    raise ValueError("the generated program has no decimal number")


async def time_edits(text: str, repeat: int,
                     pause: float) -> tuple[float, list[float], list[float]]:
    """(seconds to the first diagnostics after opening, seconds per one-line edit, seconds
    per inserted line)."""
    client = LanguageClient("lsp-bench", "1")
    published: asyncio.Queue[types.PublishDiagnosticsParams] = asyncio.Queue()

    @client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    def _diagnostics(params: types.PublishDiagnosticsParams) -> None:
        published.put_nowait(params)

    @client.feature(types.WINDOW_LOG_MESSAGE)
    def _log(params: types.LogMessageParams) -> None:
        return None

    await client.start_io(sys.executable, "-m", "rdsl", "lsp", cwd=str(ROOT))
    await client.initialize_async(types.InitializeParams(capabilities=types.ClientCapabilities()))
    client.initialized(types.InitializedParams())
    start = time.perf_counter()
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        text_document=types.TextDocumentItem(uri=URI, language_id="rdsl", version=1, text=text)))
    first = await published.get()
    opened = time.perf_counter() - start
    if first.diagnostics:
        raise SystemExit(f"the generated program has diagnostics: {first.diagnostics[:3]}")
    lines = text.split("\n")
    index = edit_line(lines)
    timings = []
    for version in range(2, repeat + 2):
        match = NUMBER.search(lines[index])
        assert match is not None
        new = f"{float(match.group()) + 0.001:.3f}"
        change = types.TextDocumentContentChangePartial(
            range=types.Range(start=types.Position(line=index, character=match.start()),
                              end=types.Position(line=index, character=match.end())),
            text=new)
        lines[index] = lines[index][:match.start()] + new + lines[index][match.end():]
        await asyncio.sleep(pause)
        start = time.perf_counter()
        client.text_document_did_change(types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=URI, version=version),
            content_changes=[change]))
        while (await published.get()).version != version:
            pass
        timings.append(time.perf_counter() - start)
    inserts = []
    for version in range(repeat + 2, 2 * repeat + 2):
        index = statement_start(lines)
        new = f"int bench_line_{version} = {version}"
        change = types.TextDocumentContentChangePartial(
            range=types.Range(start=types.Position(line=index, character=0),
                              end=types.Position(line=index, character=0)),
            text=new + "\n")
        lines.insert(index, new)
        await asyncio.sleep(pause)
        start = time.perf_counter()
        client.text_document_did_change(types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=URI, version=version),
            content_changes=[change]))
        while (found := await published.get()).version != version:
            pass
        inserts.append(time.perf_counter() - start)
        if found.diagnostics:
            raise SystemExit(f"the inserted line made diagnostics: {found.diagnostics[:3]}")
    await client.shutdown_async(None)
    client.exit(None)
    await client.stop()
    return opened, timings, inserts


def time_check(text: str, repeat: int) -> list[float]:
    model = resolve_robot("yumi")
    timings = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = check_source(text, model, "generated.rdsl")
        timings.append(time.perf_counter() - start)
        assert not result.diagnostics
    return timings


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lines", type=int, default=5000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--pause", type=float, default=0.5,
                        help="seconds between edits (the server's idle work after one)")
    args = parser.parse_args(argv)
    text = generate(args.lines, args.seed)
    opened, edits, inserts = asyncio.run(time_edits(text, args.repeat, args.pause))
    full = statistics.median(time_check(text, args.repeat))
    edit, insert = statistics.median(edits), statistics.median(inserts)
    print(f"program: {args.lines} lines, {len(text):,} characters")
    print(f"open to first diagnostics: {opened:.3f} s")
    print(f"one-line edit to diagnostics (median of {args.repeat}): {edit:.3f} s")
    print(f"inserted line to diagnostics (median of {args.repeat}): {insert:.3f} s")
    print(f"full rdsl check of the same text (median of {args.repeat}): {full:.3f} s")
    met = True
    for what, seconds in (("edit", edit), ("insert", insert)):
        ratio = seconds / full
        met = met and ratio <= GOAL
        print(f"ratio {what}/check: {ratio:.2f} (goal: at most {GOAL}): "
              f"{'met' if ratio <= GOAL else 'not met'}")
    return 0 if met else 1


if __name__ == "__main__":
    raise SystemExit(main())
