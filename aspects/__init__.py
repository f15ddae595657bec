"""The attribute engine: syn, inh, coll, circular, nta, memoisation, flush, profiling.

    from rdsl.aspects import Aspect, weave
    aspect = Aspect(__name__)

    @aspect.syn(Expr)
    def type_of(node: Expr) -> Type: ...

See docs/framework.md for the whole picture and docs/design.md ("The framework") for the
contract.
Modules, one concern each: `aspect` (declarations, refine), `evaluation` (memo, cycles,
flush, messages), `synthesized`, `inherited`, `collection`, `circular` (fixpoints, the
iteration limit), `deep` (chains past the recursion limit), `state`, `weave` (checks,
`Language` objects and the default language), `incremental` (dependency recording,
`invalidate`, graph export), `profiling` (counts, events, `dump`), `errors`.
"""

from rdsl.aspects.aspect import Aspect, Attribute, Coll, Inh, Syn
from rdsl.aspects.circular import set_iteration_limit
from rdsl.aspects.errors import (
    AttributeCycleError,
    AttributeEvaluationError,
    CircularNonConvergence,
    CycleStep,
    WeaveError,
    WeaveProblem,
)
from rdsl.aspects.evaluation import flush
from rdsl.aspects.incremental import Recorder, recording, resumed
from rdsl.aspects.profiling import Event, Profile, ProfileRow, dump, format_table, profiling
from rdsl.aspects.weave import Language, weave

__all__ = [
    "Aspect",
    "Attribute",
    "AttributeCycleError",
    "AttributeEvaluationError",
    "CircularNonConvergence",
    "Coll",
    "CycleStep",
    "Event",
    "Inh",
    "Language",
    "Profile",
    "ProfileRow",
    "Recorder",
    "Syn",
    "WeaveError",
    "WeaveProblem",
    "dump",
    "flush",
    "format_table",
    "profiling",
    "recording",
    "resumed",
    "set_iteration_limit",
    "weave",
]
