"""Tests of the generic framework (rdsl.ast_spec, rdsl.aspects)."""
