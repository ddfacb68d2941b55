#include "gl_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>

#include "meshemd/render/render.h"

namespace meshemd::render_detail {

namespace {

// Every OpenGL function is taken from OSMesa (OSMesaGetProcAddress) rather than linked by name,
// so that a host process that also loads another libGL (GLX, EGL) keeps its own and ours keep
// going to OSMesa's dispatch.
// clang-format off
#define MESHEMD_GL_FUNCTIONS(X) \
  X(glGetString) \
  X(glGetError) \
  X(glViewport) \
  X(glClearColor) \
  X(glClearDepth) \
  X(glClear) \
  X(glEnable) \
  X(glDisable) \
  X(glDepthFunc) \
  X(glDepthMask) \
  X(glPolygonOffset) \
  X(glLineWidth) \
  X(glBlendFunc) \
  X(glFinish) \
  X(glPixelStorei) \
  X(glGenBuffers) \
  X(glBindBuffer) \
  X(glBufferData) \
  X(glDeleteBuffers) \
  X(glCreateShader) \
  X(glShaderSource) \
  X(glCompileShader) \
  X(glGetShaderiv) \
  X(glGetShaderInfoLog) \
  X(glDeleteShader) \
  X(glCreateProgram) \
  X(glAttachShader) \
  X(glBindAttribLocation) \
  X(glLinkProgram) \
  X(glGetProgramiv) \
  X(glGetProgramInfoLog) \
  X(glUseProgram) \
  X(glDeleteProgram) \
  X(glGetUniformLocation) \
  X(glUniform1i) \
  X(glUniform3f) \
  X(glUniform4f) \
  X(glEnableVertexAttribArray) \
  X(glDisableVertexAttribArray) \
  X(glVertexAttribPointer) \
  X(glDrawElements) \
  X(glGenTextures) \
  X(glBindTexture) \
  X(glTexParameteri) \
  X(glTexImage1D) \
  X(glDeleteTextures) \
  X(glActiveTexture)
// clang-format on

struct Gl {
#define MESHEMD_GL_MEMBER(name) decltype(&::name) name = nullptr;
  MESHEMD_GL_FUNCTIONS(MESHEMD_GL_MEMBER)
#undef MESHEMD_GL_MEMBER
  void load() {
#define MESHEMD_GL_LOAD(name)                                              \
  name = reinterpret_cast<decltype(&::name)>(OSMesaGetProcAddress(#name)); \
  if (!name) throw RenderError(std::string("OSMesa has no OpenGL function ") + #name);
    MESHEMD_GL_FUNCTIONS(MESHEMD_GL_LOAD)
#undef MESHEMD_GL_LOAD
  }
};

// Attribute locations.
constexpr GLuint kPosition = 0, kNormal = 1, kValue = 2;

const char* const kMeshVertex = R"(#version 120
attribute vec3 position;  // camera coordinates
attribute vec3 normal;
attribute vec2 value;     // colour-map coordinate, 1 if the value is finite
uniform vec3 scale;       // camera to clip coordinates
varying vec3 v_position;
varying vec3 v_normal;
varying vec2 v_value;
void main() {
  v_position = position;
  v_normal = normal;
  v_value = value;
  gl_Position = vec4(position * scale, 1.0);
}
)";

// Phong lighting by one light at the camera, a little above and to the left of the view
// direction; both sides of a face lit alike (open meshes show their inside, and a mesh whose
// faces are not consistently oriented still shades smoothly).
const char* const kMeshFragment = R"(#version 120
uniform sampler1D colormap;
uniform int use_field;
uniform int flat_shading;
uniform vec3 surface;
uniform vec3 missing;
varying vec3 v_position;
varying vec3 v_normal;
varying vec2 v_value;
void main() {
  vec3 n = flat_shading != 0 ? cross(dFdx(v_position), dFdy(v_position)) : v_normal;
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
  vec3 base = use_field == 0 ? surface : (v_value.y > 0.5 ? texture1D(colormap, v_value.x).rgb : missing);
  const vec3 light = vec3(-0.2638, 0.3517, 0.8980);  // normalize(-0.3, 0.4, 1)
  vec3 halfway = normalize(light + vec3(0.0, 0.0, 1.0));
  float diffuse = abs(dot(n, light));
  float specular = pow(abs(dot(n, halfway)), 48.0);
  gl_FragColor = vec4(min(base * (0.35 + 0.65 * diffuse) + vec3(0.12 * specular), vec3(1.0)), 1.0);
}
)";

const char* const kLineVertex = R"(#version 120
attribute vec3 position;
uniform vec3 scale;
void main() { gl_Position = vec4(position * scale, 1.0); }
)";

const char* const kLineFragment = R"(#version 120
uniform vec4 color;
void main() { gl_FragColor = color; }
)";

}  // namespace

