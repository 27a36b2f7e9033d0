# One test executable per tests/<tier>/test_*.cpp, labelled with its tier (unit, validation,
# regression) so that `ctest -L unit` runs the fast tier. Add a file, get a test.
find_package(GTest REQUIRED)
include(GoogleTest)
set(RBCSPH_ALL_MODULES rbcsph_core rbcsph_io rbcsph_neighbor rbcsph_sph rbcsph_membrane rbcsph_boundary
  rbcsph_coupling rbcsph_integrate rbcsph_sim rbcsph_analysis rbcsph_scenario)
foreach(tier unit validation regression)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/test_*.cpp)
  foreach(src ${_tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${RBCSPH_ALL_MODULES} GTest::gtest_main rbcsph_warnings)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/: shared test helpers
    target_compile_definitions(${name} PRIVATE RBCSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      RBCSPH_BINARY="$<TARGET_FILE:rbcsph>")
    add_dependencies(${name} rbcsph)
    gtest_discover_tests(${name} PROPERTIES LABELS ${tier} DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()
# The dependency rule of ARCHITECTURE.md: no module includes a module its DEPS do not reach.
add_test(NAME ModuleDependencies
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/check_module_deps.cmake)
set_tests_properties(ModuleDependencies PROPERTIES LABELS unit)
# Scripted tests (python readers, CLI behaviour) live in tests/scripts and register themselves.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/CMakeLists.txt)
  add_subdirectory(scripts)
endif()
