# Installs the build into WORK_DIR/prefix and builds examples/cmake-consumer against it twice: with
# find_package(Pastel) alone, and with the flags `pkg-config pastel` gives. Both programs must draw, and the
# installed tool must find its codec module in the install tree.
#   cmake -DBUILD_DIR=build -DSOURCE_DIR=. -DWORK_DIR=DIR -DCXX=c++ [-DCXX_FLAGS=...] -P tests/install_consumer.cmake
cmake_minimum_required(VERSION 3.18)
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${status}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# Only the public headers are installed.
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/*)
list(SORT headers)
if(NOT headers STREQUAL "pastel/error.hpp;pastel/pastel.hpp;pastel/version.hpp")
  message(FATAL_ERROR "installed headers: ${headers} (expected pastel/error.hpp, pastel/pastel.hpp, pastel/version.hpp)")
endif()

# The shared library under its SONAME, the name to link and the full version.
file(GLOB libraries ${prefix}/lib*/libpastel.so*)
list(LENGTH libraries count)
if(NOT count EQUAL 3)
  message(FATAL_ERROR "installed libraries: ${libraries} (expected libpastel.so, .so.0.2 and .so.0.2.0)")
endif()
list(GET libraries 0 library)
get_filename_component(libdir ${library} DIRECTORY)
foreach(name libpastel.so libpastel.so.0.2 libpastel.so.0.2.0)
  if(NOT EXISTS ${libdir}/${name})
    message(FATAL_ERROR "${libdir}/${name} is missing")
  endif()
endforeach()
run(objdump -p ${libdir}/libpastel.so.0.2.0)
if(NOT run_output MATCHES "SONAME +libpastel\\.so\\.0\\.2\n")
  message(FATAL_ERROR "libpastel.so.0.2.0 has no SONAME libpastel.so.0.2")
endif()

# The tool runs from the install tree.
run(${prefix}/bin/pastel --version)
if(NOT run_output MATCHES "^pastel 0\\.2\\.0\n")
  message(FATAL_ERROR "pastel --version printed:\n${run_output}")
endif()

function(check_drawing program ppm)
  run(${program} ${ppm})
  if(NOT run_output MATCHES "drew 160x120")
    message(FATAL_ERROR "${program} printed: ${run_output}")
  endif()
  file(SIZE ${ppm} size)
  if(NOT size EQUAL 57615)  # "P6\n160 120\n255\n" and 160 x 120 RGB pixels
    message(FATAL_ERROR "${ppm} has ${size} bytes, not 57615")
  endif()
endfunction()

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cmake-consumer -B ${WORK_DIR}/consumer -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
check_drawing(${WORK_DIR}/consumer/pastel_consumer ${WORK_DIR}/find-package.ppm)

set(ENV{PKG_CONFIG_PATH} ${libdir}/pkgconfig)
run(pkg-config --cflags --libs pastel)
string(STRIP "${run_output} ${CXX_FLAGS}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${CXX} -std=c++17 ${SOURCE_DIR}/examples/cmake-consumer/main.cpp ${flags} -Wl,-rpath,${libdir}
    -o ${WORK_DIR}/pkg-config-consumer)
check_drawing(${WORK_DIR}/pkg-config-consumer ${WORK_DIR}/pkg-config.ppm)

# The installed tool reads a PPM through the codec module installed beside its library, not the build tree's.
set(ENV{LD_DEBUG} files)
execute_process(COMMAND ${prefix}/bin/pastel render ${WORK_DIR}/pkg-config.ppm --style pencil -o ${WORK_DIR}/tool.png
                RESULT_VARIABLE status ERROR_VARIABLE loaded)
unset(ENV{LD_DEBUG})
if(NOT status EQUAL 0 OR NOT EXISTS ${WORK_DIR}/tool.png)
  message(FATAL_ERROR "the installed tool could not render a PPM (${status})")
endif()
string(FIND "${loaded}" "${libdir}/libpastel-opencv-codecs.so" installed_module)
if(installed_module EQUAL -1)
  message(FATAL_ERROR "the installed tool did not load ${libdir}/libpastel-opencv-codecs.so")
endif()
message(STATUS "installed, and built against with find_package and pkg-config: ${prefix}")
