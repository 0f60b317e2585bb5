#pragma once
/// \file frame_source.hpp
/// FrameSource: one frame of a face at a given blend state, as RGBA pixels of the output size,
/// from the GLES2 renderer (headless EGL, FBO read back) or from the core's CPU reference
/// renderer (no EGL needed). Offline rendering (`talkface render`), its tests and the render
/// benchmark all draw through it, so that `--renderer gles2|cpu` differ in nothing else.
///
/// Setup (prepare_face, make_*_source) allocates and may fail with a message; render() is the
/// per-frame path. A GL source owns its EGL context and must be used on the thread that made it.

#include <memory>
#include <string>

#include "gl/gles2_renderer.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/viseme.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::platform::render {

using gl::FitMode;

/// A face ready to draw: its keys, the shared mesh and every pairwise displacement map.
struct RenderFace {
  core::FaceModel face;
  core::FaceMesh mesh;
  core::DisplacementBank bank;
};

/// Resamples `src` (bilinear at pixel centres, edges clamped) into `dst` as `fit` places it,
/// background outside. `dst` keeps its size. A copy when sizes agree.
void place_image(const core::ImageRgba8& src, FitMode fit, std::array<std::uint8_t, 3> background,
                 core::ImageRgba8& dst);

/// Builds the mesh and the displacement bank of `face` with the project's default warp.
/// Moves `face` in; the result owns everything a source needs.
core::Result<RenderFace> prepare_face(core::FaceModel face);

/// The key index of viseme v: faces load with their keys in viseme order (key i = viseme i),
/// but a hand-made FaceModel may differ, so the name decides. -1 when the face lacks it.
int key_of(const core::FaceModel& face, core::Viseme v);

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Renders frame `d` (core::FrameSampler::describe) into `out` (resized to the source's size
  /// when it differs; otherwise no allocation). Fails only on a GL error, which it names.
  virtual core::Status render(const core::FrameDescription& d, core::ImageRgba8& out) = 0;
  /// "gles2: egl: surfaceless platform, ..." or "cpu: reference renderer".
  virtual const std::string& description() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
};

struct SourceOptions {
  int width = 0;  ///< output size; 0 = the face's size
  int height = 0;
  FitMode fit = FitMode::Fit;
  gl::VertexPath path = gl::VertexPath::Static;  ///< GL only
  gl::PassMode passes = gl::PassMode::Auto;      ///< GL only: one pass where within the bound
  std::array<std::uint8_t, 3> background{0, 0, 0};
};

/// A headless EGL context, an FBO of the output size and a Gles2Renderer of `face`, which must
/// outlive the source. The error says what EGL tried (HeadlessContext::create).
core::Result<std::unique_ptr<FrameSource>> make_gl_source(const RenderFace& face,
                                                          const SourceOptions& options);

/// The CPU reference renderer at the face's size, then fitted or filled into the output size
/// (bilinear, so a second resampling the GL path does not have) when that differs. `face`
/// must outlive the source.
core::Result<std::unique_ptr<FrameSource>> make_cpu_source(const RenderFace& face,
                                                           const SourceOptions& options);

}  // namespace talkface::platform::render
