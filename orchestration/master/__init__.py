"""The master algorithm: the life cycle of a system of co-simulation FMUs (:mod:`.master`), one
running FMU (:mod:`.instance`), the transfer plan of each micro step (:mod:`.plan`), stops
from outside (:mod:`.aborts`), recording apart from stepping (:mod:`.recorder`), the Python
modules the FMUs bring (:mod:`.pymodules`) and the whole cell as one FMU
(:mod:`.system_slave`)."""
