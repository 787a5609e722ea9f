# model_file: MODEL.json (docs/model-format.md) read into the engine's plain input structs
# (engine/model_input.hpp) — every key checked at its JSON pointer, defaults and the step rule filled in,
# irregularity CSVs read strictly. The engine itself knows no file format. Depends on input/ and engine/.
add_library(viaduct_model_file STATIC model_json.cpp train_json.cpp irregularity_csv.cpp)
target_include_directories(viaduct_model_file PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/viaduct>)
target_link_libraries(viaduct_model_file PUBLIC viaduct_engine viaduct_input nlohmann_json::nlohmann_json)
