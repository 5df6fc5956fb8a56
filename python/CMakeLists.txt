# The extension module pastel._pastel: the public interface (api/pastel.cpp) and everything under it
# linked in statically, so the wheel needs no libpastel.so beside it.
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)
nanobind_add_module(_pastel NB_STATIC module.cpp ${PROJECT_SOURCE_DIR}/api/pastel.cpp
                    ${PROJECT_SOURCE_DIR}/api/program_helper.cpp)
# The wheel holds no `pastel` tool to compile beside a cold render: the module makes its interpreter the
# helper instead (module.cpp), and the tool's search paths lead nowhere.
target_compile_definitions(_pastel PRIVATE PASTEL_LIB_TO_BIN="." PASTEL_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(_pastel PRIVATE pastel_settings)
# nanobind's headers and sources shadow names on purpose; the project's own code keeps -Wshadow.
target_compile_options(_pastel PRIVATE -Wno-shadow)
target_compile_options(nanobind-static PRIVATE -Wno-shadow)
target_include_directories(_pastel PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
install(TARGETS _pastel LIBRARY DESTINATION pastel COMPONENT python)
# The OpenCV codec module beside the extension, for region maps of the types libpng and libjpeg do not read.
install(TARGETS pastel_opencv_codecs LIBRARY DESTINATION pastel COMPONENT python)
