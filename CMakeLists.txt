cmake_minimum_required(VERSION 3.18)
project(pastel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PASTEL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PASTEL_BUILD_BENCH "Build the Google Benchmark clients" ON)
option(PASTEL_FUZZ "Build the libFuzzer targets (clang), everything instrumented with ASan and UBSan" OFF)

find_package(OpenCL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# TIFFs whose samples OpenCV refuses (32-bit unsigned, 16- and 64-bit float) are read with libtiff.
find_package(TIFF REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

include(cmake/EmbedKernels.cmake)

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
target_include_directories(pastel_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${Boost_INCLUDE_DIRS})
target_include_directories(pastel_core SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})
target_link_libraries(pastel_core PUBLIC OpenCL::OpenCL pastel_kernels Threads::Threads)

# The readers of everything a user hands the tool (images, region maps and presets), apart from the tool.
add_library(pastel_io apps/image_io.cpp apps/image_header.cpp apps/exif_orientation.cpp apps/tiff_samples.cpp
                      apps/region_map.cpp)
target_include_directories(pastel_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pastel_io PUBLIC pastel_core ${OpenCV_LIBS} TIFF::TIFF nlohmann_json::nlohmann_json)

add_executable(pastel apps/pastel.cpp apps/output_files.cpp apps/stage_dump.cpp)
target_link_libraries(pastel PRIVATE pastel_io CLI11::CLI11 nlohmann_json::nlohmann_json)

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
