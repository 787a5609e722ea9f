find_package(benchmark REQUIRED)
# One benchmark program per file: bench/bench_<name>.cpp -> bench_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# `cmake --build build --target bench` builds them all (bench/RESULTS.md gives each program's command).
add_custom_target(bench)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  add_dependencies(bench ${name})
  target_link_libraries(${name} PRIVATE viaduct_engine viaduct_model_file viaduct_psd viaduct_eurocode viaduct_campaigns benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE VIADUCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
