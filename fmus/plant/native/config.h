/* PlantNative: declarations only (value references, sizes, identity).
 *
 * The value references are those of the Python Plant FMU (fmus/plant/slave.py as built by
 * orchestration/build/fmus.py), so the two modelDescriptions line up one to one; the names,
 * units and causalities are in modelDescription.xml beside this file.
 */
#ifndef PLANT_NATIVE_CONFIG_H
#define PLANT_NATIVE_CONFIG_H

#define MODEL_IDENTIFIER "PlantNative"
#define MODEL_GUID "{ca861d26-8387-5cbe-b1c3-4aac72465deb}"

/* parameters (Real, causality parameter, variability fixed): vr 0 .. N_PARAMS-1, the
 * fields of fmus/plant/params.py PlantFmuParams in declaration order */
enum {
    VR_L1 = 0, VR_L2, VR_RHO1, VR_RHO2, VR_EI1, VR_EI2, VR_M_H2, VR_J_H1, VR_J_H2, VR_M_P,
    VR_J_P, VR_ZETA, VR_Q_R0_1, VR_Q_R0_2, VR_THICK1, VR_THICK2, VR_J_M1, VR_J_M2,
    VR_GRAVITY, VR_H_MAX, VR_INTEGRATOR,
    /* the drives' limits (drives.h) */
    VR_SATURATION, VR_TAU_MAX1, VR_TAU_MAX2, VR_FRICTION, VR_F_C1, VR_F_C2, VR_F_V1, VR_F_V2,
    VR_DQ_REG,
    VR_X_G_1, VR_X_G_2, VR_X_G_3, VR_X_G_4,   /* the strain gauges' positions */
    VR_FORCE_JACOBIAN,
    N_PARAMS                                   /* = 35 */
};

/* calculated parameters (Real, fixed, from the parameters): mode_freq[1..4] */
#define VR_CALCULATED0 35
#define N_CALCULATED 4

/* inputs (Real): tau[1..2], F_tip[1..2], dF_dx[1..4], dF_dv[1..4] (continuous) from
 * VR_INPUT0; then t_s (discrete: the time of the tool state F_tip, dF_dx, dF_dv were
 * computed from), declared after every other variable: VR_INPUT_TAIL */
#define VR_INPUT0 39
enum {
    IN_TAU1 = 0, IN_TAU2, IN_F_TIP1, IN_F_TIP2, IN_DF_DX = 4, IN_DF_DV = 8, IN_T_S = 12,
    N_INPUTS = 13
};
#define VR_INPUT_TAIL 79
#define N_INPUTS_TAIL 1

/* outputs (Real), in this order from VR_OUTPUT0 (fmus/plant/model.py OUTPUTS); then t_x
 * (discrete: the time of the state the outputs describe), declared after them: VR_OUTPUT_TAIL */
#define VR_OUTPUT0 51
enum {
    OUT_Q_R = 0, OUT_DQ_R = 2, OUT_Q_F = 4, OUT_DQ_F = 8, OUT_X_TIP = 12, OUT_V_TIP = 14,
    OUT_STRAIN = 16, OUT_TIP_DEFLECTION = 18, OUT_ENERGY = 20, OUT_TAU_APPLIED = 21,
    OUT_EPS = 23,                              /* the strain gauges (gauges.c) */
    OUT_T_X = 27,
    N_OUTPUTS = 28
};
#define VR_OUTPUT_TAIL 78
#define N_OUTPUTS_TAIL 1

/* the outputs depend on the state only: the inputs are held over a step */
#define MODEL_FEEDTHROUGH 0

/* The plant as a Model Exchange FMU (model.c, its end): the continuous state x = [q; q'] of
 * model.h (12), which are the outputs q_r, q_f, dq_r, dq_f; der(x_i) has the value reference
 * VR_DERIVATIVE0 + i (after every variable of the co-simulation FMU) */
#define MODEL_ME_IDENTIFIER "PlantNativeME"
#define MODEL_ME_GUID "{76e1e52d-d791-5883-a4df-e8fc1e30c123}"
#define N_STATES 12
#define VR_DERIVATIVE0 80

#endif
