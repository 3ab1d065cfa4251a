/* PDNative: declarations only (value references, sizes, identity) of the tutorial's PD/PI
 * controller in C (docs/swap.md), built by tests/swap/native_pd.py on the shared FMI layer
 * (fmus/native). Its modelDescription (native_pd.py) declares the Controller role's names
 * and units. */
#ifndef PD_NATIVE_CONFIG_H
#define PD_NATIVE_CONFIG_H

#define MODEL_IDENTIFIER "PDNative"
#define MODEL_GUID "{5d1f0c52-8a4e-4b55-9a1e-6b0c3f2d7e10}"

/* parameters (Real, variability fixed): vr 0 .. 9 */
enum { VR_L1 = 0, VR_L2, VR_EDGE_L, VR_LAMBDA_D, VR_K_F, VR_K_I, VR_D_N, VR_K_T, VR_D_T,
       VR_K_TI, N_PARAMS };

/* inputs (Real): vr 10 .. 30 */
#define VR_INPUT0 10
enum { IN_Q1 = 0, IN_Q2, IN_W1, IN_W2, IN_QF1, IN_QF2, IN_QF3, IN_QF4, IN_DQF1, IN_DQF2,
       IN_DQF3, IN_DQF4, IN_LAMBDA, IN_F_T, IN_R_TD, IN_DR_TD, IN_DDR_TD, IN_X1, IN_X2,
       IN_V1, IN_V2, N_INPUTS };

/* outputs tau[1], tau[2]: vr 31, 32 */
#define VR_OUTPUT0 31
enum { OUT_TAU1 = 0, OUT_TAU2, N_OUTPUTS };

/* the torque is computed from the inputs at a step's start (at fmi2ExitInitializationMode
 * from the initial inputs) and held: after initialization, setting an input does not
 * change it until the next step, as in the tutorial's Python FMU */
#define MODEL_FEEDTHROUGH 0

#endif
