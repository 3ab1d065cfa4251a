"""``deburr simulate``: one scenario and its ablations run through the master (:mod:`.run`),
with progress on stderr (:mod:`.progress`)."""
