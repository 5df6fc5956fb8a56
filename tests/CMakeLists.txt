find_package(GTest REQUIRED)

add_executable(pastel_tests
  support.cpp
  oracles.cpp
  test_graph.cpp
  test_device_memory.cpp
  test_placement.cpp
  test_binary_cache.cpp
  test_limits.cpp
  test_scan.cpp
  test_load.cpp
  test_etf.cpp
  test_segmentation.cpp
  test_directions.cpp
  test_darts.cpp
  test_bold_noise.cpp
  test_color_coordination.cpp
  test_thick_filter.cpp
  test_composite.cpp
  test_pencil.cpp
  test_colored_pencil.cpp
  test_auto_regions.cpp
  test_detail.cpp
  test_lines.cpp
  test_style.cpp
  test_image_header.cpp
  test_readers.cpp
  test_codecs.cpp
  test_cli.cpp)
target_include_directories(pastel_tests PRIVATE ${PROJECT_SOURCE_DIR})
# Test arithmetic mixes ints, floats and doubles on purpose; the library keeps -Wconversion.
target_compile_options(pastel_tests PRIVATE -Wno-conversion)
target_link_libraries(pastel_tests PRIVATE pastel_io opencv_imgcodecs GTest::gtest GTest::gtest_main)
target_compile_definitions(pastel_tests PRIVATE
  PASTEL_CLI="$<TARGET_FILE:pastel>"
  PASTEL_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(pastel_tests pastel)

# The public interface through the shared library, with nothing of the source tree on the include path.
add_executable(pastel_api_tests api/test_renderer.cpp)
target_compile_options(pastel_api_tests PRIVATE -Wno-conversion)
target_link_libraries(pastel_api_tests PRIVATE Pastel::pastel opencv_imgcodecs opencv_imgproc GTest::gtest GTest::gtest_main)
target_compile_definitions(pastel_api_tests PRIVATE
  PASTEL_CLI="$<TARGET_FILE:pastel>"
  PASTEL_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(pastel_api_tests pastel)

include(GoogleTest)
# A GoogleTest skip is reported as skipped, never as a pass.
gtest_discover_tests(pastel_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
gtest_discover_tests(pastel_api_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# `cmake --install` into a folder of its own, then examples/cmake-consumer built against it with
# find_package alone, and again with pkg-config's flags; both programs run. They are compiled with this
# build's flags, so that a sanitized library is loaded by a sanitized program.
add_test(NAME Install.AConsumerBuildsWithFindPackageAndPkgConfig
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test -DCXX=${CMAKE_CXX_COMPILER}
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(Install.AConsumerBuildsWithFindPackageAndPkgConfig PROPERTIES TIMEOUT 900)

# The placements again over two devices of one kind (two PoCL pthread devices), whatever POCL_DEVICES the
# suite runs under.
add_test(NAME Placement.OnTwoPthreadDevices COMMAND pastel_tests --gtest_filter=Placement.*)
set_tests_properties(Placement.OnTwoPthreadDevices PROPERTIES
  ENVIRONMENT "POCL_DEVICES=pthread pthread;PASTEL_TEST_DEVICE=0" TIMEOUT 900 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# A new image size compiles nothing, PoCL's cache folder watched: one of its own for this test.
add_test(NAME PastelStyle.ANewImageSizeCompilesNothingInPoclsCache COMMAND pastel_tests
         --gtest_filter=PastelStyle.ANewImageSizeCompilesNothing)
set_tests_properties(PastelStyle.ANewImageSizeCompilesNothingInPoclsCache PROPERTIES
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache-of-the-size-test" TIMEOUT 900)
