"""Layout rules of docs/style: exudyn only in mbs/, matplotlib only in plotting/ (lazily)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "hypoid_exu"


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_exudyn_and_matplotlib_imported_only_in_their_stages():
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE).parts
        names = _imports(path)
        if "exudyn" in names:
            assert rel[0] == "mbs", path
        if "matplotlib" in names:
            assert rel[0] == "plotting", path


def test_numeric_core_imports_without_exudyn_or_matplotlib():
    code = ("import sys, hypoid_exu as hx; d = hx.load_preset('cheng-lim-2001');"
            " hx.modal_analysis(hx.build_linear_system(d)); import hypoid_exu.tca;"
            " import hypoid_exu.studies;"
            " print('exudyn' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "False"]
