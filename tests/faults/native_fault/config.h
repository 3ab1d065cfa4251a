/* NativeFault: declarations only (value references, sizes, identity) of the fault tests'
 * native FMU (tests/faults/faulty_fmus.py builds it on the shared FMI layer, fmus/native).
 * Variables: fail_at (vr 0, parameter), u (vr 1, input), y (vr 2, output). */
#ifndef NATIVE_FAULT_CONFIG_H
#define NATIVE_FAULT_CONFIG_H

#define MODEL_IDENTIFIER "NativeFault"
#define MODEL_GUID "{8c4e810f-3df3-4a00-8276-176fa3c9f000}"

/* parameter (Real, variability fixed): the first step with t >= fail_at fails */
enum { VR_FAIL_AT = 0, N_PARAMS };

#define VR_INPUT0 1
enum { IN_U = 0, N_INPUTS };

#define VR_OUTPUT0 2
enum { OUT_Y = 0, N_OUTPUTS };

/* y is the lag's state: no direct feedthrough */
#define MODEL_FEEDTHROUGH 0

#endif
