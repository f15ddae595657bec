"""Lowering: the analysed AST of an error-free program -> `rdsl.ir.program.Program`.

What the back ends get (`ir/program.py`): calls resolved, functions on abstract
components monomorphised (one copy per concrete receiver, the receiver name replaced by the
component the call runs on), every motion with its concrete component and joints, unit
suffixes applied (metres, degrees), statically known values folded to constants.

Lowering is a pure function of the tree: it reads attributes of the other aspects
(`function_lookup.dispatch`, `name_binding.decl`, `types.type_of`, `constants.const_value`,
`components.component_of`) and builds plain data; it reports nothing, because it only runs on
programs without errors.
"""

from __future__ import annotations

from collections import deque
from typing import cast

from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as lookup_
from rdsl.analysis import name_binding as names_
from rdsl.analysis import types as types_
from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import Node
from rdsl.ir import program as ir
from rdsl.ir.units import factor_of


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
        )

    def function_id(self, decl: ast.FuncDecl, this: str | None) -> ir.FunctionId:
        key = (id(decl), this)
        if key not in self.ids:
            params = ",".join(p.type.name for p in decl.param_list)
            where = f"@{this}" if this else ""
            fid = f"{decl.name}{where}({params})"
            if fid in self.ids.values():  # overloads differ in types, so this is paranoia
                fid = f"{fid}#{len(self.ids)}"
            self.ids[key] = fid
            self.pending.append((decl, this, fid))
        return self.ids[key]

    def function(self, decl: ast.FuncDecl, this: str | None, fid: ir.FunctionId) -> ir.Function:
        params = tuple(ir.Param(var_id(p), p.name, cast(ir.TypeName, p.type.name))
                       for p in decl.param_list)
        return ir.Function(
            id=fid, name=decl.name, component=this, params=params,
            return_type=cast(ir.TypeName, decl.return_type.name),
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
            case ast.FuncDecl() | ast.IsStmt():
                return None  # declarations do not run (A9)
            case ast.VarDecl():
                init = self.expr(s.init, func, this) if s.init is not None else None
                return ir.Declare(var_id(s), s.name, cast(ir.TypeName, s.type.name), init,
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
            case ast.Sync():
                return ir.Sync(tuple(self.receiver(u, func, this) for u in s.component_list),
                               loc(s))
            case ast.Repeat():
                count = self.expr(s.count, func, this) if s.count is not None else None
                return ir.Repeat(count, self.block(s.body.stmt_list, func, this), loc(s))
            case ast.TransformBlock():
                return ir.Transform(self.expr(s.transform, func, this),
                                    self.block(s.body.stmt_list, func, this), loc(s))
        raise AssertionError(f"lowering: unexpected statement {type(s).__name__}")

    def call_stmt(self, call: ast.Call, func: ast.FuncDecl | None,
                  this: str | None) -> ir.Stmt:
        target, runs_on = self.target(call, func, this)
        if isinstance(target, ast.PredefinedFunc):
            return self.motion(call, target, runs_on, func, this)
        args = tuple(self.expr(a, func, this) for a in call.arg_list)
        return ir.Call(self.function_id(target, runs_on), args, loc(call))

    def target(self, call: ast.Call, func: ast.FuncDecl | None,
               this: str | None) -> tuple[ast.FuncDecl, str | None]:
        """The declaration a call runs and the concrete component its body runs on (for a
        function offered by a subgroup, that subgroup: A6)."""
        receiver = self.receiver(call.receiver, func, this) if call.receiver else None
        found = lookup_.dispatch_target(call, receiver)
        assert found is not None, "lowering needs a checked tree"
        runs_on = found.runs_on if found.decl.receiver is not None else None
        return found.decl, runs_on

    def motion(self, call: ast.Call, target: ast.PredefinedFunc, receiver: str | None,
               func: ast.FuncDecl | None, this: str | None) -> ir.Motion:
        # The predefined declaration names the group that moves: for a function found on a
        # subgroup (`panda_arm_hand.open()`), that is the subgroup.
        component = target.receiver.name if target.receiver is not None else receiver
        assert component is not None
        joints = self.model.groups[component].joints
        if target.name == "moveTo":
            value = self.expr(call.arg_list[0], func, this)
            return ir.Motion(component, "moveTo", value, None, joints, loc(call))
        return ir.Motion(component, "state", None, target.name, joints, loc(call))

    # --- expressions ----------------------------------------------------------------------

    def expr(self, e: ast.Expr, func: ast.FuncDecl | None, this: str | None) -> ir.Expr:
        """Lower an expression bottom-up with an explicit stack: a sum of thousands of terms
        is as deep as it is long, deeper than Python's recursion limit."""
        done: dict[int, ir.Expr] = {}
        todo: list[tuple[ast.Expr, bool]] = [(e, False)]
        while todo:
            node, operands_done = todo.pop()
            if operands_done:
                lowered = [done.pop(id(x)) for x in operands(node)]
                done[id(node)] = self.combine(node, lowered, func, this)
                continue
            leaf = self.leaf(node)
            if leaf is not None:
                done[id(node)] = leaf
                continue
            todo.append((node, True))
            todo.extend((x, False) for x in reversed(operands(node)))
        return done[id(e)]

    def leaf(self, e: ast.Expr) -> ir.Expr | None:
        """The lowered form of `e` if it needs none of its operands: a constant (folded by
        `constants`), a number or a variable; else None."""
        type_ = cast(ir.TypeName, types_.type_of(e))
        value = constants_.const_value(e)
        if value is not None and not isinstance(e, ast.VarUse):
            return ir.Const(value, type_, loc(e))
        match e:
            case ast.NumLit():
                return ir.Const(number_value(e), type_, loc(e))
            case ast.VarUse():
                decl = names_.decl(e)
                assert decl is not None
                return ir.VarRef(var_id(decl), e.name, type_, loc(e))
            case ast.MirrorLit():
                return ir.MakeTransformation(_TRANSFORM[type(e)], None, loc(e))
        return None

    def combine(self, e: ast.Expr, args: list[ir.Expr], func: ast.FuncDecl | None,
                this: str | None) -> ir.Expr:
        """The lowered form of `e` from its lowered `operands`."""
        type_ = cast(ir.TypeName, types_.type_of(e))
        here = loc(e)
        match e:
            case ast.Call():
                return self.call_value(e, tuple(args), func, this, type_)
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
        target, runs_on = self.target(call, func, this)
        if isinstance(target, ast.PredefinedFunc):  # the one predefined function with a value
            return ir.Length(args[0], loc(call))
        return ir.CallValue(self.function_id(target, runs_on), args, type_, loc(call))


def operands(e: ast.Expr) -> list[ast.Expr]:
    """The sub-expressions of `e` that lowering turns into operands, in source order."""
    match e:
        case ast.Call():
            return list(e.arg_list)
        case ast.CVectorLit() | ast.JVectorLit():
            return list(e.element_list)
        case ast.Neg():
            return [e.operand]
        case ast.Binary():
            return [e.left, e.right]
        case ast.ScaleLit():
            return [e.factor]
        case ast.TranslateLit():
            return [e.offset]
        case ast.RotateLit():
            return [e.angle]
    return []


_BINARY: dict[type, ir.BinaryOp] = {ast.Add: "+", ast.Sub: "-", ast.Mul: "*", ast.Div: "/",
                            ast.Compose: "<<"}
_TRANSFORM: dict[type, ir.TransformationKind] = {
    ast.MirrorXLit: "MirrorX", ast.MirrorYLit: "MirrorY", ast.MirrorZLit: "MirrorZ",
    ast.RotateXLit: "RotateX", ast.RotateYLit: "RotateY", ast.RotateZLit: "RotateZ",
}


def lower(root: ast.Compilation) -> ir.Program:
    """The lowered program of an analysed, error-free compilation."""
    return _Lowerer(root).program()
