"""The host's logger callback, for the messages a host must always get (errors, discards).

pythonfmu 0.7.0 drops a slave's messages unless loggingOn and its categories allow them
(pythonfmu-export/src/pythonfmu/Logger.hpp, ``PyLogger::log``). :class:`HostLogger` reads the
callback the host gave ``fmi2Instantiate`` from pythonfmu's logger object (its address is the
slave's ``logger`` argument): a vtable pointer, ``bool debugLogging_``, ``std::string
instanceName_``, ``std::vector<std::string> categories_``, ``const fmi2CallbackFunctions *f_``,
the layout of 0.7.0 on Linux (libstdc++); used only there and once the instance name read from
it matches (docs/pythonfmu.md, errors reach the host).
"""
from __future__ import annotations

import ctypes
import platform
import re
import sys
from pathlib import Path

#: where the fields lie in pythonfmu 0.7.0's Fmi2Logger (bytes from its start)
_DEBUG_LOGGING, _NAME, _CATEGORIES, _FUNCTIONS = 8, 16, 48, 72
#: fmi2CallbackLogger(componentEnvironment, instanceName, status, category, message, ...)
_CALLBACK = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int,
                             ctypes.c_char_p, ctypes.c_char_p)
#: the pythonfmu release whose binary has that layout
LAYOUT_OF = "0.7.0"


def _word(address: int) -> int:
    return ctypes.c_size_t.from_address(address).value


class HostLogger:
    """The host's logger callback and pythonfmu's gate in front of it, read at each message
    (a host may call fmi2SetDebugLogging at any time)."""

    def __init__(self, address: int, name: bytes, callback, environment: int):
        self._address = address
        self._name = name
        self._callback = callback
        self._environment = environment

    @classmethod
    def of(cls, address, instance_name: str, pythonfmu: str | None) -> "HostLogger | None":
        """The host logger behind pythonfmu's logger object at ``address`` (the slave's
        ``logger`` argument), or None where its layout is not known to be that of the
        pythonfmu release ``pythonfmu`` (another release or platform, or the slave made
        without a host)."""
        functions = _functions(address, instance_name, pythonfmu)
        if not functions:
            return None
        logger = _word(functions)                      # fmi2CallbackFunctions.logger
        environment = _word(functions + 4 * ctypes.sizeof(ctypes.c_void_p))
        if logger == 0:
            return None
        return cls(address, instance_name.encode("utf-8"), _CALLBACK(logger), environment)

    def passes(self) -> bool:
        """Whether pythonfmu's own way passes every message on: logging on, no category
        chosen (then a message keeps its place among the others of the call)."""
        a = self._address
        return (ctypes.c_bool.from_address(a + _DEBUG_LOGGING).value
                and _word(a + _CATEGORIES) == _word(a + _CATEGORIES + 8))

    def flush(self, queue: list) -> None:
        """Deliver the messages waiting in a slave's log queue now, as pythonfmu would (all
        of them if it passes every message, else the errors and discards only), and empty
        it: a refused call leaves none for pythonfmu, which would pass them on while the
        Python exception is still pending (fmus/fmi2states.py)."""
        every = self.passes()
        for m in queue:
            if every or m.status >= 2:
                self.send(m.status, m.category or "logAll", m.msg)
        del queue[:]

    def send(self, status: int, category: str, message: str) -> None:
        """Call the host's logger now. The message is a format string to the host (FMI 2.0):
        each '%' doubled."""
        self._callback(self._environment, self._name, int(status), category.encode("utf-8"),
                       message.replace("%", "%%").encode("utf-8"))


def missing_callbacks(address, instance_name: str, pythonfmu: str | None) -> bool:
    """Whether the host gave fmi2Instantiate no callback functions (NULL), read from
    pythonfmu's logger object as :meth:`HostLogger.of` reads them (False where its layout
    is not known)."""
    return _functions(address, instance_name, pythonfmu) == 0


def silence(address) -> None:
    """Switch pythonfmu's own logging off (its debugLogging flag): with no callback
    functions it would call through a NULL pointer (fmus/fmi2states.py)."""
    ctypes.c_bool.from_address(address + _DEBUG_LOGGING).value = False


def _functions(address, instance_name: str, pythonfmu: str | None) -> int | None:
    """The address of the host's fmi2CallbackFunctions from pythonfmu's logger object at
    ``address`` (0: NULL), or None where its layout is not known to be that of the pythonfmu
    release ``pythonfmu``."""
    if (pythonfmu != LAYOUT_OF or not sys.platform.startswith("linux")
            or platform.machine() not in ("x86_64", "aarch64")
            or not isinstance(address, int) or address == 0):
        return None
    name = instance_name.encode("utf-8")
    text, size = _word(address + _NAME), _word(address + _NAME + 8)
    if size != len(name) or (size and (text == 0 or ctypes.string_at(text, size) != name)):
        return None
    return _word(address + _FUNCTIONS)


def built_with(resources: str | None) -> str | None:
    """The release of the pythonfmu an FMU was built with (its binary's: the one whose
    Python side its resources/ carry, e.g. "0.7.0"), or None."""
    if resources is None:
        return None
    try:
        text = (Path(resources) / "pythonfmu" / "_version.py").read_text()
    except OSError:
        return None
    m = re.search(r"__version__\s*=\s*[\"']([^\"']+)[\"']", text)
    return m.group(1) if m else None
