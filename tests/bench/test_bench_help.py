"""`python -m bench.run --help` says what the benchmark does in whole sentences and what
every option is for."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_help_text_is_whole():
    r = subprocess.run([sys.executable, "-m", "bench.run", "--help"], cwd=ROOT,
                       capture_output=True, text=True, env={"COLUMNS": "100", "PATH": ""})
    assert r.returncode == 0, r.stderr
    usage, description, options = r.stdout.split("\n\n")[:3]
    assert usage.startswith("usage: python -m bench.run ")
    description = " ".join(description.split())
    assert description == ("The deburr benchmark: speed, overhead, a peer master, accuracy, "
                           "controller latency and memory, measured side by side in one run.")
    # every option has its line of help (none is only its name)
    entries = re.split(r"\n(?=  -)", options.split("\n", 1)[1])
    for entry in entries:
        name, _, text = re.match(r"  (-[-\w]+( [A-Z_]+)?)(.*)", entry, re.S).groups()
        assert text.strip(), f"no help for {name}"
