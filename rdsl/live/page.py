"""The live page, built with viser: the robot, the program's objects, the TCP frames and
their jog gizmos, and a panel with the file's status and diagnostics, the timeline of the
last run, joint sliders per component, "Copy pose" and "Record path".

The robot shows one of two configurations: the jogged one (what the gizmos, the sliders and
`POST /api/jog` move, what `GET /api/pose` reads), or the last run's trace at the time of the
timeline slider. Moving the timeline shows the trace; jogging, or "Jog from here" (which
starts jogging at the trace's configuration), shows the jogged robot again.
"""

from __future__ import annotations

import html
import math
import re
import threading
import time
from typing import Any

import numpy as np
import viser
from viser.extras import ViserUrdf

from rdsl.ast_spec.source import Severity
from rdsl.ir.poses import Matrix, cvector_to_matrix, matrix_to_cvector
from rdsl.live.jogging import JogRefused
from rdsl.live.literals import move_via_text
from rdsl.live.playback import Playback
from rdsl.live.scene import camera_view, load_visual_urdf, urdf_configuration, wxyz
from rdsl.live.session import LiveSession
from rdsl.live.snapshot import Snapshot

FRAME_RATE = 30.0
"""Playback steps per second of the timeline's Play."""
MAX_DIAGNOSTICS_SHOWN = 40
MOVABLE_COLOUR = (230, 140, 50)
FIXED_COLOUR = (150, 155, 165)


def joint_slider_range(lower: float, upper: float, prismatic: bool) -> tuple[float, float]:
    """A slider's range in program units (deg or m); a continuous joint gets a turn each way."""
    if not (math.isfinite(lower) and math.isfinite(upper)):
        return (-360.0, 360.0) if not prismatic else (-1.0, 1.0)
    scale, digits = (1.0, 4) if prismatic else (180.0 / math.pi, 2)
    # rounded inward, so that every value a slider gives is within the joint's limits
    factor = 10.0 ** digits
    return (math.ceil(lower * scale * factor) / factor,
            math.floor(upper * scale * factor) / factor)