struct GlRenderer::State {
  OSMesaContext context = nullptr;
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  Gl gl;
  GLuint mesh_program = 0, line_program = 0, texture = 0;
  GLuint buffers[4] = {0, 0, 0, 0};  // vertices, triangles, wire edges, feature edges

  GLuint compile(GLenum type, const char* source) {
    const GLuint shader = gl.glCreateShader(type);
    gl.glShaderSource(shader, 1, &source, nullptr);
    gl.glCompileShader(shader);
    GLint ok = 0;
    gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
      gl.glDeleteShader(shader);
      throw RenderError(std::string("OSMesa: a shader does not compile: ") + log);
    }
    return shader;
  }

  GLuint link(const char* vertex, const char* fragment, bool mesh) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
    const GLuint program = gl.glCreateProgram();
    gl.glAttachShader(program, vs);
    gl.glAttachShader(program, fs);
    gl.glBindAttribLocation(program, kPosition, "position");
    if (mesh) {
      gl.glBindAttribLocation(program, kNormal, "normal");
      gl.glBindAttribLocation(program, kValue, "value");
    }
    gl.glLinkProgram(program);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    GLint ok = 0;
    gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
      gl.glDeleteProgram(program);
      throw RenderError(std::string("OSMesa: the shaders do not link: ") + log);
    }
    return program;
  }

  ~State() {
    if (!context) return;
    if (OSMesaMakeCurrent(context, pixels.data(), GL_UNSIGNED_BYTE, width, height)) {
      if (buffers[0]) gl.glDeleteBuffers(4, buffers);
      if (texture) gl.glDeleteTextures(1, &texture);
      if (mesh_program) gl.glDeleteProgram(mesh_program);
      if (line_program) gl.glDeleteProgram(line_program);
    }
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);  // the thread keeps no current context
    OSMesaDestroyContext(context);
  }
};

GlRenderer::GlRenderer(int width, int height, const std::vector<std::array<std::uint8_t, 3>>& colormap)
    : s_(std::make_unique<State>()) {
  s_->width = width;
  s_->height = height;
  s_->pixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            2,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            1,
                            0};
  s_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!s_->context) throw RenderError("OSMesa cannot create an OpenGL 2.1 context");
  if (!OSMesaMakeCurrent(s_->context, s_->pixels.data(), GL_UNSIGNED_BYTE, width, height))
    throw RenderError("OSMesa cannot draw " + std::to_string(width) + " x " + std::to_string(height) + " pixels");
  Gl& gl = s_->gl;
  gl.load();
  if (const GLubyte* r = gl.glGetString(GL_RENDERER)) renderer_ = reinterpret_cast<const char*>(r);
  s_->mesh_program = s_->link(kMeshVertex, kMeshFragment, true);
  s_->line_program = s_->link(kLineVertex, kLineFragment, false);
  gl.glGenBuffers(4, s_->buffers);
  // The colour map as a 1D texture, interpolated linearly between its 256 entries: a value is
  // mapped per pixel (a gradient across a face runs along the map, never straight between
  // the corners' colours).
  std::vector<std::uint8_t> texels;
  for (const auto& c : colormap) texels.insert(texels.end(), c.begin(), c.end());
  gl.glGenTextures(1, &s_->texture);
  gl.glActiveTexture(GL_TEXTURE0);
  gl.glBindTexture(GL_TEXTURE_1D, s_->texture);
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.glTexImage1D(GL_TEXTURE_1D, 0, GL_RGB8, static_cast<GLsizei>(colormap.size()), 0, GL_RGB, GL_UNSIGNED_BYTE,
                  texels.data());
  gl.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  if (const GLenum e = gl.glGetError(); e != GL_NO_ERROR)
    throw RenderError("OSMesa: OpenGL error " + std::to_string(e) + " while setting up");
}

GlRenderer::~GlRenderer() = default;

