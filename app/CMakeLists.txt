# The environment's settings of the executables (CLI and benchmarks).
add_library(meshemd_app_environment STATIC environment.cpp)
target_include_directories(meshemd_app_environment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd_app_environment PUBLIC meshemd::runtime PRIVATE meshemd_warnings)

# The CLI: meshemd, and meshemd-visual for render and view (OSMesa and cpp-httplib, whose
# loading takes 0.1 s that no other command should pay); meshemd hands those two over to it.
add_library(meshemd_cli_common STATIC cli_common.cpp front_door.cpp stage_timer.cpp)
target_include_directories(meshemd_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd_cli_common PUBLIC meshemd::meshemd meshemd::runtime meshemd_app_environment CLI11::CLI11
  nlohmann_json::nlohmann_json PRIVATE meshemd_warnings)

add_executable(meshemd_cli
  main.cpp
  visual_commands.cpp
  cmd_info.cpp
  cmd_signal.cpp
  cmd_reconstruct.cpp
  cmd_decompose.cpp
  cmd_transfer.cpp
  cmd_denoise.cpp
  cmd_generate.cpp
)
set_target_properties(meshemd_cli PROPERTIES OUTPUT_NAME meshemd)
target_link_libraries(meshemd_cli PRIVATE meshemd_cli_common $<BUILD_INTERFACE:meshemd_warnings>)

add_executable(meshemd_visual_cli main.cpp cmd_render.cpp cmd_view.cpp)
set_target_properties(meshemd_visual_cli PROPERTIES OUTPUT_NAME meshemd-visual)
target_compile_definitions(meshemd_visual_cli PRIVATE MESHEMD_CLI_VISUAL
  MESHEMD_VIEWER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/viewer")
target_link_libraries(meshemd_visual_cli PRIVATE meshemd_cli_common meshemd::render $<BUILD_INTERFACE:meshemd_warnings>)
# meshemd hands render and view over to meshemd-visual: building meshemd builds both.
add_dependencies(meshemd_cli meshemd_visual_cli)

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
)
target_include_directories(meshemd_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshemd_view PUBLIC meshemd::meshemd nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB meshemd_warnings)

target_link_libraries(meshemd_visual_cli PRIVATE meshemd_view)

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
