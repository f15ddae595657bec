"""The robot chosen by the client's settings; bad settings give diagnostics, not a crash."""

from __future__ import annotations

import asyncio

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import LanguageClient

from rdsl.robots.library import robot_files
from tests.rdsl.lsp.conftest import SERVER, change_text, open_text, params

PANDA_TEXT = "panda_hand.open()\n"


@pytest_lsp.fixture(config=SERVER)
async def fresh(lsp_client: LanguageClient):
    yield
    await lsp_client.shutdown_session()


@pytest.mark.asyncio
async def test_initialization_options_choose_the_robot(fresh: LanguageClient) -> None:
    await fresh.initialize_session(params({"rdsl": {"robot": "panda"}}))
    assert list(await open_text(fresh, "file:///tmp/s1.rdsl", PANDA_TEXT)) == []


@pytest.mark.asyncio
async def test_changed_configuration_rechecks_open_documents(fresh: LanguageClient) -> None:
    await fresh.initialize_session(params())
    found = await open_text(fresh, "file:///tmp/s2.rdsl", PANDA_TEXT)
    assert [d.code for d in found] == ["unknown-component"]  # the YuMi by default
    fresh.diagnostics.clear()
    urdf, srdf = robot_files("panda")
    fresh.workspace_did_change_configuration(types.DidChangeConfigurationParams(
        settings={"rdsl": {"urdf": str(urdf), "srdf": str(srdf)}}))
    found = await change_text(fresh, "file:///tmp/s2.rdsl", PANDA_TEXT)
    assert list(found) == []


@pytest.mark.asyncio
async def test_bad_settings_are_diagnostics_and_the_server_goes_on(
        fresh: LanguageClient) -> None:
    await fresh.initialize_session(params({"rdsl": {"robot": "r2d2", "urdf": 42}}))
    found = await open_text(fresh, "file:///tmp/s3.rdsl", PANDA_TEXT)
    assert [d.code for d in found] == ["robot-unknown"]
    fresh.workspace_did_change_configuration(types.DidChangeConfigurationParams(
        settings={"rdsl": {"urdf": "/nonexistent/robot.urdf"}}))
    found = await change_text(fresh, "file:///tmp/s3.rdsl", PANDA_TEXT)
    assert [d.code for d in found] == ["usage"]
    assert "rdsl.srdf" in found[0].message
    fresh.workspace_did_change_configuration(types.DidChangeConfigurationParams(
        settings={"rdsl": {"urdf": "/nonexistent/robot.urdf", "srdf": "/nonexistent/r.srdf"}}))
    found = await change_text(fresh, "file:///tmp/s3.rdsl", PANDA_TEXT)
    assert found and all(d.code == "unreadable-file" or d.code.startswith("robot")
                         for d in found), [d.code for d in found]
    fresh.workspace_did_change_configuration(types.DidChangeConfigurationParams(
        settings={"rdsl": {"robot": "panda"}}))
    assert list(await change_text(fresh, "file:///tmp/s3.rdsl", PANDA_TEXT)) == []




@pytest.mark.asyncio
async def test_settings_pulled_with_workspace_configuration(fresh: LanguageClient) -> None:
    fresh.set_configuration({"robot": "panda"}, section="rdsl")
    await fresh.initialize_session(params())
    uri = "file:///tmp/s4.rdsl"
    found = await open_text(fresh, uri, PANDA_TEXT)
    for _ in range(200):  # the answer may come after the first check, which then repeats
        if not found:
            break
        await asyncio.sleep(0.05)
        found = fresh.diagnostics.get(uri, found)
    assert list(found) == []
