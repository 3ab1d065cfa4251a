/* The FMI 3.0 layer for Model Exchange: fmi3.c with its Model Exchange part (a role with a
 * continuous state, role.h: N_STATES; its own identity MODEL_ME_IDENTIFIER, MODEL_ME_GUID).
 * A Model Exchange FMU compiles this file instead of fmi3.c. */
#define FMI_MODEL_EXCHANGE 1
#include "fmi3.c"
