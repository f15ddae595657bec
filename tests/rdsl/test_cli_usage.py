"""The command line as a user meets it: refusals before the run, quiet pipes, Ctrl-C.

Each option that would do nothing, and each output path that cannot be written, is a usage
error (exit 2) that names the option or path and does not blame the program's first line.
"""

from __future__ import annotations

import _thread
import json
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from rdsl.backends.summary import event_lines, render_summary
from rdsl.backends.trace_format import Trace, TraceEvent, loads
from rdsl.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ONE_MOTION = "left_arm.home()\n"
FOREVER = "repeat\n    left_arm.ready()\n    left_arm.home()\n"


def program(tmp_path: Path, text: str = ONE_MOTION) -> str:
    path = tmp_path / "p.rdsl"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("flag", ["--trace", "--timeline", "--record"])
def test_unwritable_output_path_is_a_usage_error_before_the_run(tmp_path, capsys, flag):
    target = tmp_path / "missing" / "out.file"
    assert main(["run", program(tmp_path), flag, str(target)]) == 2
    err = capsys.readouterr().err
    assert f"{flag} {target}: the folder {target.parent} does not exist" in err
    assert "p.rdsl:1" not in err and "Traceback" not in err


def test_output_directory_that_is_a_file_is_a_usage_error(tmp_path, capsys):
    a_file = tmp_path / "taken"
    a_file.write_text("mine\n")
    assert main(["build", program(tmp_path), "--backend", "cpp", "-o", str(a_file)]) == 2
    assert f"-o {a_file}: exists and is not a directory" in capsys.readouterr().err
    assert a_file.read_text() == "mine\n"


