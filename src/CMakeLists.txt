# Each module is one library built from the .cpp files of its folder; the DEPS lines are the
# architecture (see ARCHITECTURE.md). A module may include only the modules it lists.
rbcsph_module(core DEPS fmt::fmt OpenMP::OpenMP_CXX)
rbcsph_module(io DEPS rbcsph_core tomlplusplus::tomlplusplus)
rbcsph_module(neighbor DEPS rbcsph_core)
rbcsph_module(solver DEPS rbcsph_core)
rbcsph_module(sph DEPS rbcsph_core rbcsph_neighbor rbcsph_solver)
# The implicit viscous operator's pair loop vectorises only with a square root that sets no errno
# (GCC 12 keeps the libm call otherwise); nothing there reads errno, and the values are the same.
set_source_files_properties(sph/viscous_operator.cpp TARGET_DIRECTORY rbcsph_sph PROPERTIES COMPILE_OPTIONS -fno-math-errno)
rbcsph_module(membrane DEPS rbcsph_core NLopt::nlopt)
rbcsph_module(boundary DEPS rbcsph_core rbcsph_neighbor rbcsph_sph)
rbcsph_module(coupling DEPS rbcsph_core rbcsph_membrane)
rbcsph_module(integrate DEPS rbcsph_core)
rbcsph_module(sim DEPS rbcsph_core rbcsph_neighbor rbcsph_sph rbcsph_boundary rbcsph_coupling
  rbcsph_integrate)
rbcsph_module(analysis DEPS rbcsph_core rbcsph_membrane)
rbcsph_module(scenario DEPS rbcsph_sim rbcsph_io rbcsph_analysis rbcsph_membrane)
