"""Malformed requests and documents never stop the server.

Over pytest-lsp: positions out of range, documents never opened, wrongly typed parameters,
a 5 MB document of random bytes. Over a raw pipe: bytes that are no message at all, a body
that is not JSON, JSON that is not JSON-RPC; the server then still answers `initialize`.
"""

from __future__ import annotations

import json
import random
import subprocess
import sys

import pytest
from lsprotocol import types
from pygls.exceptions import JsonRpcException
from pytest_lsp import LanguageClient

from tests.rdsl.lsp.conftest import ROOT, change_text, doc, open_text, pos
from tests.rdsl.lsp.programs import ARMS

URI = "file:///tmp/robust.rdsl"
FAR = [pos(10**6, 10**6), pos(0, 10**6), pos(2**31 - 1, 0), pos(5, 2**31 - 1)]


async def still_alive(client: LanguageClient) -> None:
    found = await client.text_document_hover_async(types.HoverParams(
        text_document=doc(URI), position=pos(12, 10)))
    assert found is not None


@pytest.mark.asyncio(loop_scope="module")
async def test_positions_out_of_range(client: LanguageClient) -> None:
    assert list(await open_text(client, URI, ARMS)) == []
    for where in FAR:
        assert await client.text_document_hover_async(
            types.HoverParams(text_document=doc(URI), position=where)) is None
        assert not await client.text_document_definition_async(
            types.DefinitionParams(text_document=doc(URI), position=where))
        assert not await client.text_document_references_async(types.ReferenceParams(
            text_document=doc(URI), position=where,
            context=types.ReferenceContext(include_declaration=True)))
        await client.text_document_completion_async(
            types.CompletionParams(text_document=doc(URI), position=where))
        await client.text_document_code_action_async(types.CodeActionParams(
            text_document=doc(URI), range=types.Range(start=where, end=pos(0, 0)),
            context=types.CodeActionContext(diagnostics=[])))
        assert await client.text_document_rename_async(types.RenameParams(
            text_document=doc(URI), position=where, new_name="x")) is None
    await still_alive(client)


@pytest.mark.asyncio(loop_scope="module")
async def test_documents_never_opened(client: LanguageClient) -> None:
    other = doc("file:///tmp/never-opened.rdsl")
    assert await client.text_document_hover_async(
        types.HoverParams(text_document=other, position=pos(0, 0))) is None
    assert not await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=other))
    assert not await client.text_document_formatting_async(types.DocumentFormattingParams(
        text_document=other, options=types.FormattingOptions(tab_size=4, insert_spaces=True)))
    await still_alive(client)


@pytest.mark.asyncio(loop_scope="module")
async def test_wrongly_typed_parameters_do_not_stop_the_server(client: LanguageClient) -> None:
    # pygls's client refuses to send such a request, so it goes out as raw JSON (its error
    # answer is checked on the wire, below)
    client.protocol._send_data({"jsonrpc": "2.0", "id": "bad-hover",
                                "method": "textDocument/hover",
                                "params": {"textDocument": {"uri": 42}, "position": "here"}})
    await still_alive(client)


@pytest.mark.asyncio(loop_scope="module")
async def test_an_unknown_method_gets_an_error_answer(client: LanguageClient) -> None:
    with pytest.raises(JsonRpcException, match="rdsl/noSuchMethod"):
        await client.protocol.send_request_async("rdsl/noSuchMethod", {"x": 1})
    await still_alive(client)


@pytest.mark.asyncio(loop_scope="module")
async def test_a_5_mb_document_of_random_bytes(client: LanguageClient) -> None:
    generator = random.Random(14)
    noise = bytes(generator.randrange(256) for _ in range(5 * 2**20))
    text = noise.decode("utf-8", errors="replace")
    uri = "file:///tmp/noise.rdsl"
    found = await open_text(client, uri, text)
    assert 0 < len(found) <= 1001
    assert "more diagnostics are not shown" in found[-1].message
    for where in (pos(100, 5), pos(10**5, 0)):
        await client.text_document_hover_async(types.HoverParams(text_document=doc(uri),
                                                                 position=where))
        await client.text_document_completion_async(
            types.CompletionParams(text_document=doc(uri), position=where))
    assert list(await change_text(client, uri, ARMS)) == []
    await still_alive(client)


def _message(body: bytes) -> bytes:
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def test_garbage_on_the_wire_does_not_stop_the_server() -> None:
    initialize = json.dumps({"jsonrpc": "2.0", "id": 1, "method": "initialize",
                             "params": {"capabilities": {}, "processId": None}}).encode()
    # wrongly typed parameters: an "invalid params" error answer, then the next message
    bad_hover = json.dumps({"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover",
                            "params": {"textDocument": {"uri": 42}, "position": "here"}})
    hover = json.dumps({"jsonrpc": "2.0", "id": 4, "method": "textDocument/hover",
                        "params": {"textDocument": {"uri": "file:///x.rdsl"},
                                   "position": {"line": 10**9, "character": 0}}})
    shutdown = json.dumps({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}).encode()
    exit_ = json.dumps({"jsonrpc": "2.0", "method": "exit"}).encode()
    wire = b"".join([
        b"\x00\xff\xfe garbage without a header\r\n\r\n",
        _message(b"{this is not json"),
        _message(b"[1, 2, 3]"),
        _message(json.dumps({"jsonrpc": "2.0", "id": 7, "method": 5}).encode()),
        _message(bytes(range(256))),
        _message(initialize),
        _message(bad_hover.encode()),
        _message(hover.encode()),
        _message(shutdown),
        _message(exit_),
    ])
    done = subprocess.run([sys.executable, "-m", "rdsl", "lsp"], input=wire, cwd=ROOT,
                          capture_output=True, timeout=120)
    answers = done.stdout.decode("utf-8", errors="replace")
    bodies = [json.loads(part.split("\r\n\r\n", 1)[1])
              for part in answers.split("Content-Length: ")[1:]]
    by_id = {b["id"]: b for b in bodies if "id" in b}
    assert "hoverProvider" in by_id[1]["result"]["capabilities"]
    assert by_id[3]["error"]["code"] == -32602
    assert "textDocument/hover" in by_id[3]["error"]["message"]
    assert by_id[4]["result"] is None  # a document never opened, a position out of range
    assert by_id[2]["result"] is None  # shutdown
    assert done.returncode == 0
