"""The nearest known name to a misspelt one, for error messages ("did you mean 'K_p'?")."""
from __future__ import annotations

import difflib


def did_you_mean(name: str, known) -> str:
    """``" (did you mean 'X'?)"`` with X the known name nearest ``name`` (a match ignoring
    case first, else difflib's closest at a ratio >= 0.6), or ``""`` if none is near."""
    known = [str(k) for k in known]
    same = [k for k in known if k.lower() == str(name).lower()]
    close = same or difflib.get_close_matches(str(name), known, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""
