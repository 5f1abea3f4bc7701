"""The package travels: every subpackage and resource is in the wheel, and an installed
wheel runs from a directory outside the repository with nothing beside it."""

import json
import subprocess
import sys
import sysconfig
import tomllib
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def test_the_listed_packages_are_the_tree():
    setuptools = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    mapped = setuptools["package-dir"]
    in_tree = {".".join(p.parent.relative_to(REPO).parts)
               for p in (REPO / "drake_carry").rglob("__init__.py")}
    in_tree |= {package for package, folder in mapped.items()
                if (REPO / folder / "__init__.py").is_file()}
    assert set(setuptools["packages"]) == in_tree


@pytest.mark.slow
def test_the_wheel_installed_elsewhere_runs_with_the_embedded_data(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w",
                    str(tmp_path / "dist"), str(REPO)], check=True)
    [wheel] = (tmp_path / "dist").glob("drake_carry-*.whl")
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    python = env_dir / "bin" / "python"
    # The dependencies: those already installed for this run (no download); the package
    # itself only from the wheel (a .pth folder's own .pth files, the editable hook among
    # them, are not read; cmeel's, which puts Pinocchio's prefix on the path, is run).
    site = subprocess.run([str(python), "-c",
                           "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          check=True, capture_output=True, text=True).stdout.strip()
    Path(site, "dependencies.pth").write_text(sysconfig.get_paths()["purelib"]
                                              + "\nimport cmeel_pth\n")
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    environment = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}

    def drake_carry(*argv: str) -> dict:
        done = subprocess.run([str(env_dir / "bin" / "drake-carry"), *argv, "--json"], cwd=outside,
                              env=environment, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout.strip().splitlines()[-1])

    where = subprocess.run([str(python), "-c", "import drake_carry; print(drake_carry.__file__)"],
                           cwd=outside, env=environment, check=True, capture_output=True, text=True)
    assert where.stdout.startswith(site)
    assert drake_carry("stand", "--duration", "0.5")["fell"] is False
    assert drake_carry("assess-prediction", "--n0", "50", "--noc", "100")["predictions"] > 0
    drake_carry("report", "--quick", "--out", str(outside / "report"))
    assert "Data: `embedded`" in (outside / "report" / "report.md").read_text()
