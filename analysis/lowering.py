"""Lowering: the analysed AST of an error-free program -> `rdsl.ir.program.Program`.

What the back ends get (`ir/program.py`): calls resolved, functions on abstract
components monomorphised (one copy per concrete receiver, the receiver name replaced by the
component the call runs on), every motion with its concrete component and joints, unit
suffixes applied (metres, degrees), statically known values folded to constants.

Part B (ir/program.py's docstring): a call whose receiver is a component value (a variable
of a component type, or an expression) becomes `Dispatch` (a statement) or `DispatchValue`
(an expression) with one case per concrete component the receiver's static type admits, in
SRDF order; a component-valued member of `sync`, `follows` or `together` becomes a `Dispatch`
around the statement. The predefined functions lower to their forms: motions (`Motion` with
its kind, vias and force), `Getter`, `Setter`, `Locate`, `Print`; component values are
`Const(ComponentValue(name), "Component")`; Object variables are `Program.objects` (and a
`Declare` of their `ObjectValue`); prelude directions and other known values are folded.
A getter called as a statement (its value unused) still waits: it lowers to a `Declare` of
a hidden variable `_` whose value is the getter.

Lowering is a pure function of the tree: it reads attributes of the other aspects
(`function_lookup.dispatch`, `name_binding.decl`, `types.type_of`, `constants.const_value`,
`components.component_of`) and builds plain data; it reports nothing, because it only runs on
programs without errors.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from typing import Literal, cast

from rdsl.analysis import component_types as component_types_
from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as lookup_
from rdsl.analysis import name_binding as names_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import prelude as prelude_
from rdsl.analysis import receivers as receivers_
from rdsl.analysis import types as types_
from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import Node
from rdsl.ir import program as ir
from rdsl.ir.units import factor_of
from rdsl.ir.vectors import ComponentValue, CVectorValue, ObjectValue

_Context = tuple[ast.FuncDecl | None, str | None]
"""Where lowering is: the function declaration (None at top level) and the concrete component
its receiver means (None for a function without a receiver)."""


def ir_type(type_name: str) -> ir.TypeName:
    """The IR's name of an analysis type: a component type is "Component", `JVector<C>` is
    "JVector" (its length was checked)."""
    if component_types_.jvector_component(type_name) is not None:
        return "JVector"
    if component_types_.is_component_type(type_name):
        return "Component"
    return cast(ir.TypeName, type_name)


def loc(node: Node) -> ir.Loc:
    s = node.span
    return ir.Loc(s.line, s.col, s.end_line, s.end_col) if s else ir.Loc(0, 0)


def var_id(decl: ast.VarDecl | ast.Param) -> ir.VarId:
    """Unique per declaration: the source name and where it is declared."""
    s = decl.span
    return f"{decl.name}@{s.line}:{s.col}" if s else f"{decl.name}@{id(decl)}"


def number_value(lit: ast.NumLit) -> int | float:
    """A number literal in user units (metres, degrees); ints stay ints without a unit.

    `constants.literal_value` folds every literal that fits; this also gives the ones it
    leaves unfolded (an int beyond 64 bits, a float that overflows) the value the run time
    then reports on."""
    folded = constants_.literal_value(lit.text, lit.is_int, lit.unit)
    if folded is not None:
        return folded
    if lit.is_int and not lit.unit:
        return int(lit.text)
    return float(lit.text) * factor_of(lit.unit)


class _Lowerer:
    """One lowering run: a worklist of (declaration, concrete receiver) to monomorphise."""

    def __init__(self, root: ast.Compilation) -> None:
        self.root = root
        self.model = root.model
        self.functions: dict[ir.FunctionId, ir.Function] = {}
        self.pending: deque[tuple[ast.FuncDecl, str | None, ir.FunctionId]] = deque()
        self.ids: dict[tuple[int, str | None], ir.FunctionId] = {}
        self.objects: list[ir.ObjectDecl] = []

    # --- program and functions -----------------------------------------------------------

    def program(self) -> ir.Program:
        body = self.block(self.root.program.stmt_list, None, None)
        while self.pending:
            decl, this, fid = self.pending.popleft()
            self.functions[fid] = self.function(decl, this, fid)
        groups = self.model.groups
        return ir.Program(
            file=self.root.file,
            robot=self.model.name,
            components=tuple(groups),
            component_joints={name: g.joints for name, g in groups.items()},
            functions=self.functions,
            body=body,
            objects=tuple(self.objects),
        )

    def function_id(self, decl: ast.FuncDecl, this: str | None) -> ir.FunctionId:
        key = (id(decl), this)
        if key not in self.ids:
            params = ",".join(names_.declared_type(p) for p in decl.param_list)
            where = f"@{this}" if this else ""
            fid = f"{decl.name}{where}({params})"
            if fid in self.ids.values():  # overloads differ in types, so this is paranoia
                fid = f"{fid}#{len(self.ids)}"
            self.ids[key] = fid
            self.pending.append((decl, this, fid))
        return self.ids[key]

    def function(self, decl: ast.FuncDecl, this: str | None, fid: ir.FunctionId) -> ir.Function:
        params = tuple(ir.Param(var_id(p), p.name, ir_type(names_.declared_type(p)))
                       for p in decl.param_list)
        return ir.Function(
            id=fid, name=decl.name, component=this, params=params,
            return_type=ir_type(lookup_.return_type(decl)),
            body=self.block(decl.body.stmt_list, decl, this), loc=loc(decl),
        )

    # --- components -----------------------------------------------------------------------

    def receiver(self, use: ast.CompUse, func: ast.FuncDecl | None, this: str | None) -> str:
        """The concrete component a receiver names where it runs (A7: inside a function
        declared on X, `X` means the component the call runs on)."""
        if func is not None and func.receiver is not None and func.receiver.name == use.name \
                and this is not None:
            return this
        component = components_.component_of(use)
        assert component is not None and component.is_concrete, "lowering needs a checked tree"
        return str(component.name)

    # --- statements -----------------------------------------------------------------------

    def block(self, stmts: ast.List[ast.Stmt], func: ast.FuncDecl | None,
              this: str | None) -> tuple[ir.Stmt, ...]:
        out: list[ir.Stmt] = []
        for stmt in stmts:
            lowered = self.stmt(stmt, func, this)
            if lowered is not None:
                out.append(lowered)
        return tuple(out)

    def stmt(self, s: ast.Stmt, func: ast.FuncDecl | None, this: str | None) -> ir.Stmt | None:
        match s:
            case ast.FuncDecl() | ast.IsStmt() | ast.AbstractComp() | ast.AbstractFunc():
                return None  # declarations do not run (A9)
            case ast.VarDecl() if names_.declared_type(s) == "Object" and s.init is not None:
                return self.object_decl(s)
            case ast.VarDecl():
                init = self.expr(s.init, func, this) if s.init is not None else None
                return ir.Declare(var_id(s), s.name, ir_type(names_.declared_type(s)), init,
                                  loc(s))
            case ast.Assign():
                target = names_.decl(s.target)
                assert target is not None
                return ir.Assign(var_id(target), s.target.name,
                                 self.expr(s.expr, func, this), loc(s))
            case ast.CallStmt():
                return self.call_stmt(s.call, func, this)
            case ast.Return():
                return ir.Return(self.expr(s.expr, func, this), loc(s))
            case ast.SyncAfter():
                return self.with_members(
                    [*s.component_list, *s.after_list], func, this,
                    lambda names: ir.Sync(_unique(names[:len(s.component_list)]), loc(s),
                                          _unique(names[len(s.component_list):])))
            case ast.Sync():
                return self.with_members(
                    list(s.component_list), func, this,
                    lambda names: ir.Sync(_unique(names), loc(s)))
            case ast.SyncAll():
                every = tuple(self.model.groups)
                return ir.Sync(every, loc(s), every)
            case ast.If():
                return self.if_stmt(s, func, this)
            case ast.While():
                return ir.While(self.expr(s.cond, func, this),
                                self.block(s.body.stmt_list, func, this), loc(s))
            case ast.Follows():
                return self.with_members(
                    [s.follower, s.master], func, this,
                    lambda names: ir.Follows(names[0], names[1],
                                             self.block(s.body.stmt_list, func, this), loc(s)))
            case ast.Together():
                return self.with_members(
                    list(s.component_list), func, this,
                    lambda names: ir.Together(_unique(names),
                                              self.block(s.body.stmt_list, func, this), loc(s)))
            case ast.Repeat():
                count = self.expr(s.count, func, this) if s.count is not None else None
                return ir.Repeat(count, self.block(s.body.stmt_list, func, this), loc(s))
            case ast.TransformBlock():
                return ir.Transform(self.expr(s.transform, func, this),
                                    self.block(s.body.stmt_list, func, this), loc(s))
        raise AssertionError(f"lowering: unexpected statement {type(s).__name__}")

    def call_stmt(self, call: ast.Call, func: ast.FuncDecl | None,
                  this: str | None) -> ir.Stmt:
        receiver = receivers_.call_receiver(call)
        if receiver is not None and receiver.is_value:
            value = self.receiver_value(call, receiver, func, this)
            args = tuple(self.expr(a, func, this) for a in call.arg_list)
            cases = tuple((m, (self.call_stmt_on(call, m, args, func, this),))
                          for m in self.members(receiver.component))
            return ir.Dispatch(value, cases, loc(call))
        on = self.receiver(call.receiver, func, this) if call.receiver else None
        args = tuple(self.expr(a, func, this) for a in call.arg_list)
        return self.call_stmt_on(call, on, args, func, this)

    def call_stmt_on(self, call: ast.Call, on: str | None, args: tuple[ir.Expr, ...],
                     func: ast.FuncDecl | None, this: str | None) -> ir.Stmt:
        """The statement of a call whose receiver means the concrete component `on`."""
        target, runs_on = self.target_on(call, on)
        if isinstance(target, ast.PredefinedFunc):
            return self.predefined_stmt(call, target, runs_on, args)
        return ir.Call(self.function_id(target, runs_on), args, loc(call))

    def target_on(self, call: ast.Call, on: str | None) -> tuple[ast.FuncDecl, str | None]:
        """The declaration a call runs when its receiver means `on`, and the concrete
        component its body runs on (for a function offered by a subgroup, that subgroup)."""
        found = lookup_.dispatch_target(call, on)
        assert found is not None, "lowering needs a checked tree"
        runs_on = found.runs_on if found.decl.receiver is not None else None
        return found.decl, runs_on

    def members(self, component: str) -> tuple[str, ...]:
        """The concrete components a value of component type `component` may be."""
        return components_.concrete_members(self.root, component)

    def receiver_value(self, call: ast.Call, receiver: receivers_.Receiver,
                       func: ast.FuncDecl | None, this: str | None) -> ir.Expr:
        """The lowered receiver of a call on a component value."""
        if receiver.expr is not None:
            return self.expr(receiver.expr, func, this)
        assert receiver.variable is not None and call.receiver is not None
        return ir.VarRef(var_id(receiver.variable), call.receiver.name, "Component",
                         loc(call.receiver))

    def with_members(self, uses: Sequence[ast.CompUse], func: ast.FuncDecl | None,
                     this: str | None, build: Callable[[tuple[str, ...]], ir.Stmt]) -> ir.Stmt:
        """A statement on components some of which are component values: `build` of the
        concrete names, inside one `Dispatch` per value member (their cases' product)."""
        values: list[tuple[int, receivers_.Receiver]] = []
        for i, use in enumerate(uses):
            found = receivers_.member_receiver(use)
            if found is not None and found.is_value:
                values.append((i, found))
        fixed = [None if any(i == j for j, _ in values) else self.receiver(use, func, this)
                 for i, use in enumerate(uses)]

        def nest(k: int, chosen: list[str | None]) -> ir.Stmt:
            if k == len(values):
                return build(tuple(str(n) for n in chosen))
            index, receiver = values[k]
            assert receiver.variable is not None
            use = uses[index]
            cases = []
            for m in self.members(receiver.component):
                chosen[index] = m
                cases.append((m, (nest(k + 1, chosen),)))
            chosen[index] = None
            value = ir.VarRef(var_id(receiver.variable), use.name, "Component", loc(use))
            return ir.Dispatch(value, tuple(cases), loc(use))

        return nest(0, list(fixed))

    def if_stmt(self, s: ast.If, func: ast.FuncDecl | None, this: str | None) -> ir.If:
        """`if ... else if ... else`: the nested chain as one list of branches."""
        branches: list[tuple[ir.Expr, tuple[ir.Stmt, ...]]] = []
        current: ast.If | None = s
        orelse: tuple[ir.Stmt, ...] = ()
        while current is not None:
            branches.append((self.expr(current.cond, func, this),
                             self.block(current.then.stmt_list, func, this)))
            rest = current.else_
            current = None
            if rest is not None:
                if len(rest.stmt_list) == 1 and isinstance(rest.stmt_list[0], ast.If):
                    current = rest.stmt_list[0]
                else:
                    orelse = self.block(rest.stmt_list, func, this)
        return ir.If(tuple(branches), orelse, loc(s))

    def object_decl(self, s: ast.VarDecl) -> ir.Stmt:
        """An Object variable (B5): a world object of `Program.objects`, and a `Declare` of
        its `ObjectValue`."""
        call = s.init
        assert isinstance(call, ast.Call), "lowering needs a checked tree (objects.py)"
        values = [constants_.const_value(a) for a in call.arg_list]
        pose = values[0]
        assert isinstance(pose, CVectorValue), "lowering needs constant object arguments"
        sizes = tuple(float(cast(float, v)) for v in values[1:])
        x, y, z, roll, pitch, yaw = (float(v) for v in pose.values)
        shape: Literal["box", "cylinder"] = \
            "box" if call.name in ("box", "fixedBox") else "cylinder"
        self.objects.append(ir.ObjectDecl(
            var_id(s), s.name, shape, call.name.startswith("fixed"),
            (x, y, z, roll, pitch, yaw), sizes, loc(s)))
        return ir.Declare(var_id(s), s.name, "Object",
                          ir.Const(ObjectValue(s.name), "Object", loc(call)), loc(s))

    def predefined_stmt(self, call: ast.Call, target: ast.PredefinedFunc, on: str | None,
                        args: tuple[ir.Expr, ...]) -> ir.Stmt:
        """A call statement of a predefined function: a motion, a setter, a print, or a
        getter whose value is unused (it still waits: a hidden `Declare`)."""
        # The predefined declaration names the group that acts: for a function found on a
        # subgroup (`panda_arm_hand.open()`), that is the subgroup.
        component = target.receiver.name if target.receiver is not None else on
        here = loc(call)
        if target.kind == predefined_.PRINT:
            return ir.Print(args, here)
        if target.kind == predefined_.SETTER:
            assert component is not None
            return ir.Setter(component, cast(ir.SetterKind, target.name), args[0], here)
        if target.kind in (predefined_.GETTER, predefined_.LOCATE, predefined_.LENGTH,
                           predefined_.OBJECT):
            value = self.predefined_value(call, target, on, args)
            return ir.Declare(f"_@{here.line}:{here.col}", "_", value.type, value, here)
        assert component is not None
        joints = self.model.groups[component].joints
        if target.kind == predefined_.STATE:
            return ir.Motion(component, "state", None, target.name, joints, here)
        if target.name == "moveTo":
            return ir.Motion(component, "moveTo", args[0], None, joints, here)
        kind = cast(ir.MotionKind, target.name)
        if kind in ("moveVia", "moveArc"):
            return ir.Motion(component, kind, args[-1], None, joints, here, vias=args[:-1])
        if kind == "contactMove":
            force = args[1] if len(args) > 1 else None
            return ir.Motion(component, kind, args[0], None, joints, here, force=force)
        return ir.Motion(component, kind, args[0], None, joints, here)

    def predefined_value(self, call: ast.Call, target: ast.PredefinedFunc, on: str | None,
                         args: tuple[ir.Expr, ...]) -> ir.Expr:
        """A predefined function with a value: `length`, `locate`, a getter."""
        here = loc(call)
        if target.kind == predefined_.LOCATE:
            return ir.Locate(args[0], here)
        if target.kind == predefined_.GETTER:
            component = target.receiver.name if target.receiver is not None else on
            assert component is not None
            return ir.Getter(component, cast(ir.GetterKind, target.name), here,
                             ir_type(lookup_.return_type(target)))
        assert target.kind == predefined_.LENGTH, "objects are lowered by their declaration"
        return ir.Length(args[0], here)

    # --- expressions ----------------------------------------------------------------------

    def expr(self, e: ast.Expr, func: ast.FuncDecl | None, this: str | None) -> ir.Expr:
        """Lower an expression bottom-up with an explicit stack: a sum of thousands of terms
        is as deep as it is long, deeper than Python's recursion limit."""
        done: dict[int, ir.Expr] = {}
        todo: list[tuple[ast.Expr, bool]] = [(e, False)]
        variables = _with_variables(e)
        while todo:
            node, operands_done = todo.pop()
            if operands_done:
                lowered = [done.pop(id(x)) for x in operands(node)]
                done[id(node)] = self.combine(node, lowered, func, this)
                continue
            leaf = self.leaf(node, this, id(node) in variables)
            if leaf is not None:
                done[id(node)] = leaf
                continue
            todo.append((node, True))
            todo.extend((x, False) for x in reversed(operands(node)))
        return done[id(e)]

    def leaf(self, e: ast.Expr, this: str | None, reads_variable: bool = False
             ) -> ir.Expr | None:
        """The lowered form of `e` if it needs none of its operands: a constant (folded by
        `constants`), a number or a variable; else None. An expression that reads a
        variable (`reads_variable`) is not folded, even where its value is known: the
        variable stays in the lowered program (generated code reads it, A8 checks it). Nor
        is a composition (`A << B`): its parts stay constructors (`RotateZ 30 << MirrorY`),
        which generated code prints as such; the value a composition has no unique
        decomposition into."""
        type_ = ir_type(types_.type_of(e))
        value = constants_.const_value(e)
        if value is not None and not isinstance(e, ast.VarUse | ast.Compose) \
                and not reads_variable:
            return ir.Const(value, type_, loc(e))
        match e:
            case ast.NumLit():
                return ir.Const(number_value(e), type_, loc(e))
            case ast.StringLit():
                return ir.Const(e.value, "string", loc(e))
            case ast.VarUse():
                decl = names_.decl(e)
                if decl is None:
                    return self.named_value(e, this)
                return ir.VarRef(var_id(decl), e.name, type_, loc(e))
            case ast.MirrorLit():
                return ir.MakeTransformation(_TRANSFORM[type(e)], None, loc(e))
        return None

    def named_value(self, e: ast.VarUse, this: str | None) -> ir.Expr:
        """A name no variable declares: a component value or a prelude direction. An
        abstract component (allowed only inside a function on it) is the running one."""
        if names_.names_component(e):
            name = e.name
            if not components_.components(self.root)[name].is_concrete:
                assert this is not None, "lowering needs a checked tree"
                name = this
            return ir.Const(ComponentValue(name), "Component", loc(e))
        return ir.Const(prelude_.DIRECTIONS[e.name], "CVector", loc(e))

    def combine(self, e: ast.Expr, args: list[ir.Expr], func: ast.FuncDecl | None,
                this: str | None) -> ir.Expr:
        """The lowered form of `e` from its lowered `operands`."""
        type_ = ir_type(types_.type_of(e))
        here = loc(e)
        match e:
            case ast.Call():
                return self.call_value(e, tuple(args), func, this, type_)
            case ast.Compare():
                return ir.Compare(_COMPARE[type(e)], args[0], args[1], here)
            case ast.Logic():
                return ir.Logic("&&" if isinstance(e, ast.And) else "||", args[0], args[1], here)
            case ast.Not():
                return ir.Not(args[0], here)
            case ast.Field():
                return ir.Field(args[0], cast(ir.CVectorField, e.name), here)
            case ast.PoseLit():
                return ir.MakeTransformation("Pose", args[0], here)
            case ast.CVectorLit():
                return ir.MakeCVector(tuple(args), here)
            case ast.JVectorLit():
                return ir.MakeJVector(tuple(args), here)
            case ast.Neg():
                return ir.Unary("-", args[0], type_, here)
            case ast.Binary():
                return ir.Binary(_BINARY[type(e)], args[0], args[1], type_, here)
            case ast.ScaleLit():
                return ir.MakeTransformation("Scale", args[0], here)
            case ast.TranslateLit():
                return ir.MakeTransformation("Translate", args[0], here)
            case ast.RotateLit():
                return ir.MakeTransformation(_TRANSFORM[type(e)], args[0], here)
        raise AssertionError(f"lowering: unexpected expression {type(e).__name__}")

    def call_value(self, call: ast.Call, args: tuple[ir.Expr, ...],
                   func: ast.FuncDecl | None, this: str | None,
                   type_: ir.TypeName) -> ir.Expr:
        receiver = receivers_.call_receiver(call)
        if receiver is not None and receiver.is_value:
            value = self.receiver_value(call, receiver, func, this)
            cases = tuple((m, self.call_value_on(call, m, args, type_))
                          for m in self.members(receiver.component))
            return ir.DispatchValue(value, cases, type_, loc(call))
        on = self.receiver(call.receiver, func, this) if call.receiver else None
        return self.call_value_on(call, on, args, type_)

    def call_value_on(self, call: ast.Call, on: str | None, args: tuple[ir.Expr, ...],
                      type_: ir.TypeName) -> ir.Expr:
        target, runs_on = self.target_on(call, on)
        if isinstance(target, ast.PredefinedFunc):
            return self.predefined_value(call, target, runs_on, args)
        return ir.CallValue(self.function_id(target, runs_on), args, type_, loc(call))


def _with_variables(e: ast.Expr) -> set[int]:
    """The ids of the nodes of `e` whose value reads a declared variable (iterative: any
    depth; each node once)."""
    order: list[ast.Expr] = []
    stack = [e]
    while stack:
        node = stack.pop()
        order.append(node)
        stack.extend(operands(node))
    found: set[int] = set()
    for node in reversed(order):  # operands before the expressions holding them
        if (isinstance(node, ast.VarUse) and names_.decl(node) is not None) \
                or any(id(x) in found for x in operands(node)):
            found.add(id(node))
    return found


def operands(e: ast.Expr) -> list[ast.Expr]:
    """The sub-expressions of `e` that lowering turns into operands, in source order."""
    match e:
        case ast.Call():
            return list(e.arg_list)
        case ast.CVectorLit() | ast.JVectorLit():
            return list(e.element_list)
        case ast.Neg() | ast.Not():
            return [e.operand]
        case ast.Field():
            return [e.target]
        case ast.PoseLit():
            return [e.frame]
        case ast.Binary():
            return [e.left, e.right]
        case ast.ScaleLit():
            return [e.factor]
        case ast.TranslateLit():
            return [e.offset]
        case ast.RotateLit():
            return [e.angle]
    return []


_COMPARE: dict[type, ir.CompareOp] = {ast.Eq: "==", ast.Ne: "!=", ast.Lt: "<", ast.Le: "<=",
                                      ast.Gt: ">", ast.Ge: ">="}
_BINARY: dict[type, ir.BinaryOp] = {ast.Add: "+", ast.Sub: "-", ast.Mul: "*", ast.Div: "/",
                            ast.Compose: "<<"}
_TRANSFORM: dict[type, ir.TransformationKind] = {
    ast.MirrorXLit: "MirrorX", ast.MirrorYLit: "MirrorY", ast.MirrorZLit: "MirrorZ",
    ast.RotateXLit: "RotateX", ast.RotateYLit: "RotateY", ast.RotateZLit: "RotateZ",
}


def _unique(names: Sequence[str]) -> tuple[str, ...]:
    """The names in order, each once (`sync [a left_arm]` with `a` holding left_arm)."""
    return tuple(dict.fromkeys(names))


def lower(root: ast.Compilation) -> ir.Program:
    """The lowered program of an analysed, error-free compilation."""
    return _Lowerer(root).program()
