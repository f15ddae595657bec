"""Tests of the attribute engine (rdsl.aspects)."""
