"""JSON of the results: a float that is not finite (a figure not measured) is written as
null, as JSON has no NaN or Infinity; paths as strings."""
from __future__ import annotations

import math
from pathlib import Path


def jsonsafe(o):
    """``o`` with every non-finite float replaced by None and every Path by its string, in
    nested dicts, lists and tuples."""
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: jsonsafe(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [jsonsafe(v) for v in o]
    if isinstance(o, Path):
        return str(o)
    return o
