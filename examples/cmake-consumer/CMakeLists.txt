# A program built against an installed Pastel with nothing but find_package:
#   cmake -S examples/cmake-consumer -B consumer -DCMAKE_PREFIX_PATH=/where/pastel/is/installed
cmake_minimum_required(VERSION 3.18)
project(pastel_consumer LANGUAGES CXX)
find_package(Pastel 0.2 CONFIG REQUIRED)
add_executable(pastel_consumer main.cpp)
target_link_libraries(pastel_consumer PRIVATE Pastel::pastel)
target_compile_features(pastel_consumer PRIVATE cxx_std_17)
