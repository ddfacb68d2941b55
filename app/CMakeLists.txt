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
