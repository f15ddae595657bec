"""The .ast grammar language: reader, node-class generator, rdsl.ast, the lark grammar and the AST builder."""
