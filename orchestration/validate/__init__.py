"""The checks a user runs on files: ``deburr validate`` (:mod:`.checks`), ``check-interface``
and the roles' contracts (:mod:`.interface`), ``fmu-metadata`` (:mod:`.metadata`) and the
interface tables of the docs (:mod:`.docs`)."""
