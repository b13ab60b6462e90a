#pragma once
/// @file
/// Inlining control for the hot paths (GCC and Clang; no effect elsewhere).
///
/// A one-step integrator's step on a small fixed-size model is a few dozen flops: it must
/// inline into the caller's loop (the state then stays in registers). GCC inlines a function
/// by its estimated size, and the paths a step rarely takes (a throw, the report of a failed
/// step, the recomputation of the operators for a new step size) count in that estimate, so
/// they are kept out of line.

#if defined(__GNUC__)
/// Out of line and cold (placed away from the hot code, optimized for size): throws and
/// failure reports.
#define NSTS_COLD __attribute__((cold, noinline))
/// Out of line but not cold: work that an adaptive driver does at every step and a
/// constant-step loop does once (the operators of a new step size).
#define NSTS_NOINLINE __attribute__((noinline))
/// Always inlined: the hot path of a step (the step, its LTI part, the LCP call on the active
/// contacts). GCC's size estimate alone leaves them out of line in some translation units and
/// not in others (measured: the same 1-DOF loop at 5–7 ns or 9–14 ns per step, by what else
/// the file contains); out of line, the state, the impulses and the counters go through memory.
#define NSTS_INLINE inline __attribute__((always_inline))
#else
#define NSTS_COLD
#define NSTS_NOINLINE
#define NSTS_INLINE inline
#endif
