"""Our SSP files run in other FMI hosts, as a user runs them: libcosim (:mod:`.libcosim`) and
ecos (:mod:`.ecos`)."""