@pytest.mark.parametrize(("args", "message"), [
    (["run", "--backend", "trace", "--record", "r.gif"], "--record has no effect"),
    (["run", "--backend", "trace", "--gui"], "--gui has no effect"),
    (["run", "--backend", "trace", "--on-collision", "stop"], "--on-collision has no effect"),
    (["run", "--time-model", "unit"], "--time-model has no effect with run --backend pybullet"),
    (["build", "--backend", "cpp", "-o", "{out}", "--record", "r.gif"], "--record has no"),
    (["build", "--backend", "cpp", "-o", "{out}", "--gui"], "--gui has no effect"),
    (["build", "--backend", "cpp", "-o", "{out}", "--max-time", "3"], "--max-time has no"),
    (["build", "--backend", "pybullet", "-o", "{out}", "--executor", "trace"],
     "--executor has no effect"),
    (["run", "--robot", "panda", "--urdf", "a.urdf", "--srdf", "a.srdf"],
     "--robot and --urdf/--srdf both choose the robot"),
    (["check", "--robot", "yumi", "--urdf", "a.urdf", "--srdf", "a.srdf"],
     "--robot and --urdf/--srdf both choose the robot"),
    (["run", "--backend", "trace", "--max-time", "0"], "--max-time must be a number of seconds"),
    (["run", "--backend", "trace", "--max-time", "-1"], "--max-time must be"),
    (["run", "--backend", "trace", "--max-time", "nan"], "--max-time must be"),
])
def test_options_that_would_do_nothing_are_usage_errors(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    argv = [args[0], program(tmp_path), *(a.replace("{out}", str(out)) for a in args[1:])]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_closed_stdout_ends_quietly(tmp_path):
    many = "\n".join(f"left_arm.moveTo(nowhere{i})" for i in range(3000)) + "\n"
    path = program(tmp_path, many)
    reader = subprocess.Popen([sys.executable, "-m", "rdsl", "check", "--format", "json", path],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert reader.stdout is not None and reader.stderr is not None
    reader.stdout.close()  # as `| head -1` does once it has its line
    err = reader.stderr.read().decode()
    assert reader.wait(timeout=120) == 0, err
    assert "Traceback" not in err and "BrokenPipe" not in err


def test_pybullet_banner_does_not_reach_the_terminal(tmp_path):
    ran = subprocess.run([sys.executable, "-m", "rdsl", "run", program(tmp_path),
                          "--max-time", "0.2"], capture_output=True, text=True, timeout=300)
    assert ran.returncode == 0, ran.stderr
    assert "pybullet build time" not in ran.stderr + ran.stdout
    assert "1 motions" in ran.stdout


def test_empty_program_runs_and_says_so(tmp_path, capsys):
    assert main(["run", program(tmp_path, "// nothing yet\n"), "--backend", "trace"]) == 0
    assert "0 motions, 0 syncs, 0 events" in capsys.readouterr().out


class CtrlC:
    """Ctrl-C pressed on `main` while a run is under way, robust under load.

    One `_thread.interrupt_main` on a timer is flaky: it can come before the run started
    (in the check, where there is no trace to keep), be lost (raised in a `__del__` or a
    callback, where Python prints and drops it), or land after the run or `main` returned
    (while the outputs are written, or in the test itself). So a SIGINT handler raises
    KeyboardInterrupt only while it is armed: a thread arms it and presses once the run has
    made `after` calls of the hooked progress function (so there is something to keep), and
    again every `every` s while the run has not raised one; if the run has not ended
    `patience` s after one was raised, that one was lost and the thread presses again.
    Arming (in the thread) and raising (in the handler) hold one lock, so a press cannot be
    armed just after the handler raised, which would raise a second KeyboardInterrupt while
    the run is saving its trace. When the hooked run function returns or raises, no press
    counts any more; the handler is restored after the thread has stopped, so no press
    reaches the test.
    """

    def __init__(self, monkeypatch: pytest.MonkeyPatch, progress: tuple[object, str],
                 run: tuple[object, str], after: int, every: float = 0.2,
                 patience: float = 10.0) -> None:
        self.after, self.every, self.patience = after, every, patience
        self.calls = 0
        self.armed = False
        self.lock = threading.Lock()  # arming (thread) and disarming (handler) exclude each other
        self.raised_at: float | None = None
        self.raised = 0
        self.progressed = threading.Event()
        self.over = threading.Event()  # the run returned or raised: presses are ignored
        self.stop = threading.Event()
        monkeypatch.setattr(*progress, self._counting(getattr(*progress)))
        monkeypatch.setattr(*run, self._bounded(getattr(*run)))

    def _counting(self, function: Callable[..., object]) -> Callable[..., object]:
        def counted(*args: object, **kwargs: object) -> object:
            self.calls += 1
            if self.calls >= self.after:
                self.progressed.set()
            return function(*args, **kwargs)
        return counted

    def _bounded(self, function: Callable[..., object]) -> Callable[..., object]:
        def bounded(*args: object, **kwargs: object) -> object:
            try:
                return function(*args, **kwargs)
            finally:
                self.over.set()
        return bounded

    def _handler(self, signum: int, frame: object) -> None:
        """Runs in the main thread, between two bytecodes of whatever it is doing."""
        with self.lock:
            if not self.armed or self.over.is_set():
                return  # too early, already raised, or the run is over: the press is ignored
            self.armed = False
            self.raised += 1
            self.raised_at = time.monotonic()
        raise KeyboardInterrupt

    def _press(self) -> None:
        while not self.progressed.wait(0.05):
            if self.stop.is_set():
                return
        while not (self.over.is_set() or self.stop.is_set()):
            with self.lock:  # else the handler could raise between the test and the arming
                stale = self.raised_at is None or time.monotonic() - self.raised_at > self.patience
                if stale and not self.over.is_set():
                    self.armed = True
                    _thread.interrupt_main()
            self.over.wait(self.every)

    def main(self, argv: list[str]) -> int:
        """`rdsl.cli.main(argv)`, pressed as described above."""
        previous = signal.signal(signal.SIGINT, self._handler)
        presser = threading.Thread(target=self._press, daemon=True)
        presser.start()
        try:
            return main(argv)
        finally:
            self.stop.set()
            presser.join()
            signal.signal(signal.SIGINT, previous)


def test_ctrl_c_keeps_the_trace_and_timeline_so_far(tmp_path, capsys, monkeypatch):
    from rdsl.backends.trace import backend, recorder

    trace, timeline = tmp_path / "t.json", tmp_path / "t.svg"
    # A finite --max-time (some 10 s of work unloaded) ends the run if every press were lost.
    argv = ["run", program(tmp_path, FOREVER), "--backend", "trace", "--time-model", "unit",
            "--max-time", "200000", "--trace", str(trace), "--timeline", str(timeline)]
    ctrl_c = CtrlC(monkeypatch, progress=(recorder.Recorder, "motion"),
                   run=(backend, "run_trace"), after=20)
    code = ctrl_c.main(argv)
    err = capsys.readouterr().err
    assert code == 130, err
    assert ctrl_c.raised >= 1
    assert "rdsl: interrupted; what ran before it is in" in err and str(trace) in err
    ran = loads(trace.read_text())
    assert 10 < len(ran.motions) < 200000 and ran.time_model == "unit"
    assert ran.makespan < 200000  # stopped by Ctrl-C, not by the time limit
    assert timeline.read_text().startswith("<svg")


def test_ctrl_c_in_simulation_keeps_the_recording_so_far(tmp_path, capsys, monkeypatch):
    from rdsl.backends.pybullet import executor

    trace, gif = tmp_path / "t.json", tmp_path / "r.gif"
    # Small frames: the recording so far is held in memory until it is written.
    argv = ["run", program(tmp_path, FOREVER), "--max-time", "1200", "--trace", str(trace),
            "--record", str(gif), "--record-size", "80x60"]
    # Pressed once the simulation has finished two motions (planning comes first; Ctrl-C
    # there keeps no simulation), so the simulated trace and the frames so far are written.
    ctrl_c = CtrlC(monkeypatch, progress=(executor._Execution, "measured"),
                   run=(executor, "simulate"), after=2)
    code = ctrl_c.main(argv)
    assert code == 130, capsys.readouterr().err
    ran = json.loads(trace.read_text())
    assert ran["time_model"] == "physics" and ran["motions"]
    assert ran["makespan"] < 1200
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")


def test_summary_lists_the_events_it_counts_with_repeats_merged():
    collision = TraceEvent(1.0, "collision", 3, ("a", "b"))
    events = (collision, collision, TraceEvent(1.25, "collision", 4, ("a", "c")),
              TraceEvent(2.0, "time-limit", 9))
    trace = Trace("yumi", "physics", 2.0, events=events)
    lines = event_lines(trace)
    assert lines == ["collision a - b at 1.000 s (line 3) (x2)",
                     "collision a - c at 1.250 s (line 4)",
                     "time-limit at 2.000 s (line 9)"]
    text = render_summary(trace, width=200)
    assert "4 events; collision a - b at 1.000 s (line 3) (x2);" in text


def test_summary_counts_the_events_it_leaves_out():
    events = tuple(TraceEvent(float(i), "collision", i, ("a", "b")) for i in range(15))
    lines = event_lines(Trace("yumi", "physics", 15.0, events=events))
    assert len(lines) == 11 and lines[-1] == "5 more events"
