find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(meshemd_tests
  test_io.cpp
  test_operators.cpp
  test_signal.cpp
  test_reconstruct.cpp
  test_helpers.cpp
)
target_link_libraries(meshemd_tests PRIVATE meshemd::meshemd GTest::gtest GTest::gtest_main meshemd_warnings)
target_compile_definitions(meshemd_tests PRIVATE
  MESHEMD_DATA_DIR="${PROJECT_SOURCE_DIR}/data/cgal/meshes"
  MESHEMD_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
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
