# The renderer (include/meshemd/render/render.h, docs/render.md): a library of its own so that
# meshemd::meshemd needs no OpenGL. OSMesa (Debian libosmesa6-dev: Mesa's software OpenGL, no
# display or GPU), libpng and FreeType, linked by path so that the exported target needs none of
# their find modules downstream.
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
# The target is meshemd_render_lib (examples/ has an executable meshemd_render); its file is
# libmeshemd_render.a and its name downstream meshemd::render.
add_library(meshemd_render_lib STATIC
  render.cpp
  gl_renderer.cpp
  text.cpp
  png.cpp
  colormaps.cpp
)
add_library(meshemd::render ALIAS meshemd_render_lib)
set_target_properties(meshemd_render_lib PROPERTIES OUTPUT_NAME meshemd_render EXPORT_NAME render
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(meshemd_render_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OSMESA_INCLUDE_DIR} ${PNG_INCLUDE_DIRS}
  ${FREETYPE_INCLUDE_DIRS})
target_link_libraries(meshemd_render_lib PUBLIC meshemd
  PRIVATE ${OSMESA_LIBRARY} ${PNG_LIBRARIES} ${FREETYPE_LIBRARIES} $<BUILD_INTERFACE:meshemd_warnings>)
install(TARGETS meshemd_render_lib EXPORT meshemdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
