/* ControllerNative: declarations only (value references, sizes, identity).
 *
 * The value references are those of the Python Controller FMU (fmus/controller/slave.py as
 * built by orchestration/build/fmus.py), so the two modelDescriptions line up one to one; the
 * names, units and causalities are in modelDescription.xml beside this file.
 */
#ifndef CONTROLLER_NATIVE_CONFIG_H
#define CONTROLLER_NATIVE_CONFIG_H

#define MODEL_IDENTIFIER "ControllerNative"
#define MODEL_GUID "{509b8ae5-9326-4a9d-8541-620731b3187e}"

/* parameters (Real, causality parameter, variability fixed): vr 0 .. N_PARAMS-1, the
 * fields of fmus/controller/params.py ControllerParams in order */
enum {
    VR_T = 0,
    VR_K_R,
    VR_K_P,
    VR_GAMMA1_INV,
    VR_GAMMA2_INV,
    VR_SIGMA1,
    VR_SIGMA2,
    VR_LAMBDA_D,
    VR_K_DN,
    VR_V_REG,
    VR_FAST_ENABLED,
    VR_ADAPTIVE_ENABLED,
    VR_DEFLECTED_KINEMATICS,
    VR_COMPUTE_DELAY,
    VR_FAST_E_MAX,
    VR_FAST_TAU_MAX,
    VR_FAST_DTAU_MAX,
    VR_FAST_BETA,
    VR_WS_R_T_LO,
    VR_WS_R_T_HI,
    VR_ELBOW,
    VR_EDGE_KIND,
    VR_L,
    VR_C1,
    VR_C2,
    VR_R,
    VR_NOM_L1,
    VR_NOM_L2,
    VR_NOM_RHO1,
    VR_NOM_RHO2,
    VR_NOM_EI1,
    VR_NOM_EI2,
    VR_NOM_M_H2,
    VR_NOM_J_H1,
    VR_NOM_J_H2,
    VR_NOM_M_P,
    VR_NOM_J_P,
    VR_NOM_ZETA,
    VR_NOM_J_M1,
    VR_NOM_J_M2,
    VR_NOM_GRAVITY,
    N_PARAMS
};

/* calculated parameters (Real, fixed): the Theorem 3.3 figures of the design */
#define N_CALCULATED 5
#define VR_CALCULATED0 41
enum { CALC_MARGIN = 0, CALC_VARIATION, CALC_RATIO, CALC_MAX_REAL, CALC_MAX_RHO };

/* inputs (Real, discrete): q_r[2], dq_r[2], q_f[4], dq_f[4], lambda, f_t, r_td, dr_td,
 * ddr_td (fmus/controller/law.py INPUTS), then the measured tool tip x_tip[2], v_tip[2]
 * (law.py TIP_INPUTS: not used by the law), declared after every other variable */
#define VR_INPUT0 46
#define N_INPUTS 21
#define VR_INPUT_TAIL 91
#define N_INPUTS_TAIL 4

/* the String parameter: the contour's table (edge_kind = 2, fmus/process/contour.py),
 * declared after every other variable */
#define VR_STRING0 95
#define N_STRINGS 1

/* outputs (Real, discrete), fmus/controller/law.py OUTPUTS element by element */
#define VR_OUTPUT0 63
#define N_OUTPUTS 28

/* tau_k is a direct function of the inputs of sample k, held over the period */
#define MODEL_FEEDTHROUGH 1
#define MODEL_REEVALUATE_AFTER_STEP 0

/* evaluate differs in initialization mode (a singular arm gives zero torque there) */
#define MODEL_TRACKS_INIT 1

/* model_step refuses an input that is not finite itself (fmus/sampling.py check_step) */
#define MODEL_STEP_CHECKS_INPUTS 1

/* the clocked FMI 3.0 FMU (fmus/native/fmi3clocked.c): the samples t0 + k T are the
 * activations of the input clock 'sample', whose interval is the parameter T */
#define MODEL_CLOCKED_IDENTIFIER "ControllerNativeClocked"
#define MODEL_CLOCKED_GUID "{1f0e3c52-7d3b-5b8e-9a40-3c1d2b6f8e71}"
#define MODEL_CLOCK_VR 1000
#define MODEL_CLOCK_NAME "sample"
#define MODEL_CLOCK_PERIOD VR_T

#endif
