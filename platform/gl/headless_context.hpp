#pragma once
/// \file headless_context.hpp
/// HeadlessContext: a GLES2 context with no window and no display server, through EGL. Tried
/// in order: the Mesa surfaceless platform (EGL_MESA_platform_surfaceless), then every device
/// of the EGL device platform (EGL_EXT_platform_device). On Mesa llvmpipe the first works with
/// no environment variables. Rendering goes into an OffscreenTarget (an FBO); the context has
/// no default framebuffer. The EGL steps themselves are egl_setup.hpp's, shared with KMS.
///
/// Threading: the context is made current on the thread that creates it and must be used and
/// destroyed there. GL objects made in it (textures, targets, renderers) must be destroyed
/// before it.

#include <EGL/egl.h>

#include <memory>
#include <string>
#include <vector>

#include "talkface/core/result.hpp"

namespace talkface::platform::gl {

/// The ways to reach a headless display, in the order HeadlessContext tries them by default.
enum class EglPlatform { Surfaceless, Device };

/// "surfaceless" / "device".
const char* egl_platform_name(EglPlatform p);

struct HeadlessOptions {
  /// Platforms to try, in order; the first that gives a current GLES2 context wins.
  std::vector<EglPlatform> order{EglPlatform::Surfaceless, EglPlatform::Device};
};

namespace detail {
struct EglState;
}

/// An initialised EGL display with a current GLES2 context. Move-only.
class HeadlessContext {
 public:
  /// Tries the platforms of `options` in order. On failure, one error lists each attempt, the
  /// step that failed and eglGetError's name for it.
  static core::Result<HeadlessContext> create(const HeadlessOptions& options = {});

  HeadlessContext(HeadlessContext&&) noexcept;
  HeadlessContext& operator=(HeadlessContext&&) noexcept;
  ~HeadlessContext();

  /// Makes the context current again on this thread (after another context was used).
  core::Status make_current();

  /// The platform that worked.
  EglPlatform platform() const;
  /// One line for the start-up log: "egl: surfaceless platform, EGL 1.5 (Mesa Project),
  /// GL_RENDERER llvmpipe (...), OpenGL ES 3.2 Mesa 22.3.6".
  const std::string& description() const;
  /// Whether the context's GL extension string lists `name`.
  bool has_gl_extension(const char* name) const;

 private:
  explicit HeadlessContext(std::unique_ptr<detail::EglState> state);
  std::unique_ptr<detail::EglState> state_;
};

}  // namespace talkface::platform::gl
