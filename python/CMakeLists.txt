# The Python module `rbcsph` (pybind11): a thin layer over the same static libraries as the
# program (ARCHITECTURE.md). Built into build/python, with its type stub, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import rbcsph"
# works after the ordinary build; `cmake --install build` puts both where Debian's python finds
# them (RBCSPH_PYTHON_INSTALL_DIR).
#
# The interpreter and pybind11 were found by the top-level CMakeLists.txt (Debian's python).
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

file(GLOB _py_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO or stripping, the libraries are compiled as for the program.
pybind11_add_module(rbcsph_python MODULE NO_EXTRAS ${_py_src})
set_target_properties(rbcsph_python PROPERTIES OUTPUT_NAME rbcsph
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(rbcsph_python PRIVATE rbcsph_scenario rbcsph_io rbcsph_analysis rbcsph_membrane
  rbcsph_warnings)
target_compile_definitions(rbcsph_python PRIVATE RBCSPH_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
add_dependencies(rbcsph_python rbcsph_build_info)

# The type stubs beside the module (type hints and docstrings for editors and type checkers): a
# folder rbcsph/ of .pyi files only, which `import rbcsph` passes over for the module itself.
set(_stubs ${CMAKE_CURRENT_SOURCE_DIR}/rbcsph/__init__.pyi ${CMAKE_CURRENT_SOURCE_DIR}/rbcsph/membrane.pyi)
set(_stubs_built ${CMAKE_BINARY_DIR}/python/rbcsph/__init__.pyi ${CMAKE_BINARY_DIR}/python/rbcsph/membrane.pyi)
add_custom_command(OUTPUT ${_stubs_built}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/python/rbcsph
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_stubs} ${CMAKE_BINARY_DIR}/python/rbcsph/
  DEPENDS ${_stubs} COMMENT "Python stubs rbcsph/*.pyi")
add_custom_target(rbcsph_python_stubs ALL DEPENDS ${_stubs_built})
add_dependencies(rbcsph_python rbcsph_python_stubs)

execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE _py_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(RBCSPH_PYTHON_INSTALL_DIR "${_py_platlib}" CACHE PATH
  "Where `cmake --install` puts the Python module (default: the platlib of ${Python_EXECUTABLE})")
install(TARGETS rbcsph_python LIBRARY DESTINATION ${RBCSPH_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES ${_stubs} DESTINATION ${RBCSPH_PYTHON_INSTALL_DIR}/rbcsph COMPONENT python)

if(RBCSPH_BUILD_TESTS)
  # The python tier: pytest (Debian python3-pytest) on the module just built, one CTest test
  # per file so that they run side by side.
  file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${_py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RBCSPH_BINARY=$<TARGET_FILE:rbcsph>;RBCSPH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endforeach()
endif()
