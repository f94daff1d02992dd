// The shapes of bench_copy.comp (specialization constant 2), shared by GLSL and C++.
#ifndef FACEMOTE_SHADERS_BENCH_COPY_H
#define FACEMOTE_SHADERS_BENCH_COPY_H

#ifdef __cplusplus
#include <cstdint>
namespace facemote::shaders {
#define FACEMOTE_CONST inline constexpr std::uint32_t
#else
#define FACEMOTE_CONST const uint
#endif

FACEMOTE_CONST kShapeStrided = 0;
FACEMOTE_CONST kShapeContiguous = 1;
FACEMOTE_CONST kShapeTexelStrided = 2;
FACEMOTE_CONST kShapeTexelContiguous = 3;
FACEMOTE_CONST kShapeScalar = 4;

// bench_arith.comp's operations (specialization constant 1).
FACEMOTE_CONST kOpFma = 0;
FACEMOTE_CONST kOpPow = 1;
FACEMOTE_CONST kOpSin = 2;
FACEMOTE_CONST kOpExp2 = 3;

#undef FACEMOTE_CONST
#ifdef __cplusplus
}  // namespace facemote::shaders
#endif

#endif
