"""The type stubs (fcgrasp/__init__.pyi) describe the module as it is: every public function and
class, with the same parameters in the same order and the same defaults."""
import ast
import os
import re

import fcgrasp


def stub_tree():
    path = os.path.join(os.path.dirname(fcgrasp.__file__), "__init__.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def runtime_parameters(function):
    """(name, default text) of each parameter, from pybind11's signature line."""
    signature = function.__doc__.split("\n")[0]
    inside = signature[signature.index("(") + 1:signature.rindex(") ->")]
    parameters = []
    for part in re.split(r",\s*(?![^()\[\]]*[)\]])", inside):
        part = part.strip()
        if part in ("*", ""):
            continue
        name, _, rest = part.partition(":")
        default = rest.split("=", 1)[1].strip() if "=" in rest else None
        parameters.append((name.strip(), default))
    return parameters


def stub_parameters(node):
    args = node.args
    names = [a.arg for a in args.args + args.kwonlyargs]
    defaults = [None] * (len(args.args) - len(args.defaults)) + list(args.defaults) + \
        list(args.kw_defaults)
    return [(n, None if d is None else ast.literal_eval(d)) for n, d in zip(names, defaults)]


def test_every_public_name_is_in_the_stubs():
    tree = stub_tree()
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in fcgrasp.__all__ if not n.startswith("__")}
    assert declared == public


def test_stub_signatures_match_the_module():
    for node in stub_tree().body:
        if not isinstance(node, ast.FunctionDef):
            continue
        runtime = runtime_parameters(getattr(fcgrasp, node.name))
        stub = stub_parameters(node)
        assert [n for n, _ in stub] == [n for n, _ in runtime], node.name
        for (name, stub_default), (_, runtime_default) in zip(stub, runtime):
            if runtime_default is None or runtime_default == "None":
                assert stub_default is None, (node.name, name)
            else:
                assert stub_default == ast.literal_eval(runtime_default), (node.name, name)


def test_docstrings_cite_the_paper():
    assert "prop. 7" in fcgrasp.plan.__doc__ and "section VI" in fcgrasp.plan.__doc__
    assert "eq. 4" in fcgrasp.PlanResult.basis_quality.__doc__
    assert "Ferrari-Canny" in fcgrasp.epsilon.__doc__
