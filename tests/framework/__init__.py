"""Tests of the framework as a whole (rdsl.ast_spec with rdsl.aspects), and helpers shared by
tests/ast_spec and tests/aspects."""
