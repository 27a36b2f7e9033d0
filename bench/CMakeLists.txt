# Benchmark programs (never timed tests): Google Benchmark kernels in bench/*.cpp.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  foreach(src ${_bench})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE rbcsph_scenario benchmark::benchmark rbcsph_warnings)
    target_compile_definitions(${name} PRIVATE RBCSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
  # The prototypes of other pair-loop designs are hand-written AVX-512 (measured on an AVX-512
  # machine, docs/performance.md): built for it whatever RBCSPH_NATIVE says; run them only there.
  foreach(name bench_mixed_precision bench_pair_tiles)
    if(TARGET ${name} AND NOT RBCSPH_SANITIZE)
      target_compile_options(${name} PRIVATE -mavx512f -mavx512dq -mavx512vl -mavx512bw -mavx2 -mfma)
    endif()
  endforeach()
endif()
