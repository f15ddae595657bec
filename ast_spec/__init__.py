"""The .ast grammar language: reader, node-class generator; rdsl.ast, its lark grammar, the
parser and the AST builder; source spans and diagnostics."""
