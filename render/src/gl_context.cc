#include "gl_context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "radcam/core/error.h"

namespace radcam::render {

GlContext::GlContext(int major_version, int minor_version) {
  const std::string version = std::to_string(major_version) + "." + std::to_string(minor_version);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            major_version,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            minor_version,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) {
    throw Error("render: OSMesa could not create an OpenGL " + version +
                " core-profile context (is libOSMesa's llvmpipe available, and does it offer "
                "that version?)");
  }
  dummy_buffer_.assign(4 * 4 * 4, 0);
  MakeCurrent();
  clip_control_ = reinterpret_cast<void (*)(GLenum, GLenum)>(OSMesaGetProcAddress("glClipControl"));
  if (!clip_control_) {
    OSMesaDestroyContext(context_);
    throw Error("render: the OpenGL context (" +
                std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))) +
                ") lacks glClipControl (OpenGL 4.5 or ARB_clip_control)");
  }
  GLint samples = 1, renderbuffer = 0, viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  max_samples_ = std::max(1, samples);
  max_size_ = std::min({renderbuffer, viewport[0], viewport[1]});
}

GlContext::~GlContext() {
  if (context_) OSMesaDestroyContext(context_);
}

void GlContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, dummy_buffer_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    throw Error("render: OSMesaMakeCurrent failed");
  }
}

namespace {

GLuint Compile(GLenum type, const std::string& source) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    glDeleteShader(shader);
    throw Error(std::string("render: shader compilation failed: ") + log);
  }
  return shader;
}

}  // namespace

GLuint BuildProgram(const std::string& vertex_source, const std::string& fragment_source) {
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = Compile(GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
    glDeleteProgram(program);
    throw Error(std::string("render: shader linking failed: ") + log);
  }
  return program;
}

void CheckGl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    throw Error(std::string("render: OpenGL error 0x") +
                [&] {
                  char buf[16];
                  std::snprintf(buf, sizeof(buf), "%04x", e);
                  return std::string(buf);
                }() +
                " in " + what);
  }
}

}  // namespace radcam::render
