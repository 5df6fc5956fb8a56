find_package(benchmark REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ximgproc photo)

add_executable(pastel_bench bench_pastel.cpp)
target_include_directories(pastel_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(pastel_bench PRIVATE pastel_io benchmark::benchmark ${OpenCV_LIBS})
target_compile_definitions(pastel_bench PRIVATE PASTEL_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")

add_executable(pastel_filter_accuracy filter_accuracy.cpp)
target_include_directories(pastel_filter_accuracy PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(pastel_filter_accuracy PRIVATE pastel_io CLI11::CLI11 ${OpenCV_LIBS})

add_executable(pastel_api_render api_render.cpp)
target_link_libraries(pastel_api_render PRIVATE Pastel::pastel)
