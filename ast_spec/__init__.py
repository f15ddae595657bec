"""The .ast grammar language: reader, node-class generator and node base classes; rdsl.ast
and its generated node classes (`rdsl_nodes`); source spans and diagnostics. The concrete
syntax of rdsl (lexer, lark grammar, parser) is `rdsl.syntax`."""
