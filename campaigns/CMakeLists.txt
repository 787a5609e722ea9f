# campaigns: campaign files, case expansion, the parallel resumable runner, the SQLite store, aggregation.
# Drives engine, psd and eurocode; nothing below depends on it.
find_package(SQLite3 REQUIRED)
add_library(viaduct_campaigns STATIC campaign.cpp campaign_sections.cpp expansion.cpp runner.cpp store.cpp aggregate.cpp
                              plan.cpp output_lock.cpp guards.cpp case_metrics.cpp sampling.cpp estimators.cpp uncertain.cpp)
target_include_directories(viaduct_campaigns PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(viaduct_campaigns PUBLIC viaduct_engine viaduct_model_file viaduct_psd viaduct_eurocode SQLite::SQLite3
                                               OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
# Scale-out (docs/cluster.md): shards of a campaign and their merge.
target_sources(viaduct_campaigns PRIVATE shard.cpp merge.cpp)
# `mpirun -np N viaduct run`: a library of its own, so that switching VIADUCT_WITH_MPI rebuilds one file
# and a build without MPI installed needs nothing of it (the file then only refuses several processes).
add_library(viaduct_campaigns_mpi STATIC mpi_runner.cpp)
target_link_libraries(viaduct_campaigns_mpi PUBLIC viaduct_campaigns)
if(VIADUCT_WITH_MPI)
  target_link_libraries(viaduct_campaigns_mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(viaduct_campaigns_mpi PRIVATE VIADUCT_WITH_MPI=1)
endif()
