"""Generation must not depend on Python's hash seed (the entry point pins it; this proves it
would not need to). Its time is logged by the generator and listed in docs/effector-types.md, not
asserted here: the machine is shared."""
import hashlib
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HAND_WRITTEN = {"CMakeLists.txt", "README.md"}  # in generated/, not the generator's
DIGEST = ("import hashlib, generator; files = generator.generate(); "
          "print(hashlib.sha256(repr(sorted(files.items())).encode()).hexdigest())")


def _digest(seed: str) -> str:
    env = {"PYTHONHASHSEED": seed, "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", DIGEST], cwd=ROOT, env=env, check=True,
                         capture_output=True, text=True)
    return out.stdout.strip()


def test_output_identical_under_two_hash_seeds():
    assert _digest("1") == _digest("12345")


def test_drift_check_reports_a_diff(tmp_path):
    # A committed file that differs from what the generator makes must fail the check with a diff.
    import shutil
    shutil.copytree(ROOT / "generated" / "include", tmp_path / "include")
    victim = tmp_path / "include" / "backsub" / "generated" / "registry.h"
    victim.write_text(victim.read_text().replace("EffectorTypeList", "EffectorTypeLizt", 1))
    out = subprocess.run([sys.executable, "-m", "generator", "--check", "--quiet", "--out",
                          str(tmp_path)], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 1
    assert "EffectorTypeLizt" in out.stdout and "regenerate with" in out.stdout


def test_regenerating_into_a_temporary_folder_reproduces_generated(tmp_path):
    """Every file the generator writes (the headers and manifest.json) is the committed one, and
    generated/ holds nothing else but its hand-written CMakeLists.txt and README.md."""
    subprocess.run([sys.executable, "-m", "generator", "--quiet", "--out", str(tmp_path)],
                   cwd=ROOT, check=True)
    committed = ROOT / "generated"
    fresh = {p.relative_to(tmp_path): p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    ours = {p.relative_to(committed): p.read_bytes() for p in committed.rglob("*")
            if p.is_file() and str(p.relative_to(committed)) not in HAND_WRITTEN}
    assert Path("manifest.json") in fresh
    assert sorted(fresh) == sorted(ours)
    stale = [str(k) for k in fresh if fresh[k] != ours[k]]
    assert not stale, f"{stale} differ: regenerate with /usr/bin/python3 -m generator --out generated"
