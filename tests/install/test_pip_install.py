"""`pip install` of the Python package as a Python user does it: into a fresh virtual environment
(with Debian's NumPy visible), through the project's own build (setup.py drives CMake; here the
suite's build tree, so nothing is compiled twice), imported and run from another folder, then
uninstalled without a trace."""
import glob
import json
import os
import subprocess
import sys

SOURCE = os.environ["BACKSUB_SOURCE_DIR"]
BUILD = os.environ["BACKSUB_BUILD_DIR"]
DEFAULT = os.path.join(SOURCE, "scenarios", "default.json")


def run(*args, **kw):
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=600, **kw)
    assert p.returncode == 0, f"{args}: {p.stdout}\n{p.stderr}"
    return p.stdout


def test_pip_install_import_from_anywhere_and_uninstall(tmp_path):
    venv = tmp_path / "venv"
    run(sys.executable, "-m", "venv", "--system-site-packages", venv)
    pip, python = venv / "bin" / "pip", venv / "bin" / "python"
    env = {**os.environ, "BACKSUB_CMAKE_BUILD_DIR": BUILD, "PIP_NO_INDEX": "1"}
    env.pop("PYTHONPATH", None)
    run(pip, "install", "--no-build-isolation", "--no-deps", SOURCE, env=env, cwd=tmp_path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    script = ("import backsub, json, sys\n"
              f"sc = backsub.load({DEFAULT!r})\n"
              "print(json.dumps({'file': backsub.__file__, 'version': backsub.__version__,\n"
              "                  'xdot': sc.derivatives().tolist(),\n"
              "                  'units': [p['units'] for p in backsub.hub_fields()['params']]}))\n")
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    got = json.loads(run(python, "-c", script, cwd=elsewhere, env=clean))
    site = run(python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))", env=clean).strip()
    assert got["file"] == os.path.join(site, "backsub", "__init__.py")
    with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
        assert f"project(backsub VERSION {got['version']} " in f.read()
    installed = os.path.join(site, "backsub")
    assert got["units"] == ["kg", "m", "kg m^2"]  # manifest.json shipped beside _core
    for name in ("py.typed", "__init__.pyi", "manifest.json"):
        assert os.path.exists(os.path.join(installed, name)), name
    assert glob.glob(os.path.join(installed, "_core*.so"))
    assert glob.glob(os.path.join(site, f"backsub-{got['version']}.dist-info"))
    # The same numbers as the build tree's module (the same code, built once).
    tree = json.loads(run(sys.executable, "-c", script, cwd=elsewhere,
                          env={**clean, "PYTHONPATH": os.path.join(BUILD, "python")}))
    assert got["xdot"] == tree["xdot"]
    run(pip, "uninstall", "-y", "backsub", env=env, cwd=tmp_path)
    assert glob.glob(os.path.join(site, "backsub*")) == []
