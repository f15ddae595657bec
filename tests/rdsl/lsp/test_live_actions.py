"""The code actions "Insert current pose of `C`" and "Insert current joints of `C`": the
server asks a running `rdsl live` session (a real one, a subprocess, tests/live/conftest.py)
for the pose when the action is chosen, and inserts the literal the session gives. Without a
session the actions are absent (and the reason logged); a chosen action whose session has
gone shows a message. `rdsl.lsp.live` is also checked against a stdlib HTTP server that
answers what a session must not (errors, malformed JSON)."""

from __future__ import annotations

import asyncio
import json
import socket
import sys
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest
import pytest_lsp
from lsprotocol import types
from pygls.lsp.client import LanguageClient as PyglsClient
from pytest_lsp import LanguageClient

import rdsl
from rdsl.lsp import live
from tests.live.conftest import LiveServer, start_live, stop_live
from tests.rdsl.lsp.conftest import ROOT, SERVER, doc, open_text, params, pos

TEXT = """CVector p = [0.3, 0.1, 0.2, 180, 0, 90]
left_arm.moveTo(p)
right_gripper.open()
"""
URI = "file:///tmp/live_actions.rdsl"


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    server = start_live(tmp_path_factory.mktemp("lsp_live"))
    yield server
    stop_live(server)


@pytest_lsp.fixture(config=SERVER)
async def client(lsp_client: LanguageClient):
    yield
    await lsp_client.shutdown_session()


