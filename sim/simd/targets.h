// The Highway configuration every translation unit that compiles vector code shares, included by
// sim/simd/lanes.h before Highway itself (so no file can compile the vector passes in another
// mode). Two modes, chosen by the build (CMakeLists.txt, PERIGRAN_NATIVE):
// - native (HWY_COMPILE_ONLY_STATIC, set PUBLIC on perigran_sim): one target, the build's -march;
// - portable (the default here): Highway's runtime dispatch. The vector passes are compiled for
//   the baseline (Highway's SCALAR target on x86-64), SSE4, AVX2, AVX-512 (AVX3) and AVX-512 with
//   VNNI/VBMI2 (AVX3_DL), and the step loop runs the widest one the CPU it runs on supports
//   (sim/run/force_kernels.h).
// AVX3_DL is listed explicitly: Highway 1.0.3 leaves it out of the dynamic targets unless asked,
// and then refuses a -march that has it (sapphirerapids, native on AVX-512 CPUs with
// VP2INTERSECT) with "best baseline should be included in dynamic targets". SSSE3 is left out: a
// CPU with SSSE3 and no SSE4 runs the baseline target.
#pragma once

#if defined(HIGHWAY_HWY_DETECT_TARGETS_H_) && !defined(HWY_WANT_AVX3_DL)
#error "Highway was included before sim/simd/targets.h, without perigran_sim's definitions"
#endif
#ifndef HWY_WANT_AVX3_DL
#define HWY_WANT_AVX3_DL 1
#endif
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3
#endif
