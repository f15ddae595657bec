"""B5's grasp contact for a hand holding an object, in PyBullet: the holding hand touching the
object its held object rests on is part of the grasp (sidefold1's finger pinching the flap
laid flat, in the parcel's top); the holding hand touching anything else is a collision.
Real runs of examples/stenmark/sidefold1.rdsl (a few seconds of simulation each)."""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.registry import RunOptions
from rdsl.running import run_file
from tests.robot_models import model

SIDEFOLD1 = Path(__file__).resolve().parents[3] / "examples" / "stenmark" / "sidefold1.rdsl"
BLOCK = "Object block = box([0.40, -0.105, 0.09, 0, 0, 0], 0.04, 0.03, 0.02)   // beside it\n"


def test_a_finger_pinching_a_flap_laid_flat_is_part_of_the_grasp() -> None:
    """Fails without the rule: the finger under the card is 1 cm in the parcel's top as the
    flap comes down flat (a collision with the parcel at line 40)."""
    outcome = run_file(SIDEFOLD1, model("yumi"), "pybullet", RunOptions())
    assert not outcome.failed, [d.message for d in outcome.diagnostics]
    assert outcome.trace is not None
    kinds = [(e.kind, e.object) for e in outcome.trace.events
             if e.kind in ("grasp", "release", "collision")]
    assert kinds == [("grasp", "corner"), ("release", "corner")]


def test_a_holding_hand_touching_what_its_object_does_not_touch_collides(
        tmp_path: Path) -> None:
    """The same program with a block on the parcel beside the flap (the flap never touches
    it): the holding hand's finger coming down onto it is still a collision."""
    text = SIDEFOLD1.read_text()
    assert "Object corner = " in text
    path = tmp_path / "sidefold1_block.rdsl"
    path.write_text(text.replace("Object corner = ", BLOCK + "Object corner = ", 1))
    outcome = run_file(path, model("yumi"), "pybullet", RunOptions())
    assert outcome.failed
    error = outcome.diagnostics[-1]
    assert error.code == "collision" and "the object block" in error.message
    assert "gripper_r_finger" in error.message
    assert outcome.trace is not None
    held = [e.kind for e in outcome.trace.events if e.object == "corner"]
    assert held == ["grasp"]  # it happened while the hand held the flap

