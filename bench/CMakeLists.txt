find_package(benchmark REQUIRED)
add_executable(meshemd_bench_core bench_core.cpp)
target_link_libraries(meshemd_bench_core PRIVATE meshemd::meshemd meshemd_app_environment benchmark::benchmark meshemd_warnings ${CMAKE_DL_LIBS})
target_compile_definitions(meshemd_bench_core PRIVATE MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes")
add_executable(meshemd_table1 table1.cpp)
target_compile_definitions(meshemd_table1 PRIVATE MESHEMD_TABLE1_RUNTIME=1)
target_link_libraries(meshemd_table1 PRIVATE meshemd::meshemd meshemd_app_environment meshemd_warnings ${CMAKE_DL_LIBS})
# The same rows with the library alone: no process runtime, the default ExecutionPolicy.
add_executable(meshemd_table1_library table1.cpp)
target_link_libraries(meshemd_table1_library PRIVATE meshemd::meshemd meshemd_warnings ${CMAKE_DL_LIBS})
# The benchmarks time internals too (src/ private headers).
foreach(t meshemd_bench_core meshemd_table1 meshemd_table1_library)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endforeach()
# The viewer's round trip (meshemd view): POST /api/filter to an in-process server on a loopback
# port, against the session's solve alone.
add_executable(meshemd_bench_view bench_view.cpp)
target_link_libraries(meshemd_bench_view PRIVATE meshemd_view meshemd_app_environment benchmark::benchmark
  PkgConfig::HTTPLIB meshemd_warnings)
target_compile_definitions(meshemd_bench_view PRIVATE MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes"
  MESHEMD_BENCH_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
