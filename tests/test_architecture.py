"""Layout rules of the package (docs/conventions.md, house style):

* stage order design -> geometry -> tca -> ltca -> mesh -> response -> linear | mbs ->
  planning -> post -> studies -> plotting -> report -> cli, with errors/units/progress (and
  results above them) as the base: a module imports only its own stage or earlier ones,
  and linear and mbs (one rank) never import each other;
* exudyn only in mbs/, matplotlib only in plotting/ (lazily);
* one exception to the order: a result's ``plot(ax=None)`` method may import
  ``hypoid_exu.plotting`` lazily, in its own body (every result plots itself).

Imports are read with ``ast`` from every module, at any depth (lazy imports inside
functions count), relative ones resolved against the module's package, plus
``importlib.import_module("...")`` calls with a constant name.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from collections.abc import Set as AbstractSet
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "hypoid_exu"
ROOT = "hypoid_exu"

#: stage -> rank; equal ranks are siblings that must not import each other; the result
#: base (save/load of every result) raises the errors of the base, so it ranks just above
STAGE_RANK: dict[str, float] = {
    "errors": 0, "units": 0, "progress": 0, "results": 0.5,
    "design": 1, "geometry": 2, "tca": 3, "ltca": 4, "mesh": 5,
    # the recorded time response: data written by mbs, read by post and later, no exudyn
    "response": 5.5,
    "linear": 6, "mbs": 6,
    # run planning from the linear model, before the runs (the studies) happen
    "planning": 6.5,
    "post": 7, "studies": 8, "plotting": 9, "report": 10, "cli": 11,
}
#: stage -> earlier stages it must not import either: planning plans the Exudyn runs from
#: the linear model before they happen, post analyses time data and the linear module with
#: numpy/scipy; both are used without exudyn
FORBIDDEN: dict[str, set[str]] = {"planning": {"mbs"}, "post": {"mbs"}}
#: (module, imported module) pairs allowed to break the order: none
KNOWN_EXCEPTIONS: set[tuple[str, str]] = set()
#: the top-level package re-exports the public API of every stage: it may import any
#: stage, and no stage may import it (that would be an import of every stage)
FACADE = ROOT


def module_name(path: Path, root: Path = PACKAGE) -> str:
    """Dotted name of a module file of the package (``hypoid_exu.mbs.model``)."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join([ROOT, *parts])


def from_target(node: ast.ImportFrom, package: str) -> str:
    """Absolute name of the module of ``from X import ...`` in ``package`` (relative
    ones resolved: one dot is the package itself)."""
    if not node.level:
        return node.module or ""
    base = package.split(".")
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))



def _targets(node: ast.AST, package: str) -> set[str]:
    """Absolute names of the modules one import node (or importlib call) imports."""
    if isinstance(node, ast.Import):
        return {a.name for a in node.names}
    if isinstance(node, ast.ImportFrom):
        if node.level:
            base = package.split(".")
            base = base[:len(base) - (node.level - 1)]
            target = ".".join(base + ([node.module] if node.module else []))
        else:
            target = node.module or ""
        if target == ROOT:  # ``from .. import units``: the names are submodules
            return {f"{ROOT}.{a.name}" for a in node.names}
        return {target}
    if (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(
            node.func, "id", None)) == "import_module" and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
            and not node.args[0].value.startswith(".")):
        return {node.args[0].value}
    return set()


#: the one function name in which an earlier stage may import the plots: a result's
#: ``plot(ax=None)`` method, a lazy import that runs only when a picture is asked for
PLOT_HOOK = "plot"


def _plot_hook_imports(tree: ast.AST, package: str) -> set[int]:
    """Import nodes of ``hypoid_exu.plotting`` directly inside a function named
    :data:`PLOT_HOOK` (not in a function nested in it)."""
    out = set()
    for fn in ast.walk(tree):
        if isinstance(fn, ast.FunctionDef) and fn.name == PLOT_HOOK:
            for node in fn.body:
                names = _targets(node, package)
                if names and all(stage_of(n) == "plotting" for n in names):
                    out.add(id(node))
    return out


