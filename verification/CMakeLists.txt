# verification: the verification suite and manual (`viaduct verify`, docs/verification.md). Each case checks
# the engine, psd and eurocode libraries against an independent reference (verification/reference.cpp:
# closed forms and small solvers that use no production code). Linked above engine, psd, eurocode and
# campaigns (the uncertain-parameter cases run a campaign in memory); uses reports/ for the HTML and PDF.
add_library(viaduct_verification STATIC case.cpp reference.cpp suite.cpp report.cpp
  beams.cpp moving_force.cpp interaction.cpp modal.cpp procedure.cpp psd_cases.cpp seed.cpp uncertainty.cpp viaducts.cpp torsion.cpp lateral.cpp)
# Each case file names its deck's constants (L, EI, mu, group) at file scope: the torsion and lateral cases
# share those names with the viaduct case, so a unity build (CMAKE_UNITY_BUILD) compiles them on their own.
set_source_files_properties(torsion.cpp lateral.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(viaduct_verification PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(viaduct_verification PUBLIC viaduct_engine viaduct_model_file viaduct_psd viaduct_eurocode viaduct_campaigns viaduct_reports
                                           nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
target_compile_definitions(viaduct_verification PRIVATE VIADUCT_VERSION="${PROJECT_VERSION}")
