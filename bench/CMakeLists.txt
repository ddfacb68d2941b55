find_package(benchmark REQUIRED)
add_executable(meshemd_bench_core bench_core.cpp)
target_link_libraries(meshemd_bench_core PRIVATE meshemd::meshemd benchmark::benchmark meshemd_warnings)
target_compile_definitions(meshemd_bench_core PRIVATE MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes")
