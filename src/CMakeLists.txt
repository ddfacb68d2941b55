add_library(meshemd
  core/errors.cpp
  core/mesh.cpp
  io/mesh_io.cpp
  io/format_off.cpp
  io/format_obj.cpp
  io/format_ply.cpp
  io/format_stl.cpp
  io/atomic_file.cpp
  operators/topology.cpp
  operators/cotan_laplacian.cpp
  operators/voronoi_areas.cpp
  operators/vertex_normals.cpp
  operators/kring.cpp
  operators/surface_operators.cpp
  operators/edge_distance.cpp
  emd/extrema.cpp
  emd/envelope.cpp
  emd/emd.cpp
  emd/coordinates.cpp
  filter/filter.cpp
  denoise/features.cpp
  denoise/fpmd.cpp
  denoise/denoise.cpp
  denoise/vertex_update.cpp
  metrics/noise.cpp
  metrics/compare.cpp
  core/signal.cpp
  reconstruct/reconstruct.cpp
  solver/cholesky.cpp
  solver/supernodal_solve.cpp
  solver/inverse_gram.cpp
  solver/ordering.cpp
  solver/gram.cpp
  solver/blas_threads.cpp
  solver/execution.cpp
  solver/process_hooks.cpp
  generators/generators.cpp
  generators/subdivision.cpp
  util/colormap.cpp
  util/progress.cpp
  util/spatial_order.cpp
  util/parallel.cpp
  util/vector_exp.cpp
)
add_library(meshemd::meshemd ALIAS meshemd)
target_include_directories(meshemd PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE OpenMeshCore ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:meshemd_warnings>)
if(MESHEMD_WITH_CHOLMOD)
  target_compile_definitions(meshemd PRIVATE MESHEMD_WITH_CHOLMOD=1)
  target_include_directories(meshemd PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(meshemd PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  if(BLAS_LIBRARY)
    target_compile_definitions(meshemd PRIVATE MESHEMD_WITH_BLAS=1)
    target_link_libraries(meshemd PRIVATE ${BLAS_LIBRARY})
  endif()
  if(MESHEMD_WITH_METIS)
    target_compile_definitions(meshemd PRIVATE MESHEMD_WITH_METIS=1)
    target_include_directories(meshemd PRIVATE ${METIS_INCLUDE_DIR})
    target_link_libraries(meshemd PRIVATE ${METIS_LIBRARY})
  endif()
endif()
if(MVEC_LIBRARY)
  target_compile_definitions(meshemd PRIVATE MESHEMD_WITH_LIBMVEC=1)
  target_link_libraries(meshemd PRIVATE ${MVEC_LIBRARY})
endif()
set_target_properties(meshemd PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The process runtime (include/meshemd/runtime/process_runtime.h): process-wide speed-ups for
# executables that opt in (the CLI, the benchmarks). Defines rand, srand and GOMP_parallel, so
# it is never part of the library itself; the executable exports them to the shared libraries
# that import them (libmetis, libcholmod).
add_library(meshemd_runtime STATIC
  runtime/process_runtime.cpp
  runtime/inline_openmp.cpp
  runtime/thread_rand.cpp
  runtime/memory.cpp
)
add_library(meshemd::runtime ALIAS meshemd_runtime)
set_target_properties(meshemd_runtime PROPERTIES EXPORT_NAME runtime POSITION_INDEPENDENT_CODE ON)
target_include_directories(meshemd_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd_runtime PUBLIC meshemd PRIVATE ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:meshemd_warnings>)
target_link_options(meshemd_runtime INTERFACE
  "LINKER:--export-dynamic-symbol=rand,--export-dynamic-symbol=srand,--export-dynamic-symbol=GOMP_parallel")
