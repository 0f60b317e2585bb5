#pragma once
/// \file face_sheet.hpp
/// The contact sheet of a face: every key shrunk into a tile, with its feature points and both
/// meshes (the coarse face grid and the fine mouth grid, as core::build_face_mesh stitches them)
/// drawn over it, labelled with the key's name. People would rather look than read.

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"
#include "video/text_painter.hpp"

namespace talkface::platform::face {

struct FaceSheetOptions {
  int columns = 7;       ///< tiles a row
  int tile_width = 320;  ///< pixels; the height follows the keys' aspect ratio
  bool draw_points = true;
  bool draw_mesh = true;
};

/// Draws the sheet. `mesh` is the face's mesh (each key's tile shows that key's own rest
/// layout, mesh.rest(key), in key pixels); `painter` draws the labels. Fails on an empty face
/// or a mesh built for another key count.
core::Result<core::ImageRgba8> draw_face_sheet(const core::FaceModel& face,
                                               const core::FaceMesh& mesh,
                                               const video::TextPainter& painter,
                                               const FaceSheetOptions& options = {});

}  // namespace talkface::platform::face
