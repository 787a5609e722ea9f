# psd: track-irregularity spectra, EN 13848 bands and reproducible profile realisations (issue 4).
# Depends on FFTW, the header-only Random123 Philox and nlohmann-json, and of ours only on the strict JSON
# input layer (input/: the irregularity sections of campaigns and the profile SPEC are parsed here, once).
add_library(viaduct_psd STATIC
  bands.cpp
  defects.cpp
  fft.cpp
  irregularity_input.cpp
  profile_spec.cpp
  quality.cpp
  realisation.cpp
  spectral.cpp
  spectrum.cpp
  variance.cpp
  welch.cpp)
target_include_directories(viaduct_psd PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/viaduct>)
target_link_libraries(viaduct_psd PUBLIC viaduct_input PkgConfig::FFTW3 nlohmann_json::nlohmann_json)
