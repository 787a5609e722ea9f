# Worked examples written as programs (read them top to bottom). Built with the project and run as tests.
add_executable(example_bridge_to_verdict bridge_to_verdict.cpp)
target_link_libraries(example_bridge_to_verdict PRIVATE viaduct::eurocode viaduct::engine)
if(VIADUCT_BUILD_TESTS)
  # The walk-through's story: the first design fails on deck acceleration, the deeper deck passes (exit 0).
  add_test(NAME "examples: bridge_to_verdict" COMMAND example_bridge_to_verdict)
  set_tests_properties("examples: bridge_to_verdict" PROPERTIES
    PASS_REGULAR_EXPRESSION "the bridge FAILS.*deck_acceleration.*Verdict with the deeper deck: the bridge PASSES")
  # The same program as another project builds it (issue 21): `cmake --install` into a scratch prefix, then
  # examples/consumer configured with find_package(Viaduct) against that prefix only, built and run.
  set(consumer_dir ${CMAKE_BINARY_DIR}/test-output/consumer)
  add_test(NAME "examples: bridge_to_verdict built with find_package(Viaduct) against cmake --install"
           COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && \"$2\" --install \"$3\" --prefix \"$1/prefix\" >\"$1/install.log\" && \"$2\" -S \"$4\" -B \"$1/build\" -DCMAKE_PREFIX_PATH=\"$1/prefix\" >\"$1/configure.log\" 2>&1 && \"$2\" --build \"$1/build\" >\"$1/build.log\" 2>&1 && \"$1/build/bridge_to_verdict\" || { cat \"$1\"/*.log; exit 1; }"
                   sh ${consumer_dir} ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
  set_tests_properties("examples: bridge_to_verdict built with find_package(Viaduct) against cmake --install" PROPERTIES
    PASS_REGULAR_EXPRESSION "the bridge FAILS.*deck_acceleration.*Verdict with the deeper deck: the bridge PASSES"
    FAIL_REGULAR_EXPRESSION "CMake Error")
endif()
