# The Python module `viaduct` (issue 22, docs/python.md): the C++ entry points as viaduct._core (pybind11),
# and the package viaduct/ around it (viaduct/__init__.py: the re-exports and load(), pure Python).
# In the build tree: build/python/viaduct/, so `PYTHONPATH=build/python /usr/bin/python3 -c "import viaduct"`.
set(viaduct_python_dir ${CMAKE_BINARY_DIR}/python/viaduct)
# NO_EXTRAS: no link-time optimisation (the libraries are not LTO objects; it only lengthened the link).
pybind11_add_module(viaduct_python_core MODULE NO_EXTRAS viaduct_module.cpp
                    # summary.json as `viaduct simulate` writes it, `viaduct modes`' JSON, and the command
                    # line's pointers for the model builders' messages: one definition each.
                    ${PROJECT_SOURCE_DIR}/apps/output_files.cpp ${PROJECT_SOURCE_DIR}/apps/cmd_modes.cpp
                    ${PROJECT_SOURCE_DIR}/apps/run_guarded.cpp)
set_target_properties(viaduct_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${viaduct_python_dir})
target_include_directories(viaduct_python_core PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(viaduct_python_core PRIVATE viaduct_campaigns viaduct_model_file viaduct_psd viaduct_eurocode viaduct_engine
                                                  nlohmann_json::nlohmann_json CLI11::CLI11)

# The package's Python files, copied into the build tree whenever they change.
set(viaduct_python_sources __init__.py)
foreach(f ${viaduct_python_sources})
  add_custom_command(OUTPUT ${viaduct_python_dir}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/viaduct/${f} ${viaduct_python_dir}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viaduct/${f} VERBATIM)
  list(APPEND viaduct_python_outputs ${viaduct_python_dir}/${f})
endforeach()
add_custom_target(viaduct_python_files ALL DEPENDS ${viaduct_python_outputs})
add_dependencies(viaduct_python_core viaduct_python_files)

# `cmake --install`: into the prefix's dist-packages of that Python (on Debian, /usr/local/lib/python3.11/
# dist-packages is on sys.path).
set(VIADUCT_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE PATH "where `cmake --install` puts the viaduct package (relative to the prefix)")
# Component "python": `cmake --install build --component python` installs the package alone.
install(TARGETS viaduct_python_core LIBRARY DESTINATION ${VIADUCT_PYTHON_INSTALL_DIR}/viaduct COMPONENT python)
install(FILES viaduct/__init__.py DESTINATION ${VIADUCT_PYTHON_INSTALL_DIR}/viaduct COMPONENT python)

if(VIADUCT_BUILD_TESTS)
  # pytest on the module (tests/python), against the command line's own outputs of the same inputs.
  add_test(NAME "python: pytest tests/python"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties("python: pytest tests/python" PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VIADUCT_EXE=$<TARGET_FILE:viaduct>;VIADUCT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # The examples of examples/python, run as an engineer would (each asserts what it shows).
  set(example_out ${CMAKE_BINARY_DIR}/test-output/python)
  foreach(example speed_sweep monte_carlo custom_train)
    set(args)
    if(example STREQUAL "speed_sweep")
      set(args -o ${example_out}/speed_sweep.png)
    elseif(example STREQUAL "monte_carlo")
      set(args -o ${example_out}/monte_carlo --fresh)  # solved again, not read back from the last test
    endif()
    add_test(NAME "python: examples/python/${example}.py"
             COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py ${args}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties("python: examples/python/${example}.py" PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endforeach()
  # `cmake --install` gives an importable package (into a scratch prefix, imported from elsewhere).
  add_test(NAME "python: cmake --install gives an importable package"
           COMMAND sh -c "rm -rf \"$1\" && \"$2\" --install \"$3\" --component python --prefix \"$1\" >/dev/null && cd / && PYTHONPATH=\"$1/$4\" \"$5\" -c 'import viaduct, os; assert viaduct.__file__.startswith(os.environ[\"PYTHONPATH\"]), viaduct.__file__; assert \"ICE2\" in viaduct.trains()'"
                   sh ${example_out}/install ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${VIADUCT_PYTHON_INSTALL_DIR} ${Python_EXECUTABLE})
  # The tests run the module and the program they compare it with: ctest needs both built.
  add_dependencies(viaduct_python_core viaduct)
endif()
