"""The installed wheel is complete: it holds every data file and runs built-in scenarios outside the source tree.

The wheel is built from a copy of the project in a temporary folder (no build/ or *.egg-info left in the tree),
without build isolation and without an index (setuptools and wheel come from the test extra), and installed with
``pip install --no-deps --target`` beside the test environment's own numpy/scipy/numba. The runs use the
installed copy (PYTHONPATH first, cwd outside the tree, ``wvb.__file__`` checked): the editable install's finder
sits after the path finder on sys.meta_path, so it would only be reached for a module the wheel lacks.
"""

import json
import os
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PIP = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input", "-q"]


def _tracked_package_files() -> list[str]:
    """Files under wvb/ tracked by git (and present in the working tree), as posix paths from the root."""
    git = shutil.which("git")
    if git is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    res = subprocess.run([git, "-C", str(ROOT), "ls-files", "-z", "--", "wvb"], capture_output=True, text=True)
    if res.returncode != 0:
        pytest.skip(f"git ls-files failed: {res.stderr.strip()}")
    files = [f for f in res.stdout.split("\0") if f and (ROOT / f).is_file()]
    assert files, "git ls-files lists nothing under wvb/"
    return files


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The project's wheel, built from a copy of the working tree (pyproject.toml, README.md, wvb/)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    shutil.copytree(ROOT / "wvb", src / "wvb", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    dist = tmp / "dist"
    res = subprocess.run([*PIP, "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-w", str(dist),
                          str(src)], capture_output=True, text=True, cwd=tmp)
    assert res.returncode == 0, f"pip wheel failed:\n{res.stdout}\n{res.stderr}"
    wheels = list(dist.glob("wvb-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """The wheel installed (without dependencies) into a folder of its own; returns that folder."""
    target = tmp_path_factory.mktemp("site")
    res = subprocess.run([*PIP, "install", "--no-deps", "--no-index", "--target", str(target), str(wheel)],
                         capture_output=True, text=True, cwd=target)
    assert res.returncode == 0, f"pip install failed:\n{res.stdout}\n{res.stderr}"
    assert (target / "wvb" / "__init__.py").is_file()
    return target


def test_wheel_holds_every_tracked_package_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    tracked = _tracked_package_files()
    missing = sorted(f for f in tracked if f not in names)
    assert not missing, f"tracked under wvb/ but not in the wheel (pyproject [tool.setuptools.package-data]): {missing}"
    data = [f for f in tracked if not f.endswith(".py")]
    assert "wvb/vehicle/data/crh-trailer.toml" in data and "wvb/scenarios/case-study.toml" in data
    # only the package and its metadata: no tests, benchmarks or caches
    tops = {n.split("/", 1)[0] for n in names}
    meta = {t for t in tops if t.endswith(".dist-info")}
    assert len(meta) == 1 and tops - meta == {"wvb"}, tops
    assert not [n for n in names if "__pycache__" in n or n.endswith((".pyc", ".nbi", ".nbc"))]


# Runs in the installed copy: the built-in scenario by name (crh-motor), then a short version of it, written
# from the installed copy's `scenarios show`, with a crh-trailer behind the motor car.
_RUN = textwrap.dedent("""
    import json, sys
    from importlib import resources
    import wvb
    from wvb.cli import main
    from wvb.scenario import builtin_names, builtin_text
    from wvb.vehicle.library import builtin_vehicles

    print(json.dumps({"wvb": wvb.__file__, "scenarios": str(resources.files("wvb.scenarios")),
                      "vehicles": str(resources.files("wvb.vehicle.data")),
                      "builtin_names": builtin_names(), "builtin_vehicles": builtin_vehicles()}))
    sys.stdout.flush()
    assert main(["run", "vehicle-bridge", "--out", "vb.nc", "--quiet"]) == 0

    text = builtin_text("vehicle-bridge")
    edits = [('consist = ["M"]', 'consist = ["M", "T"]'),
             ('vehicle = "crh-motor"', 'vehicle = "crh-motor"\\n\\n[train.cars.T]\\nvehicle = "crh-trailer"'),
             ("approach = 60.0", "approach = 5.0"),
             ("[analysis]", "[analysis]\\nduration = 0.2")]
    for old, new in edits:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    open("short.toml", "w").write(text)
    assert main(["run", "short.toml", "--out", "short.nc", "--quiet"]) == 0
""")


@pytest.mark.slow
def test_installed_wheel_runs_builtin_scenarios_outside_the_tree(installed, tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSAFEPATH")}
    env["PYTHONPATH"] = str(installed)
    res = subprocess.run([sys.executable, "-c", _RUN], capture_output=True, text=True, cwd=run_dir, env=env,
                         timeout=600)
    assert res.returncode == 0, f"run in the installed wheel failed:\n{res.stdout}\n{res.stderr}"
    info = json.loads(res.stdout.splitlines()[0])
    # the installed copy, not the editable source
    for key in ("wvb", "scenarios", "vehicles"):
        path = Path(info[key]).resolve()
        assert path.is_relative_to(installed.resolve()), (key, path)
        assert not path.is_relative_to(ROOT), (key, path)
    assert {"case-study", "vehicle-bridge", "wind-bridge", "wind-vehicle"} <= set(info["builtin_names"])
    assert {"crh-motor", "crh-trailer"} <= set(info["builtin_vehicles"])
    assert (run_dir / "vb.nc").is_file() and (run_dir / "short.nc").is_file()

    # the console script installed with the wheel
    script = installed / "bin" / "wvb"
    res = subprocess.run([str(script), "scenarios", "list"], capture_output=True, text=True, cwd=run_dir, env=env)
    assert res.returncode == 0, res.stderr
    assert "vehicle-bridge" in res.stdout