def closed_port() -> int:
    """A port nothing listens on (bound, then closed)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


async def actions_at(client: LanguageClient, line: int, start: int,
                     end: int | None = None) -> list[types.CodeAction]:
    found = await client.text_document_code_action_async(types.CodeActionParams(
        text_document=doc(URI), range=types.Range(start=pos(line, start),
                                                  end=pos(line, start if end is None else end)),
        context=types.CodeActionContext(diagnostics=[])))
    return [a for a in found or [] if isinstance(a, types.CodeAction)]


def inserted(action: types.CodeAction) -> tuple[types.Range, str]:
    assert action.edit is not None and action.edit.changes is not None
    (edit,) = action.edit.changes[URI]
    return edit.range, edit.new_text


@pytest.mark.asyncio
async def test_the_current_pose_of_the_component_on_the_line_is_inserted(
        client: LanguageClient, session: LiveServer) -> None:
    await client.initialize_session(params({"rdsl": {"liveApi": session.api}}))
    await open_text(client, URI, TEXT)
    offered = await actions_at(client, 1, 16, 17)  # `p` in left_arm.moveTo(p) selected
    titles = [a.title for a in offered]
    assert titles == ["Insert current pose of `left_arm`", "Insert current joints of `left_arm`"]
    assert all(a.edit is None for a in offered)  # asked for when chosen (resolve)
    pose = session.get("/pose/left_arm").body
    resolved = await client.code_action_resolve_async(offered[0])
    where, text = inserted(resolved)
    assert text == pose["text"] and text.startswith("[")
    assert (where.start, where.end) == (pos(1, 16), pos(1, 17))  # replaces the selection
    program = TEXT.replace("left_arm.moveTo(p)", f"left_arm.moveTo({text})")
    assert rdsl.check(program) == []  # the literal is a reachable CVector in program units
    _, joints = inserted(await client.code_action_resolve_async(offered[1]))
    assert joints == pose["joints_text"] and joints.startswith("<")
    # jogged in the session: the next insertion is the new pose
    moved = [round(v + 5.0, 2) for v in pose["jvector"]]
    assert session.post("/jog", {"component": "left_arm", "joints": moved}).status == 200
    _, after = inserted(await client.code_action_resolve_async(offered[0]))
    assert after == session.get("/pose/left_arm").body["text"] != text


@pytest.mark.asyncio
async def test_a_line_without_a_chain_offers_every_chain_and_a_gripper_only_joints(
        client: LanguageClient, session: LiveServer) -> None:
    await client.initialize_session(params({"rdsl": {"liveApi": session.api + "/"}}))
    await open_text(client, URI, TEXT)
    chains = session.get("").body["chains"]
    titles = [a.title for a in await actions_at(client, 0, 12)]
    assert titles == [t for c in chains for t in (f"Insert current pose of `{c}`",
                                                  f"Insert current joints of `{c}`")]
    titles = [a.title for a in await actions_at(client, 2, 3)]
    assert titles == ["Insert current joints of `right_gripper`"]


@pytest.mark.asyncio
async def test_without_a_session_the_actions_are_absent_and_a_chosen_one_says_why(
        client: LanguageClient) -> None:
    api = f"http://127.0.0.1:{closed_port()}/api"
    await client.initialize_session(params({"rdsl": {"liveApi": api}}))
    await open_text(client, URI, TEXT.replace("moveTo(p)", "mvoeTo(p)"))
    offered = await actions_at(client, 1, 10)
    assert [a.title for a in offered] == ["Change 'mvoeTo' to 'moveTo'"]  # the quick fix only
    for _ in range(100):
        if any("live code actions are off" in m.message for m in client.log_messages):
            break
        await asyncio.sleep(0.05)
    logged = [m.message for m in client.log_messages if "live code actions" in m.message]
    assert len(logged) == 1 and api in logged[0] and "rdsl live FILE" in logged[0]
    await actions_at(client, 1, 10)  # asked again: not logged again
    assert len([m for m in client.log_messages if "live code actions" in m.message]) == 1
    # an action chosen after its session stopped: no edit, a message
    stale = types.CodeAction(title="Insert current pose of `left_arm`", data={
        "uri": URI, "component": "left_arm", "what": "pose", "api": api,
        "range": [1, 16, 1, 17]})
    resolved = await client.code_action_resolve_async(stale)
    assert resolved.edit is None
    for _ in range(100):
        if client.messages:
            break
        await asyncio.sleep(0.05)
    assert client.messages and client.messages[-1].type == types.MessageType.Error
    assert "cannot insert the pose of left_arm" in client.messages[-1].message


@pytest.mark.asyncio
async def test_a_file_url_is_refused(client: LanguageClient) -> None:
    await client.initialize_session(params({"rdsl": {"liveApi": "file:///etc/passwd"}}))
    await open_text(client, URI, TEXT)
    assert await actions_at(client, 1, 16) == []
    assert isinstance(live.checked_api("file:///etc/passwd"), live.LiveProblem)
    assert live.checked_api(" http://127.0.0.1:1/api/ ") == "http://127.0.0.1:1/api"
    assert live.checked_api(None) is None and live.checked_api("  ") is None


@pytest.mark.asyncio
async def test_the_live_api_option_and_a_client_that_cannot_resolve(
        session: LiveServer) -> None:
    """`rdsl lsp --live-api URL`, and a client without `codeAction/resolve`: the edit comes
    with the action."""
    client = PyglsClient("live-test", "1")
    client.feature(types.WINDOW_LOG_MESSAGE)(lambda params: None)
    client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)(lambda params: None)
    await client.start_io(sys.executable, "-m", "rdsl", "lsp", "--live-api", session.api,
                          cwd=str(ROOT))
    try:
        await client.initialize_async(types.InitializeParams(
            capabilities=types.ClientCapabilities()))
        client.initialized(types.InitializedParams())
        client.text_document_did_open(types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=URI, language_id="rdsl", version=1,
                                                 text=TEXT)))
        found = await client.text_document_code_action_async(types.CodeActionParams(
            text_document=doc(URI), range=types.Range(start=pos(1, 18), end=pos(1, 18)),
            context=types.CodeActionContext(diagnostics=[])))
        offered = [a for a in found or [] if isinstance(a, types.CodeAction)]
        assert [a.title for a in offered] == ["Insert current pose of `left_arm`",
                                              "Insert current joints of `left_arm`"]
        where, text = inserted(offered[0])
        assert text == session.get("/pose/left_arm").body["text"]
        assert where.start == where.end == pos(1, 18)  # at the cursor
        await client.shutdown_async(None)
        client.exit(None)
    finally:
        await client.stop()


# ---------------------------------------------------------------- answers a session must not give


class _Stub(BaseHTTPRequestHandler):
    answers: dict[str, tuple[int, bytes]] = {}

    def do_GET(self) -> None:  # noqa: N802 - http.server's name
        status, body = self.answers.get(self.path, (404, b'{"error": "no such path"}'))
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args: object) -> None:
        return None


@pytest.fixture(scope="module")
def stub() -> Iterator[str]:
    server = ThreadingHTTPServer(("127.0.0.1", 0), _Stub)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}/api"
    server.shutdown()
    server.server_close()


def test_the_client_reads_the_contract_and_refuses_anything_else(stub: str) -> None:
    _Stub.answers = {
        "/api": (200, json.dumps({"components": ["left_arm", "hand"],
                                  "chains": ["left_arm"]}).encode()),
        "/api/pose/left_arm": (200, json.dumps({"cvector": [0.3, -0.0, 0.25, 180, 0, 90.5],
                                                "jvector": [1.5, -2, 3]}).encode()),
        "/api/pose/hand": (200, json.dumps({"cvector": None, "jvector": [0.0123456],
                                            "text": "<0.0123>"}).encode()),
        "/api/pose/bad": (200, json.dumps({"cvector": [1, 2], "jvector": [1]}).encode()),
        "/api/pose/text": (200, b"<html>not json</html>"),
        "/api/pose/gone": (404, json.dumps({"error": "no component 'gone'"}).encode()),
    }
    assert live.session(stub) == live.Session(stub, ("left_arm", "hand"), ("left_arm",))
    # without "text"/"joints_text" (the contract) the literals are made here
    assert live.pose(stub, "left_arm") == live.Pose("left_arm", "[0.3, 0, 0.25, 180, 0, 90.5]",
                                                    "<1.5, -2, 3>")
    assert live.pose(stub, "hand") == live.Pose("hand", None, "<0.0123>")
    for component, words in (("bad", "is not a pose"), ("text", "is not JSON"),
                             ("gone", "404 (no component 'gone')")):
        problem = live.pose(stub, component)
        assert isinstance(problem, live.LiveProblem) and words in problem.message
    _Stub.answers = {"/api": (200, b'{"robot": "yumi"}')}
    problem = live.session(stub)
    assert isinstance(problem, live.LiveProblem) and "lists no components" in problem.message
    problem = live.session(f"http://127.0.0.1:{closed_port()}/api")
    assert isinstance(problem, live.LiveProblem) and "no rdsl live session answers" in \
        problem.message

