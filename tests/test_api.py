"""The public surface: names, docstrings, help(), doctests, and the stub of auv._auv."""

from __future__ import annotations

import ast
import doctest
import inspect
import pydoc
import re
import subprocess
import sys
from importlib import resources
from pathlib import Path
from types import ModuleType
from typing import Any, Callable

import auv
import auv._auv
import auv.control
import auv.controllers
import auv.errors
import auv.guidance
import auv.ivp
import auv.plot
import auv.reference
import auv.simulation
import auv.transforms
import numpy as np
import pytest

PUBLIC_MODULES = [
    auv,
    auv.errors,
    auv.transforms,
    auv.ivp,
    auv.simulation,
    auv.reference,
    auv.controllers,
    auv.control,
    auv.guidance,
    auv.plot,
]
FUNCTIONS = [getattr(auv.transforms, name) for name in auv.transforms.__all__]
# Public functions beyond the transforms: full numpydoc, every parameter documented.
DOCUMENTED = [
    auv.integrate,
    auv.simulate,
    auv.simulate_many,
    auv.make_scenario,
    auv.monte_carlo,
    auv.control.flat_system,
    auv.control.flat_state,
    auv.control.flat_reference,
]
PARTS = [
    auv.reference.Sinusoid,
    auv.reference.StraightLine,
    auv.reference.Helix,
    auv.reference.Waypoints,
    auv.reference.FlatReference,
    auv.controllers.ApproximateLinearization,
    auv.controllers.DynamicFeedbackLinearization,
    auv.controllers.TimeVaryingPointStabilization,
]
PLOTS = [getattr(auv.plot, name) for name in auv.plot.__all__ if callable(getattr(auv.plot, name))]


@pytest.mark.parametrize("module", PUBLIC_MODULES, ids=lambda m: m.__name__)
def test_all_lists_existing_names(module: ModuleType) -> None:
    assert module.__all__, module.__name__
    for name in module.__all__:
        assert hasattr(module, name), f"{module.__name__}.{name}"
    assert module.__doc__


def test_import_auv_gives_the_transforms_submodule() -> None:
    assert auv.transforms.to_chained(np.zeros((3, 6))).shape == (3, 6)
    assert set(auv.transforms.__all__) == {
        "to_chained",
        "from_chained",
        "chained_inputs",
        "body_inputs",
        "to_power",
        "from_power",
    }


def sections(doc: str) -> dict[str, str]:
    """numpydoc sections of a docstring: title → body."""
    doc = inspect.cleandoc(doc)
    parts = re.split(r"^(\w[\w ]*)\n-{3,}\n", doc, flags=re.MULTILINE)
    return {parts[i].strip(): parts[i + 1] for i in range(1, len(parts) - 1, 2)}


@pytest.mark.parametrize("f", FUNCTIONS, ids=lambda f: f.__name__)
def test_every_public_function_has_a_numpydoc_docstring(f: Callable[..., Any]) -> None:
    doc = inspect.getdoc(f)
    assert doc, f
    found = sections(doc)
    for title in ("Parameters", "Returns", "Raises", "See Also", "Examples"):
        assert title in found, f"{f} lacks {title}"
    assert re.search(r"eq(s)?\. \(?\d\.\d\d", doc), "docstring must cite the book's equation"
    for name in inspect.signature(f).parameters:
        assert re.search(rf"^{name} : ", found["Parameters"], flags=re.MULTILINE), name


@pytest.mark.parametrize("f", FUNCTIONS, ids=lambda f: f.__name__)
def test_help_reads_well(f: Callable[..., Any]) -> None:
    text = pydoc.plain(pydoc.render_doc(f))
    name = f.__name__
    params = ", ".join(inspect.signature(f).parameters)
    assert f"{name}({params.split(', ')[0]}" in text
    assert "Parameters" in text and "Examples" in text and "NDArray" in text


@pytest.mark.parametrize("f", FUNCTIONS, ids=lambda f: f.__name__)
def test_python_signature_matches_the_extension(f: Callable[..., Any]) -> None:
    compiled = getattr(auv._auv, f.__name__)
    assert compiled.__doc__
    assert list(inspect.signature(compiled).parameters) == list(inspect.signature(f).parameters)


def documented_names(section: str) -> set[str]:
    names = set()
    for m in re.finditer(r"^(\*{0,2}\w+)(?:, (\w+))* : ", section, flags=re.MULTILINE):
        names.add(m.group(1))
    for line in section.splitlines():
        if re.match(r"^\*\*\w+$", line):
            names.add(line)
    return names


def parameter_names(f: Callable[..., Any]) -> list[str]:
    out = []
    for p in inspect.signature(f).parameters.values():
        if p.name == "self":
            continue
        out.append(("**" if p.kind is p.VAR_KEYWORD else "") + p.name)
    return out


