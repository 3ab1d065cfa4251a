"""The ``deburr`` command line (:mod:`.main`): the dispatcher; each command's parser sits with
its code (``<package>/command.py``)."""
