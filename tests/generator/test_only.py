"""`--only TYPE`: one effector type regenerated alone gives the committed text (which the drift
test proves equal to a whole run), leaves every other file as it is, and an unknown type is
refused."""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HEADERS = Path("include") / "backsub" / "generated"


def _generator(*args):
    return subprocess.run([sys.executable, "-m", "generator", "--quiet", *args], cwd=ROOT,
                          capture_output=True, text=True)


def test_one_type_alone_reproduces_its_header_and_touches_nothing_else(tmp_path):
    shutil.copytree(ROOT / "generated" / "include", tmp_path / "include")
    target = tmp_path / HEADERS / "linear_spring_mass_damper.h"
    target.unlink()
    other = tmp_path / HEADERS / "hinged_rigid_body.h"
    other.write_text(other.read_text() + "// edited by hand\n")  # not this run's business
    (tmp_path / HEADERS / "registry.h").write_text("stale\n")
    out = _generator("--only", "linear_spring_mass_damper", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    committed = ROOT / "generated" / HEADERS
    assert target.read_text() == (committed / "linear_spring_mass_damper.h").read_text()
    assert (tmp_path / HEADERS / "registry.h").read_text() == (committed / "registry.h").read_text()
    # the manifest needs every model's declaration, no derivation: written whole by any run
    assert (tmp_path / "manifest.json").read_text() == (ROOT / "generated" / "manifest.json").read_text()
    assert other.read_text().endswith("// edited by hand\n")
    check = _generator("--check", "--only", "linear_spring_mass_damper", "--out", str(ROOT / "generated"))
    assert check.returncode == 0 and "up to date" in check.stdout, check.stdout + check.stderr


def test_an_unknown_type_is_refused_naming_it(tmp_path):
    out = _generator("--only", "warp_drive", "--out", str(tmp_path))
    assert out.returncode == 2 and "warp_drive" in out.stderr and out.stderr.count("\n") == 1, out.stderr
    assert not any(tmp_path.iterdir())
