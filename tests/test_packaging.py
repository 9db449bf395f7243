"""The package works installed, not only from its checkout: a wheel of the source tree, installed
into a fresh environment, plans and runs a scene from a directory outside the checkout, with
the case templates and presets it carries."""
import json
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from small_scenes import needs_liggghts

ROOT = Path(__file__).resolve().parents[1]
TINY_COLLAPSE = ["geometry.column_length=0.016", "geometry.column_height=0.008", "geometry.tank_length=0.048",
                 "numerics.settle_time=0.1", "end_T=2", "outputs.profiles_T=[0,2]", "outputs.velocity_T=[2]",
                 "outputs.vtk=false", "outputs.plots=false"]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """bin/ of a fresh environment into which `pip install .` (not editable) put a copy of this
    source tree. The dependencies come from the test environment's site-packages (a .pth line,
    so nothing but the build backend is fetched); its editable install of cfdemrun is not among
    them, since the .pth files of a folder named by a .pth line are not run."""
    tmp = tmp_path_factory.mktemp("install")
    src = tmp / "src"  # a copy: building in the checkout would write build/ and egg-info there
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    for name in ("cfdemrun", "case_templates"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
    env = tmp / "env"
    subprocess.run([sys.executable, "-m", "venv", str(env)], check=True)
    python = str(env / "bin" / "python")
    site = Path(subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    (site / "test_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run([python, "-m", "pip", "install", "-q", "--no-deps", "."], check=True, cwd=src)
    shutil.rmtree(src)  # nothing of the source tree is left to fall back on
    return env / "bin"


def _cfdemrun(bin_dir: Path, cwd: Path, *args) -> subprocess.CompletedProcess:
    return subprocess.run([str(bin_dir / "cfdemrun"), *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def test_the_installed_package_is_the_wheel_with_its_templates(installed, tmp_path):
    code = "import cfdemrun, cfdemrun.templates as t; print(cfdemrun.__file__); print(t.TEMPLATES)"
    out = subprocess.run([str(installed / "python"), "-c", code], cwd=tmp_path, check=True,
                         capture_output=True, text=True).stdout.split()
    env = installed.parent
    assert all(Path(p).is_relative_to(env) for p in out), out
    assert (Path(out[1]) / "liggghts" / "in.release.j2").exists()


def test_the_installed_package_plans_a_scene_outside_the_checkout(installed, tmp_path):
    res = _cfdemrun(installed, tmp_path, "collapse", "--submerged", "--dry-run")
    assert res.returncode == 0, res.stderr
    assert "cfdemSolverVOF" in res.stdout and "wall time" in res.stdout
    res = _cfdemrun(installed, tmp_path, "collapse", "--set", "material.diameter=-1", "--dry-run")
    assert res.returncode == 2 and "material.diameter" in res.stderr + res.stdout


@needs_liggghts
@pytest.mark.engine
def test_the_installed_package_runs_a_small_dry_collapse(installed, tmp_path):
    sets = [a for s in TINY_COLLAPSE for a in ("--set", s)]
    res = _cfdemrun(installed, tmp_path, "collapse", "--np", "1", "--out", "run", *sets)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["end_T"] == 2.0 and summary["particles"]["conserved"] and summary["particles"]["final"] > 500
    assert summary["final_runout"] > 0
