"""The pictures of a run (GIF frames, final.png), checked on the rendered pixels: the camera
frames what moves, the floor grid, the base axes and the target frames are drawn where the
renderer put the robot, `--record-size` and `--view` (real PyBullet, TinyRenderer)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import attrs
import numpy as np
import numpy.typing as npt
import pybullet
import pytest
from PIL import Image

from rdsl.backends.errors import RunError
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.pybullet.camera import Camera, frame_camera
from rdsl.backends.pybullet.executor import execute, simulate
from rdsl.backends.pybullet.recording import (
    FLOOR,
    GRID,
    X_AXIS,
    Y_AXIS,
    Z_AXIS,
    Picture,
)
from rdsl.backends.pybullet.simulator import Simulation
from rdsl.backends.pybullet.views import VIEWS
from rdsl.backends.registry import RunOptions
from rdsl.backends.timeline import timeline_svg
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import Trace
from rdsl.ir import program as ir
from rdsl.ir.poses import rpy_to_matrix
from rdsl.ir.transformation import mirror_y
from rdsl.robots.model import RobotModel
from tests.backends.programs import Builder, cv, jv

SVG = "{http://www.w3.org/2000/svg}"
ABOVE = (0.40, 0.20, 0.22, 180.0, 0.0, 90.0)
PICK = (0.40, 0.20, 0.10, 180.0, 0.0, 90.0)


class Run:
    """A simulated run's pictures: every frame, the final picture, the camera, the trace."""

    def __init__(self, program: ir.Program, model: RobotModel, view: str = "iso",
                 size: tuple[int, int] = (320, 240), frames: bool = False) -> None:
        options = RunOptions(view=view, record_size=size)
        planner = model_planner_for(model)
        plan = run_trace(program, planner, None, start_joints=planner.start).trace
        self.frames: list[Picture] = []
        finals: list[Picture] = []
        done = simulate(program, model, plan, planner, options,
                        frame_sink=self.frames.append if frames else None,
                        final_frame=finals.append)
        assert done.camera is not None and len(finals) == 1
        self.final, self.camera, self.trace = finals[0], done.camera, done.result.trace


def mirrored_program(model: RobotModel) -> ir.Program:
    b = Builder(model)
    return b.program(b.state("left_gripper", "open", 2), b.state("right_gripper", "open", 3),
                     b.move("left_arm", cv(*ABOVE), 4),
                     b.transform(mirror_y(), b.move("right_arm", cv(*ABOVE), 6), line=5))


def robot_box(mask: npt.NDArray[np.bool_]) -> tuple[int, int, int, int]:
    """(first column, last column, first row, last row) of the robot's pixels."""
    cols, rows = np.flatnonzero(mask.any(axis=0)), np.flatnonzero(mask.any(axis=1))
    assert len(cols) and len(rows), "no robot in the picture"
    return int(cols[0]), int(cols[-1]), int(rows[0]), int(rows[-1])


def touches_border(mask: npt.NDArray[np.bool_]) -> bool:
    return bool(mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any())


def hue_near(image: npt.NDArray[np.uint8], x: float, y: float, colour: tuple[int, int, int],
             radius: int = 3) -> bool:
    """Whether a pixel within `radius` of (x, y) has the hue of `colour` (its strongest
    channel clearly above the others), as the axes are drawn: fully, or faint where the
    robot hides them."""
    strongest = int(np.argmax(colour))
    others = [c for c in range(3) if c != strongest]
    h, w, _ = image.shape
    i, j = int(x), int(y)
    patch = image[max(j - radius, 0):min(j + radius + 1, h),
                  max(i - radius, 0):min(i + radius + 1, w)].astype(int)
    margin = patch[..., strongest] - patch[..., others].max(axis=-1)
    return bool((margin > 12).any())


# --- the camera -------------------------------------------------------------------------


def test_the_camera_matrices_are_the_ones_pybullet_computes() -> None:
    camera = Camera((1.2, 0.7, 0.9), (0.1, -0.05, 0.3), (0.0, 0.0, 1.0), 640, 480, 45.0,
                    0.05, 12.0)
    view = pybullet.computeViewMatrix(camera.eye, camera.target, camera.up)
    projection = pybullet.computeProjectionMatrixFOV(45.0, 640 / 480, 0.05, 12.0)
    assert np.allclose(camera.view_matrix(), view, atol=1e-6)
    assert np.allclose(camera.projection().T.reshape(16), projection, atol=1e-6)


