"""The registration of every feature on the server: one thin handler per protocol method.

Handlers convert between the protocol and the feature modules (which work in rdsl terms:
`Analysis`, `Cursor`, spans) and are guarded (`server.guarded`): a failing feature answers
nothing and logs why.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import attrs
from lsprotocol import types
from pygls.exceptions import JsonRpcInvalidParams

from rdsl.lsp import actions, formatting, live, navigation, symbols, tokens
from rdsl.lsp import completion as completion_
from rdsl.lsp import hover as hover_
from rdsl.lsp import settings as settings_
from rdsl.lsp.diagnostics import to_lsp
from rdsl.lsp.documents import Analysis
from rdsl.lsp.positions import Cursor, to_cursor, to_position, to_range

if TYPE_CHECKING:
    from rdsl.lsp.server import RdslServer

Guard = Callable[..., Callable[[Any], Any]]


def register(server: RdslServer, guarded: Guard) -> None:
    """Register the lifecycle, document and feature handlers on `server`."""
    _register_lifecycle(server, guarded)
    _register_reading(server, guarded)
    _register_navigation(server, guarded)
    _register_completion(server, guarded)
    _register_editing(server, guarded)


def _republish_all(server: RdslServer) -> None:
    for uri in list(server.workspace.text_documents):
        server.publish(server.workspace.get_text_document(uri), fresh=True)


def _register_lifecycle(server: RdslServer, guarded: Guard) -> None:
    from rdsl.lsp.server import UNREADABLE

    @server.feature(UNREADABLE)
    def unreadable(params: Any) -> None:
        method = (params.get("method") if isinstance(params, dict)
                  else getattr(params, "method", None)) or "the request"
        raise JsonRpcInvalidParams(f"the parameters of {method} do not have the types of the "
                                   "protocol")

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
    cursor = to_cursor(analysis.lines, position, codec)
    return None if cursor is None else (analysis, cursor, codec)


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


_SYMBOL_KINDS = {
    "function": types.SymbolKind.Function,
    "variable": types.SymbolKind.Variable,
    "component": types.SymbolKind.Class,
    "inheritance": types.SymbolKind.Interface,
}


def _location(found: navigation.Location, uri: str, analysis: Analysis,
              codec: Any) -> types.Location:
    if found.uri is not None:  # another file (the SRDF): its line, column 0
        line = types.Position(line=found.span.line - 1, character=0)
        return types.Location(uri=found.uri, range=types.Range(start=line, end=line))
    return types.Location(uri=uri, range=to_range(found.span, analysis.lines, codec))


def _document_symbol(o: symbols.Outline, analysis: Analysis, codec: Any) -> types.DocumentSymbol:
    return types.DocumentSymbol(
        name=o.name, kind=_SYMBOL_KINDS[o.kind], detail=o.detail or None,
        range=to_range(o.span, analysis.lines, codec),
        selection_range=to_range(o.name_span, analysis.lines, codec),
        children=[_document_symbol(c, analysis, codec) for c in o.children] or None)


def _register_navigation(server: RdslServer, guarded: Guard) -> None:
    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    @guarded(server, [])
    def definition(params: types.DefinitionParams) -> list[types.Location]:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return []
        analysis, cursor, codec = found
        return [_location(place, params.text_document.uri, analysis, codec)
                for place in navigation.definition(analysis, cursor)]

    @server.feature(types.TEXT_DOCUMENT_REFERENCES)
    @guarded(server, [])
    def references(params: types.ReferenceParams) -> list[types.Location]:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return []
        analysis, cursor, codec = found
        uri = params.text_document.uri
        return [types.Location(uri=uri, range=to_range(span, analysis.lines, codec))
                for span in navigation.references(analysis, cursor,
                                                  params.context.include_declaration)]

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_HIGHLIGHT)
    @guarded(server, [])
    def highlight(params: types.DocumentHighlightParams) -> list[types.DocumentHighlight]:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return []
        analysis, cursor, codec = found
        return [types.DocumentHighlight(range=to_range(span, analysis.lines, codec))
                for span in navigation.references(analysis, cursor, True)]

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    @guarded(server, [])
    def document_symbols(params: types.DocumentSymbolParams) -> list[types.DocumentSymbol]:
        analysis = server.analysis(params.text_document.uri)
        if analysis is None:
            return []
        codec = server.workspace.get_text_document(params.text_document.uri).position_codec
        return [_document_symbol(o, analysis, codec) for o in symbols.outline(analysis)]

    @server.feature(types.TEXT_DOCUMENT_PREPARE_RENAME)
    @guarded(server)
    def prepare_rename(params: types.PrepareRenameParams) -> types.Range | None:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, cursor, codec = found
        try:
            return to_range(symbols.prepare(analysis, cursor), analysis.lines, codec)
        except symbols.RenameRefused as exc:
            raise JsonRpcInvalidParams(str(exc)) from None

    @server.feature(types.TEXT_DOCUMENT_RENAME)
    @guarded(server)
    def rename(params: types.RenameParams) -> types.WorkspaceEdit | None:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, cursor, codec = found
        try:
            spans = symbols.rename(analysis, cursor, params.new_name)
        except symbols.RenameRefused as exc:
            raise JsonRpcInvalidParams(str(exc)) from None
        edits = [types.TextEdit(range=to_range(span, analysis.lines, codec),
                                new_text=params.new_name) for span in spans]
        return types.WorkspaceEdit(changes={params.text_document.uri: edits})


_ITEM_KINDS = {
    "function": types.CompletionItemKind.Function,
    "variable": types.CompletionItemKind.Variable,
    "component": types.CompletionItemKind.Class,
    "keyword": types.CompletionItemKind.Keyword,
    "snippet": types.CompletionItemKind.Snippet,
    "field": types.CompletionItemKind.Field,
}


def _completion_item(item: completion_.Item) -> types.CompletionItem:
    return types.CompletionItem(
        label=item.label, kind=_ITEM_KINDS[item.kind], detail=item.detail or None,
        insert_text=item.text or None,
        insert_text_format=(types.InsertTextFormat.Snippet if item.snippet
                            else types.InsertTextFormat.PlainText),
        documentation=(types.MarkupContent(kind=types.MarkupKind.Markdown,
                                           value=item.documentation)
                       if item.documentation else None))


def _register_completion(server: RdslServer, guarded: Guard) -> None:
    @server.feature(types.TEXT_DOCUMENT_COMPLETION,
                    types.CompletionOptions(trigger_characters=["."]))
    @guarded(server)
    def completion(params: types.CompletionParams) -> types.CompletionList | None:
        found = at(server, params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, cursor, _ = found
        return types.CompletionList(is_incomplete=False, items=[
            _completion_item(item) for item in completion_.complete(analysis, cursor)])


LEGEND = types.SemanticTokensLegend(token_types=list(tokens.TOKEN_TYPES),
                                    token_modifiers=list(tokens.TOKEN_MODIFIERS))


def encode_tokens(found: list[tokens.Token], lines: list[str], codec: Any) -> list[int]:
    """The protocol's relative encoding: per token, line delta, start delta (from the
    previous token on the same line), length, type index, modifier bits."""
    data: list[int] = []
    last_line = last_start = 0
    for span, kind, modifiers in found:
        start = to_position(lines, span.line, span.col, codec)
        end = to_position(lines, span.end_line, span.end_col, codec)
        line_delta = start.line - last_line
        start_delta = start.character - (last_start if line_delta == 0 else 0)
        bits = sum(1 << tokens.TOKEN_MODIFIERS.index(m) for m in modifiers)
        data += [line_delta, start_delta, end.character - start.character,
                 tokens.TOKEN_TYPES.index(kind), bits]
        last_line, last_start = start.line, start.character
    return data


def _register_editing(server: RdslServer, guarded: Guard) -> None:
    @server.feature(types.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL, LEGEND)
    @guarded(server)
    def semantic_tokens(params: types.SemanticTokensParams) -> types.SemanticTokens | None:
        analysis = server.analysis(params.text_document.uri)
        if analysis is None:
            return None
        codec = server.workspace.get_text_document(params.text_document.uri).position_codec
        return types.SemanticTokens(
            data=encode_tokens(tokens.semantic_tokens(analysis), analysis.lines, codec))

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    @guarded(server, [])
    def format_document(params: types.DocumentFormattingParams) -> list[types.TextEdit]:
        analysis = server.analysis(params.text_document.uri)
        if analysis is None:
            return []
        new = formatting.formatted(analysis.text, analysis.root, analysis.filename)
        if new is None:
            return []
        lines = analysis.lines
        codec = server.workspace.get_text_document(params.text_document.uri).position_codec
        whole = types.Range(start=types.Position(line=0, character=0),
                            end=to_position(lines, len(lines), len(lines[-1]) + 1, codec))
        return [types.TextEdit(range=whole, new_text=new)]

    @server.feature(types.TEXT_DOCUMENT_CODE_ACTION, types.CodeActionOptions(
        code_action_kinds=[types.CodeActionKind.QuickFix, types.CodeActionKind.RefactorRewrite],
        resolve_provider=True))
    @guarded(server, [])
    def code_actions(params: types.CodeActionParams) -> list[types.CodeAction]:
        uri = params.text_document.uri
        analysis = server.analysis(uri)
        if analysis is None:
            return []
        codec = server.workspace.get_text_document(uri).position_codec
        lines = analysis.lines
        start = to_cursor(lines, params.range.start, codec)
        end = to_cursor(lines, params.range.end, codec)
        if start is None or end is None:
            return []
        found = []
        for fix in actions.quick_fixes(analysis.diagnostics, lines, (start.line, start.col),
                                       (end.line, end.col)):
            edit = types.TextEdit(range=to_range(fix.span, lines, codec), new_text=fix.text)
            found.append(types.CodeAction(
                title=fix.title, kind=types.CodeActionKind.QuickFix, is_preferred=True,
                diagnostics=[to_lsp(fix.diagnostic, uri, lines, codec)],
                edit=types.WorkspaceEdit(changes={uri: [edit]})))
        found.extend(_live_actions(server, analysis, params, start.line))
        return found

    @server.feature(types.CODE_ACTION_RESOLVE)
    @guarded(server)
    def resolve_code_action(action: types.CodeAction) -> types.CodeAction:
        data = action.data
        if action.edit is not None or not isinstance(data, dict) or "component" not in data:
            return action
        edit = _live_edit(server, data)
        return attrs.evolve(action, edit=edit) if edit is not None else action


# ---------------------------------------------------------------- live poses


def _live_api(server: RdslServer) -> str | None:
    """The live API URL (the client's setting, else `--live-api`), or None; a URL that is not
    http is logged and counts as none."""
    found = live.checked_api(server.settings.live_api or server.live_api)
    if isinstance(found, live.LiveProblem):
        _note_live(server, found)
        return None
    return found


def _note_live(server: RdslServer, problem: live.LiveProblem | None) -> None:
    """Log why the live session does not answer, once per change of reason."""
    message = None if problem is None else problem.message
    if message != server.live_problem and message is not None:
        server.log(f"rdsl: the live code actions are off: {message}")
    server.live_problem = message


def _resolves_edits(server: RdslServer) -> bool:
    """Whether the client fills in a code action's edit by `codeAction/resolve`."""
    text = server.client_capabilities.text_document
    action = text.code_action if text is not None else None
    support = action.resolve_support if action is not None else None
    return support is not None and "edit" in support.properties


def _live_actions(server: RdslServer, analysis: Analysis, params: types.CodeActionParams,
                  line: int) -> list[types.CodeAction]:
    """The offers to insert a component's current pose or joints at the cursor (replacing
    the selection), when a live session answers; the edit itself is asked for when the
    action is chosen (`codeAction/resolve`), or now for a client that cannot resolve."""
    api = _live_api(server)
    if api is None:
        return []
    offered = live.session(api)
    _note_live(server, offered if isinstance(offered, live.LiveProblem) else None)
    if isinstance(offered, live.LiveProblem):
        return []
    where = params.range
    found = []
    for offer in actions.live_offers(analysis.tree, line, offered.components, offered.chains):
        data = {"uri": params.text_document.uri, "component": offer.component,
                "what": offer.what, "api": api,
                "range": [where.start.line, where.start.character, where.end.line,
                          where.end.character]}
        action = types.CodeAction(title=offer.title, kind=types.CodeActionKind.RefactorRewrite,
                                  data=data)
        if not _resolves_edits(server):
            edit = _live_edit(server, data, tell=False)
            if edit is None:
                continue
            action = attrs.evolve(action, edit=edit)
        found.append(action)
    return found


def _live_edit(server: RdslServer, data: dict[str, Any],
               tell: bool = True) -> types.WorkspaceEdit | None:
    """The edit inserting the literal that `data` (of a live action) asks for, or None (after
    showing the user why, when `tell`: the action was chosen)."""
    try:
        uri, component, what, api = (str(data[k]) for k in ("uri", "component", "what", "api"))
        numbers = [int(v) for v in data["range"]]
        where = types.Range(start=types.Position(line=numbers[0], character=numbers[1]),
                            end=types.Position(line=numbers[2], character=numbers[3]))
    except (KeyError, TypeError, ValueError, IndexError):
        return None
    checked = live.checked_api(api)
    found = live.pose(checked, component) if isinstance(checked, str) else checked
    if isinstance(found, live.Pose):
        text = found.cvector if what == "pose" else found.jvector
        if text is not None:
            return types.WorkspaceEdit(changes={uri: [types.TextEdit(range=where,
                                                                     new_text=text)]})
        found = live.LiveProblem(f"{component} has no TCP: it has joints, not a pose")
    assert isinstance(found, live.LiveProblem)
    if tell:
        server.window_show_message(types.ShowMessageParams(
            type=types.MessageType.Error, message=f"rdsl: cannot insert the {what} of "
            f"{component}: {found.message}"))
    return None
