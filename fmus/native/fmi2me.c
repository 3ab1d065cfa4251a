/* The FMI 2.0 layer for Model Exchange: fmi2.c with its Model Exchange part (a role with a
 * continuous state, role.h: N_STATES; its own identity MODEL_ME_IDENTIFIER, MODEL_ME_GUID).
 * A Model Exchange FMU lists this file in its SourceFiles instead of fmi2.c. */
#define FMI_MODEL_EXCHANGE 1
#include "fmi2.c"
