/* SensorsNative: declarations only (value references, sizes, identity).
 *
 * The value references are those of the Python Sensors FMU (fmus/sensors/slave.py as built
 * by orchestration/build/fmus.py), so the two modelDescriptions line up one to one; the
 * names, units and causalities are in modelDescription.xml beside this file.
 */
#ifndef SENSORS_NATIVE_CONFIG_H
#define SENSORS_NATIVE_CONFIG_H

#define MODEL_IDENTIFIER "SensorsNative"
#define MODEL_GUID "{cd204f94-0e95-5615-8423-5857ca0c9078}"

/* parameters (Real, causality parameter, variability fixed): vr 0 .. N_PARAMS-1, the
 * fields of fmus/sensors/params.py SensorsParams in declaration order */
enum {
    VR_T = 0, VR_SEED, VR_NOISE, VR_QUANTIZATION, VR_FORCE_FILTER, VR_STAMPED,
    VR_SIGMA_EPS, VR_F_C_MODAL, VR_COUNTS_PER_REV, VR_DECODING, VR_GEAR_1, VR_GEAR_2,
    VR_F_C_JOINT, VR_SIGMA_FORCE, VR_F_C_FORCE, VR_OFFSET_LAMBDA, VR_OFFSET_F_T,
    /* the plant's fields that define its mode shapes and its gauges */
    VR_L1, VR_L2, VR_RHO1, VR_RHO2, VR_EI1, VR_EI2, VR_M_H2, VR_J_H2, VR_M_P, VR_J_P,
    VR_THICK1, VR_THICK2, VR_X_G_1, VR_X_G_2, VR_X_G_3, VR_X_G_4,
    N_PARAMS                                   /* = 33 */
};

/* inputs (Real, discrete): eps[1..4], q_r_true[1..2], lambda_true, f_t_true (model.py
 * INPUTS) from VR_INPUT0; then t_s (the time of the tool state the forces describe),
 * declared after every other variable: VR_INPUT_TAIL */
#define VR_INPUT0 33
enum {
    IN_EPS = 0, IN_Q_R_TRUE = 4, IN_LAMBDA_TRUE = 6, IN_F_T_TRUE = 7, IN_T_S = 8,
    N_INPUTS = 9
};
/* the inputs of a sample (all but t_s): those a step refuses if they are not finite */
#define N_SAMPLE_INPUTS 8
#define VR_INPUT_TAIL 55
#define N_INPUTS_TAIL 1

/* outputs (Real, discrete), in this order from VR_OUTPUT0 (model.py OUTPUTS) */
#define VR_OUTPUT0 41
enum {
    OUT_Q_R = 0, OUT_DQ_R = 2, OUT_Q_F = 4, OUT_DQ_F = 8, OUT_LAMBDA = 12, OUT_F_T = 13,
    N_OUTPUTS = 14
};

/* sample k is a direct function of its inputs, held over the period */
#define MODEL_FEEDTHROUGH 1
#define MODEL_REEVALUATE_AFTER_STEP 0

/* model_step refuses an input that is not finite itself (fmus/sampling.py check_step) */
#define MODEL_STEP_CHECKS_INPUTS 1

#endif
