// Instruction-set dispatch for the few hottest loops (docs/performance.md, "Update 5"). The
// project is built for baseline x86-64 (no -march=native: host and plugins must agree on Eigen's
// alignment, docs/design.md), which gives loops of doubles two lanes. A function marked
// POEGRASP_HOT_CLONES is compiled also for AVX2 and AVX-512 and the loader picks the best one
// the CPU has (GCC/Clang target_clones, an ELF ifunc). The clones compute the same values bit
// for bit: poegrasp_core is built with -ffp-contract=off, so no clone fuses a multiply and an
// add the baseline rounds twice, and floating-point sums are never reassociated (no
// -ffast-math). Eigen inside a clone keeps its baseline code and alignment: only the compiler's
// own vectorisation of plain loops changes. Define POEGRASP_NO_CLONES to build without.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && defined(__ELF__) && !defined(POEGRASP_NO_CLONES) && \
    !defined(__SANITIZE_ADDRESS__)
#define POEGRASP_HOT_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
// Hand-written AVX-512 kernels (intrinsics in a function with target("avx512f"), chosen at run
// time by __builtin_cpu_supports) where the compiler cannot vectorise a loop itself; each has a
// plain fallback with the same values.
#define POEGRASP_X86_DISPATCH 1
#else
#define POEGRASP_HOT_CLONES
#endif
