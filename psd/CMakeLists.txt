# psd: track-irregularity spectra, EN 13848 bands and reproducible profile realisations (issue 4).
# Stands alone: depends on FFTW (and the header-only Random123 Philox and nlohmann-json, for the profile
# SPEC) and on nothing else of ours.
add_library(viaduct_psd STATIC
  bands.cpp
  defects.cpp
  fft.cpp
  profile_spec.cpp
  quality.cpp
  realisation.cpp
  spectral.cpp
  spectrum.cpp
  variance.cpp
  welch.cpp)
target_include_directories(viaduct_psd PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/viaduct>)
target_link_libraries(viaduct_psd PUBLIC PkgConfig::FFTW3 nlohmann_json::nlohmann_json)
