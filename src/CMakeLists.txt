# Each module is one library built from the .cpp files of its folder; the DEPS lines are the
# architecture (see ARCHITECTURE.md). A module may include only the modules it lists.
rbcsph_module(core DEPS fmt::fmt OpenMP::OpenMP_CXX)
rbcsph_module(io DEPS rbcsph_core tomlplusplus::tomlplusplus)
rbcsph_module(neighbor DEPS rbcsph_core)
rbcsph_module(sph DEPS rbcsph_core rbcsph_neighbor)
rbcsph_module(membrane DEPS rbcsph_core NLopt::nlopt)
rbcsph_module(boundary DEPS rbcsph_core rbcsph_neighbor rbcsph_sph)
rbcsph_module(coupling DEPS rbcsph_core rbcsph_membrane)
rbcsph_module(integrate DEPS rbcsph_core)
rbcsph_module(sim DEPS rbcsph_core rbcsph_neighbor rbcsph_sph rbcsph_boundary rbcsph_coupling
  rbcsph_integrate)
rbcsph_module(geometry DEPS rbcsph_core)
rbcsph_module(analysis DEPS rbcsph_core rbcsph_membrane rbcsph_geometry)
rbcsph_module(scenario DEPS rbcsph_sim rbcsph_io rbcsph_analysis rbcsph_membrane)