def imported_modules(source: str, module: str, *, is_package: bool = False,
                     plot_hooks: bool = True) -> set[str]:
    """Absolute names of every module ``source`` (module ``module``) imports; with
    ``plot_hooks=False`` without the plotting imports of ``plot`` methods."""
    package = module if is_package else module.rpartition(".")[0]
    tree = ast.parse(source)
    skip = set() if plot_hooks else _plot_hook_imports(tree, package)
    names: set[str] = set()
    for node in ast.walk(tree):
        if id(node) not in skip:
            names |= _targets(node, package)
    return names


def stage_of(name: str) -> str | None:
    """Stage of a module of the package, FACADE for the package itself, None outside."""
    parts = name.split(".")
    if parts[0] != ROOT:
        return None
    if len(parts) == 1:
        return FACADE
    return parts[1] if parts[1] in STAGE_RANK else None


def stage_violations(source: str, module: str, *, is_package: bool = False,
                     exceptions: AbstractSet[tuple[str, str]] = frozenset()) -> list[str]:
    """Every import of ``module`` that breaks the stage order, as readable lines."""
    own = stage_of(module)
    if own is None or own == FACADE:
        return []
    out = []
    for target in sorted(imported_modules(source, module, is_package=is_package,
                                          plot_hooks=False)):
        other = stage_of(target)
        if other is None or other == own or (module, target) in exceptions:
            continue
        if other == FACADE:
            out.append(f"{module} imports the package facade {target!r}")
        elif STAGE_RANK[other] > STAGE_RANK[own]:
            out.append(f"{module} ({own}) imports the later stage {target!r}")
        elif STAGE_RANK[other] == STAGE_RANK[own]:
            out.append(f"{module} ({own}) imports its sibling stage {target!r}")
        elif other in FORBIDDEN.get(own, set()):
            out.append(f"{module} ({own}) imports {target!r}")
    return out


def package_violations(root: Path = PACKAGE, *,
                       exceptions: AbstractSet[tuple[str, str]] = frozenset()) -> list[str]:
    out = []
    for path in sorted(root.rglob("*.py")):
        out += stage_violations(path.read_text(), module_name(path, root),
                                is_package=path.name == "__init__.py", exceptions=exceptions)
    return out


def test_every_stage_imports_only_itself_and_earlier_stages():
    modules = list(PACKAGE.rglob("*.py"))
    assert len(modules) > 50  # the walk found the package
    # every sub-package is a known stage (a new one must be ranked here)
    for path in modules:
        assert stage_of(module_name(path)) is not None, path
    assert package_violations(exceptions=KNOWN_EXCEPTIONS) == []


def test_known_exceptions_still_occur():
    """Each tolerated import is still there (else its entry must go); there are none."""
    found = package_violations()
    for module, target in KNOWN_EXCEPTIONS:
        assert any(line.startswith(f"{module} (") and f"{target!r}" in line
                   for line in found), (module, target)


@pytest.mark.parametrize("source, module, is_package, expected", [
    # a later stage, relative, at module level
    ("from ..studies import run_study\n", "hypoid_exu.mesh.fake", False,
     "(mesh) imports the later stage 'hypoid_exu.studies'"),
    # a lazy import inside a function, absolute
    ("def f():\n    import hypoid_exu.report.tables\n", "hypoid_exu.post.fake", False,
     "(post) imports the later stage 'hypoid_exu.report.tables'"),
    # the same-rank sibling linear -> mbs
    ("from ..mbs.model import build_model\n", "hypoid_exu.linear.fake", False,
     "(linear) imports its sibling stage 'hypoid_exu.mbs.model'"),
    # a sub-package's __init__: one dot is the package itself, two dots the root
    ("from ..cli.main import main\n", "hypoid_exu.plotting", True,
     "(plotting) imports the later stage 'hypoid_exu.cli.main'"),
    # ``from .. import x`` names submodules of the root
    ("from .. import studies\n", "hypoid_exu.tca.fake", False,
     "(tca) imports the later stage 'hypoid_exu.studies'"),
    # an importlib call with a constant name
    ("import importlib\nimportlib.import_module('hypoid_exu.studies')\n",
     "hypoid_exu.post.fake", False, "(post) imports the later stage 'hypoid_exu.studies'"),
    # post works on time data and the linear module only (no Exudyn model)
    ("from ..mbs.simulation import TimeResponse\n", "hypoid_exu.post.fake", False,
     "(post) imports 'hypoid_exu.mbs.simulation'"),
    # the facade re-exports every stage
    ("import hypoid_exu\n", "hypoid_exu.design.fake", False, "imports the package facade"),
])
def test_checker_reports_a_bad_import(source, module, is_package, expected):
    """The checker itself: a synthetic module with one bad import is reported."""
    found = stage_violations(source, module, is_package=is_package)
    assert len(found) == 1 and expected in found[0], found


