"""The command line contract (docs/design.md): output formats, exit codes, files written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rdsl.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
GOOD = "left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)\n"
BAD = "CVector p = [1, 2, 3]\nleft_arm.moveTo(q)\n"


def write(tmp_path: Path, text: str | bytes, name: str = "p.rdsl") -> Path:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def test_check_clean_program_exits_0_quietly(tmp_path, capsys):
    assert main(["check", str(write(tmp_path, GOOD))]) == 0
    out = capsys.readouterr()
    assert out.err == "" and out.out == ""


def test_check_reports_all_errors_sorted_with_caret(tmp_path, capsys):
    path = write(tmp_path, BAD)
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    lines = err.splitlines()
    heads = [line for line in lines if line.startswith(str(path))]
    assert len(heads) == 2
    assert heads[0].startswith(f"{path}:1:") and heads[1].startswith(f"{path}:2:17: error:")
    assert heads[1].endswith("[unknown-variable]")
    caret_line = lines[lines.index(heads[1]) + 2]
    assert caret_line.index("^") == lines[lines.index(heads[1]) + 1].index("q")


def test_check_json_format(tmp_path, capsys):
    assert main(["check", str(write(tmp_path, BAD)), "--format", "json"]) == 1
    found = json.loads(capsys.readouterr().out)
    assert [d["line"] for d in found] == [1, 2]
    assert set(found[0]) == {"file", "line", "col", "end_line", "end_col", "severity", "code",
                             "message"}
    assert found[1]["code"] == "unknown-variable" and found[1]["severity"] == "error"


def test_check_profile_prints_the_attribute_table(tmp_path, capsys):
    assert main(["check", str(write(tmp_path, GOOD)), "--profile"]) == 0
    err = capsys.readouterr().err
    assert "evaluations" in err and "cache hits" in err and "problems" in err


@pytest.mark.parametrize("content", [b"left_arm.home()\n\xff\xfe\n", b"\x00\x01\x02garbage"])
def test_garbage_bytes_give_a_diagnostic_not_a_traceback(tmp_path, capsys, content):
    code = main(["check", str(write(tmp_path, content))])
    err = capsys.readouterr().err
    assert code in (1, 2) and "Traceback" not in err and "p.rdsl:" in err


def test_missing_file_is_exit_2(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nope.rdsl")]) == 2
    assert "unreadable-file" in capsys.readouterr().err


def test_broken_robot_file_is_exit_2_with_file_and_line(tmp_path, capsys):
    urdf = write(tmp_path, "<robot name='x'>\n  <link name='a'>\n</robot>\n", "r.urdf")
    srdf = write(tmp_path, "<robot name='x'></robot>\n", "r.srdf")
    code = main(["check", str(write(tmp_path, GOOD)), "--urdf", str(urdf), "--srdf", str(srdf)])
    err = capsys.readouterr().err
    assert code == 2 and f"{urdf}:3:" in err and "Traceback" not in err
    assert "    </robot>" in err  # the offending line of the URDF is shown


def test_panda_example_with_panda_robot(capsys):
    assert main(["check", str(EXAMPLES / "panda_pick_place.rdsl"), "--robot", "panda"]) == 0


def test_run_trace_backend_writes_trace_and_timeline(tmp_path, capsys):
    trace_path, svg_path = tmp_path / "t.json", tmp_path / "t.svg"
    code = main(["run", str(EXAMPLES / "language_tour.rdsl"), "--backend", "trace",
                 "--time-model", "unit", "--trace", str(trace_path),
                 "--timeline", str(svg_path)])
    assert code == 0
    trace = json.loads(trace_path.read_text())
    assert trace["time_model"] == "unit" and trace["robot"] == "yumi"
    # 2 gripper opens, 2 x 2 reach motions, 2 closes, 3 x 2 in the repeat; under `unit`:
    # opens and first reach motions at 0-1, second reach 1-2, closes 2-3, repeat 3-6.
    assert len(trace["motions"]) == 14 and trace["makespan"] == 6.0
    assert trace_path.stat().st_mode & 0o777 == 0o644  # an ordinary file, not mkstemp's 0600
    assert svg_path.read_text().lstrip().startswith("<svg") or "<svg" in svg_path.read_text()
    assert "makespan" in capsys.readouterr().out


def test_run_time_error_exits_1_with_the_trace_so_far(tmp_path, capsys):
    program = write(tmp_path, "void go(float a)\n"
                              "    left_arm.moveTo(<a, -130, 135, 30, 0, 40, 0>)\n"
                              "go(10)\ngo(500)\n")
    trace_path = tmp_path / "t.json"
    code = main(["run", str(program), "--backend", "trace", "--time-model", "unit",
                 "--trace", str(trace_path)])
    err = capsys.readouterr().err
    assert code == 1 and f"{program}:2:5: error:" in err and "[joint-limit]" in err
    assert "500 deg" in err
    assert len(json.loads(trace_path.read_text())["motions"]) == 1


def test_unknown_start_state_is_a_usage_error(capsys):
    code = main(["run", str(EXAMPLES / "language_tour.rdsl"), "--backend", "trace",
                 "--start-state", "hom"])
    assert code == 2 and "home" in capsys.readouterr().err


def test_start_state_changes_where_the_first_motion_starts(tmp_path):
    program = write(tmp_path, "left_arm.moveTo([0.40, 0.20, 0.25, 180, 0, 90])\n")
    durations = []
    for state in ("home", "ready"):
        out = tmp_path / f"{state}.json"
        assert main(["run", str(program), "--backend", "trace", "--start-state", state,
                     "--trace", str(out)]) == 0
        (motion,) = json.loads(out.read_text())["motions"]
        durations.append(motion["end"] - motion["start"])
    # `ready` is a few centimetres from the target, `home` is folded against the body.
    assert durations[1] < durations[0]
