#pragma once
/// \file gl_handles.hpp
/// RAII owners for GLES2 object names (textures, buffers, framebuffers, renderbuffers, shaders,
/// programs) and a census of the live GL objects of the current context, for leak tests.
///
/// Every owner deletes its name in its destructor, so it must be destroyed while the context
/// that created it is current on the calling thread (HeadlessContext keeps that order: objects
/// made in a context are owned by things that die before it). Move-only; a moved-from owner
/// holds 0 and deletes nothing.

#include <GLES2/gl2.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "talkface/core/result.hpp"

namespace talkface::platform::gl {

namespace detail {

/// A GL name and the function that deletes it. Kind is a tag type with a static release(name).
template <class Kind>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint name) : name_(name) {}
  ~GlName() { reset(); }
  GlName(GlName&& o) noexcept : name_(std::exchange(o.name_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      name_ = std::exchange(o.name_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  GLuint get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }
  void reset() {
    if (name_ != 0) Kind::release(name_);
    name_ = 0;
  }

 private:
  GLuint name_ = 0;
};

struct TextureKind {
  static void release(GLuint n) { glDeleteTextures(1, &n); }
};
struct BufferKind {
  static void release(GLuint n) { glDeleteBuffers(1, &n); }
};
struct FramebufferKind {
  static void release(GLuint n) { glDeleteFramebuffers(1, &n); }
};
struct RenderbufferKind {
  static void release(GLuint n) { glDeleteRenderbuffers(1, &n); }
};
struct ShaderKind {
  static void release(GLuint n) { glDeleteShader(n); }
};
struct ProgramKind {
  static void release(GLuint n) { glDeleteProgram(n); }
};

}  // namespace detail

using Texture = detail::GlName<detail::TextureKind>;
using Buffer = detail::GlName<detail::BufferKind>;
using Framebuffer = detail::GlName<detail::FramebufferKind>;
using Renderbuffer = detail::GlName<detail::RenderbufferKind>;
using Shader = detail::GlName<detail::ShaderKind>;
using Program = detail::GlName<detail::ProgramKind>;

/// New owned names (glGen*). Shaders and programs are made by compile_shader / link_program.
Texture make_texture();
Buffer make_buffer();
Framebuffer make_framebuffer();
Renderbuffer make_renderbuffer();

/// Compiles and links a program from GLSL ES 1.00 sources, binding the attribute names in
/// `attributes` to locations 0, 1, ... in order before linking. The error names `what` and
/// carries the compiler's or linker's log.
core::Result<Program> link_program(std::string_view what, std::string_view vertex_source,
                                   std::string_view fragment_source,
                                   std::initializer_list<const char*> attributes);

/// Live GL objects of the current context, counted by probing names 1..max_name with glIs*
/// (Mesa hands out small names in order, so a few thousand cover every test). For leak tests,
/// not for the frame path.
struct GlObjectCensus {
  int textures = 0;
  int buffers = 0;
  int framebuffers = 0;
  int renderbuffers = 0;
  int shaders = 0;
  int programs = 0;
  bool operator==(const GlObjectCensus&) const = default;
  int total() const {
    return textures + buffers + framebuffers + renderbuffers + shaders + programs;
  }
};
GlObjectCensus count_gl_objects(GLuint max_name = 4096);

/// "GL_INVALID_ENUM" etc. for a glGetError value.
const char* gl_error_name(GLenum error);

/// Drains glGetError; returns "" when there was none, else the names joined by ", ".
std::string take_gl_errors();

}  // namespace talkface::platform::gl