class LivePage:
    """The page of one session on a viser server; it follows the session's changes."""

    def __init__(self, server: viser.ViserServer, session: LiveSession) -> None:
        self.server = server
        self.session = session
        self.robot = session.robot
        self.urdf = load_visual_urdf(session.model)
        self._showing_trace = False
        self._time = 0.0
        self._recorded: list[tuple[float, ...]] = []
        self._ik_busy = threading.Lock()
        self._stop = threading.Event()
        self._object_nodes: list[Any] = []
        self._build_scene()
        self._build_panel()
        self.robot.on_change(lambda _: self._jog_changed())
        session.on_reload(self.reloaded)
        self._player = threading.Thread(target=self._play_loop, name="rdsl-live-play",
                                        daemon=True)
        self._player.start()

    @property
    def showing_trace(self) -> bool:
        """Whether the robot shows the trace at the timeline's time (else the jogged one)."""
        return self._showing_trace

    def stop(self) -> None:
        self._stop.set()
        self._player.join(timeout=2.0)

    # --- scene ------------------------------------------------------------------------

    def _build_scene(self) -> None:
        scene = self.server.scene
        scene.set_up_direction("+z")
        eye, centre = camera_view(self.urdf)
        self.server.initial_camera.position = eye
        self.server.initial_camera.look_at = centre
        scene.add_grid("/grid", width=2.0, height=2.0, cell_size=0.1, plane="xy",
                       position=(0.0, 0.0, 0.0))
        scene.add_frame("/robot", show_axes=False)
        self.viser_urdf = ViserUrdf(self.server, self.urdf, root_node_name="/robot")
        self.tcp_frames: dict[str, Any] = {}
        self.gizmos: dict[str, Any] = {}
        for chain in self.robot.chains:
            self.tcp_frames[chain] = scene.add_frame(f"/tcp/{chain}", axes_length=0.06,
                                                     axes_radius=0.003)
            gizmo = scene.add_transform_controls(f"/jog/{chain}", scale=0.15,
                                                 depth_test=False, opacity=0.8)
            gizmo.on_update(self._gizmo_handler(chain))
            self.gizmos[chain] = gizmo
        self._show_configuration(self.robot.configuration(), gizmos=True)

    def _show_configuration(self, joints: dict[str, float], gizmos: bool) -> None:
        self.viser_urdf.update_cfg(urdf_configuration(self.urdf, joints))
        for chain, frame in self.tcp_frames.items():
            tcp = self.robot.tcp_matrix(chain, joints)
            if tcp is None:
                continue
            frame.position, frame.wxyz = tuple(tcp[:3, 3]), wxyz(tcp)
            gizmo = self.gizmos[chain]
            gizmo.visible = gizmos
            if gizmos:
                gizmo.position, gizmo.wxyz = tuple(tcp[:3, 3]), wxyz(tcp)

    def _show_objects(self, poses: dict[str, Matrix]) -> None:
        for node in self._object_nodes:
            name = node.name.rsplit("/", 1)[-1]
            if name in poses:
                node.position, node.wxyz = tuple(poses[name][:3, 3]), wxyz(poses[name])

    def _rebuild_objects(self, snapshot: Snapshot) -> None:
        node: Any
        for old in self._object_nodes:
            old.remove()
        self._object_nodes = []
        for obj in snapshot.objects:
            pose = cvector_to_matrix(obj.pose)
            colour = FIXED_COLOUR if obj.fixed else MOVABLE_COLOUR
            position = (float(pose[0, 3]), float(pose[1, 3]), float(pose[2, 3]))
            if obj.shape == "box":
                sx, sy, sz = obj.size
                node = self.server.scene.add_box(f"/objects/{obj.name}", color=colour,
                                                 dimensions=(sx, sy, sz), position=position,
                                                 wxyz=wxyz(pose))
            else:
                radius, height = obj.size
                node = self.server.scene.add_cylinder(f"/objects/{obj.name}", radius=radius,
                                                      height=height, color=colour,
                                                      position=position, wxyz=wxyz(pose))
            self._object_nodes.append(node)

    # --- panel ------------------------------------------------------------------------

    def _build_panel(self) -> None:
        # The handles are kept as Any: mypy reads the setter of viser's generic `value`
        # property as missing (it is there, and the page sets values all the time).
        gui = self.server.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        self.status: Any = gui.add_markdown("starting ...")
        with gui.add_folder("Diagnostics"):
            self.diagnostics: Any = gui.add_markdown("(none)")
        with gui.add_folder("Output", expand_by_default=False):
            self.output: Any = gui.add_markdown("(nothing printed)")
        with gui.add_folder("Timeline"):
            self.timeline: Any = gui.add_slider("time (s)", min=0.0, max=1.0, step=0.01,
                                           initial_value=0.0)
            self.playing: Any = gui.add_checkbox("Play", initial_value=False)
            self.jog_here: Any = gui.add_button("Jog from here")
        self.timeline.on_update(self._timeline_moved)
        self.playing.on_update(self._play_toggled)
        self.jog_here.on_click(lambda _: self.jog_from_here())
        components = list(self.robot.chains) or list(self.robot.components)
        with gui.add_folder("Pose"):
            self.component: Any = gui.add_dropdown("component", options=components,
                                              initial_value=components[0])
            self.copy: Any = gui.add_button("Copy pose")
            self.cvector_text: Any = gui.add_text("CVector", "", hint="the TCP pose (m, deg)")
            self.jvector_text: Any = gui.add_text("JVector", "", hint="the joints (deg, m)")
        self.copy.on_click(lambda _: self._copy_pose())
        self.component.on_update(lambda _: self._copy_pose())
        with gui.add_folder("Record path", expand_by_default=False):
            self.recording: Any = gui.add_checkbox("Record", initial_value=False,
                                              hint="add the pose at the end of every jog")
            self.add_pose: Any = gui.add_button("Add pose")
            self.clear_path: Any = gui.add_button("Clear")
            self.path_text: Any = gui.add_text("moveVia", "", multiline=True)
        self.add_pose.on_click(lambda _: self.record(force=True))
        self.clear_path.on_click(lambda _: self.clear_path_text())
        self.sliders: dict[str, list[Any]] = {}
        with gui.add_folder("Joints"):
            for component in self.robot.components:
                joints = self.session.model.groups[component].joints
                if not joints:
                    continue
                with gui.add_folder(component, expand_by_default=not self.sliders):
                    self.sliders[component] = self._joint_sliders(component, joints)
        self._copy_pose()

    def _joint_sliders(self, component: str, joints: tuple[str, ...]) -> list[Any]:
        sliders = []
        values = self.robot.pose(component).jvector
        for name, value, prismatic in zip(joints, values, self.robot.is_prismatic(component),
                                          strict=True):
            joint = self.session.model.joints[name]
            low, high = joint_slider_range(joint.lower, joint.upper, prismatic)
            slider = self.server.gui.add_slider(
                f"{name} ({'m' if prismatic else 'deg'})", min=low, max=high,
                step=0.0005 if prismatic else 0.1, initial_value=min(max(value, low), high))
            slider.on_update(self._slider_handler(component))
            sliders.append(slider)
        return sliders

    # --- handlers (viser's threads) -----------------------------------------------------

    def _slider_handler(self, component: str) -> Any:
        def moved(event: viser.GuiEvent) -> None:
            if event.client is None:  # set by the page itself, not by the user
                return
            values = [float(s.value) for s in self.sliders[component]]
            try:
                self.robot.jog_joints(component, values)
            except JogRefused as exc:
                event.client.add_notification("Cannot jog", str(exc), auto_close_seconds=4.0)
        return moved

    def _gizmo_handler(self, chain: str) -> Any:
        def dragged(event: viser.TransformControlsEvent) -> None:
            gizmo = self.gizmos[chain]
            target = np.eye(4)
            target[:3, :3] = viser.transforms.SO3(np.asarray(gizmo.wxyz, dtype=float)).as_matrix()
            target[:3, 3] = np.asarray(gizmo.position, dtype=float)
            problem = self.drag_tcp(chain, target, final=event.phase == "end")
            if problem is not None and event.client is not None:
                event.client.add_notification("Unreachable", problem, auto_close_seconds=4.0)
        return dragged

    def drag_tcp(self, chain: str, target: Matrix, final: bool) -> str | None:
        """A gizmo of `chain` dragged to `target` (4x4): jog there by IK. While dragging, an
        update that arrives as a jog is still solving is dropped (the next one will do); the
        end of a drag always solves, snaps the gizmo to the TCP and records the pose. The
        message of an unreachable end pose, else None."""
        if not self._ik_busy.acquire(blocking=final):
            return None
        problem = None
        try:
            self.robot.jog_pose(chain, matrix_to_cvector(target))
        except JogRefused as exc:
            problem = str(exc)
        finally:
            self._ik_busy.release()
        if not final:
            return None
        self._show_configuration(self.robot.configuration(), gizmos=True)
        self.component.value = chain
        self._copy_pose()
        self.record()
        return problem

    def _timeline_moved(self, event: viser.GuiEvent) -> None:
        if event.client is not None:  # (the page moves it too, while playing)
            self.show_time(float(self.timeline.value))

    def show_time(self, seconds: float) -> None:
        """Show the last run at `seconds` (the timeline moved)."""
        self._time = seconds
        self._show_trace()

    def _play_toggled(self, event: viser.GuiEvent) -> None:
        if self.playing.value and self._time >= float(self.timeline.max) - 1e-9:
            self._time = 0.0  # Play at the end starts again

    def _play_loop(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(1.0 / FRAME_RATE):
            now = time.monotonic()
            step, last = now - last, now
            if not self.playing.value or self.session.playback is None:
                continue
            end = self.session.playback.makespan
            self._time = min(self._time + step, end)
            self.timeline.value = round(self._time, 2)
            self._show_trace()
            if self._time >= end:
                self.playing.value = False

    def _show_trace(self) -> None:
        playback = self.session.playback
        if playback is None:
            return
        self._showing_trace = True
        joints = playback.joints_at(self._time)
        self._show_configuration(joints, gizmos=False)
        self._show_objects(playback.objects_at(self._time, joints))

    def jog_from_here(self) -> None:
        """Start jogging at the configuration the timeline shows (or just show the jogged
        robot again if the timeline shows nothing)."""
        playback = self.session.playback
        self.playing.value = False
        if playback is not None and self._showing_trace:
            self.robot.set_configuration(playback.joints_at(self._time))
        else:
            self._jog_changed()

    def _jog_changed(self) -> None:
        """The jogged configuration changed: show it, with its sliders and the pose texts."""
        joints = self.robot.configuration()
        if self._showing_trace:
            self._showing_trace = False
            self._show_objects({o.name: cvector_to_matrix(o.pose)
                                for o in self.session.snapshot.objects})
        self._show_configuration(joints, gizmos=True)
        for component, sliders in self.sliders.items():
            for slider, value in zip(sliders, self.robot.pose(component).jvector, strict=True):
                slider.value = min(max(value, slider.min), slider.max)
        self._copy_pose()

    def _copy_pose(self) -> None:
        report = self.robot.pose(self.component.value)
        self.cvector_text.value = "" if report.cvector is None else report.text
        self.jvector_text.value = report.joints_text

    def record(self, force: bool = False) -> None:
        """Add the chosen component's pose to the recorded path (if Record is on, or
        `force`: "Add pose"), and show the moveVia call through the path."""
        if not (force or self.recording.value):
            return
        report = self.robot.pose(self.component.value)
        if report.cvector is None:
            return
        if self._recorded and not force and np.allclose(self._recorded[-1], report.cvector,
                                                        atol=1e-4):
            return
        self._recorded.append(report.cvector)
        text = move_via_text(report.component, self._recorded)
        self.path_text.value = text or "(1 pose: add one more for a moveVia)"

    def clear_path_text(self) -> None:
        self._recorded.clear()
        self.path_text.value = ""

    # --- reloads (the watcher's thread) -----------------------------------------------

    def reloaded(self, snapshot: Snapshot, playback: Playback | None) -> None:
        """A new evaluation of the file: its objects, timeline, status and diagnostics."""
        self._rebuild_objects(snapshot)
        end = playback.makespan if playback is not None else 0.0
        self.timeline.max = max(math.ceil(end * 100.0) / 100.0, 0.01)
        self._time = min(self._time, end)
        self.timeline.value = round(self._time, 2)
        self.status.content = status_markdown(snapshot)
        self.diagnostics.content = diagnostics_markdown(snapshot)
        self.output.content = output_markdown(snapshot)
        if self._showing_trace:
            self._show_trace()


def status_markdown(snapshot: Snapshot) -> str:
    """The panel's first lines: the file, its version, errors, the run."""
    errors = snapshot.errors
    warnings = len(snapshot.diagnostics) - errors
    verdict = "ok" if errors == 0 else f"{errors} error{'s' if errors != 1 else ''}"
    if warnings:
        verdict += f", {warnings} warning{'s' if warnings != 1 else ''}"
    ran = ("not run" if snapshot.trace is None else
           f"ran on {snapshot.backend}: {snapshot.trace.makespan:.2f} s, "
           f"{len(snapshot.trace.motions)} motions")
    return (f"**{_plain(snapshot.file)}** (version {snapshot.version})  \n{verdict}; {ran} "
            f"(in {snapshot.seconds:.2f} s)")


def diagnostics_markdown(snapshot: Snapshot) -> str:
    """The diagnostics as a list: `line:col severity: message [code]`."""
    if not snapshot.diagnostics:
        return "(none)"
    lines = []
    for d in snapshot.diagnostics[:MAX_DIAGNOSTICS_SHOWN]:
        mark = "**error**" if d.severity is Severity.ERROR else "warning"
        message = _plain(d.message)
        lines.append(f"- {d.span.line}:{d.span.col} {mark}: {message} `[{d.code}]`")
    hidden = len(snapshot.diagnostics) - MAX_DIAGNOSTICS_SHOWN
    if hidden > 0:
        lines.append(f"- ... and {hidden} more")
    return "\n".join(lines)


def output_markdown(snapshot: Snapshot) -> str:
    """What the run's `print` statements printed (B7), stamped with the program's clock."""
    if snapshot.trace is None:
        return "(not run)"
    lines = [f"- `[{e.time:.3f} s]` {_plain(e.text)}" for e in snapshot.trace.events
             if e.kind == "print" and e.text is not None]
    return "\n".join(lines[:MAX_DIAGNOSTICS_SHOWN]) if lines else "(nothing printed)"


def _plain(text: str) -> str:
    """Text shown as itself in the panel's markdown: a JVector's `<...>` is not an HTML tag,
    `*` and `_` are not emphasis, one line."""
    escaped = html.escape(text.replace("\n", " "), quote=False)
    return re.sub(r"([\\`*_\[\]|#])", r"\\\1", escaped)
