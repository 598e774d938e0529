import glob
import json
import os
import subprocess

import pytest

CLI = os.environ["BACKSUB_CLI"]
SCENARIOS = sorted(glob.glob(os.path.join(os.environ["BACKSUB_SCENARIOS"], "*.json")))


def run_cli(*args, check=True):
    """The backsub command's (returncode, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=240)
    if check and p.returncode != 0:
        raise AssertionError(f"backsub {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The CLI's one stderr line for bad input, without the 'backsub: ' prefix (exit code 2)."""
    code, _, err = run_cli(*args, check=False)
    assert code == 2, (code, err)
    line = err.strip()
    assert line.startswith("backsub: ") and "\n" not in line, err
    return line[len("backsub: "):]


def write_json(path, data):
    with open(path, "w") as f:
        json.dump(data, f)
    return str(path)


@pytest.fixture(params=SCENARIOS, ids=lambda p: os.path.basename(p))
def scenario_path(request):
    return request.param