const std::vector<std::uint8_t>& GlRenderer::draw(const GlMesh& mesh, const GlStyle& style) {
  State& s = *s_;
  Gl& gl = s.gl;
  auto unit = [](std::uint8_t c) { return static_cast<float>(c) / 255.0f; };
  gl.glViewport(0, 0, s.width, s.height);
  gl.glClearColor(unit(style.background[0]), unit(style.background[1]), unit(style.background[2]), 1.0f);
  gl.glClearDepth(1.0);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glDepthMask(GL_TRUE);
  gl.glDisable(GL_BLEND);

  auto upload = [&](GLenum target, GLuint buffer, const auto& data) {
    gl.glBindBuffer(target, buffer);
    gl.glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(data[0])), data.data(), GL_STATIC_DRAW);
  };
  upload(GL_ARRAY_BUFFER, s.buffers[0], mesh.vertices);
  constexpr GLsizei stride = GlMesh::kFloatsPerVertex * sizeof(float);
  auto offset = [](int floats) {
    return reinterpret_cast<const void*>(static_cast<std::size_t>(floats) * sizeof(float));
  };
  const bool lines = !mesh.wire_edges.empty() || !mesh.feature_edges.empty();

  // Lit triangles, pushed back by a polygon offset when lines lie on them.
  gl.glUseProgram(s.mesh_program);
  gl.glUniform3f(gl.glGetUniformLocation(s.mesh_program, "scale"), style.scale[0], style.scale[1], style.scale[2]);
  gl.glUniform1i(gl.glGetUniformLocation(s.mesh_program, "colormap"), 0);
  gl.glUniform1i(gl.glGetUniformLocation(s.mesh_program, "use_field"), style.has_field ? 1 : 0);
  gl.glUniform1i(gl.glGetUniformLocation(s.mesh_program, "flat_shading"), style.flat ? 1 : 0);
  gl.glUniform3f(gl.glGetUniformLocation(s.mesh_program, "surface"), unit(style.surface[0]), unit(style.surface[1]),
                 unit(style.surface[2]));
  gl.glUniform3f(gl.glGetUniformLocation(s.mesh_program, "missing"), 0.45f, 0.45f, 0.45f);
  gl.glEnableVertexAttribArray(kPosition);
  gl.glEnableVertexAttribArray(kNormal);
  gl.glEnableVertexAttribArray(kValue);
  gl.glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, stride, offset(0));
  gl.glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, stride, offset(3));
  gl.glVertexAttribPointer(kValue, 2, GL_FLOAT, GL_FALSE, stride, offset(6));
  if (lines) {
    gl.glEnable(GL_POLYGON_OFFSET_FILL);
    gl.glPolygonOffset(1.0f, 1.0f);
  }
  upload(GL_ELEMENT_ARRAY_BUFFER, s.buffers[1], mesh.triangles);
  gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.triangles.size()), GL_UNSIGNED_INT, nullptr);
  gl.glDisable(GL_POLYGON_OFFSET_FILL);
  gl.glDisableVertexAttribArray(kNormal);
  gl.glDisableVertexAttribArray(kValue);

  // Lines: the wireframe thin and half transparent, feature edges opaque and wider.
  if (lines) {
    gl.glUseProgram(s.line_program);
    gl.glUniform3f(gl.glGetUniformLocation(s.line_program, "scale"), style.scale[0], style.scale[1], style.scale[2]);
    const GLint color = gl.glGetUniformLocation(s.line_program, "color");
    gl.glDepthFunc(GL_LEQUAL);
    auto draw_lines = [&](GLuint buffer, const std::vector<std::uint32_t>& edges, float width) {
      if (edges.empty()) return;
      upload(GL_ELEMENT_ARRAY_BUFFER, buffer, edges);
      gl.glLineWidth(std::max(1.0f, width * style.line_scale));
      gl.glDrawElements(GL_LINES, static_cast<GLsizei>(edges.size()), GL_UNSIGNED_INT, nullptr);
    };
    gl.glEnable(GL_BLEND);
    gl.glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl.glDepthMask(GL_FALSE);
    gl.glUniform4f(color, 0.1f, 0.1f, 0.1f, 0.55f);
    draw_lines(s.buffers[2], mesh.wire_edges, 1.0f);
    gl.glDepthMask(GL_TRUE);
    gl.glDisable(GL_BLEND);
    gl.glUniform4f(color, 0.0f, 0.0f, 0.0f, 1.0f);
    draw_lines(s.buffers[3], mesh.feature_edges, 1.5f);
  }
  gl.glDisableVertexAttribArray(kPosition);
  gl.glUseProgram(0);
  gl.glFinish();  // OSMesa's pixels are in s.pixels once the drawing is finished
  if (const GLenum e = gl.glGetError(); e != GL_NO_ERROR)
    throw RenderError("OSMesa: OpenGL error " + std::to_string(e) + " while drawing");
  return s.pixels;
}

}  // namespace meshemd::render_detail
