/* ProcessNative: declarations only (value references, sizes, identity).
 *
 * The value references are those of the Python Process FMU (fmus/process/slave.py as
 * built by orchestration/build/fmus.py), so the two modelDescriptions line up one to one;
 * the names, units and causalities are in modelDescription.xml beside this file.
 */
#ifndef PROCESS_NATIVE_CONFIG_H
#define PROCESS_NATIVE_CONFIG_H

#define MODEL_IDENTIFIER "ProcessNative"
#define MODEL_GUID "{9e1b4401-7545-4647-9984-d58d60e78b1d}"

/* parameters (Real, causality parameter, variability fixed): vr 0 .. N_PARAMS-1 */
enum {
    VR_EDGE_KIND = 0, VR_L, VR_C1, VR_C2, VR_R,
    VR_K_E, VR_C_E,
    VR_K_B, VR_BURR_THICKNESS, VR_B2, VR_B3, VR_V_REG,
    VR_N_SECTIONS, VR_BURR_START,
    VR_SECTION_END_1, VR_SECTION_END_2, VR_SECTION_END_3, VR_SECTION_END_4,
    VR_BURR_HEIGHT_1, VR_BURR_HEIGHT_2, VR_BURR_HEIGHT_3, VR_BURR_HEIGHT_4,
    N_PARAMS                                   /* = 22 */
};

/* the String parameters: the path of the burr CSV table ('' = use the sections), the
 * contour's table (edge_kind = 2, fmus/process/contour.py), the burr profile as a table */
#define VR_BURR_TABLE 22
#define VR_EDGE 23
#define VR_BURR_PROFILE 24
#define VR_STRING0 VR_BURR_TABLE
#define N_STRINGS 3
enum { STR_BURR_TABLE = 0, STR_EDGE, STR_BURR_PROFILE };

/* inputs (Real): x_tip[1], x_tip[2], v_tip[1], v_tip[2] (continuous) from VR_INPUT0; then
 * t_x (discrete, the time of that tool state), declared after the outputs: VR_INPUT_TAIL */
#define VR_INPUT0 25
enum { IN_X1 = 0, IN_X2, IN_V1, IN_V2, IN_T_X, N_INPUTS };
#define VR_INPUT_TAIL 51
#define N_INPUTS_TAIL 1

/* outputs (Real, continuous), in this order from VR_OUTPUT0; then t_s (discrete, the time
 * of the tool state every other output is computed from: the input t_x), declared last:
 * VR_OUTPUT_TAIL */
#define VR_OUTPUT0 29
enum {
    OUT_F_TIP_1 = 0, OUT_F_TIP_2, OUT_LAMBDA, OUT_F_T, OUT_R_N, OUT_R_T, OUT_DR_N, OUT_DR_T,
    OUT_BURR_HEIGHT, OUT_CHAMFER_DEPTH, OUT_MRR, OUT_REMOVED_VOLUME, OUT_B1, OUT_IN_CONTACT,
    OUT_DF_DX = 14,                            /* dF_dx[1..4], row-major 2x2 */
    OUT_DF_DV = 18,                            /* dF_dv[1..4] */
    OUT_T_S = 22,
    N_OUTPUTS = 23
};
#define VR_OUTPUT_TAIL 52
#define N_OUTPUTS_TAIL 1

#define N_VR (VR_OUTPUT_TAIL + N_OUTPUTS_TAIL) /* = 53 */

/* the outputs are direct functions of the inputs (the contact force) */
#define MODEL_FEEDTHROUGH 1

/* burr profile */
#define N_SECTIONS_MAX 4

#endif
