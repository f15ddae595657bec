"""`--view` and `--record-size` on the command line: checked before the run, refused where
they would do nothing, and obeyed by the GIF and final.png."""

from __future__ import annotations

from pathlib import Path

import pytest
from PIL import Image

from rdsl.cli import main
from rdsl.usage import parse_size

ONE_MOTION = "left_gripper.open()\n"


def program(tmp_path: Path) -> str:
    path = tmp_path / "p.rdsl"
    path.write_text(ONE_MOTION)
    return str(path)


@pytest.mark.parametrize("text", ["640", "640x", "x480", "0x480", "640x15", "5000x480",
                                  "640×480", "-640x480", "64.5x48", "axb", ""])
def test_a_bad_record_size_is_a_usage_error(tmp_path, capsys, text):
    gif = tmp_path / "r.gif"
    assert main(["run", program(tmp_path), "--record", str(gif), f"--record-size={text}"]) == 2
    err = capsys.readouterr().err
    assert "--record-size must be WIDTHxHEIGHT in pixels, each from 16 to 4096" in err
    assert repr(text) in err and "Traceback" not in err and "p.rdsl:1" not in err
    assert not gif.exists()  # refused before the run


def test_sizes_are_width_by_height_in_pixels() -> None:
    assert parse_size("640x480") == (640, 480)
    assert parse_size(" 200X150 ") == (200, 150)
    assert parse_size("16x4096") == (16, 4096)
    assert parse_size("15x100") is None and parse_size("100x4097") is None


@pytest.mark.parametrize(("args", "message"), [
    (["run", "--view", "top"], "--view has no effect without --record"),
    (["run", "--record-size", "320x240"], "--record-size has no effect without --record"),
    (["run", "--backend", "trace", "--view", "top"],
     "--view has no effect with run --backend trace: only the PyBullet back end draws"),
    (["run", "--backend", "trace", "--record-size", "320x240"],
     "--record-size has no effect with run --backend trace"),
    (["build", "--backend", "cpp", "-o", "{out}", "--view", "front"],
     "--view has no effect with build --backend cpp"),
    (["build", "--backend", "cpp", "-o", "{out}", "--record-size", "320x240"],
     "--record-size has no effect with build --backend cpp"),
])
def test_picture_options_that_would_do_nothing_are_usage_errors(tmp_path, capsys, args,
                                                                message):
    out = tmp_path / "out"
    argv = [args[0], program(tmp_path), *(a.replace("{out}", str(out)) for a in args[1:])]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_an_unknown_view_is_refused_by_the_parser(tmp_path, capsys):
    assert main(["run", program(tmp_path), "--record", str(tmp_path / "r.gif"),
                 "--view", "side"]) == 2
    assert "invalid choice: 'side'" in capsys.readouterr().err


def test_run_records_at_the_size_and_view_asked_for(tmp_path, capsys):
    gif = tmp_path / "r.gif"
    assert main(["run", program(tmp_path), "--record", str(gif), "--record-size", "160x120",
                 "--view", "top"]) == 0
    with Image.open(gif) as image:
        assert image.size == (160, 120) and int(getattr(image, "n_frames", 1)) >= 3


def test_build_pybullet_takes_view_and_size_for_final_png_without_record(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["build", program(tmp_path), "--backend", "pybullet", "-o", str(out),
                 "--view", "front", "--record-size", "200x100"]) == 0
    with Image.open(out / "final.png") as image:
        assert image.size == (200, 100)
    assert not list(out.glob("*.gif"))
