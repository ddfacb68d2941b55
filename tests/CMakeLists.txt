find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(meshemd_tests
  test_io.cpp
  test_operators.cpp
  test_signal.cpp
  test_reconstruct.cpp
  test_emd.cpp
  test_filter.cpp
  test_feature_filter.cpp
  test_transfer.cpp
  test_denoise.cpp
  test_noise_level.cpp
  test_l0.cpp
  test_tangential_relaxation.cpp
  test_detail_gate.cpp
  test_vertex_update.cpp
  test_solver.cpp
  test_ordering.cpp
  test_memory.cpp
  test_helpers.cpp
  test_main.cpp
)
# OpenMeshTools: the decimater that remeshes lion for the transfer tests (test_transfer.cpp).
target_link_libraries(meshemd_tests PRIVATE meshemd::meshemd meshemd::runtime GTest::gtest meshemd_warnings
  OpenMeshCore OpenMeshTools ${CMAKE_DL_LIBS})
# The unit tests test internals too (src/ private headers).
target_include_directories(meshemd_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(meshemd_tests PRIVATE
  MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes"
  MESHEMD_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
# An OpenMP region of the tests' own calls the solver from inside a team (test_solver.cpp).
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(meshemd_tests PRIVATE OpenMP::OpenMP_CXX)
  target_compile_definitions(meshemd_tests PRIVATE MESHEMD_TEST_OPENMP=1)
endif()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
gtest_discover_tests(meshemd_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The README's main job, end to end, through the CLI.
add_test(NAME cli_main_job
  COMMAND ${CMAKE_COMMAND} -E env MESHEMD=$<TARGET_FILE:meshemd_cli>
          bash ${PROJECT_SOURCE_DIR}/tests/cli_main_job.sh ${PROJECT_SOURCE_DIR}/data/cgal/meshes
          ${CMAKE_CURRENT_BINARY_DIR}/tmp/cli)
add_test(NAME cli_errors
  COMMAND ${CMAKE_COMMAND} -E env MESHEMD=$<TARGET_FILE:meshemd_cli>
          bash ${PROJECT_SOURCE_DIR}/tests/cli_errors.sh ${CMAKE_CURRENT_BINARY_DIR}/tmp/clierr)
# transfer across connectivities: accepted when aligned, refused with the misfit named otherwise.
add_test(NAME cli_transfer
  COMMAND ${CMAKE_COMMAND} -E env MESHEMD=$<TARGET_FILE:meshemd_cli>
          bash ${PROJECT_SOURCE_DIR}/tests/cli_transfer.sh ${CMAKE_CURRENT_BINARY_DIR}/tmp/clitransfer)
# The README's quick start and Python block, run as written from a clone's layout.
add_test(NAME readme_commands
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/readme_commands.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/tmp/readme "$<$<BOOL:${MESHEMD_BUILD_PYTHON}>:${MESHEMD_PYTHON_EXECUTABLE}>")

# Install into a scratch prefix and build a downstream project against it (find_package).
add_test(NAME install_and_find_package
  COMMAND bash -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/tmp/prefix' '${CMAKE_CURRENT_BINARY_DIR}/tmp/consumer' && \
    '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${CMAKE_CURRENT_BINARY_DIR}/tmp/prefix' >/dev/null && \
    '${CMAKE_COMMAND}' -S '${PROJECT_SOURCE_DIR}/tests/consumer' -B '${CMAKE_CURRENT_BINARY_DIR}/tmp/consumer' \
      -DCMAKE_PREFIX_PATH='${CMAKE_CURRENT_BINARY_DIR}/tmp/prefix' -DCMAKE_BUILD_TYPE=Release >/dev/null && \
    '${CMAKE_COMMAND}' --build '${CMAKE_CURRENT_BINARY_DIR}/tmp/consumer' >/dev/null && \
    '${CMAKE_CURRENT_BINARY_DIR}/tmp/consumer/consumer' && \
    if [ '${MESHEMD_BUILD_PYTHON}' = ON ]; then cd / && \
      PYTHONPATH='${CMAKE_CURRENT_BINARY_DIR}/tmp/prefix/${MESHEMD_PYTHON_INSTALL_DIR}' '${MESHEMD_PYTHON_EXECUTABLE}' -c \
      'import meshemd; assert meshemd.__file__.startswith(\"${CMAKE_CURRENT_BINARY_DIR}/tmp/prefix/\"), meshemd.__file__; print(\"installed module:\", meshemd.__file__)'; fi")

# The library in a host process that links it alone (tests/host): the host's rand(), OpenMP,
# BLAS settings untouched; loaded through dlopen; and its symbol table.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(meshemd_host_module MODULE host/host_module.cpp host/host_work.cpp)
target_link_libraries(meshemd_host_module PRIVATE meshemd::meshemd meshemd_warnings)
add_executable(meshemd_host_tests host/test_host.cpp host/host_work.cpp)
target_link_libraries(meshemd_host_tests PRIVATE meshemd::meshemd GTest::gtest GTest::gtest_main OpenMP::OpenMP_CXX
  meshemd_warnings ${CMAKE_DL_LIBS})
target_compile_definitions(meshemd_host_tests PRIVATE
  MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes"
  MESHEMD_HOST_MODULE="$<TARGET_FILE:meshemd_host_module>")
add_dependencies(meshemd_host_tests meshemd_host_module)
gtest_discover_tests(meshemd_host_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_test(NAME library_symbols
  COMMAND ${CMAKE_COMMAND} -E env RUNTIME_ARCHIVE=$<TARGET_FILE:meshemd_runtime>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/host/check_symbols.sh $<TARGET_FILE:meshemd> $<TARGET_FILE:meshemd_host_module>)

# The checked-in .clang-format applied to every source file.
add_test(NAME format_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
# The folders depend one way, in the order of the method.
add_test(NAME layering_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.sh ${PROJECT_SOURCE_DIR})

# The Python module's tests (pytest, Debian's interpreter that has NumPy).
if(MESHEMD_BUILD_PYTHON)
  # The front door: each operation through the CLI, Python and the viewer's HTTP API alike.
  add_test(NAME front_door_conformance
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python MESHEMD_CLI=$<TARGET_FILE:meshemd_cli>
            MESHEMD_DATA_DIR=${PROJECT_SOURCE_DIR}/data/cgal/meshes
            ${MESHEMD_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/conformance)
  add_test(NAME python_tests
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python MESHEMD_CLI=$<TARGET_FILE:meshemd_cli>
            MESHEMD_DATA_DIR=${PROJECT_SOURCE_DIR}/data/cgal/meshes
            ${MESHEMD_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
endif()

# The generated bad-input corpus (tests/bad_inputs/corpus.py): truncations, header lies, bad values
# and indices, odd topology, special files, outputs and option ranges, one line per entry.
add_test(NAME bad_input_corpus
  COMMAND ${CMAKE_COMMAND} -E env MESHEMD=$<TARGET_FILE:meshemd_cli>
          /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/bad_inputs/corpus.py)
# ~2000 runs of the tool, each paying its start (about 0.1 s: the dynamic loading of OSMesa's LLVM
# and OpenSSL); under the sanitizers (scripts/sanitize.sh) every start is slower still.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set_tests_properties(bad_input_corpus PROPERTIES TIMEOUT 3000)
else()
  set_tests_properties(bad_input_corpus PROPERTIES TIMEOUT 900)
endif()

# The renderer (meshemd::render, docs/render.md): its own binary, so that the core tests need no
# OpenGL; libpng reads the PNGs back; the CLI's render command is run too.
find_package(PNG REQUIRED)
add_executable(meshemd_render_tests test_render.cpp)
target_link_libraries(meshemd_render_tests PRIVATE meshemd::render GTest::gtest GTest::gtest_main ${PNG_LIBRARIES}
  meshemd_warnings)
target_include_directories(meshemd_render_tests PRIVATE ${PNG_INCLUDE_DIRS})
target_compile_definitions(meshemd_render_tests PRIVATE
  MESHEMD_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  MESHEMD_CLI="$<TARGET_FILE:meshemd_cli>")
add_dependencies(meshemd_render_tests meshemd_cli)
gtest_discover_tests(meshemd_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The viewer (meshemd view, docs/view.md): its session and HTTP side in-process (GoogleTest),
# then the page itself in Debian's headless Chromium through playwright-core (exit 77, a skip,
# only where node, Chromium or viewer/node_modules are missing, saying which).
add_executable(meshemd_view_tests view/test_view_session.cpp view/test_view_server.cpp test_helpers.cpp
  test_main.cpp)
target_link_libraries(meshemd_view_tests PRIVATE meshemd_view meshemd::runtime GTest::gtest PkgConfig::HTTPLIB
  meshemd_warnings)
target_include_directories(meshemd_view_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(meshemd_view_tests PRIVATE
  MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes"
  MESHEMD_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(meshemd_view_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_test(NAME viewer_browser
  COMMAND ${CMAKE_COMMAND} -E env MESHEMD=$<TARGET_FILE:meshemd_cli>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh ${PROJECT_SOURCE_DIR}/data/cgal/meshes
          ${CMAKE_CURRENT_BINARY_DIR}/tmp/browser)
set_tests_properties(viewer_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
