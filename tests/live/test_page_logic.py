"""The page's behaviour behind its widgets, on a real viser server in this process: what a
gizmo drag, the timeline, "Jog from here", "Record path" and a save do to the session."""

from __future__ import annotations

import contextlib
import io
from collections.abc import Iterator

import numpy as np
import pytest
import viser

from rdsl.ir.poses import cvector_to_matrix
from rdsl.live.page import LivePage
from rdsl.live.session import LiveSession
from tests.live.conftest import PROGRAM


@pytest.fixture(scope="module")
def page(tmp_path_factory, yumi) -> Iterator[LivePage]:
    file = tmp_path_factory.mktemp("page") / "cell.rdsl"
    file.write_text(PROGRAM)
    session = LiveSession(file, yumi)
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    built = LivePage(server, session)
    built.reloaded(session.reload(), session.playback)
    yield built
    built.stop()
    with contextlib.redirect_stdout(io.StringIO()):
        server.stop()


def test_dragging_a_gizmo_jogs_the_arm_and_records_the_path(page: LivePage):
    robot = page.robot
    page.clear_path_text()
    page.recording.value = True
    start = robot.tcp_matrix("left_arm")
    assert start is not None
    for dz in (0.03, 0.06):
        target = start.copy()
        target[2, 3] += dz
        assert page.drag_tcp("left_arm", target, final=True) is None
        now = robot.tcp_matrix("left_arm")
        assert now is not None and np.linalg.norm(now[:3, 3] - target[:3, 3]) < 1e-3
        assert np.allclose(page.gizmos["left_arm"].position, now[:3, 3], atol=1e-6)
    assert page.path_text.value.startswith("left_arm.moveVia([")
    assert page.path_text.value.count("[") == 2
    assert page.cvector_text.value == robot.pose("left_arm").text
    page.recording.value = False


def test_an_unreachable_drag_says_so_and_moves_nothing(page: LivePage):
    before = page.robot.configuration()
    far = cvector_to_matrix([2.5, 0.0, 0.3, 180, 0, 0])
    problem = page.drag_tcp("right_arm", far, final=True)
    assert problem is not None and "cannot reach" in problem
    assert page.robot.configuration() == before


def test_the_timeline_shows_the_trace_and_jog_from_here_takes_its_configuration(
        page: LivePage):
    playback = page.session.playback
    assert playback is not None and playback.makespan > 0
    middle = playback.makespan / 2
    page.show_time(middle)
    assert page.showing_trace
    assert not page.gizmos["left_arm"].visible
    page.jog_from_here()
    assert not page.showing_trace and page.gizmos["left_arm"].visible
    jogged = page.robot.configuration()
    for joint, value in playback.joints_at(middle).items():
        assert jogged[joint] == pytest.approx(value, abs=1e-9)


def test_a_save_updates_the_status_and_diagnostics(page: LivePage):
    session = page.session
    version = session.snapshot.version
    session.path.write_text(PROGRAM + "left_arm.moveTo(<1, 2>)\n")
    session.reload()
    assert f"(version {version + 1})" in page.status.content
    assert "1 error" in page.status.content and "not run" in page.status.content
    assert "jvector-length" in page.diagnostics.content
    assert "5:17 **error**: left\\_arm has 7 joints" in page.diagnostics.content
    session.path.write_text(PROGRAM)
    session.reload()
    assert "ok; ran on trace" in page.status.content
    assert page.diagnostics.content == "(none)"
