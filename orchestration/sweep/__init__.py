"""``deburr sweep``: parameter studies of a scenario on Dask (docs/studies.md)."""
