"""The attribute engine: syn, inh, coll, circular, nta, memoisation, flush, profiling.

    from rdsl.aspects import Aspect, weave
    aspect = Aspect(__name__)

    @aspect.syn(Expr)
    def type_of(node: Expr) -> Type: ...

See docs/framework.md for the whole picture and docs/design.md ("The framework") for the
contract.
Modules, one concern each: `aspect` (declarations), `evaluation` (memo, cycles, flush),
`synthesized`, `inherited`, `collection`, `circular`, `deep` (chains past the recursion
limit), `state`, `weave` (checks and installation), `profiling`, `errors`.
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
from rdsl.aspects.incremental import Recorder, recording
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
    "set_iteration_limit",
    "weave",
]
