/* NativeFault: declarations only (value references, sizes, identity) of the fault tests'
 * native FMU (tests/faults/faulty_fmus.py builds it on the shared FMI layer, fmus/native).
 * Variables: fail_at, slow_at, slow_for (vr 0-2, parameters), u (vr 3, input), y (vr 4,
 * output). */
#ifndef NATIVE_FAULT_CONFIG_H
#define NATIVE_FAULT_CONFIG_H

#define MODEL_IDENTIFIER "NativeFault"
#define MODEL_GUID "{8c4e810f-3df3-4a00-8276-176fa3c9f000}"

/* parameters (Real, variability fixed): the first step with t >= fail_at fails; the first
 * step with t >= slow_at takes slow_for seconds of wall time */
enum { VR_FAIL_AT = 0, VR_SLOW_AT, VR_SLOW_FOR, N_PARAMS };

#define VR_INPUT0 3
enum { IN_U = 0, N_INPUTS };

#define VR_OUTPUT0 4
enum { OUT_Y = 0, N_OUTPUTS };

/* y is the lag's state: no direct feedthrough */
#define MODEL_FEEDTHROUGH 0

#endif
