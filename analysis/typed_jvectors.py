"""`JVector<C>` where it meets a component (docs/language.md B2).

- A JVector of known length given where a `JVector<C>` is expected (an initialiser, an
  assignment, a return value, an argument) must have one value per joint of C
  (`jvector-length`, the Part A code for the same mistake at `C.moveTo`).
- `C.moveTo` takes `JVector<C>`: a `JVector<A>` fits only when C is A or inherits from A;
  any other is `jvector-component-mismatch`, naming both components. On a component value
  of static type X (`other.moveTo(<...>)`), a JVector of known length must fit X's joints
  (`jvector-length`; a concrete receiver is joint_targets.py's).

- `JVector<C>` with C abstract needs every concrete member of C to have the same number
  and kinds of joints (`jvector-mixed-joints`).

(Plain `JVector` is the supertype of every `JVector<C>`: its length is checked where it is
used, by joint_targets.py at `C.moveTo`.)
"""

from __future__ import annotations

from rdsl.analysis import component_types as component_types_
from rdsl.analysis import components as components_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import receivers as receivers_
from rdsl.analysis import types as types_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import Assign, Call, Expr, JVectorTypeUse, Return, VarDecl
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)


def _expected_component(e: Expr) -> str | None:
    """C where the context of `e` expects a `JVector<C>`, else None."""
    holder = components_.context_of(e)
    if isinstance(holder, Call):  # an argument: the resolved parameter (no inherited walk)
        func = function_lookup_.resolve(holder)
        if func is None or e is holder.receiver_expr or e.child_index >= len(func.param_list):
            return None
        written = name_binding_.declared_type(func.param_list[e.child_index])
        return component_types_.jvector_component(written)
    expected = types_.expected_types(e)
    if expected is None or len(expected) != 1:
        return None
    return component_types_.jvector_component(expected[0])


def _length_problem(e: Expr) -> Diagnostic | None:
    if not component_types_.is_jvector(types_.type_of(e)):
        return None
    component = _expected_component(e)
    if component is None:
        return None
    length, joints = types_.jvector_length(e), types_.joint_count(e, component)
    if length is None or joints is None or length == joints:
        return None
    return error(span_of(e), "jvector-length",
                 f"a JVector for {component} has {joints} values (one per joint), "
                 f"found {length}")


@aspect.contribute("problems", on=Expr, each=True)
def _typed_length(e: Expr) -> tuple[Diagnostic, ...]:
    holder = components_.context_of(e)
    if not isinstance(holder, VarDecl | Assign | Return | Call):
        return ()  # cheap filter: only these contexts can expect a JVector<C>
    problem = _length_problem(e)
    return () if problem is None else (problem,)


def _moved_component(call: Call) -> str | None:
    func = function_lookup_.resolve(call)
    if func is None or predefined_.predefined_kind(func) != predefined_.MOVE_JOINTS:
        return None
    receiver = receivers_.call_receiver(call)
    return None if receiver is None else receiver.component


def _component_mismatch(call: Call) -> bool:
    component = _moved_component(call)
    if component is None or len(call.arg_list) != 1:
        return False
    of = component_types_.jvector_component(types_.type_of(call.arg_list[0]))
    root = components_.compilation_of(call)
    return of is not None and not components_.inherits(root, component, of)


@aspect.contribute("problems", on=Call, when=_component_mismatch)
def _component_mismatch_problem(call: Call) -> Diagnostic:
    component = _moved_component(call)
    argument = call.arg_list[0]
    of = component_types_.jvector_component(types_.type_of(argument))
    return error(span_of(argument), "jvector-component-mismatch",
                 f"{component}.moveTo takes a JVector for {component}, found a JVector for "
                 f"{of}",
                 f"a JVector<{of}> fits only {of} and the components that inherit from it")


def _value_receiver_length(call: Call) -> bool:
    receiver = receivers_.call_receiver(call)
    if receiver is None or not receiver.is_value or _moved_component(call) is None \
            or len(call.arg_list) != 1:
        return False
    length = types_.jvector_length(call.arg_list[0])
    joints = types_.joint_count(call, receiver.component)
    return length is not None and joints is not None and length != joints


@aspect.contribute("problems", on=Call, when=_value_receiver_length)
def _value_receiver_length_problem(call: Call) -> Diagnostic:
    receiver = receivers_.call_receiver(call)
    assert receiver is not None
    return error(span_of(call.arg_list[0]), "jvector-length",
                 f"a JVector for {receiver.component} has "
                 f"{types_.joint_count(call, receiver.component)} values (one per joint), "
                 f"found {types_.jvector_length(call.arg_list[0])}")


def member_joint_kinds(t: JVectorTypeUse) -> dict[str, tuple[str, ...]]:
    """The URDF joint types of each concrete member of the component a `JVector<C>` names."""
    root = components_.compilation_of(t)
    return {m: root.model.group_joint_types(m)
            for m in components_.concrete_members(root, t.of.name)}


def _mixed_joints(t: JVectorTypeUse) -> bool:
    return len(set(member_joint_kinds(t).values())) > 1


def _joints_text(kinds: tuple[str, ...]) -> str:
    counts = {k: kinds.count(k) for k in dict.fromkeys(kinds)}
    return ", ".join(f"{n} {k}" for k, n in counts.items()) or "no joints"


@aspect.contribute("problems", on=JVectorTypeUse, when=_mixed_joints)
def _mixed_joints_problem(t: JVectorTypeUse) -> Diagnostic:
    kinds = member_joint_kinds(t)
    shown = "; ".join(f"{m}: {_joints_text(k)}" for m, k in kinds.items())
    return error(span_of(t), "jvector-mixed-joints",
                 f"JVector<{t.of.name}> needs members with the same joints, and the members "
                 f"of {t.of.name} differ ({shown})",
                 "type the JVector for one concrete component, or use plain JVector")
