/* The FMI 3.0 co-simulation layer of a sampled role whose samples are the activations of an
 * input clock (fmi3.c: FMI_CLOCKED; its own identity MODEL_CLOCKED_IDENTIFIER,
 * MODEL_CLOCKED_GUID; the clock MODEL_CLOCK_VR, MODEL_CLOCK_NAME, its interval the parameter
 * MODEL_CLOCK_PERIOD). A clocked FMU compiles this file instead of fmi3.c. */
#define FMI_CLOCKED 1
#include "fmi3.c"
