"""Where ``deburr build``'s files are when no ``--dist DIR`` is given: the ``dist/`` folder
(one that holds ``fmus/``) in the folder of the file a command reads (the scenario, the
study, the FMU) or in one of its parents, else in the working folder, else beside this
package (the checkout it is installed from). A command run outside the checkout thus finds
the checkout's build from the scenario's location."""
from __future__ import annotations

from pathlib import Path

#: the checkout this package runs from (an editable install: where `deburr build` ran)
CHECKOUT = Path(__file__).resolve().parents[1]


def is_dist(folder: Path) -> bool:
    """A folder ``deburr build`` wrote (its FMUs in ``fmus/``)."""
    return (folder / "fmus").is_dir()


def find_dist(given, *anchors) -> tuple[Path, str]:
    """``(dist, looked)``: ``given`` (``--dist``) if given; else the first ``dist/`` found
    (see the module docstring) from the files ``anchors`` (None ones left out). When none
    is found, ``dist`` is ``dist`` in the working folder and ``looked`` says where it was
    looked for, for the message of a missing file (else "")."""
    if given is not None:
        return Path(given), ""
    places = []
    for anchor in anchors:
        if anchor is None:
            continue
        folder = Path(anchor).expanduser().resolve().parent
        places.append(f"{folder} and its parents")
        for d in (folder, *folder.parents):
            if is_dist(d / "dist"):
                return d / "dist", ""
    for d, where in ((Path("dist"), f"the working folder {Path.cwd()}"),
                     (CHECKOUT / "dist", f"the package's checkout {CHECKOUT}")):
        if is_dist(d):
            return d, ""
        places.append(where)
    return Path("dist"), (f"no dist/ folder of `deburr build` in {', '.join(places[:-1])} "
                          f"or {places[-1]}; give --dist DIR")
