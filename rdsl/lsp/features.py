"""The registration of every feature on the server: one thin handler per protocol method.

Handlers convert between the protocol and the feature modules (which work in rdsl terms:
`Analysis`, `Cursor`, spans) and are guarded (`server.guarded`): a failing feature answers
nothing and logs why.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from lsprotocol import types

from rdsl.lsp import hover as hover_
from rdsl.lsp import settings as settings_
from rdsl.lsp.documents import Analysis
from rdsl.lsp.positions import Cursor, to_cursor, to_range

if TYPE_CHECKING:
    from rdsl.lsp.server import RdslServer

Guard = Callable[..., Callable[[Any], Any]]


def register(server: RdslServer, guarded: Guard) -> None:
    """Register the lifecycle, document and feature handlers on `server`."""
    _register_lifecycle(server, guarded)
    _register_reading(server, guarded)


def _republish_all(server: RdslServer) -> None:
    for uri in list(server.workspace.text_documents):
        server.publish(server.workspace.get_text_document(uri))


def _register_lifecycle(server: RdslServer, guarded: Guard) -> None:
    @server.feature(types.INITIALIZE)
    @guarded(server)
    def initialize(params: types.InitializeParams) -> None:
        if params.initialization_options is not None:
            server.settings = settings_.settings_from(params.initialization_options)

    @server.feature(types.INITIALIZED)
    async def initialized(params: types.InitializedParams) -> None:
        capabilities = server.client_capabilities.workspace
        if capabilities is None or not capabilities.configuration:
            return
        try:
            found = await server.workspace_configuration_async(types.ConfigurationParams(
                items=[types.ConfigurationItem(section="rdsl")]))
        except Exception as exc:  # a client that cannot answer: keep the settings we have
            server.log(f"rdsl: workspace/configuration failed: {exc!r}")
            return
        if found and isinstance(found[0], dict) and found[0]:
            server.settings = settings_.settings_from({"rdsl": found[0]})
            _republish_all(server)

    @server.feature(types.WORKSPACE_DID_CHANGE_CONFIGURATION)
    @guarded(server)
    def did_change_configuration(params: types.DidChangeConfigurationParams) -> None:
        server.settings = settings_.settings_from(params.settings)
        _republish_all(server)

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    @guarded(server)
    def did_open(params: types.DidOpenTextDocumentParams) -> None:
        server.publish(server.workspace.get_text_document(params.text_document.uri))

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    @guarded(server)
    def did_change(params: types.DidChangeTextDocumentParams) -> None:
        server.publish(server.workspace.get_text_document(params.text_document.uri))

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    @guarded(server)
    def did_save(params: types.DidSaveTextDocumentParams) -> None:
        server.publish(server.workspace.get_text_document(params.text_document.uri))

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    @guarded(server)
    def did_close(params: types.DidCloseTextDocumentParams) -> None:
        server.analyses.pop(params.text_document.uri, None)
        server.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=params.text_document.uri, diagnostics=[]))


def at(server: RdslServer, uri: str,
       position: types.Position) -> tuple[Analysis, Cursor, Any] | None:
    """The analysis of a document, the cursor and the document's position codec."""
    analysis = server.analysis(uri)
    if analysis is None:
        return None
    codec = server.workspace.get_text_document(uri).position_codec
    return analysis, to_cursor(analysis.lines, position, codec), codec


def _register_reading(server: RdslServer, guarded: Guard) -> None:
    @server.feature(types.TEXT_DOCUMENT_HOVER)
    @guarded(server)
    def hover(params: types.HoverParams) -> types.Hover | None:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, cursor, codec = found
        shown = hover_.hover(analysis, cursor)
        if shown is None:
            return None
        text, span = shown
        return types.Hover(
            contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
            range=to_range(span, analysis.lines, codec))
