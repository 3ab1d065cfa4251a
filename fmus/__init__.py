"""deburr FMU models.

Each sub-package is one model of the deburring cell (plant, process, trajectory,
controller, sensors): ``params.py`` holds its parameter record, ``model.py`` the pure numpy
physics or control law, ``slave.py`` the thin pythonfmu wrapper, ``readme.md`` the
equations.

Modules inside ``fmus`` import each other only with *relative* imports: the build
copies the needed part of this tree into each FMU under a package name of its own
(``_deburr_plant``, ...), so that two FMUs in one process never share a module.
"""
