"""``deburr build``: the FMUs (:mod:`.fmus`: pythonfmu; :mod:`.native`: the C twins), the
modules each carries (:mod:`.bundle`), reproducible archives (:mod:`.reproducible`) and the
standard system files (:mod:`.systemfiles`)."""