def test_checker_accepts_allowed_imports():
    source = ("from ..errors import DesignError\nfrom ..linear.frf import frequency_response\n"
              "from .spectrum import Spectrum\nimport numpy as np\n"
              "def f():\n    from ..mesh import excitation\n")
    assert stage_violations(source, "hypoid_exu.post.fake") == []
    # the package facade may re-export every stage
    assert stage_violations("from .cli import main\n", "hypoid_exu", is_package=True) == []


def test_a_plot_method_may_import_the_plots_lazily():
    hook = ("class R:\n    def plot(self, ax=None):\n"
            "        from ..plotting.results import plot_r\n        return plot_r(self, ax)\n")
    assert stage_violations(hook, "hypoid_exu.linear.fake") == []
    # the same import anywhere else, or to another later stage, is still reported
    for source, target in (
            (hook.replace("def plot(", "def draw("), "hypoid_exu.plotting.results"),
            ("def plot():\n    from ..plotting import figure\n", None),
            ("def plot():\n    from ..report import tables\n", "hypoid_exu.report"),
            ("def plot():\n    def inner():\n        from ..plotting import figure\n",
             "hypoid_exu.plotting"),
            ("from ..plotting import figure\n", "hypoid_exu.plotting")):
        found = stage_violations(source, "hypoid_exu.linear.fake")
        if target is None:
            assert found == [], source
        else:
            assert len(found) == 1 and f"later stage '{target}" in found[0], (source, found)


def test_checker_on_a_temporary_package(tmp_path):
    """The whole walk on a small package tree with one upward import."""
    for rel, text in (("__init__.py", "from .mesh import x\n"),
                      ("mesh/__init__.py", "from .vectors import x\n"),
                      ("mesh/vectors.py", "x = 1\n"),
                      ("linear/__init__.py", ""),
                      ("linear/system.py", "def f():\n    from ..post import planning\n"),
                      ("post/__init__.py", ""),
                      ("planning/", "from ..linear import system\n")):
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    found = package_violations(tmp_path)
    assert found == ["hypoid_exu.linear.system (linear) imports the later stage"
                     " 'hypoid_exu.post'"]


def _third_party(path: Path) -> set[str]:
    return {n.split(".")[0] for n in imported_modules(path.read_text(), module_name(path))}


def test_exudyn_and_matplotlib_imported_only_in_their_stages():
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE).parts
        names = _third_party(path)
        if "exudyn" in names:
            assert rel[0] == "mbs", path
        if "matplotlib" in names:
            assert rel[0] == "plotting", path


def test_numeric_core_imports_without_exudyn_or_matplotlib():
    code = ("import sys, hypoid_exu as hx; d = hx.load_preset('cheng-lim-2001');"
            " hx.modal_analysis(hx.build_linear_system(d)); import hypoid_exu.tca;"
            " import hypoid_exu.studies; import hypoid_exu.post; import hypoid_exu.report;"
            " import hypoid_exu.response; import hypoid_exu.results;"
            " print('exudyn' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "False"]


def _required_distributions() -> set[str]:
    """Import names of the runtime dependencies declared in pyproject.toml."""
    import tomllib

    project = tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())["project"]
    names = {spec.split(">")[0].split("=")[0].split("<")[0].split("[")[0].strip().lower()
             for spec in project["dependencies"]}
    import_name = {"scikit-fem": "skfem"}
    return {import_name.get(n, n) for n in names}


def test_tests_do_not_skip_on_a_required_dependency():
    """A broken install must fail the suite, not skip the half of it that needs exudyn."""
    required = _required_distributions()
    assert {"exudyn", "numpy", "scipy", "dask", "skfem"} <= required
    offenders = []
    for path in (PACKAGE.parent / "tests").rglob("*.py"):
        for name in re.findall(r"importorskip\(\s*['\"]([\w.]+)['\"]", path.read_text()):
            if name.split(".")[0] in required:
                offenders.append(f"{path.name}: {name}")
    assert offenders == []


