# The `viaduct` command line: one file per sub-command (cmd_<name>.cpp), registered in main.cpp.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(viaduct ${app_sources})
target_link_libraries(viaduct PRIVATE viaduct_engine viaduct_model_file viaduct_psd viaduct_eurocode viaduct_campaigns viaduct_reports viaduct_verification CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(viaduct PRIVATE viaduct_campaigns_mpi)  # mpirun -np N viaduct run (campaigns/run/mpi_runner.hpp)
target_compile_definitions(viaduct PRIVATE VIADUCT_VERSION="${PROJECT_VERSION}")
foreach(cmd profile trains run report plan)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd}.cpp)
    string(TOUPPER ${cmd} CMD)
    target_compile_definitions(viaduct PRIVATE VIADUCT_HAS_${CMD}=1)
  endif()
endforeach()

# `viaduct demo` embeds examples/smoke.json: the demo and `viaduct run` on the example run the same
# parser and the same pipeline.
set(demo_json ${PROJECT_SOURCE_DIR}/examples/smoke.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${demo_json})
file(READ ${demo_json} VIADUCT_DEMO_JSON)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/demo_campaign.inc "R\"VIADUCT_JSON(${VIADUCT_DEMO_JSON})VIADUCT_JSON\"\n")
# ... and the limits file it names (examples/annex/project_limits.json), inlined by the demo.
set(demo_limits_json ${PROJECT_SOURCE_DIR}/examples/annex/project_limits.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${demo_limits_json})
file(READ ${demo_limits_json} VIADUCT_DEMO_LIMITS_JSON)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/demo_limits.inc "R\"VIADUCT_JSON(${VIADUCT_DEMO_LIMITS_JSON})VIADUCT_JSON\"\n")
target_include_directories(viaduct PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
