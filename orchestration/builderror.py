"""The error every step of ``deburr build`` raises."""


class BuildError(Exception):
    """The build failed; the message names what is wrong."""
