# A downstream project that finds an installed meshemd with find_package.
cmake_minimum_required(VERSION 3.20)
project(meshemd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(meshemd REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE meshemd::meshemd)
