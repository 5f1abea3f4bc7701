"""The layers of CONTRIBUTING.md: a module imports only from its own layer or below, and
the three numerical cores of one layer (walking, control, partner) not from each other."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "drake_carry"

# Lowest first. Top-level modules of the package are named by their module name.
LAYERS = [
    {"errors", "files", "yaml_files", "geometry", "cores", "sweep", "resources", "diagrams",
     "models"},
    {"study"},
    {"table_model"},
    {"robot"},
    {"walking", "control", "partner", "handling"},
    {"systems"},
    {"viz"},
    {"scenarios"},
    {"report"},
    {"commands", "cli", "api"},
]
LAYER_OF = {unit: level for level, units in enumerate(LAYERS) for unit in units}
SEPARATE = {"walking", "control", "partner", "handling"}  # one layer, independent of each other


def unit_of(module: str) -> str | None:
    """`drake_carry.walking.nmpc` -> `walking`; None outside the package or for the package."""
    parts = module.split(".")
    return parts[1] if parts[0] == "drake_carry" and len(parts) > 1 else None


def imports(path: Path) -> set[str]:
    """The drake_carry modules `path` imports (also inside functions)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found |= {node.module} | {f"{node.module}.{alias.name}" for alias in node.names}
    return {name for name in found if unit_of(name) in LAYER_OF}


def modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        if parts != ("__init__",):
            yield parts[0], path


def test_every_part_of_the_package_has_a_layer():
    assert {unit for unit, _ in modules()} <= set(LAYER_OF)


def test_no_module_imports_from_a_higher_layer_or_a_sibling_core():
    wrong = []
    for unit, path in modules():
        for name in imports(path):
            other = unit_of(name)
            if LAYER_OF[other] > LAYER_OF[unit] or (
                    unit in SEPARATE and other in SEPARATE and other != unit):
                wrong.append(f"{path.relative_to(PACKAGE)} imports {name}")
    assert not wrong, "\n".join(wrong)


def test_the_check_sees_a_violation(tmp_path):
    module = tmp_path / "bad.py"
    module.write_text("def f():\n    from drake_carry.scenarios.runner import run\n")
    assert imports(module) == {"drake_carry.scenarios.runner", "drake_carry.scenarios.runner.run"}
