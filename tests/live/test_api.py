"""The HTTP API of a real `rdsl live` session, end to end (docs/live.md)."""

from __future__ import annotations

import math

import numpy as np

import rdsl
from rdsl.ir.poses import angular_distance, cvector_to_matrix
from tests.live.conftest import PROGRAM, LiveServer


def pose_gap(a: list[float], b: list[float]) -> tuple[float, float]:
    """(mm, degrees) between two CVectors."""
    ma, mb = cvector_to_matrix(a), cvector_to_matrix(b)
    return (1000.0 * float(np.linalg.norm(ma[:3, 3] - mb[:3, 3])),
            math.degrees(angular_distance(ma[:3, :3], mb[:3, :3])))


def test_index_names_the_robot_and_its_components(live: LiveServer):
    answer = live.get("")
    assert answer.status == 200
    assert answer.body["robot"] == "yumi"
    assert {"left_arm", "right_arm", "left_gripper"} <= set(answer.body["components"])
    assert answer.body["chains"] == ["left_arm", "right_arm"]


def test_jog_round_trip_by_pose_and_by_joints(live: LiveServer):
    before = live.get("/pose/left_arm").body
    assert len(before["cvector"]) == 6 and len(before["jvector"]) == 7
    target = [before["cvector"][0] + 0.03, before["cvector"][1] - 0.02,
              before["cvector"][2] + 0.04, *before["cvector"][3:5], before["cvector"][5] + 10]
    jogged = live.post("/jog", {"component": "left_arm", "pose": target})
    assert jogged.status == 200, jogged.body
    now = live.get("/pose/left_arm").body  # the path form and the query form agree
    assert live.get("/pose?component=left_arm").body == now == jogged.body
    mm, deg = pose_gap(now["cvector"], target)
    assert mm < 1.0 and deg < 0.5
    assert now["jvector"] != before["jvector"]
    # The copied text is a CVector literal of the program language, and means this pose.
    assert rdsl.check(f"CVector p = {now['text']}\n") == []
    written = [float(v) for v in now["text"].strip("[]").split(",")]
    assert max(pose_gap(written, now["cvector"])) < 0.5
    assert rdsl.check(f"left_arm.moveTo({now['joints_text']})\n") == []

    back = live.post("/jog", {"component": "left_arm", "joints": before["jvector"]})
    assert back.status == 200
    assert np.allclose(back.body["jvector"], before["jvector"], atol=1e-6)
    mm, deg = pose_gap(back.body["cvector"], before["cvector"])
    assert mm < 1.0 and deg < 0.5
    # A gripper has no TCP pose: its text is its JVector.
    gripper = live.get("/pose/left_gripper").body
    assert gripper["cvector"] is None and gripper["text"] == gripper["joints_text"]


def test_unreachable_pose_and_joints_out_of_limits_are_422_and_move_nothing(live: LiveServer):
    before = live.get("/pose/right_arm").body
    far = live.post("/jog", {"component": "right_arm", "pose": [3.0, 0, 0.5, 0, 0, 0]})
    assert far.status == 422
    assert "cannot reach" in far.body["error"]
    joints = list(before["jvector"])
    joints[1] = 400.0
    limits = live.post("/jog", {"component": "right_arm", "joints": joints})
    assert limits.status == 422
    assert "outside its limits" in limits.body["error"] and "yumi_joint_2_r" in limits.body[
        "error"]
    no_tcp = live.post("/jog", {"component": "both_arms", "pose": before["cvector"]})
    assert no_tcp.status == 422
    assert live.get("/pose/right_arm").body == before


def test_bad_requests_are_400_404_413_and_the_server_goes_on(live: LiveServer):
    bad_bodies: list[object] = [
        [1, 2], {"pose": [0] * 6}, {"component": 3, "joints": [0]},
        {"component": "left_arm"}, {"component": "left_arm", "pose": [0] * 6, "joints": [0]},
        {"component": "left_arm", "pose": [0, 0, 0]},
        {"component": "left_arm", "pose": ["0", 0, 0, 0, 0, 0]},
        {"component": "left_arm", "joints": [True] * 7},
        {"component": "left_arm", "joints": "<0, 0>"},
        {"component": "left_arm", "joints": [0, 0]},  # 7 joints: a wrong length is 422
    ]
    statuses = [live.post("/jog", body).status for body in bad_bodies]
    assert statuses == [400] * 9 + [422]
    assert live.post("/jog", raw=b"{not json").status == 400
    assert live.post("/jog", raw=b"\xff\xfe").status == 400
    assert live.post("/jog", raw=b"[" + b"0," * 40_000 + b"0]").status == 413
    unknown = live.post("/jog", {"component": "left_leg", "joints": [0]})
    assert unknown.status == 404 and "left_arm" in unknown.body["error"]
    assert live.get("/pose/left_leg").status == 404
    assert live.get("/pose").status == 400
    assert live.get("/nothing").status == 404
    assert live.post("/state").status == 405
    assert live.get("/state").status == 200


def test_foreign_host_or_origin_is_refused(live: LiveServer):
    assert live.get("/state", headers={"Host": "rebind.example.com"}).status == 403
    port = live.api.rsplit(":", 1)[1].split("/")[0]
    assert live.get("/state", headers={"Host": f"localhost:{port}"}).status == 200
    assert live.get("/state", headers={"Origin": "http://evil.example"}).status == 403
    jog = live.post("/jog", {"component": "left_arm", "joints": [0] * 7},
                    headers={"Origin": "http://evil.example"})
    assert jog.status == 403
    page_origin = live.page.rstrip("/")
    assert live.get("/state", headers={"Origin": page_origin}).status == 200


def test_a_save_is_checked_and_run_and_the_file_is_never_written(live: LiveServer):
    state = live.get("/state").body
    assert state["diagnostics"] == [] and state["trace"]["robot"] == "yumi"
    assert len(state["trace"]["motions"]) == 2
    version = state["version"]
    live.post("/jog", {"component": "left_arm", "joints": [0, -130, 135, 30, 0, 40, 0]})
    assert live.file.read_text() == PROGRAM  # jogging never writes the file

    live.file.write_text(PROGRAM + "left_arm.moveTo(nowhere)\n")
    broken = live.wait_for_version(version + 1)
    assert broken["version"] == version + 1
    (problem,) = broken["diagnostics"]
    assert (problem["line"], problem["col"], problem["severity"], problem["code"]) == (
        5, 17, "error", "unknown-variable")
    assert "nowhere" in problem["message"]
    assert broken["trace"] is None

    live.file.write_text(PROGRAM + "left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)\n")
    fixed = live.wait_for_version(version + 2)
    assert fixed["diagnostics"] == []
    assert len(fixed["trace"]["motions"]) == 3
    assert [o["name"] for o in fixed["trace"]["objects"]] == ["block", "table"]
