cmake_minimum_required(VERSION 3.25)
project(rbcsph VERSION 0.1.0 LANGUAGES CXX)

# One library per module; the dependency rule is in ARCHITECTURE.md:
#   core <- neighbor, sph, membrane, boundary <- coupling <- integrate <- sim <- scenario, analysis <- app
#   io sees only core.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RBCSPH_WERROR "Treat warnings as errors" ON)
option(RBCSPH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# Off by default: the vector kernels are compiled for every SIMD target and chosen at run time
# (Google Highway, src/simd/target.hpp), so one binary runs the best path of any x86-64 or ARM
# processor. ON adds -march=native to everything (the binary then runs only on such machines).
option(RBCSPH_NATIVE "Optimise for the build machine (-march=native)" OFF)
option(RBCSPH_BUILD_TESTS "Build the test suite" ON)
option(RBCSPH_BUILD_BENCH "Build the benchmarks" ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(hwy REQUIRED)  # Google Highway (Debian libhwy-dev): one kernel source, every SIMD target

add_library(rbcsph_warnings INTERFACE)
target_compile_options(rbcsph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${RBCSPH_WERROR}>:-Werror>
  # GCC 12 reports false stringop-overflow on std::vector::resize at -O3 and array-bounds and restrict (GCC bugs 106199, 107852, 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow -Wno-array-bounds -Wno-restrict>)
if(RBCSPH_NATIVE AND NOT RBCSPH_SANITIZE)
  target_compile_options(rbcsph_warnings INTERFACE -march=native)
endif()
if(RBCSPH_SANITIZE)
  target_compile_options(rbcsph_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(rbcsph_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Build information baked into run.json: refreshed at every build (cmake/build_info.cmake).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(RBCSPH_BUILD_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(RBCSPH_NATIVE AND NOT RBCSPH_SANITIZE)
  string(APPEND RBCSPH_BUILD_FLAGS " -march=native")
endif()
if(RBCSPH_SANITIZE)
  string(APPEND RBCSPH_BUILD_FLAGS " -fsanitize=address,undefined")
endif()
string(STRIP "${RBCSPH_BUILD_FLAGS}" RBCSPH_BUILD_FLAGS)
add_custom_target(rbcsph_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/core/build_info.hpp
    -DPROJECT_VERSION=${PROJECT_VERSION} "-DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}"
    "-DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION}" "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    "-DRBCSPH_BUILD_FLAGS=${RBCSPH_BUILD_FLAGS}" -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/core/build_info.hpp
  COMMENT "Build information (commit, flags)")

# rbcsph_module(NAME DEPS ...): library rbcsph_NAME from src/NAME/*.cpp (header-only if none).
function(rbcsph_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(_src)
    add_library(rbcsph_${name} STATIC ${_src})
    target_include_directories(rbcsph_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(rbcsph_${name} PUBLIC ${M_DEPS} PRIVATE rbcsph_warnings)
  else()
    add_library(rbcsph_${name} INTERFACE)
    target_include_directories(rbcsph_${name} INTERFACE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(rbcsph_${name} INTERFACE ${M_DEPS})
  endif()
endfunction()

add_subdirectory(src)
file(GLOB RBCSPH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
add_executable(rbcsph ${RBCSPH_APP_SOURCES})
target_link_libraries(rbcsph PRIVATE rbcsph_scenario rbcsph_io rbcsph_analysis CLI11::CLI11 rbcsph_warnings)
# The two users of generated/core/build_info.hpp.
add_dependencies(rbcsph rbcsph_build_info)
add_dependencies(rbcsph_io rbcsph_build_info)
target_compile_definitions(rbcsph PRIVATE RBCSPH_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")

if(RBCSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RBCSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
