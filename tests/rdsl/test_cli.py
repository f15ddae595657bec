import subprocess
import sys

from rdsl import __version__
from rdsl.cli import main


def test_version_flag(capsys):
    assert main(["--version"]) == 0
    assert __version__ in capsys.readouterr().out


def test_help_lists_usage(capsys):
    assert main(["--help"]) == 0
    assert "usage: rdsl" in capsys.readouterr().out


def test_no_command_is_a_usage_error(capsys):
    assert main([]) == 2


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "rdsl", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.startswith("rdsl ")


def test_public_api_check_returns_diagnostics():
    import rdsl

    assert rdsl.check("left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)\n") == []
    (problem,) = rdsl.check("left_arm.moveTo(targt)\n")
    assert (problem.code, problem.span.line, problem.span.col) == ("unknown-variable", 1, 17)


def test_the_command_flushes_its_output_before_the_fast_exit(tmp_path):
    """`rdsl check` ends with `os._exit` (no interpreter teardown): what it printed, to a
    pipe (block-buffered), must all be there, and the exit code must be main's."""
    import json

    program = tmp_path / "bad.rdsl"
    program.write_text("left_arm.moveTo(<0, -130, 135, 30, 0, 40>)\n" * 300)
    text = subprocess.run([sys.executable, "-m", "rdsl", "check", str(program)],
                          capture_output=True, text=True)
    assert text.returncode == 1
    assert text.stderr.count("[jvector-length]") == 300
    as_json = subprocess.run([sys.executable, "-m", "rdsl", "check", "--format", "json",
                              str(program)], capture_output=True, text=True)
    assert as_json.returncode == 1
    assert [d["code"] for d in json.loads(as_json.stdout)] == ["jvector-length"] * 300
