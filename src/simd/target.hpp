#pragma once
/// \file Which instruction set the vector kernels run on (Google Highway targets, chosen at run
/// time). Every kernel of sph/, boundary/ and integrate/ that is written against Highway is
/// compiled once per target of `compiledTargets()` (hwy/foreach_target.h) and called through
/// `dispatchIndex`: one binary, built without -march=native, runs the best target the processor
/// has (ARCHITECTURE.md, "One kernel source, every target").
///
/// The process-wide choice (`chosenTarget`) is the best available target, or the one the
/// environment variable RBCSPH_SIMD names (avx512, avx2, sse4, neon, scalar), which may only be
/// lower; it is made once and never changes. Objects that run kernels (sph::FluidForces,
/// boundary::WallsAdami2012, sim::Simulation) hold their own target, so that tests run several
/// targets side by side in one process.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rbcsph::simd {

/// One Highway target: a single bit of HWY_TARGETS (HWY_AVX3, HWY_AVX2, HWY_SSE4, HWY_NEON,
/// HWY_EMU128, ...). 0 means "the process-wide choice" where a target is an option.
using Target = std::int64_t;

/// The targets this binary holds kernels for, best first.
std::vector<Target> compiledTargets();
/// Those of them this processor (and operating system) can run, best first.
std::vector<Target> availableTargets();
/// The best available target, or the one RBCSPH_SIMD names. Throws UserError (one line:
/// "RBCSPH_SIMD=...: ... (available: ...)") if the variable names no target or one that is not
/// available; decided once per process (thread-safe), later calls return the same.
Target chosenTarget();
/// `t`, or chosenTarget() for 0.
inline Target resolve(Target t) { return t != 0 ? t : chosenTarget(); }
/// Highway's name of a target ("AVX3", "AVX2", "SSE4", "NEON", "EMU128"): run.json's `simd_target`.
std::string targetName(Target t);
/// The RBCSPH_SIMD value that selects a target ("avx512", "avx2", "sse4", "neon", "scalar").
std::string optionName(Target t);
/// The target an RBCSPH_SIMD value names among `available` (0: none of them). "avx512" is
/// the best AVX-512 target compiled (AVX3_DL before AVX3), "scalar" the portable fallback.
Target targetFromOption(const std::string& option, const std::vector<Target>& available);
/// Index of target t in a Highway dispatch table (HWY_DISPATCH_TABLE of an HWY_EXPORT): the
/// same for every translation unit of this build. Precondition: t is one of compiledTargets().
std::size_t dispatchIndex(Target t);

}  // namespace rbcsph::simd