def test_tiny_renderer_pixels_agree_with_the_cameras_projection() -> None:
    """A box edge placed a quarter pixel before and after a pixel centre: the renderer
    covers exactly the pixels whose centres `Camera.project` puts inside the box."""
    client = pybullet.connect(pybullet.DIRECT)
    try:
        shape = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=[1, 1, 0.01],
                                           physicsClientId=client)
        body = pybullet.createMultiBody(0, -1, shape, physicsClientId=client)
        camera = Camera((0.0, 0.0, 2.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 200, 100, 45.0,
                        0.1, 10.0)
        x, y, _ = camera.project([[0, 0, 0.01], [0.1, 0, 0.01], [0, 0.1, 0.01]])
        per_metre_x, per_metre_y = (x[1] - x[0]) / 0.1, (y[2] - y[0]) / 0.1
        for fraction, first_col, first_row in ((0.25, 100, 50), (0.75, 101, 51)):
            left = (100 + fraction - x[0]) / per_metre_x  # world x of the box's left edge
            top = (50 + fraction - y[0]) / per_metre_y  # world y of its edge at the top
            pybullet.resetBasePositionAndOrientation(body, [left + 1, top - 1, 0],
                                                     [0, 0, 0, 1], physicsClientId=client)
            _, _, _, _, seg = pybullet.getCameraImage(
                200, 100, camera.view_matrix(), camera.projection_matrix(),
                renderer=pybullet.ER_TINY_RENDERER, physicsClientId=client)
            covered = np.asarray(seg).reshape(100, 200) >= 0
            assert robot_box(covered)[0] == first_col, fraction
            assert robot_box(covered)[2] == first_row, fraction
    finally:
        pybullet.disconnect(client)


@pytest.mark.parametrize("view", sorted(VIEWS))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_frame_holds_every_point_centred_and_filled(view: str, seed: int) -> None:
    points = np.random.default_rng(seed).uniform([-0.3, -0.6, 0.0], [0.7, 0.6, 0.9], (200, 3))
    camera = frame_camera(points, view, 640, 480, margin=0.05)
    x, y, depth = camera.project(points)
    assert (depth > camera.near).all() and (depth < camera.far).all()
    assert x.min() >= 32 - 0.5 and x.max() <= 608 + 0.5
    assert y.min() >= 24 - 0.5 and y.max() <= 456 + 0.5
    assert (x.min() + x.max()) / 2 == pytest.approx(320, abs=1.0)
    assert (y.min() + y.max()) / 2 == pytest.approx(240, abs=1.0)
    # filled: the points reach the margin on one of the two axes
    assert x.max() - x.min() >= 576 - 1.0 or y.max() - y.min() >= 432 - 1.0


def test_the_overlay_projection_matches_the_rendered_robot(yumi: RobotModel) -> None:
    """The robot's rendered pixels lie inside the projection of its links' bounding boxes
    (which contain them) and fill most of it."""
    with Simulation(yumi) as sim:
        sim.reset(yumi.start_configuration("ready"))
        corners = sim.link_points([{}], None)
        camera = frame_camera(corners, "iso", 320, 240)
        _, depth, background = sim.snapshot(camera)
        x, y, _ = camera.project(corners)
        left, right, top, bottom = robot_box(~background)
        assert x.min() - 1 <= left and right <= x.max() + 1
        assert y.min() - 1 <= top and bottom <= y.max() + 1
        assert right - left >= 0.7 * (x.max() - x.min())
        # the base link's centre: the surface in front of it is nearer than the centre
        base = sim.link_points([{}], [-1])
        centre = (base.min(axis=0) + base.max(axis=0)) / 2
        (cx,), (cy,), (cd,) = camera.project([centre])
        assert not background[int(cy), int(cx)]
        assert camera.linear_depth(depth)[int(cy), int(cx)] < cd


# --- what the pictures show -------------------------------------------------------------


@pytest.fixture(scope="module")
def two_arms_iso(yumi: RobotModel) -> Run:
    b = Builder(yumi)
    program = b.program(b.state("left_gripper", "open", 2), b.move("left_arm", cv(*ABOVE), 3),
                        b.move("left_arm", cv(*PICK), 4),
                        b.transform(mirror_y(), b.move("right_arm", cv(*ABOVE), 6), line=5))
    return Run(program, yumi, "iso", (640, 480), frames=True)


def test_the_floor_grid_is_drawn_where_no_robot_is(two_arms_iso: Run) -> None:
    image, robot = two_arms_iso.final.image.astype(int), two_arms_iso.final.robot
    floor = (np.abs(image - FLOOR).max(axis=-1) <= 2) & ~robot
    grid = (np.abs(image - GRID).max(axis=-1) <= 8) & ~robot
    assert floor.sum() > 0.15 * robot.size and grid.sum() > 0.01 * robot.size
    # the grid is lines: a row through the floor crosses several of them
    row = int(np.flatnonzero(floor.sum(axis=1) > 0.5 * image.shape[1])[-1])
    crossings = np.flatnonzero(np.diff(grid[row].astype(int)) == 1)
    assert len(crossings) >= 5


def test_the_base_axes_and_the_targets_are_drawn(two_arms_iso: Run) -> None:
    run = two_arms_iso
    image = run.final.image
    for direction, colour in zip(np.eye(3), (X_AXIS, Y_AXIS, Z_AXIS), strict=True):
        points = [direction * s * 0.1 for s in (0.4, 0.6, 0.8, 1.0)]  # at least 0.1 m long
        x, y, _ = run.camera.project(points)
        assert all(hue_near(image, px, py, colour) for px, py in zip(x, y, strict=True)), \
            colour
    targets = {m.target_pose for m in run.trace.motions if m.target_pose is not None}
    assert len(targets) == 3
    for pose in targets:
        assert pose is not None
        tip = np.asarray(pose[:3]) + rpy_to_matrix(*pose[3:])[:, 0] * 0.02  # along its x
        x, y, _ = run.camera.project([tip])
        assert hue_near(image, x[0], y[0], X_AXIS), pose


def test_the_robot_stays_inside_every_frame(two_arms_iso: Run) -> None:
    """Every frame of the run: no robot pixel on the border, the near arm included."""
    assert len(two_arms_iso.frames) >= 10
    for k, frame in enumerate(two_arms_iso.frames):
        assert not touches_border(frame.robot), k
        assert frame.image.shape == (480, 640, 3)


def test_a_stretching_near_arm_stays_in_the_picture(yumi: RobotModel) -> None:
    """The left arm is the near one in the iso view (the camera is on its side); it reaches
    out far to its side and back: every frame holds it."""
    b = Builder(yumi)
    program = b.program(b.move("left_arm", cv(0.2, 0.5, 0.2, 180, 0, 90), 2),
                        b.move("left_arm", cv(0.45, 0.1, 0.2, 180, 0, 90), 3))
    run = Run(program, yumi, "iso", (160, 120), frames=True)
    assert all(not touches_border(frame.robot) for frame in run.frames)
    left, right, top, bottom = robot_box(np.logical_or.reduce([f.robot for f in run.frames]))
    assert max(right - left + 1, bottom - top + 1) >= 0.6 * 160  # and it is not tiny


def test_the_panda_fills_the_frame(panda: RobotModel) -> None:
    b = Builder(panda)
    program = b.program(b.state("panda_hand", "open", 1),
                        b.move("panda_arm", cv(0.5, -0.2, 0.25, 180, 0, 45), 2),
                        b.move("panda_arm", cv(0.45, 0.25, 0.2, 180, 0, 45), 3))
    run = Run(program, panda, "iso", (320, 240), frames=True)
    union = np.logical_or.reduce([f.robot for f in run.frames])
    left, right, top, bottom = robot_box(union)
    assert not touches_border(union)
    assert bottom - top + 1 >= 0.7 * 240  # it stood in 62 % of the height before framing


@pytest.mark.parametrize("view", ["top", "front"])
def test_a_mirrored_program_gives_a_mirrored_picture(yumi: RobotModel, view: str) -> None:
    run = Run(mirrored_program(yumi), yumi, view, (320, 240))
    robot = run.final.robot
    flipped = np.fliplr(robot)
    assert (robot & flipped).sum() / (robot | flipped).sum() >= 0.98
    assert robot.sum() > 0.05 * robot.size


def test_a_one_armed_program_is_not_mirror_symmetric_from_the_top(yumi: RobotModel) -> None:
    """The control of the test above: symmetry is not what every picture has."""
    b = Builder(yumi)
    run = Run(b.program(b.move("left_arm", cv(*ABOVE), 2)), yumi, "top", (320, 240))
    robot = run.final.robot
    flipped = np.fliplr(robot)
    assert (robot & flipped).sum() / (robot | flipped).sum() < 0.9


def test_the_views_look_from_where_they_say(yumi: RobotModel) -> None:
    points = np.array([[0.4, 0.3, 0.1], [0.4, -0.3, 0.1], [-0.1, 0.0, 0.6]])
    top = frame_camera(points, "top", 320, 240)
    front = frame_camera(points, "front", 320, 240)
    assert top.eye[2] > 1.0 and top.eye[0] == pytest.approx(top.target[0])
    assert front.eye[0] > 0.5 and front.eye[1] == pytest.approx(0.0, abs=1e-6)
    # from the top, +x is up in the image and +y to the left (the robot's own left)
    (x0, x1, x2), (y0, y1, y2), _ = top.project([[0.2, 0, 0], [0.4, 0, 0], [0.2, 0.2, 0]])
    assert y1 < y0 and x2 < x0


# --- the files ----------------------------------------------------------------------------


def test_record_size_sets_the_gif_and_the_final_image(yumi: RobotModel, tmp_path: Path) -> None:
    b = Builder(yumi)
    program = b.program(b.state("left_gripper", "open", 2))
    gif, png = tmp_path / "run.gif", tmp_path / "final.png"
    execute(program, yumi, RunOptions(record=gif, record_size=(200, 150), view="top"),
            final_image=png)
    with Image.open(gif) as image:
        assert image.size == (200, 150) and int(getattr(image, "n_frames", 1)) >= 5
    with Image.open(png) as image:
        assert image.size == (200, 150)
        pixels = np.asarray(image.convert("RGB")).astype(int)
    assert (np.abs(pixels - GRID).max(axis=-1) <= 8).sum() > 100  # the grid is in it


def test_a_picture_of_a_run_without_motions_shows_the_whole_robot(yumi: RobotModel) -> None:
    run = Run(Builder(yumi).program(), yumi, "iso", (160, 120))
    left, right, top, bottom = robot_box(run.final.robot)
    assert not touches_border(run.final.robot)
    assert bottom - top + 1 >= 0.6 * 120
    assert isinstance(run.trace, Trace) and run.trace.motions == ()


# --- what the timeline of a simulated run needs -----------------------------------------


def test_a_collision_that_stops_the_run_names_the_stopped_motion(yumi: RobotModel) -> None:
    b = Builder(yumi)
    crossing = b.program(b.move("left_arm", jv(-80, -130, 135, 30, 0, 40, 0), 3),
                         b.move("right_arm", jv(80, -130, -135, 30, 0, 40, 0), 4))
    with pytest.raises(RunError) as caught:
        execute(crossing, yumi, RunOptions(on_collision="stop"))
    trace, diagnostic = caught.value.trace, caught.value.diagnostic
    assert trace is not None and trace.failure is not None
    failure = trace.failure
    assert (failure.line, failure.code) == (diagnostic.span.line, "collision")
    assert failure.time == pytest.approx(trace.makespan)
    (stopped,) = [m for m in trace.motions if m.line == failure.line]
    assert stopped.component == failure.component and stopped.end == failure.time
    root = ET.fromstring(timeline_svg(trace))
    (red,) = root.findall(f".//{SVG}g[@class='motion failed']")
    assert red.get("data-id") == str(stopped.id)


def test_an_unreachable_pose_fails_when_the_simulated_motions_before_it_ended(
        yumi: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.move("left_arm", cv(*ABOVE), 2),
                        b.sync("left_arm", "right_arm", line=3),
                        b.move("left_arm", cv(0.2, 0.9, 0.1, 180, 0, 90), 4))
    with pytest.raises(RunError) as caught:
        execute(program, yumi, RunOptions())
    trace = caught.value.trace
    assert trace is not None and trace.time_model == "physics" and trace.failure is not None
    (before,) = trace.motions
    assert trace.failure.after == (before.id,)
    assert trace.failure.time == before.end != before.planned_end  # measured, not planned


def test_the_physics_trace_keeps_the_call_chains(yumi: RobotModel) -> None:
    b = Builder(yumi)
    function = ir.Function("Arm.reach/left_arm", "reach", "left_arm", (), "void",
                           (b.move("left_arm", cv(*ABOVE), 2),), ir.Loc(1, 1))
    program = attrs.evolve(b.program(ir.Call(function.id, (), ir.Loc(5, 1))),
                           functions={function.id: function})
    trace = execute(program, yumi, RunOptions()).trace
    assert [(m.line, m.calls) for m in trace.motions] == [(2, (5,))]
