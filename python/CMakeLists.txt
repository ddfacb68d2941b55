# The Python module `meshemd` (pybind11 over the library's public headers), built for
# MESHEMD_PYTHON_EXECUTABLE (top-level CMakeLists.txt).
find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(meshemd_python MODULE NO_EXTRAS module.cpp)
set_target_properties(meshemd_python PROPERTIES OUTPUT_NAME meshemd
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(meshemd_python PRIVATE meshemd::meshemd $<BUILD_INTERFACE:meshemd_warnings>)

# Installed into the interpreter's platform site-packages, relative to the install prefix
# (Debian: lib/python3.11/dist-packages, read from /usr and /usr/local).
execute_process(COMMAND ${Python_EXECUTABLE} -c
  "import sysconfig, os; p = sysconfig.get_path('platlib'); i = p.find('lib/python'); print(p[i:] if i >= 0 else os.path.relpath(p, sysconfig.get_config_var('base')))"
  OUTPUT_VARIABLE MESHEMD_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(MESHEMD_PYTHON_INSTALL_DIR ${MESHEMD_PYTHON_SITE} CACHE STRING "Where cmake --install puts the module (relative: under the prefix)")
install(TARGETS meshemd_python LIBRARY DESTINATION ${MESHEMD_PYTHON_INSTALL_DIR})
