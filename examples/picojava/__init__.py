"""PicoJava built with the rdsl framework: the proof that the framework is general.

    from examples.picojava import build_tree, decl, errors
    program = build_tree(["Program", [["VarDecl", "b", ["Use", "boolean"]],
                                      ["AssignStmt", ["Use", "b"], ["Use", "c"]]]])
    errors(program)   # one diagnostic: cannot find symbol c

Importing the package weaves its aspects (name_analysis, type_analysis) into the node
classes generated from picojava.ast (nodes.py, checked in). It works as `examples.picojava`
from the repository root and as `picojava` with examples/ on sys.path.
"""

from rdsl.aspects import Language, weave

from . import name_analysis, nodes, type_analysis
from .build import DescriptionError, build_tree, id_uses
from .name_analysis import decl, errors, lookup, remote_lookup, superclass_decl, type_decl
from .type_analysis import is_subtype_of, type_errors, type_of

LANGUAGE: Language = weave(nodes, name_analysis, type_analysis)

__all__ = [
    "LANGUAGE",
    "DescriptionError",
    "build_tree",
    "decl",
    "errors",
    "id_uses",
    "is_subtype_of",
    "lookup",
    "nodes",
    "remote_lookup",
    "superclass_decl",
    "type_decl",
    "type_errors",
    "type_of",
]
