#include "aramis/osmesa/vobs_osmesa.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// glcorearb after osmesa.h (which pulls in GL/gl.h): the core-profile entry points, exported by libOSMesa.
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aramis/model/config_error.hpp"

#if defined(__SANITIZE_ADDRESS__)
// Mesa 22's OSMesa keeps the framebuffer that OSMesaMakeCurrent allocates after OSMesaDestroyContext (inside
// libOSMesa, not ours); the ASan+UBSan stage runs with detect_leaks=1, so that one library is suppressed.
extern "C" const char* __lsan_default_suppressions();   // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __lsan_default_suppressions() {  // NOLINT(bugprone-reserved-identifier)
  return "leak:libOSMesa.so\n";
}
#endif

namespace aramis::osmesa {

namespace {

constexpr std::size_t kBlockFloats = 4096 * 4;  // vobs_prelude.frag: vec4 vo_data[4096]

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw GlError(file.string() + ": cannot open shader source");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

GLuint compile(GLenum type, const std::string& source, const std::string& what) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::vector<char> log(8192);
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw GlError(what + ": compile error: " + log.data());
  }
  return shader;
}

}  // namespace

struct OsmesaVobs::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> backing = std::vector<unsigned char>(4);  // 1 x 1 default framebuffer
  GLuint program = 0, vao = 0, ssbo = 0,                               // ssbo: the problem's uniform buffer
      buffer_texture = 0,                                              // the same buffer as RGBA32F texels
      texture = 0, framebuffer = 0;
  int size = 0;  // current render-target side
};

OsmesaVobs::OsmesaVobs(const std::filesystem::path& shader_dir) : impl_(std::make_unique<Impl>()) {
  // llvmpipe's rasterizer threads: one per core unless the caller chose (read when the first context of the
  // process creates the driver screen; an LP_NUM_THREADS already set wins).
  if (const unsigned cores = std::thread::hardware_concurrency(); cores > 0)
    setenv("LP_NUM_THREADS", std::to_string(cores).c_str(), 0);  // NOLINT(concurrency-mt-unsafe): before GL starts
  const std::filesystem::path dir = shader_dir.empty() ? model::dataDir() / "shaders" : shader_dir;
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl_->context) throw GlError("OSMesa: no core-profile GL 4.5 context (OSMesaCreateContextAttribs failed)");
  if (!OSMesaMakeCurrent(impl_->context, impl_->backing.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw GlError("OSMesa: OSMesaMakeCurrent failed");
  const std::string fragment = readFile(dir / "vobs_prelude.frag") + "#line 1 1\n" +
                               readFile(dir / "vobs_kernel.glsl") + "#line 1 2\n" + readFile(dir / "vobs_main.frag");
  const GLuint vs = compile(GL_VERTEX_SHADER, readFile(dir / "vobs.vert"), (dir / "vobs.vert").string());
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, (dir / "vobs_kernel.glsl").string() + " (fragment pass)");
  impl_->program = glCreateProgram();
  glAttachShader(impl_->program, vs);
  glAttachShader(impl_->program, fs);
  glLinkProgram(impl_->program);
  GLint ok = 0;
  glGetProgramiv(impl_->program, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::vector<char> log(8192);
    glGetProgramInfoLog(impl_->program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw GlError(std::string("virtual-obstacle program: link error: ") + log.data());
  }
  glDeleteShader(vs);
  glDeleteShader(fs);
  glGenVertexArrays(1, &impl_->vao);
  glGenBuffers(1, &impl_->ssbo);
  const std::vector<float> zeros(kBlockFloats, 0.0f);
  glBindBuffer(GL_UNIFORM_BUFFER, impl_->ssbo);
  glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(zeros.size() * sizeof(float)), zeros.data(), GL_DYNAMIC_DRAW);
  // The same buffer as the samplerBuffer of vobs_prelude.frag (FETCH4: the list reads), texture unit 0.
  glGenTextures(1, &impl_->buffer_texture);
  glBindTexture(GL_TEXTURE_BUFFER, impl_->buffer_texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, impl_->ssbo);
  glGenFramebuffers(1, &impl_->framebuffer);
}

OsmesaVobs::~OsmesaVobs() {
  if (!impl_->context) return;
  OSMesaMakeCurrent(impl_->context, impl_->backing.data(), GL_UNSIGNED_BYTE, 1, 1);
  if (impl_->texture) glDeleteTextures(1, &impl_->texture);
  glDeleteFramebuffers(1, &impl_->framebuffer);
  glDeleteTextures(1, &impl_->buffer_texture);
  glDeleteBuffers(1, &impl_->ssbo);
  glDeleteVertexArrays(1, &impl_->vao);
  glDeleteProgram(impl_->program);
  OSMesaDestroyContext(impl_->context);
}

std::string OsmesaVobs::renderer() const {
  OSMesaMakeCurrent(impl_->context, impl_->backing.data(), GL_UNSIGNED_BYTE, 1, 1);
  const GLubyte* r = glGetString(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "";
}

fluid::SampleMap OsmesaVobs::compute(const fluid::VirtualObstacleProblem& problem) {
  Impl& g = *impl_;
  OSMesaMakeCurrent(g.context, g.backing.data(), GL_UNSIGNED_BYTE, 1, 1);
  const int n = problem.samples();
  if (n != g.size) {
    if (g.texture) glDeleteTextures(1, &g.texture);
    glGenTextures(1, &g.texture);
    glBindTexture(GL_TEXTURE_2D, g.texture);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8UI, n, n);
    glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.texture, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("virtual-obstacle render target (R8UI " + std::to_string(n) + "x" + std::to_string(n) +
                    ") is not complete");
    g.size = n;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
  // The problem buffer as the uniform block of vobs_prelude.frag (4096 vec4, zero padded).
  // The block is allocated once (zero padded, in the constructor); each map uploads only its own floats.
  const std::vector<float>& data = problem.data();
  if (data.size() > kBlockFloats)
    throw GlError("virtual-obstacle problem of " + std::to_string(data.size()) + " floats exceeds the " +
                  std::to_string(kBlockFloats) + " of the uniform block");
  glBindBuffer(GL_UNIFORM_BUFFER, g.ssbo);
  glBufferSubData(GL_UNIFORM_BUFFER, 0, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data());
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, g.ssbo);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, g.buffer_texture);
  glUseProgram(g.program);
  glBindVertexArray(g.vao);
  glViewport(0, 0, n, n);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  // One byte per sample, read straight into the map (row b = V, column a = U; the shader writes 0 or 1).
  fluid::SampleMap out(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, n, n, GL_RED_INTEGER, GL_UNSIGNED_BYTE, out.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw GlError("virtual-obstacle pass: GL error " + std::to_string(e));
  return out;
}

}  // namespace aramis::osmesa
