"""scenarios/default.json (embedded in the binary) is exactly what scenarios/make_default.py writes."""
import os
import pathlib
import runpy

import backsub


def test_default_json_is_what_make_default_writes():
    scenarios = pathlib.Path(os.environ["BACKSUB_SCENARIOS"])
    script = runpy.run_path(str(scenarios / "make_default.py"))
    written = backsub.from_dict(script["scenario"]()).to_json()
    assert written == (scenarios / "default.json").read_text(), (
        "regenerate: PYTHONPATH=build/python /usr/bin/python3 scenarios/make_default.py > scenarios/default.json")
