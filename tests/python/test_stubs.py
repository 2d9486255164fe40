"""python/tangent/__init__.pyi against the module: the same classes, members, kinds (property,
read-only or not, static method, method) and parameters (names, order, which have defaults), so
the stubs editors read cannot drift from what the bindings define."""
import ast
import os

import pytest

import tangent
from tangent import _tangent

STUB = os.path.join(os.path.dirname(tangent.__file__), "__init__.pyi")


def stub_tree():
    return ast.parse(open(STUB).read())


def split_top_level(text):
    parts, depth, current = [], 0, ""
    for ch in text:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += ch
    if current.strip():
        parts.append(current)
    return [p.strip() for p in parts]


def runtime_params(obj, name):
    """[(name, has_default)] from pybind11's signature line, self left out."""
    doc = obj.__doc__ or ""
    line = next(l for l in doc.splitlines() if l.startswith(name + "("))
    inner = line[len(name) + 1:line.rindex(") ->")]
    out = []
    for p in split_top_level(inner):
        pname = p.split(":")[0].split("=")[0].strip()
        if pname != "self":
            out.append((pname, "=" in p))
    return out


def stub_params(fn):
    args = fn.args.args
    defaults = [None] * (len(args) - len(fn.args.defaults)) + list(fn.args.defaults)
    return [(a.arg, d is not None) for a, d in zip(args, defaults) if a.arg != "self"]


def stub_classes():
    return {n.name: n for n in stub_tree().body if isinstance(n, ast.ClassDef)}


def decorators(fn):
    return {d.id for d in fn.decorator_list if isinstance(d, ast.Name)}


def test_module_names_match():
    tree = stub_tree()
    names = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert names == set(tangent.__all__)


@pytest.mark.parametrize("cls_name", sorted(n for n in tangent.__all__ if isinstance(getattr(tangent, n), type)))
def test_class_members_match(cls_name):
    node = stub_classes()[cls_name]
    cls = getattr(_tangent, cls_name)
    if cls_name == "Error":
        assert issubclass(cls, ValueError)
        return
    runtime = {n: v for n, v in vars(cls).items() if not n.startswith("_")}
    stubbed = {}
    for item in node.body:
        if isinstance(item, ast.AnnAssign):
            stubbed[item.target.id] = ("attribute", None)
        elif isinstance(item, ast.FunctionDef):
            stubbed[item.name] = ("function", item)
    assert set(stubbed) - {"__init__", "__len__"} == set(runtime), cls_name
    for name, (kind, fn) in stubbed.items():
        if name in ("__init__", "__len__"):
            assert name in vars(cls), f"{cls_name}.{name}"
            if name == "__init__":
                assert stub_params(fn) == runtime_params(vars(cls)["__init__"], "__init__"), f"{cls_name}.__init__"
            continue
        value = runtime[name]
        if kind == "attribute":
            # writable properties, or the values of an enum
            assert isinstance(value, cls) or (isinstance(value, property) and value.fset is not None), f"{cls_name}.{name}"
        elif "property" in decorators(fn):
            assert isinstance(value, property) and value.fset is None, f"{cls_name}.{name} is not a read-only property"
        elif "staticmethod" in decorators(fn):
            assert isinstance(value, staticmethod), f"{cls_name}.{name} is not static"
            assert stub_params(fn) == runtime_params(getattr(cls, name), name), f"{cls_name}.{name}"
        else:
            assert callable(value) and not isinstance(value, (property, staticmethod)), f"{cls_name}.{name}"
            assert stub_params(fn) == runtime_params(value, name), f"{cls_name}.{name}"


@pytest.mark.parametrize("fn_name", sorted(n for n in tangent.__all__ if not isinstance(getattr(tangent, n), type)))
def test_function_signatures_match(fn_name):
    fn = next(n for n in stub_tree().body if isinstance(n, ast.FunctionDef) and n.name == fn_name)
    assert stub_params(fn) == runtime_params(getattr(_tangent, fn_name), fn_name)


def test_every_binding_has_a_docstring_or_is_self_explanatory():
    # the classes people start from explain themselves in help()
    for name in ("Filter", "PolicyRunner", "CartesianPolicy", "ConstraintSet", "RobotModel", "SphereCover", "Camera",
                 "SceneResult", "FilterStep"):
        assert len(getattr(tangent, name).__doc__ or "") > 20, name
    assert "dq_safe" in tangent.Filter.step.__doc__
    assert "(count, action_dim)" in tangent.PolicyRunner.submit.__doc__
