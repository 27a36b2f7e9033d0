# Each module is one library built from the .cpp files of its folder; the DEPS lines are the
# architecture (see ARCHITECTURE.md). A module may include only the modules it lists.
rbcsph_module(core DEPS fmt::fmt OpenMP::OpenMP_CXX)
# Which SIMD target the kernels run on (chosen once per process at run time). Every file that
# includes Highway gets the same target policy from here, so that all dispatch tables agree:
# every attainable target is compiled (the portable fallback too, for the tests), except
# SSSE3 (SSE4 covers the x86-64 machines that lack AVX2) and SVE (NEON on ARM; a Batch holds
# at most 8 lanes, SVE's count is only known at run time).
rbcsph_module(simd DEPS rbcsph_core hwy::hwy)
target_compile_definitions(rbcsph_simd PUBLIC HWY_COMPILE_ALL_ATTAINABLE
  "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")
# Highway 1.0.3 adds AVX3_DL (Ice Lake, Zen 4 and later) to the targets only when asked
# (detect_targets.h tests an undefined HWY_BASELINE for it), and refuses to build when the
# baseline is AVX3_DL, as -march=native makes it on those machines: ask for it then.
if(RBCSPH_NATIVE AND NOT RBCSPH_SANITIZE)
  target_compile_definitions(rbcsph_simd PUBLIC HWY_WANT_AVX3_DL)
endif()
rbcsph_module(io DEPS rbcsph_core rbcsph_simd tomlplusplus::tomlplusplus)
rbcsph_module(neighbor DEPS rbcsph_core rbcsph_simd)
rbcsph_module(solver DEPS rbcsph_core)
# The solver's sums are specified to the bit (solver/reduction.hpp: the fixed order the tests
# check): no fused multiply-adds chosen by the compiler, which a build for a target with FMA
# (-march=x86-64-v3) would otherwise place differently in two loops of the same formula.
target_compile_options(rbcsph_solver PRIVATE -ffp-contract=off)
rbcsph_module(sph DEPS rbcsph_core rbcsph_simd rbcsph_neighbor rbcsph_solver)
rbcsph_module(membrane DEPS rbcsph_core NLopt::nlopt)
rbcsph_module(boundary DEPS rbcsph_core rbcsph_simd rbcsph_neighbor rbcsph_sph)
rbcsph_module(coupling DEPS rbcsph_core rbcsph_membrane rbcsph_sph)
rbcsph_module(integrate DEPS rbcsph_core rbcsph_simd)
rbcsph_module(sim DEPS rbcsph_core rbcsph_simd rbcsph_neighbor rbcsph_sph rbcsph_boundary rbcsph_coupling
  rbcsph_integrate)
rbcsph_module(geometry DEPS rbcsph_core)
rbcsph_module(analysis DEPS rbcsph_core rbcsph_neighbor rbcsph_membrane rbcsph_geometry)
rbcsph_module(scenario DEPS rbcsph_sim rbcsph_io rbcsph_analysis rbcsph_membrane)
