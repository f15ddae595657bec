"""A real client for `rdsl lsp` over stdio (pytest-lsp), and helpers to drive it.

Starting the server and loading a robot take seconds, so a client is shared by the tests
of one module (`client`); a test that changes settings starts its own (`make_client`).
"""

from __future__ import annotations

import asyncio
import sys
from collections.abc import Sequence
from pathlib import Path

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

ROOT = Path(__file__).resolve().parents[3]
SERVER = ClientServerConfig(server_command=[sys.executable, "-m", "rdsl", "lsp"],
                            server_env={"PYTHONPATH": str(ROOT)})


def params(options: object = None) -> types.InitializeParams:
    return types.InitializeParams(capabilities=client_capabilities("visual-studio-code"),
                                  initialization_options=options)


@pytest_lsp.fixture(scope="module", config=SERVER)
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(params())
    yield
    await lsp_client.shutdown_session()


_versions: dict[str, int] = {}


async def published(client: LanguageClient, uri: str,
                    timeout: float = 60.0) -> Sequence[types.Diagnostic]:
    """The diagnostics published for `uri` after the last `open_text` or `change_text`."""
    for _ in range(int(timeout / 0.05)):
        if uri in client.diagnostics:
            return client.diagnostics[uri]
        await asyncio.sleep(0.05)
    raise AssertionError(f"no diagnostics were published for {uri}")


async def open_text(client: LanguageClient, uri: str, text: str) -> Sequence[types.Diagnostic]:
    """Open a document and wait for its diagnostics."""
    client.diagnostics.pop(uri, None)
    _versions[uri] = 1
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        text_document=types.TextDocumentItem(uri=uri, language_id="rdsl", version=1,
                                             text=text)))
    return await published(client, uri)


async def change_text(client: LanguageClient, uri: str, text: str,
                      range_: types.Range | None = None) -> Sequence[types.Diagnostic]:
    """Replace the whole text (or `range_` of it) and wait for the new diagnostics."""
    client.diagnostics.pop(uri, None)
    _versions[uri] = _versions.get(uri, 1) + 1
    change: types.TextDocumentContentChangeEvent = (
        types.TextDocumentContentChangeWholeDocument(text=text) if range_ is None
        else types.TextDocumentContentChangePartial(range=range_, text=text))
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=_versions[uri]),
        content_changes=[change]))
    return await published(client, uri)


def pos(line: int, character: int) -> types.Position:
    """A 0-based protocol position."""
    return types.Position(line=line, character=character)


def doc(uri: str) -> types.TextDocumentIdentifier:
    return types.TextDocumentIdentifier(uri=uri)


def find(text: str, needle: str, nth: int = 0) -> types.Position:
    """The 0-based position of the nth occurrence of `needle` in `text`."""
    index = -1
    for _ in range(nth + 1):
        index = text.index(needle, index + 1)
    line = text.count("\n", 0, index)
    return pos(line, index - (text.rfind("\n", 0, index) + 1))
