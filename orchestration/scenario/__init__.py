"""Scenario files: reading and checking them (:mod:`.scenario`), their acceptance criteria
(:mod:`.expect`) and another FMU in a role (:mod:`.swaps`)."""
