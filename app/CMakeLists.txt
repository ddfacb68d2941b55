# The environment's settings of the executables (CLI and benchmarks).
add_library(meshemd_app_environment STATIC environment.cpp)
target_include_directories(meshemd_app_environment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd_app_environment PUBLIC meshemd::runtime PRIVATE meshemd_warnings)

add_executable(meshemd_cli
  main.cpp
  cli_common.cpp
  cmd_info.cpp
  cmd_signal.cpp
  cmd_reconstruct.cpp
  cmd_decompose.cpp
  cmd_filter.cpp
  cmd_transfer.cpp
  cmd_denoise.cpp
  cmd_generate.cpp
  cmd_render.cpp
)
set_target_properties(meshemd_cli PROPERTIES OUTPUT_NAME meshemd)
target_link_libraries(meshemd_cli PRIVATE meshemd::meshemd meshemd::render meshemd::runtime meshemd_app_environment CLI11::CLI11 nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:meshemd_warnings>)

# The viewer's state and HTTP side (meshemd view; docs/view.md): a library of the app's own, so
# that the tests and the benchmarks use it without the CLI. cpp-httplib is Debian's split build
# (libcpp-httplib-dev: a header of declarations, the code in libcpp-httplib.so, compiled with
# the options its pkg-config file names).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB IMPORTED_TARGET GLOBAL cpp-httplib)
if(NOT HTTPLIB_FOUND)
  message(FATAL_ERROR "cpp-httplib not found: install libcpp-httplib-dev (scripts/setup.sh does)")
endif()
add_library(meshemd_view STATIC
  view/requests.cpp
  view/session.cpp
  view/server.cpp
  view/denoise_call.cpp
)
target_include_directories(meshemd_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd_view PUBLIC meshemd::meshemd nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB meshemd_warnings)

target_sources(meshemd_cli PRIVATE cmd_view.cpp)
target_link_libraries(meshemd_cli PRIVATE meshemd_view)
target_compile_definitions(meshemd_cli PRIVATE MESHEMD_VIEWER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/viewer")

# The page and the parts of three.js it loads (viewer/node_modules, from scripts/setup.sh's npm
# install), beside the executable's prefix: PREFIX/share/meshemd/viewer.
install(FILES ${PROJECT_SOURCE_DIR}/viewer/index.html DESTINATION ${CMAKE_INSTALL_DATADIR}/meshemd/viewer)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/viewer/src DESTINATION ${CMAKE_INSTALL_DATADIR}/meshemd/viewer)
install(FILES
  ${PROJECT_SOURCE_DIR}/viewer/node_modules/three/build/three.module.js
  ${PROJECT_SOURCE_DIR}/viewer/node_modules/three/build/three.core.js
  DESTINATION ${CMAKE_INSTALL_DATADIR}/meshemd/viewer/node_modules/three/build OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/viewer/node_modules/three/examples/jsm/controls/OrbitControls.js
  DESTINATION ${CMAKE_INSTALL_DATADIR}/meshemd/viewer/node_modules/three/examples/jsm/controls OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/viewer/node_modules/three/LICENSE
  DESTINATION ${CMAKE_INSTALL_DATADIR}/meshemd/viewer/node_modules/three OPTIONAL)
