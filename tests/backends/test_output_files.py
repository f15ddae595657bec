"""`OutputDirectory`, the writer of every `rdsl build -o DIR`: a build stopped half-way leaves
a marker that still vouches for rdsl's files, and a write is all staged before any rename."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rdsl.backends.output_files import MARKER, OutputDirectory


def marker(root: Path) -> dict[str, object]:
    data: dict[str, object] = json.loads((root / MARKER).read_text())
    return data


def test_a_build_that_stops_half_way_keeps_its_files_rdsls(tmp_path: Path) -> None:
    root = tmp_path / "out"
    with OutputDirectory.prepare(root, "test", {"a.txt": b"1", "old.txt": b"x"}) as out:
        out.write({"a.txt": b"1", "old.txt": b"x"})
    with pytest.raises(RuntimeError), \
            OutputDirectory.prepare(root, "test", {"a.txt": b"2", "b.txt": b"3"}) as out:
        out.write({"a.txt": b"2"})
        (root / "b.txt").write_bytes(b"half written by the process that died")
        raise RuntimeError("the build stops here")
    data = marker(root)
    assert data["pending"] == ["b.txt"]  # not recorded as written: any content is rdsl's
    assert (root / "old.txt").read_bytes() == b"x"  # a failed build removes nothing
    assert set(data["files"]) == {"a.txt", "old.txt"}  # type: ignore[arg-type]
    with OutputDirectory.prepare(root, "test", {"a.txt": b"4", "b.txt": b"5"}) as out:
        out.write({"a.txt": b"4", "b.txt": b"5"})  # b.txt is not refused as edited
    assert (root / "b.txt").read_bytes() == b"5" and not (root / "old.txt").exists()
    assert "pending" not in marker(root)


def test_while_a_build_runs_its_outputs_are_pending(tmp_path: Path) -> None:
    root = tmp_path / "out"
    with OutputDirectory.prepare(root, "test", {"a.txt": None}):
        assert marker(root)["pending"] == ["a.txt"]
        (root / "a.txt").write_bytes(b"written by another writer")
    assert marker(root)["files"] == {}  # never recorded: not claimed as rdsl's


def test_a_write_that_fails_renames_nothing_and_leaves_no_temporary(tmp_path: Path) -> None:
    root = tmp_path / "out"
    with OutputDirectory.prepare(root, "test", {"a.txt": b"1"}) as out:
        out.write({"a.txt": b"1"})
        with pytest.raises(ValueError, match="not prepared"):
            out.write({"a.txt": b"changed", "z.txt": b"not an output"})
        assert (root / "a.txt").read_bytes() == b"1"
    assert sorted(p.name for p in root.iterdir()) == [MARKER, "a.txt"]
