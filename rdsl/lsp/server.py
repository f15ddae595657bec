"""The server wiring: protocol messages to the feature modules, and the per-document state.

Every open document is re-checked on open and on every change, and its diagnostics are
published. Requests answer from the document's latest `Analysis`. Each handler is guarded:
an unexpected exception in a feature is logged to the client (window/logMessage) and the
request gets an empty answer, so a bug in one feature never stops the server; malformed
messages are pygls's concern (it answers them with JSON-RPC errors).
"""

from __future__ import annotations

import contextlib
import functools
import traceback
from collections.abc import Callable
from typing import Any, TypeVar

from lsprotocol import types
from pygls.exceptions import JsonRpcException, JsonRpcInternalError, JsonRpcInvalidParams
from pygls.lsp.server import LanguageServer
from pygls.protocol import LanguageServerProtocol
from pygls.protocol.json_rpc import JsonRPCRequestMessage
from pygls.workspace import TextDocument

from rdsl import __version__
from rdsl.aspects import resumed
from rdsl.lsp import settings as settings_
from rdsl.lsp.diagnostics import publishable
from rdsl.lsp.documents import Analysis, analyse_document

F = TypeVar("F", bound=Callable[..., Any])

MAX_PUBLISHED = 1000
"""At most this many diagnostics are published per document (a binary file opened by
mistake has hundreds of thousands); the last one published says how many more there are."""


UNREADABLE = "rdsl/unreadableRequest"
"""The method a request is given when its parameters cannot be read (see `RdslProtocol`)."""


class RdslProtocol(LanguageServerProtocol):
    """pygls's protocol, except that a request whose parameters do not have the protocol's
    types still gets an answer: pygls would drop it (it fails while reading the message, so
    it has no id to answer) and leave the client waiting forever. Such a request becomes one
    of the method `UNREADABLE`, whose handler answers with an "invalid params" error."""

    def structure_message(self, data: dict[str, Any]) -> Any:
        try:
            return super().structure_message(data)
        except (JsonRpcInvalidParams, JsonRpcInternalError):
            if isinstance(data, dict) and isinstance(data.get("id"), int | str) \
                    and isinstance(data.get("method"), str):
                return JsonRPCRequestMessage(id=data["id"], method=UNREADABLE, jsonrpc="2.0",
                                             params={"method": data["method"]})
            raise


class RdslServer(LanguageServer):
    """The rdsl language server: pygls's server plus the settings and the analyses."""

    def __init__(self) -> None:
        super().__init__("rdsl", __version__, protocol_cls=RdslProtocol)
        self.settings = settings_.Settings()
        self.analyses: dict[str, Analysis] = {}
        self.live_api: str | None = None
        """The `--live-api` URL (the client's `rdsl.liveApi` setting wins over it)."""
        self.live_problem: str | None = None
        """Why the live session did not answer last time (logged once, when it changes)."""

    def log(self, message: str, kind: types.MessageType = types.MessageType.Log) -> None:
        self.window_log_message(types.LogMessageParams(type=kind, message=message))

    def analysis(self, uri: str) -> Analysis | None:
        """The analysis of the document's current text (re-checked if it is stale)."""
        document = self.workspace.text_documents.get(uri)
        found = self.analyses.get(uri)
        if document is None:
            return found
        if found is None or found.text != document.source:
            found = self.refresh(document)
        return found

    def refresh(self, document: TextDocument) -> Analysis:
        """Check the document's text now and remember the result."""
        previous = self.analyses.get(document.uri)
        found = analyse_document(document.uri, document.source, document.version,
                                 self.settings, previous)
        self.analyses[document.uri] = found
        if found.fault is not None:
            self.log(f"rdsl: internal error in the incremental re-analysis of {document.uri} "
                     f"(checked afresh):\n{found.fault}", types.MessageType.Error)
        if found.robot_problem is not None:
            self.log(f"rdsl: {document.uri}: " + "; ".join(
                d.message for d in found.robot_problem.diagnostics), types.MessageType.Error)
        return found

    def publish(self, document: TextDocument, fresh: bool = False) -> None:
        """Publish the diagnostics of the document's current text (checked again only if it
        changed, or from scratch when `fresh`: the settings changed)."""
        if fresh:
            self.analyses.pop(document.uri, None)
        found = self.analysis(document.uri) or self.refresh(document)
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=document.uri, version=document.version,
            diagnostics=publishable(found.diagnostics, document.uri, found.lines,
                                    document.position_codec, MAX_PUBLISHED)))
        if found.recorder is not None:
            found.recorder.index()  # now, not on the next edit: the client has its answer


def guarded(server: RdslServer, default: Any = None) -> Callable[[F], F]:
    """A handler that logs its exceptions and answers `default` instead of failing."""

    def wrap(handler: F) -> F:
        @functools.wraps(handler)
        def run(*args: Any) -> Any:
            try:
                with _recording_for(server, args):
                    return handler(*args)
            except JsonRpcException:
                raise  # an answer for the client (an invalid rename), not a failure
            except Exception as exc:  # a feature's bug must not stop the server
                server.log(f"rdsl: internal error in {handler.__name__}: {exc!r}\n"
                           + traceback.format_exc(), types.MessageType.Error)
                return default
        return run  # type: ignore[return-value]

    return wrap


def _recording_for(server: RdslServer, args: tuple[Any, ...]) -> Any:
    """The dependency recording of the document a request names, resumed for the request
    (its document brought up to date first), so that whatever the handler evaluates on the
    tree is recorded and flushed by later edits; no context for other messages."""
    uri = getattr(getattr(args[0], "text_document", None), "uri", None) if args else None
    found = server.analysis(uri) if isinstance(uri, str) else None
    if found is None or found.recorder is None:
        return contextlib.nullcontext()
    return resumed(found.recorder)


def build_server(live_api: str | None = None) -> RdslServer:
    """A server with every feature registered; `live_api` is the `--live-api` URL."""
    from rdsl.lsp import features

    server = RdslServer()
    server.live_api = live_api
    features.register(server, guarded)
    return server


def main(live_api: str | None = None) -> int:
    """`rdsl lsp [--live-api URL]`: serve on stdin/stdout until the client exits."""
    build_server(live_api).start_io()
    return 0
