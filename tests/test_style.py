"""The code style the project keeps: ruff's checks (pyproject.toml) and the package's layers."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_finds_nothing():
    # pycodestyle, pyflakes and import order over the whole repository ([tool.ruff]);
    # ruff comes with the dev extra
    run = subprocess.run([sys.executable, "-m", "ruff", "check", "--output-format", "concise",
                          str(ROOT)], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stdout + run.stderr


#: The layers of the package, lowest first: a module imports only from its own layer or
#: those below it (t2t_mdao/__init__.py).
LAYERS = {"components": 0, "errors": 0, "config": 1, "output": 1, "mission": 2, "post": 3,
          "studies": 4, "cli": 5, "__main__": 5}


def _layer(module):
    """Layer of a dotted module name inside t2t_mdao (None outside the package)."""
    parts = module.split(".")
    if parts[0] != "t2t_mdao" or len(parts) < 2:
        return None
    return LAYERS[parts[1]]


def test_no_module_imports_a_higher_layer():
    # module-level and function-level imports alike (a lazy import is still a dependency)
    pkg = {"t2t_mdao": ROOT / "t2t_mdao", "t2t_mdao.components": ROOT / "components"}
    upward = []
    for prefix, folder in pkg.items():
        for path in sorted(folder.rglob("*.py")):
            rel = path.relative_to(folder).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            module = ".".join([prefix] + parts)
            own = _layer(module) if parts else None
            if own is None:  # t2t_mdao/__init__.py re-exports the public API
                continue
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                    target = _layer(node.module)
                    if target is not None and target > own:
                        upward.append(f"{module} imports {node.module}")
    assert not upward, "\n".join(upward)


#: Names of documents outside the repository that the code once cited.
OUTSIDE_DOCUMENTS = ("T2T-SPEC", "../shared", "NUMERICS.md", "INTERFACES.md")


def test_nothing_cites_a_document_outside_the_repository():
    # code, cases and docs cite docs/model.md and docs/numerics.md, never the files the
    # project was specified from (a reader of the repository does not have them)
    files = [p for pattern in ("*.py", "*.md", "*.toml", "*.csv")
             for p in ROOT.rglob(pattern)
             if not any(part.startswith(".") or part == "reports" for part in
                        p.relative_to(ROOT).parts)]
    this = Path(__file__).resolve()
    found = [f"{p.relative_to(ROOT)}: {name}" for p in files if p.resolve() != this
             for name in OUTSIDE_DOCUMENTS if name in p.read_text(errors="replace")]
    assert not found, found


def test_every_shipped_case_file_and_table_is_installed():
    # a non-editable install carries only what package-data names: a shipped case whose
    # table is left out cannot run from an installed `t2t`
    import fnmatch
    import tomllib

    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["t2t_mdao.cases"]
    cases = ROOT / "cases"
    shipped = [p.relative_to(cases).as_posix() for p in cases.rglob("*")
               if p.is_file() and p.suffix not in (".py", ".pyc")]
    missing = [name for name in shipped if not any(fnmatch.fnmatch(name, g) for g in globs)]
    assert not missing, missing
