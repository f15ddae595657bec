"""A program written for another library robot gets a note naming that robot."""

from __future__ import annotations

from rdsl.api import check_source
from tests.robot_models import model


def notes(source: str, robot: str) -> list[str]:
    return [n for d in check_source(source, model(robot), "t.rdsl").diagnostics
            for n in d.notes]


def test_panda_component_checked_against_the_yumi_names_the_panda() -> None:
    found = notes("sync [panda_arm panda_hand]\n", "yumi")
    assert any("--robot panda" in n for n in found)


def test_yumi_function_receiver_checked_against_the_panda_names_the_yumi() -> None:
    found = notes("void left_arm.wave()\n    left_arm.home()\n", "panda")
    assert any("--robot yumi" in n for n in found)


def test_a_plain_typo_gets_no_robot_note() -> None:
    found = notes("sync [left_arn]\n", "yumi")
    assert not any("--robot" in n for n in found)
