"""The concrete syntax of the rdsl language: the lexer, the layout pass (indentation,
brackets, vector elements), the lark grammar `rdsl.lark`, the parser with its error recovery,
and the builder that makes the AST (`rdsl.ast_spec.rdsl_nodes`) while parsing."""
