"""`rdsl lsp`: the language server (pygls), on stdin/stdout.

One module per concern: `server` wires the protocol to the features; `settings` chooses the
robot; `documents` holds the analysed state of each open document; `positions` maps source
spans to editor ranges and finds the node under the cursor; then one module per feature
(`diagnostics`, `hover`, `navigation`, `completion`, `symbols`, `tokens`, `formatting`,
`actions`). Every feature answers from the attributes of the analysed tree (the AST is the
one source of truth); only what the tree does not hold (where a declared name is written, doc
comments, the line of an SRDF group) is found in the text.
"""
