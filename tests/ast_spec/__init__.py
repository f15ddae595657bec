"""Tests of the grammar side of the framework (rdsl.ast_spec): grammar, code generation, nodes."""
