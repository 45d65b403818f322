"""The Python tooling as a package (pyproject.toml): python/ is installed editable into .venv, so
no module or test puts a folder on sys.path; its modules import each other in one direction only;
the paper's oracle (python/asst_oracle.py) stays independent of the FMU and of the Rust code."""

import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODULES = {p.stem: p for p in (ROOT / "python").glob("*.py")}


def imported(path: pathlib.Path) -> set[str]:
    """The top-level names of every import in the file, at any depth (function-local ones too)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def test_the_modules_are_installed_from_python():
    import asst_oracle

    assert pathlib.Path(asst_oracle.__file__).resolve() == MODULES["asst_oracle"].resolve()
    assert (ROOT / "pyproject.toml").is_file()


def test_no_file_puts_a_folder_on_sys_path():
    files = [*MODULES.values(), *(ROOT / "tests" / "python").glob("*.py")]
    said = [str(f.relative_to(ROOT)) for f in files if "sys.path." + "insert" in f.read_text()]
    assert said == []


def test_the_modules_import_each_other_without_a_circle():
    graph = {m: sorted(imported(p) & MODULES.keys() - {m}) for m, p in MODULES.items()}
    done, path = set(), []

    def visit(m):
        if m in path:
            raise AssertionError("a circle of imports: " + " -> ".join(path[path.index(m):] + [m]))
        if m in done:
            return
        path.append(m)
        for n in graph[m]:
            visit(n)
        path.pop()
        done.add(m)

    for m in sorted(graph):
        visit(m)


def test_the_oracle_runs_no_fmu_and_no_rust():
    # Written from the paper: no FMU loader, no subprocess (the asst command line), no sibling.
    assert imported(MODULES["asst_oracle"]) <= {"__future__", "math", "dataclasses", "numpy"}
    assert imported(MODULES["stribeck"]) <= {"__future__", "math", "numpy"}
