"""The rdsl language: the node classes woven with every analysis aspect, and `analyse`.

Weaving runs once, on first use (its static checks run before any tree exists). The order
of the modules below is the reading order of the language's concerns.
"""

from __future__ import annotations

import functools

from rdsl.aspects import Language, weave
from rdsl.ast_spec import rdsl_nodes
from rdsl.ast_spec.rdsl_nodes import Compilation, Program
from rdsl.ast_spec.source import Diagnostic
from rdsl.robots.model import RobotModel


@functools.cache
def language() -> Language:
    """The woven rdsl language (idempotent: the weave happens on the first call)."""
    from rdsl.analysis import (
        abstract_functions,
        components,
        conditions,
        constants,
        coordination,
        definite_assignment,
        diagnostics,
        function_lookup,
        global_effects,
        joint_targets,
        motions,
        name_binding,
        objects,
        placement,
        predefined,
        reach,
        receivers,
        robot,
        settings,
        strings,
        typed_jvectors,
        types,
        units,
    )

    return weave(
        rdsl_nodes,
        robot,
        diagnostics,
        name_binding,
        placement,
        components,
        predefined,
        function_lookup,
        receivers,
        abstract_functions,
        types,
        conditions,
        typed_jvectors,
        strings,
        units,
        constants,
        joint_targets,
        reach,
        definite_assignment,
        # Part B checks that are not types (issue 11)
        motions,
        global_effects,
        coordination,
        objects,
        settings,
    )


def analyse(program: Program, model: RobotModel, file: str) -> Compilation:
    """Root `program` in a `Compilation` for `model`; attributes then evaluate on demand."""
    language()
    return Compilation(program, model, file, span=program.span)


def diagnostics(root: Compilation) -> list[Diagnostic]:
    """Every diagnostic of the analysed program, sorted by position. Long operator chains
    are evaluated bottom-up first (`chains`: the same values, without deep recursion)."""
    from rdsl.analysis import chains
    from rdsl.analysis import diagnostics as diagnostics_

    chains.evaluate_long_chains(root)
    return diagnostics_.diagnostics(root)
