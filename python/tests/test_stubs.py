"""The stubs cover every public name and every option, so that an editor completes and
explains every call."""

import ast
import inspect
import pathlib
import typing

import pytest

import handstand
import handstand._handstand as native

PACKAGE = pathlib.Path(handstand.__file__).parent


def stub(name):
    return ast.parse((PACKAGE / name).read_text())


def defined(tree):
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, ast.ImportFrom):
            for a in node.names:
                names[a.asname or a.name] = node
        elif isinstance(node, (ast.AnnAssign, ast.Assign)):
            targets = [node.target] if isinstance(node, ast.AnnAssign) else node.targets
            names.update({t.id: node for t in targets if isinstance(t, ast.Name)})
    return names


def test_typed_package_files_are_installed():
    assert (PACKAGE / "py.typed").exists()


def test_all_lists_every_public_name():
    """``__all__`` names what the module defines or re-exports from the native half, and no
    more: not the typing helpers or modules it imports."""
    tree = ast.parse(pathlib.Path(handstand.__file__).read_text())
    public = {n for n in defined(tree) if not n.startswith("_")}
    imported = {a.asname or a.name for node in tree.body if isinstance(node, (ast.Import, ast.ImportFrom))
                and getattr(node, "module", None) != "_handstand" for a in node.names}
    assert set(handstand.__all__) == (public - imported) | {"__version__"}
    assert len(handstand.__all__) == len(set(handstand.__all__))
    for name in handstand.__all__:
        assert hasattr(handstand, name), name


def test_every_public_name_has_a_stub():
    names = defined(stub("__init__.pyi"))
    assert set(handstand.__all__) <= set(names)
    for name in handstand.__all__:
        # The version string and the type aliases (PathLike, SubjectLike) carry no docstring.
        if name != "__version__" and typing.get_origin(getattr(handstand, name)) is not typing.Union:
            assert getattr(handstand, name).__doc__, name


@pytest.mark.parametrize(
    "function, command",
    [("read_trial", "read_trial"), ("analyze", "analyze"), ("analyze_many", "analyze"),
     ("simulate", "simulate"), ("optimize", "optimize"), ("strength", "strength"), ("study", "study")],
)
def test_every_option_is_a_stub_keyword(function, command):
    node = defined(stub("__init__.pyi"))[function]
    keywords = {a.arg for a in node.args.args + node.args.kwonlyargs}
    assert set(native.option_names(command)) <= keywords
    assert ast.get_docstring(node)


def test_every_native_member_has_a_stub():
    classes = {n.name: n for n in stub("_handstand.pyi").body if isinstance(n, ast.ClassDef)}
    for cls in [handstand.Trial, handstand.Subject, handstand.Analysis]:
        body = {n.name if hasattr(n, "name") else n.target.id for n in classes[cls.__name__].body
                if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
        public = {m for m in dir(cls) if not m.startswith("_")}
        assert public <= body, cls
        for m in public:
            assert inspect.getdoc(getattr(cls, m)), f"{cls.__name__}.{m}"
    functions = {n.name for n in stub("_handstand.pyi").body if isinstance(n, ast.FunctionDef)}
    assert {m for m in dir(native) if inspect.isbuiltin(getattr(native, m))} <= functions
