# Three test programs, one per label: unit (fast, exact), stat (statistical, fixed
# seeds, tolerances from the estimator's standard error), e2e (the apps and scenes).
include(GoogleTest)

file(GLOB MLT_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(mlt_test_support STATIC ${MLT_TEST_SUPPORT})
target_include_directories(mlt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mlt_test_support PUBLIC mlt GTest::gtest)
target_compile_definitions(mlt_test_support PUBLIC
  MLT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MLT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  MLT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The hot code is the library's (built -O3); the test programs' own code is gtest's
# macros and loops that call into it, so they build at -O1 (MLT_FRONT_END_OPT, a third of
# the compile time) and share a precompiled gtest and standard library (each of the 90
# files parsed them for about 2 s). The statistical tests' samples come from the library:
# the same images.
set(MLT_TEST_PCH <gtest/gtest.h> <algorithm> <cmath> <cstdint> <cstdio> <functional>
  <memory> <string> <vector>)
foreach(label unit stat e2e)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.cpp)
  if(sources)
    add_executable(mlt_${label}_tests ${sources})
    target_link_libraries(mlt_${label}_tests PRIVATE mlt_test_support GTest::gtest_main)
    target_compile_options(mlt_${label}_tests PRIVATE ${MLT_FRONT_END_OPT})
    target_precompile_headers(mlt_${label}_tests PRIVATE ${MLT_TEST_PCH})
    gtest_discover_tests(mlt_${label}_tests
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
      PROPERTIES LABELS ${label}
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
if(TARGET mlt_e2e_tests)
  add_dependencies(mlt_e2e_tests mlt-render mlt-imgtool mlt-merge)
  target_compile_definitions(mlt_e2e_tests PRIVATE
    MLT_RENDER_EXE="$<TARGET_FILE:mlt-render>"
    MLT_MERGE_EXE="$<TARGET_FILE:mlt-merge>"
    MLT_IMGTOOL_EXE="$<TARGET_FILE:mlt-imgtool>")
  foreach(tool vdbgen vdbinfo)
    if(TARGET mlt-${tool})
      string(TOUPPER ${tool} upper)
      add_dependencies(mlt_e2e_tests mlt-${tool})
      target_compile_definitions(mlt_e2e_tests PRIVATE
        MLT_${upper}_EXE="$<TARGET_FILE:mlt-${tool}>")
    endif()
  endforeach()
endif()

# Scale tests, run once more on their own under a TIMEOUT that a linear parser meets
# with a wide margin (about 1 s in Release) and a quadratic one misses: no test
# asserts a time itself.
if(TARGET mlt_unit_tests)
  add_test(NAME unit.scale.SceneParser
    COMMAND mlt_unit_tests --gtest_filter=SceneParserScale.*
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(unit.scale.SceneParser PROPERTIES TIMEOUT 20 LABELS unit)
endif()

# The input fuzzer (test/fuzz): a program, not a test case; scripts/sanitize.sh runs it
# against the sanitizer build.
add_executable(mlt-fuzz-inputs fuzz/fuzz_inputs.cpp)
target_link_libraries(mlt-fuzz-inputs PRIVATE mlt_test_support)
