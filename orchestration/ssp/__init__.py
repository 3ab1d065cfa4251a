"""The system as data: SSP archives (:mod:`.archive`, :mod:`.ssd`), what each FMU declares and
the check of a system's wiring (:mod:`.wiring`), and the standard cell (:mod:`.cell`)."""