@pytest.mark.parametrize("f", DOCUMENTED, ids=lambda f: f.__name__)
def test_other_public_functions_have_full_numpydoc(f: Callable[..., Any]) -> None:
    doc = inspect.getdoc(f)
    assert doc, f
    found = sections(doc)
    for title in ("Parameters", "Returns", "Raises", "See Also", "Examples"):
        assert title in found, f"{f.__name__} lacks {title}"
    documented = documented_names(found["Parameters"])
    for name in parameter_names(f):
        assert name in documented, f"{f.__name__}: {name} is not documented"


@pytest.mark.parametrize("cls", PARTS, ids=lambda c: c.__name__)
def test_scenario_parts_document_their_parameters(cls: type) -> None:
    doc = inspect.getdoc(cls)
    assert doc
    found = sections(doc)
    for title in ("Parameters", "Raises", "Examples"):
        assert title in found, f"{cls.__name__} lacks {title}"
    documented = documented_names(found["Parameters"])
    for name in parameter_names(cls.__init__):
        assert name in documented, f"{cls.__name__}: {name} is not documented"
    assert re.search(r"(§|eqs?\. )\(?\d\.\d", inspect.getdoc(cls) or ""), cls


@pytest.mark.parametrize("f", PLOTS, ids=lambda f: f.__name__)
def test_plot_functions_document_parameters_and_returns(f: Callable[..., Any]) -> None:
    found = sections(inspect.getdoc(f) or "")
    assert "Parameters" in found and "Returns" in found, f
    documented = documented_names(found["Parameters"])
    assert set(parameter_names(f)) <= documented, f


@pytest.mark.parametrize(
    "call",
    [
        lambda: auv.simulate_many([], thread=2),
        lambda: auv.make_scenario(controler=None),
        lambda: auv.simulate(controller=None, bogus=1),
        lambda: auv._auv.simulate(auv.Scenario.builtin("book-4.3"), rtoll=1.0),
    ],
)
def test_unknown_keyword_arguments_raise(call: Callable[[], Any]) -> None:
    with pytest.raises(TypeError):
        call()


def test_unknown_integrate_options_warn_as_scipy_does() -> None:
    # solve_ivp passes **options to the solver, which ignores unknown ones with a warning.
    with pytest.warns(UserWarning, match="`rtoll`"):
        auv.integrate(lambda t, y: y, (0, 1), [1.0], rtoll=1e-3)


def test_help_of_simulate_reads_well() -> None:
    text = pydoc.plain(pydoc.render_doc(auv.simulate))
    assert "simulate(scenario" in text and "SingularityError" in text and "Examples" in text


@pytest.mark.parametrize("module", PUBLIC_MODULES, ids=lambda m: m.__name__)
def test_docstring_examples_run(module: ModuleType) -> None:
    if module is auv.plot:
        pytest.importorskip("matplotlib").use("Agg")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
    if module not in (auv.errors, auv.plot):
        assert result.attempted > 0


def stub_names() -> dict[str, ast.AST]:
    source = (resources.files("auv") / "_auv.pyi").read_text(encoding="utf-8")
    names: dict[str, ast.AST] = {}
    for node in ast.parse(source).body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = node
    return names


def exported_names() -> set[str]:
    dunder = re.compile(r"^__\w+__$")
    return {n for n in dir(auv._auv) if not dunder.match(n)} | {"__version__"}


def test_stub_lists_every_name_the_extension_exports() -> None:
    assert set(stub_names()) == exported_names()


def test_stub_all_matches_the_extension_all() -> None:
    source = (resources.files("auv") / "_auv.pyi").read_text(encoding="utf-8")
    (stub_all,) = [
        ast.literal_eval(node.value)
        for node in ast.parse(source).body
        if isinstance(node, ast.Assign)
        and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)
    ]
    assert sorted(stub_all) == sorted(auv._auv.__all__) == sorted(exported_names())


def test_stub_function_parameters_match_the_extension() -> None:
    for name, node in stub_names().items():
        if isinstance(node, ast.FunctionDef):
            stub_params = [a.arg for a in node.args.args + node.args.kwonlyargs]
            real = inspect.signature(getattr(auv._auv, name)).parameters
            assert stub_params == list(real), name


def test_stub_exception_bases_match_the_extension() -> None:
    for name, node in stub_names().items():
        if isinstance(node, ast.ClassDef):
            cls = getattr(auv._auv, name)
            bases = [b.id for b in node.bases if isinstance(b, ast.Name)] or ["object"]
            assert bases == [b.__name__ for b in cls.__bases__], name


def test_mypy_stubtest_finds_no_mismatch(tmp_path: Path) -> None:
    pytest.importorskip("mypy.stubtest")
    run = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "auv._auv"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
