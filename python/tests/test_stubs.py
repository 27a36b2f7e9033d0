"""The type stubs (python/rbcsph/*.pyi) name what the module has: every function, class, method
and property of a stub exists in the module, and every public name of the module is in a stub."""
import ast

import pytest

import rbcsph
from conftest import SOURCE

STUBS = SOURCE / "python" / "rbcsph"
SKIP = {"StrPath", "Overrides", "Ring", "Energies", "RelaxResult"}  # type aliases and TypedDicts


def declared(path):
    tree = ast.parse(path.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name not in SKIP:
            members = set()
            if isinstance(node, ast.ClassDef):
                for item in node.body:
                    if isinstance(item, ast.FunctionDef):
                        members.add(item.name)
                    elif isinstance(item, ast.AnnAssign):
                        members.add(item.target.id)
            names[node.name] = members
    return names


@pytest.mark.parametrize("stub,module", [("__init__.pyi", rbcsph), ("membrane.pyi", rbcsph.membrane)],
                         ids=["rbcsph", "membrane"])
def test_stubs_match_the_module(stub, module):
    names = declared(STUBS / stub)
    for name, members in names.items():
        assert hasattr(module, name), f"{stub}: {name} is not in the module"
        for m in members - {"__init__"}:
            assert hasattr(getattr(module, name), m), f"{stub}: {name}.{m} is not in the module"
    public = {n for n in dir(module) if not n.startswith("_") and n not in ("membrane", "git_commit")}
    assert public - set(names) == set(), f"{stub}: not declared"
