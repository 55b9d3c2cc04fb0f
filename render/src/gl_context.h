#pragma once

// The OSMesa context and small OpenGL helpers. Private to render/: the only place with GL.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// clang-format off
#include <GL/glcorearb.h>
// clang-format on

#include <string>
#include <vector>

namespace radcam::render {

// An OSMesa (llvmpipe) OpenGL core-profile context, rendering only into framebuffer objects.
class GlContext {
 public:
  // Throws radcam::Error naming the requested version when OSMesa cannot create the context.
  GlContext(int major_version, int minor_version);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread (OSMesa keeps one per thread).
  void MakeCurrent();

  // glClipControl (GL 4.5 / ARB_clip_control; not exported by libOSMesa, so looked up).
  void ClipControl(GLenum origin, GLenum depth) const { clip_control_(origin, depth); }

  int max_samples() const { return max_samples_; }
  int max_size() const { return max_size_; }  // largest framebuffer side, pixels

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> dummy_buffer_;  // the (unused) default framebuffer
  void (*clip_control_)(GLenum, GLenum) = nullptr;
  int max_samples_ = 1;
  int max_size_ = 0;
};

// Compiles and links a program; throws radcam::Error with the GL's log.
GLuint BuildProgram(const std::string& vertex_source, const std::string& fragment_source);

// Throws radcam::Error naming `what` if the GL reported an error.
void CheckGl(const char* what);

}  // namespace radcam::render
