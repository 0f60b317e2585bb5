/// \file gl_handles.cpp
/// GL name owners, program linking with readable logs, and the object census for leak tests.

#include "gl/gl_handles.hpp"

namespace talkface::platform::gl {

Texture make_texture() {
  GLuint n = 0;
  glGenTextures(1, &n);
  return Texture(n);
}

Buffer make_buffer() {
  GLuint n = 0;
  glGenBuffers(1, &n);
  return Buffer(n);
}

Framebuffer make_framebuffer() {
  GLuint n = 0;
  glGenFramebuffers(1, &n);
  return Framebuffer(n);
}

Renderbuffer make_renderbuffer() {
  GLuint n = 0;
  glGenRenderbuffers(1, &n);
  return Renderbuffer(n);
}

namespace {

std::string shader_log(GLuint shader) {
  GLint len = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<std::size_t>(len > 1 ? len : 1), '\0');
  GLsizei got = 0;
  glGetShaderInfoLog(shader, len, &got, log.data());
  log.resize(static_cast<std::size_t>(got));
  return log;
}

std::string program_log(GLuint program) {
  GLint len = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<std::size_t>(len > 1 ? len : 1), '\0');
  GLsizei got = 0;
  glGetProgramInfoLog(program, len, &got, log.data());
  log.resize(static_cast<std::size_t>(got));
  return log;
}

core::Result<Shader> compile(std::string_view what, GLenum type, std::string_view source) {
  Shader shader(glCreateShader(type));
  if (!shader)
    return core::Error{std::string(what) + ": glCreateShader failed: " + take_gl_errors()};
  const char* text = source.data();
  const auto len = static_cast<GLint>(source.size());
  glShaderSource(shader.get(), 1, &text, &len);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    return core::Error{std::string(what) + ": " +
                       (type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                       " shader does not compile: " + shader_log(shader.get())};
  }
  return shader;
}

}  // namespace

core::Result<Program> link_program(std::string_view what, std::string_view vertex_source,
                                   std::string_view fragment_source,
                                   std::initializer_list<const char*> attributes) {
  auto vs = compile(what, GL_VERTEX_SHADER, vertex_source);
  if (!vs) return vs.error();
  auto fs = compile(what, GL_FRAGMENT_SHADER, fragment_source);
  if (!fs) return fs.error();
  Program program(glCreateProgram());
  glAttachShader(program.get(), vs.value().get());
  glAttachShader(program.get(), fs.value().get());
  GLuint location = 0;
  for (const char* name : attributes) glBindAttribLocation(program.get(), location++, name);
  glLinkProgram(program.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  // Detach so that the shaders are freed when their owners go out of scope below; the linked
  // program does not need them.
  glDetachShader(program.get(), vs.value().get());
  glDetachShader(program.get(), fs.value().get());
  if (ok != GL_TRUE)
    return core::Error{std::string(what) +
                       ": program does not link: " + program_log(program.get())};
  return program;
}

GlObjectCensus count_gl_objects(GLuint max_name) {
  GlObjectCensus c;
  for (GLuint n = 1; n <= max_name; ++n) {
    c.textures += glIsTexture(n) ? 1 : 0;
    c.buffers += glIsBuffer(n) ? 1 : 0;
    c.framebuffers += glIsFramebuffer(n) ? 1 : 0;
    c.renderbuffers += glIsRenderbuffer(n) ? 1 : 0;
    c.shaders += glIsShader(n) ? 1 : 0;
    c.programs += glIsProgram(n) ? 1 : 0;
  }
  return c;
}

const char* gl_error_name(GLenum error) {
  switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error (unknown code)";
  }
}

std::string take_gl_errors() {
  std::string out;
  // A lost context can report errors forever; 16 is more than any real sequence.
  for (int i = 0; i < 16; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (!out.empty()) out += ", ";
    out += gl_error_name(e);
  }
  return out;
}

}  // namespace talkface::platform::gl
