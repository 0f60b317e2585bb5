// talkface check-face DIR [--contact-sheet FILE.png] [--points]: validates a face folder
// (docs/face-format.md) and prints what the player will use: keys, image size, feature points,
// the mouth-grid region and the fold-overs over all ordered transitions. Exits with
// kExitBadFace listing every error found.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "face/face_loader.hpp"
#include "face/face_sheet.hpp"
#include "face/image_io.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "video/text_painter.hpp"

namespace talkface::app {
namespace {

namespace pf = platform::face;

void print_report(const core::FaceModel& face, const core::FaceMesh& mesh,
                  const pf::FaceLoadReport& report, bool all_points) {
  std::printf("face: %s (%s)\n", face.name.c_str(), report.manifest_path.c_str());
  std::printf("keys: %zu:", face.keys.size());
  for (const auto& k : face.keys) std::printf(" %s", k.name.c_str());
  std::printf("\nimage size: %dx%d\n", face.width(), face.height());
  std::printf("points: %d labelled per key, plus the 4 image corners\n", core::kFeaturePointCount);
  // One line a key: the lip measures that tell visemes apart, in pixels.
  std::printf("  %-6s %8s %8s %8s %8s\n", "key", "mouth_w", "opening", "lips_h", "chin_y");
  using FP = core::FeaturePoint;
  for (const auto& k : face.keys) {
    auto p = [&](FP f) { return k.points[std::size_t(f)]; };
    std::printf("  %-6s %8.1f %8.1f %8.1f %8.1f\n", k.name.c_str(),
                double(p(FP::MouthRight).x - p(FP::MouthLeft).x),
                double(p(FP::LowerLipTop).y - p(FP::UpperLipBottom).y),
                double(p(FP::LowerLipBottom).y - p(FP::UpperLipTop).y), double(p(FP::Chin).y));
    if (all_points)
      for (int i = 0; i < core::kFeaturePointCount; ++i)
        std::printf("         %-17s %7.1f %7.1f\n",
                    std::string(core::feature_point_label(FP(i))).c_str(),
                    double(k.points[std::size_t(i)].x), double(k.points[std::size_t(i)].y));
  }
  const auto& g = face.grid;
  const auto& r = mesh.mouth;
  std::printf("face grid: %dx%d cells of %.1fx%.1f px\n", g.face_cols, g.face_rows,
              double(face.width()) / g.face_cols, double(face.height()) / g.face_rows);
  std::printf(
      "mouth-grid region: x %.1f..%.1f, y %.1f..%.1f (%.1fx%.1f px), %dx%d cells of %.1fx%.1f px\n",
      double(r.x0), double(r.x1), double(r.y0), double(r.y1), double(r.x1 - r.x0),
      double(r.y1 - r.y0), g.mouth_cols, g.mouth_rows, double(r.x1 - r.x0) / g.mouth_cols,
      double(r.y1 - r.y0) / g.mouth_rows);
  std::printf("mesh: %d nodes, %d triangles\n", mesh.node_count(), mesh.triangle_count());
  std::printf("fold-overs: %d of %d ordered transitions (warp %s)\n", report.fold_overs,
              report.transitions_checked, core::describe(core::WarpSettings{}).c_str());
}

// Draws the contact sheet; the exit code of a failure, or kExitOk.
int write_sheet(const core::FaceModel& face, const core::FaceMesh& mesh, const std::string& path,
                const char* note) {
  auto painter = platform::video::TextPainter::open(platform::video::default_font_path(), 18);
  if (!painter) {
    std::fprintf(stderr, "check-face: %s\n", painter.error().message.c_str());
    return kExitData;
  }
  auto sheet = pf::draw_face_sheet(face, mesh, painter.value());
  if (!sheet) {
    std::fprintf(stderr, "check-face: %s\n", sheet.error().message.c_str());
    return kExitFailure;
  }
  if (auto st = pf::write_png(path, sheet.value()); !st) {
    std::fprintf(stderr, "check-face: %s\n", st.error().message.c_str());
    return kExitOutput;
  }
  std::printf("contact sheet: %s (%dx%d)%s\n", path.c_str(), sheet.value().width,
              sheet.value().height, note);
  return kExitOk;
}

}  // namespace

int cmd_check_face(int argc, char** argv) {
  CLI::App app{"Validate a face folder and report what the player will use", "talkface check-face"};
  std::string dir, sheet_path;
  bool all_points = false;
  app.add_option("DIR", dir, "Face folder (holding face.json) or the face.json itself")->required();
  app.add_option("--contact-sheet", sheet_path,
                 "Write a PNG of every key with its points and meshes");
  app.add_flag("--points", all_points, "Print every feature point of every key");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }

  const pf::FaceLoadReport report = pf::load_face_report(dir);
  if (!report.face) {
    for (const auto& e : report.errors) std::fprintf(stderr, "error: %s\n", e.text().c_str());
    std::fprintf(stderr, "check-face: %s: %zu error%s\n", report.manifest_path.c_str(),
                 report.errors.size(), report.errors.size() == 1 ? "" : "s");
    // A face whose only faults are folds can still be drawn, and the sheet is what shows which
    // points to move (make-face's faces, before they are corrected in LabelMe).
    if (!sheet_path.empty() && report.fold_overs > 0) {
      pf::FaceLoadOptions no_folds;
      no_folds.check_fold_overs = false;
      const pf::FaceLoadReport drawable = pf::load_face_report(dir, no_folds);
      auto mesh = drawable.face ? core::build_face_mesh(*drawable.face)
                                : core::Result<core::FaceMesh>(core::Error{"not loaded"});
      if (mesh)
        write_sheet(*drawable.face, mesh.value(), sheet_path, ", of the face above that fails");
    }
    return kExitBadFace;
  }
  const core::FaceModel& face = *report.face;
  auto mesh = core::build_face_mesh(face);
  if (!mesh) {
    std::fprintf(stderr, "error: %s\n", mesh.error().message.c_str());
    return kExitBadFace;
  }
  print_report(face, mesh.value(), report, all_points);

  if (!sheet_path.empty())
    if (const int e = write_sheet(face, mesh.value(), sheet_path, ""); e != kExitOk) return e;
  std::printf("ok\n");
  return kExitOk;
}

}  // namespace talkface::app
