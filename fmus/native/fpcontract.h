/* No fused multiply-add in the native FMUs, whatever the build flags: a * b + c rounded
 * twice, as Python computes it, so that the C twins give the Python FMUs' doubles.
 * orchestration/build/native.py compiles with -ffp-contract=off already; fmpy's CMake build of
 * the sources uses gnu99, where GCC contracts a * b + c on targets with FMA (aarch64).
 * Every C file of a native FMU includes this header first. */
#ifndef DEBURR_NATIVE_FPCONTRACT_H
#define DEBURR_NATIVE_FPCONTRACT_H

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize ("fp-contract=off")
#endif

#endif
