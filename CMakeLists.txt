cmake_minimum_required(VERSION 3.18)
project(pastel VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static parts are linked into the shared library.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PASTEL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PASTEL_BUILD_BENCH "Build the Google Benchmark clients" ON)
option(PASTEL_FUZZ "Build the libFuzzer targets (clang), everything instrumented with ASan and UBSan" OFF)
option(PASTEL_PYTHON "Build the Python extension (pip install . sets it)" OFF)

find_package(OpenCL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# TIFFs whose samples OpenCV refuses (32-bit unsigned, 16- and 64-bit float) are read with libtiff.
find_package(TIFF REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

include(cmake/EmbedKernels.cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/pastel/version.hpp @ONLY)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(PASTEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PASTEL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Boost.Compute 1.74 and the OpenCL 3.0 headers disagree unless the target version is pinned.
add_compile_definitions(CL_TARGET_OPENCL_VERSION=120 BOOST_COMPUTE_USE_CPP11)

pastel_embed_kernels(pastel_kernels
  kernels/rng.h
  kernels/duotone_error.h
  kernels/kubelka_munk.h
  kernels/prefetch.h
  kernels/lanes.h
  kernels/load.cl
  kernels/blur.cl
  kernels/etf.cl
  kernels/scan.cl
  kernels/segment.cl
  kernels/directions.cl
  kernels/darts.cl
  kernels/noise.cl
  kernels/thick_filter.cl
  kernels/oriented_box.cl
  kernels/limits.cl
  kernels/paper.cl
  kernels/composite.cl
  kernels/pencil.cl
  kernels/lic.cl
  kernels/colored_pencil.cl
  kernels/auto_regions.cl
  kernels/detail.cl
  kernels/lines.cl)

add_library(pastel_core
  host/device.cpp
  host/device_memory.cpp
  host/program_cache.cpp
  host/binary_cache.cpp
  host/pocl_cache.cpp
  host/memory_budget.cpp
  host/error.cpp
  pipeline/graph.cpp
  pipeline/placement.cpp
  pipeline/image.cpp
  pipeline/presets.cpp
  pipeline/palette.cpp
  pipeline/regions.cpp
  pipeline/region_statistics.cpp
  pipeline/dart_set.cpp
  pipeline/stroke_table.cpp
  pipeline/stages/stage_util.cpp
  pipeline/stages/load_stage.cpp
  pipeline/stages/etf_stage.cpp
  pipeline/stages/segment_stage.cpp
  pipeline/stages/directions_stage.cpp
  pipeline/stages/stroke_stage.cpp
  pipeline/stages/darts_stage.cpp
  pipeline/stages/noise_stage.cpp
  pipeline/stages/thick_filter_stage.cpp
  pipeline/stages/composite_stage.cpp
  pipeline/stages/pencil_stage.cpp
  pipeline/stages/colored_pencil_stage.cpp
  pipeline/color_summary.cpp
  pipeline/stages/auto_region_stages.cpp
  pipeline/stages/reduce_stage.cpp
  pipeline/stages/detail_stage.cpp
  pipeline/stages/lines_stage.cpp
  pipeline/region_merge.cpp
  pipeline/auto_regions.cpp
  pipeline/styles.cpp
  pipeline/filter_accuracy.cpp
  pipeline/bilateral_levels.cpp)
target_include_directories(pastel_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              ${CMAKE_CURRENT_BINARY_DIR}/include)
target_include_directories(pastel_core SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})
target_link_libraries(pastel_core PUBLIC OpenCL::OpenCL pastel_kernels Threads::Threads)

# The readers of everything a user hands the tool (images, region maps and presets), apart from the tool.
# PNG and JPEG go through libpng and libjpeg; every other image type through OpenCV's imgcodecs, in a module
# loaded only when a file needs it (apps/codecs.hpp): Debian's imgcodecs links GDAL and GDCM, a hundred
# libraries that took 80 ms of dynamic linking from every process.
file(RELATIVE_PATH PASTEL_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
add_library(pastel_opencv_codecs MODULE apps/opencv_codecs_module.cpp)
target_link_libraries(pastel_opencv_codecs PRIVATE opencv_imgcodecs opencv_core)
set_target_properties(pastel_opencv_codecs PROPERTIES OUTPUT_NAME pastel-opencv-codecs CXX_VISIBILITY_PRESET hidden)
install(TARGETS pastel_opencv_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
add_library(pastel_io apps/image_io.cpp apps/image_header.cpp apps/exif_orientation.cpp apps/tiff_samples.cpp
                      apps/region_map.cpp apps/codecs.cpp apps/png_codec.cpp apps/jpeg_codec.cpp apps/opencv_codecs.cpp)
target_include_directories(pastel_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pastel_io PUBLIC pastel_core opencv_imgproc opencv_core PNG::PNG JPEG::JPEG TIFF::TIFF
                                       nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(pastel_io PRIVATE PASTEL_BIN_TO_LIB="${PASTEL_BIN_TO_LIB}" PASTEL_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(pastel_io pastel_opencv_codecs)

# The settings of a render, described once for the command line and the library's Options.
add_library(pastel_settings api/render_settings.cpp api/profile.cpp)
target_link_libraries(pastel_settings PUBLIC pastel_io CLI11::CLI11 nlohmann_json::nlohmann_json)

# pastel::Renderer, compiled once for the public library and the tool (which draws through it, with the
# private api/renderer_access.hpp besides).
add_library(pastel_renderer OBJECT api/pastel.cpp api/program_helper.cpp)
target_link_libraries(pastel_renderer PUBLIC pastel_settings)
file(RELATIVE_PATH PASTEL_LIB_TO_BIN /${CMAKE_INSTALL_LIBDIR} /${CMAKE_INSTALL_BINDIR})
target_compile_definitions(pastel_renderer PRIVATE PASTEL_LIB_TO_BIN="${PASTEL_LIB_TO_BIN}"
                                                   PASTEL_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
set_target_properties(pastel_renderer PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The public library: include/pastel/*.hpp over everything above, which it keeps to itself (its symbols
# are not exported, so a program may link other versions of OpenCV or CLI11 beside it).
add_library(libpastel SHARED $<TARGET_OBJECTS:pastel_renderer>)
target_link_libraries(libpastel PRIVATE pastel_settings)
target_link_options(libpastel PRIVATE -Wl,--exclude-libs,ALL)
target_include_directories(libpastel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# 0.x keeps its interface within a minor version, so the minor version is part of the SONAME.
set_target_properties(libpastel PROPERTIES OUTPUT_NAME pastel EXPORT_NAME pastel VERSION ${PROJECT_VERSION}
                                           SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                                           CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_library(Pastel::pastel ALIAS libpastel)

add_executable(pastel apps/pastel.cpp apps/output_files.cpp apps/stage_dump.cpp)
target_link_libraries(pastel PRIVATE pastel_renderer pastel_settings)
set_target_properties(pastel PROPERTIES INSTALL_RPATH "$ORIGIN/${PASTEL_BIN_TO_LIB}")

install(TARGETS pastel RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS libpastel EXPORT PastelTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/pastel/pastel.hpp include/pastel/error.hpp ${CMAKE_CURRENT_BINARY_DIR}/include/pastel/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pastel)
set(PASTEL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Pastel)
install(EXPORT PastelTargets NAMESPACE Pastel:: DESTINATION ${PASTEL_CMAKE_DIR})
configure_package_config_file(cmake/PastelConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/PastelConfig.cmake
                              INSTALL_DESTINATION ${PASTEL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/PastelConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/PastelConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/PastelConfigVersion.cmake
        DESTINATION ${PASTEL_CMAKE_DIR})
# Relative to the .pc file, so that the installed tree can be moved (or installed with --prefix).
file(RELATIVE_PATH PASTEL_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" PASTEL_PC_TO_PREFIX ${PASTEL_PC_TO_PREFIX})
configure_file(cmake/pastel.pc.in ${CMAKE_CURRENT_BINARY_DIR}/pastel.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pastel.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(PASTEL_PYTHON)
  add_subdirectory(python)
endif()
if(PASTEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PASTEL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PASTEL_FUZZ)
  add_subdirectory(fuzz)
endif()
