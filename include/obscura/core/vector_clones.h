// SPDX-License-Identifier: Apache-2.0
/// @file vector_clones.h
/// @brief OBSCURA_VECTOR_CLONES: build a row kernel for AVX2 and for the baseline ISA (GCC / Clang
///        `target_clones`, picked at load time), so that one binary vectorises wide where the CPU
///        can and still runs everywhere. Define OBSCURA_NO_TARGET_CLONES to build the baseline only.
///        OBSCURA_INLINE forces helpers inline, so that they are compiled for each clone's ISA.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(OBSCURA_NO_TARGET_CLONES)
#define OBSCURA_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define OBSCURA_VECTOR_CLONES
#endif

#if defined(__GNUC__) || defined(__clang__)
#define OBSCURA_INLINE inline __attribute__((always_inline))
#else
#define OBSCURA_INLINE inline
#endif
