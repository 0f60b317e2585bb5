#pragma once
/// \file test_face.hpp
/// A small synthetic face for the warp tests, the kernel table and the warp benchmark: known
/// feature points and drawn pixels (shaded skin, eyes, nose, lips, mouth cavity, teeth) whose
/// mouth moves like a real one: the lower lip and the jaw drop together, the chin follows, the
/// corners round or spread, and every key has a small head shift, as photographs do.
/// Geometry is laid out for 512x512 and scaled to the size asked.

#include <span>
#include <vector>

#include "talkface/core/warp/face_model.hpp"

namespace talkface::test {

/// One key's mouth shape, in pixels at 512x512 (scaled with the image).
struct TestMouthShape {
  const char* name;
  float open;    ///< extra inner-lip gap over the closed mouth (closed: 3 px gap)
  float jaw;     ///< chin drop
  float spread;  ///< each mouth corner moves out by this much (negative: in)
  float round;   ///< rounding: corners in, lips pushed out
  float head_dx; ///< head shift of the whole face
  float head_dy;
};

/// CM (closed), AA (jaw drop 45 px, lips 41 px apart), OW (rounded), IY (spread).
std::span<const TestMouthShape> basic_shapes();

/// n deterministic shapes (CM first), for a face with as many keys as the real 26 + extras.
std::vector<TestMouthShape> many_shapes(int n);

/// The feature points of a shape at this image size.
core::FeaturePoints test_points(const TestMouthShape& s, int size);

/// A size x size face with one key per shape. draw = false leaves the images blank (same size),
/// for benchmarks that only need the geometry.
core::FaceModel make_test_face(int size, std::span<const TestMouthShape> shapes, bool draw = true);

/// make_test_face(size, basic_shapes()).
core::FaceModel make_basic_face(int size = 512);

/// Writes a binary PPM (for looking at test output; returns false on failure).
bool write_ppm(const char* path, const core::ImageRgba8& image);

}  // namespace talkface::test
