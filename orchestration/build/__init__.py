"""``deburr build``: the FMUs (:mod:`.fmus`: pythonfmu; :mod:`.native`: the C twins), the
modules each carries (:mod:`.bundle`) and the standard system files (:mod:`.systemfiles`)."""
