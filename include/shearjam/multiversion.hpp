#pragma once
// SHEARJAM_MULTIVERSION: compile a hot function twice, for baseline x86-64 and for x86-64-v3
// (AVX2), and let the loader pick one per process. Results are bit-identical on both paths:
// -ffp-contract=off forbids FMA contraction (guarded by Build.NoFusedMultiplyAddContraction)
// and vector lanes do the same IEEE double arithmetic as scalar code. Off under
// AddressSanitizer (ifunc resolvers run before it is initialised) and with
// -DSHEARJAM_NO_MULTIVERSION.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(SHEARJAM_NO_MULTIVERSION)
#define SHEARJAM_MULTIVERSION __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define SHEARJAM_MULTIVERSION
#endif