def shadowed_modules(root: Path = PACKAGE) -> list[str]:
    """Submodules of a package whose name the package's ``__init__`` binds to something else
    (a function or class imported from a sibling module): ``package.name`` would then mean
    the object, while ``import package.name`` means the module."""
    out = []
    for init in sorted(root.rglob("__init__.py")):
        submodules = {p.stem for p in init.parent.glob("*.py") if p.name != "__init__.py"}
        submodules |= {p.name for p in init.parent.iterdir() if (p / "__init__.py").is_file()}
        for node in ast.walk(ast.parse(init.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
                bound = {a.asname or a.name for a in node.names}
            elif isinstance(node, ast.FunctionDef | ast.ClassDef):
                bound = {node.name}
            else:
                continue
            out += [f"{module_name(init, root)}.{name}" for name in sorted(bound & submodules)]
    return out


def test_no_function_shadows_its_module():
    """``hypoid_exu.mbs.simulate`` is the function; its module has another name."""
    assert shadowed_modules() == []


def test_shadow_checker_on_a_temporary_package(tmp_path):
    for rel, text in (("__init__.py", ""),
                      ("mbs/__init__.py", "from .simulate import simulate\n"
                                          "from .simulation import run\n"),
                      ("mbs/simulate.py", "def simulate(): pass\n"),
                      ("mbs/simulation.py", "def run(): pass\n")):
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    assert shadowed_modules(tmp_path) == ["hypoid_exu.mbs.simulate"]


def _type_checking_lines(tree: ast.AST) -> set[int]:
    """Line numbers inside ``if TYPE_CHECKING:`` blocks: imports for annotations only,
    which never run."""
    lines: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", getattr(
                node.test, "attr", None)) == "TYPE_CHECKING":
            for inner in node.body:
                lines |= set(range(inner.lineno, (inner.end_lineno or inner.lineno) + 1))
    return lines


def runtime_imports(path: Path, root: Path = PACKAGE) -> set[str]:
    """Modules of the package that ``path`` imports when it runs, at any depth (lazy
    imports count), ``if TYPE_CHECKING:`` blocks and the plot hooks of results left out;
    ``from P import name`` is the module ``P.name`` where that is a module of the package,
    else ``P``."""
    module = module_name(path, root)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    tree = ast.parse(path.read_text())
    skip = _type_checking_lines(tree)
    # a result's plot(ax=None) hook imports the plots only when a picture is asked for
    hooks = _plot_hook_imports(tree, package)

    def exists(name: str) -> bool:
        rel = Path(*name.split(".")[1:]) if "." in name else Path()
        return (root / rel).with_suffix(".py").is_file() or (root / rel / "__init__.py").is_file()

    found: set[str] = set()
    for node in ast.walk(tree):
        if getattr(node, "lineno", 0) in skip or id(node) in hooks:
            continue
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            target = from_target(node, package)
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.add(sub if exists(sub) else target)
    return {n for n in found if n == ROOT or n.startswith(ROOT + ".")}


def import_cycles(root: Path = PACKAGE) -> list[list[str]]:
    """Every cycle of the package's runtime import graph (one per strongly connected
    component of more than one module, or a module that imports itself)."""
    graph = {module_name(p, root): runtime_imports(p, root) for p in sorted(root.rglob("*.py"))}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in graph[v]:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def test_no_import_cycles():
    """No module of the package imports, directly or through others, a module that
    imports it back (lazy imports count: a cycle is two modules that need each other),
    none at all."""
    assert import_cycles() == []


def test_cycle_checker_finds_a_cycle(tmp_path):
    for rel, text in (("__init__.py", ""), ("studies/__init__.py", ""),
                      ("studies/a.py", "def f():\n    from .b import g\n"),
                      ("studies/b.py", "from . import c\n"),
                      ("studies/c.py", "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                       "    from .a import f\nfrom .a import f\n"),
                      ("studies/d.py", "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                       "    from .e import x\n"),
                      ("studies/e.py", "from .d import y\n")):
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    # a -> b -> c -> a is a cycle; d -> e only for annotations is none
    assert import_cycles(tmp_path) == [["hypoid_exu.studies.a", "hypoid_exu.studies.b",
                                        "hypoid_exu.studies.c"]]


#: the longest a module may be [lines] (house style: one concept, readable in one sitting)
MAX_MODULE_LINES = 500
def test_modules_stay_short():
    long = {str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
            if len(p.read_text().splitlines()) > MAX_MODULE_LINES}
    assert long == set(), sorted(long)
