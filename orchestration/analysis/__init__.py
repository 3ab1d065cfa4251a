"""What a run's results say: the summary figures (:mod:`.figures`), the PNGs (:mod:`.plots`)
and the JUnit report of the acceptance checks (:mod:`.junit`)."""
