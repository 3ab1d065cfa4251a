/* TrajectoryNative: declarations only (value references, sizes, identity).
 *
 * The value references are those of the Python Trajectory FMU (fmus/trajectory/slave.py as
 * built by orchestration/build/fmus.py), so the two modelDescriptions line up one to one; the
 * names, units and causalities are in modelDescription.xml beside this file.
 */
#ifndef TRAJECTORY_NATIVE_CONFIG_H
#define TRAJECTORY_NATIVE_CONFIG_H

#define MODEL_IDENTIFIER "TrajectoryNative"
#define MODEL_GUID "{7deef6db-96f7-450a-b1cf-01677e019709}"

/* parameters (Real, causality parameter, variability fixed): vr 0 .. N_PARAMS-1 */
enum {
    VR_F_TD = 0, VR_B3, VR_V0, VR_V_E, VR_T, VR_PE_AMP, VR_PE_FREQ, VR_R_T0, VR_MODIFY,
    VR_INPUT_AGE, VR_STAMPED, VR_V_MAX, VR_E_MAX, VR_R_T_END, VR_A_STOP, VR_TAU_STOP,
    N_PARAMS                                                        /* = 16 */
};

/* inputs (Real, discrete): the process's r_t, dr_t, f_t and t_s (the time of the tool state
 * they describe) */
#define VR_INPUT0 16
enum { IN_R_T = 0, IN_DR_T, IN_F_T, IN_T_S, N_INPUTS };

/* outputs (Real), in this order from VR_OUTPUT0 */
#define VR_OUTPUT0 20
enum { OUT_R_TD = 0, OUT_DR_TD, OUT_DDR_TD, OUT_R_TC, OUT_V_C, OUT_ADAPTING, N_OUTPUTS };

/* the outputs depend on the state and the time only: the inputs are sampled by a step */
#define MODEL_FEEDTHROUGH 0


/* model_step refuses an input that is not finite itself (fmus/sampling.py check_step) */
#define MODEL_STEP_CHECKS_INPUTS 1

#endif
