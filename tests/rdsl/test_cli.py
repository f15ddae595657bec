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
