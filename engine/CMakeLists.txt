# engine: the track–bridge finite-element model, moving forces, modes (and, later, vehicles and coupling).
# Depends on no other Viaduct folder.
add_library(viaduct_engine STATIC
  beam.cpp
  coupled_passage.cpp
  energy_balance.cpp
  irregularity.cpp
  json_input.cpp
  model_json.cpp
  modes.cpp
  newmark.cpp
  passage.cpp
  simulate.cpp
  sparse_ldlt.cpp
  structure.cpp
  track_presets.cpp
  train_model.cpp
  vehicle_presets.cpp)
target_include_directories(viaduct_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(viaduct_engine PUBLIC Eigen3::Eigen Spectra::Spectra viaduct_suitesparse
                                            nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
