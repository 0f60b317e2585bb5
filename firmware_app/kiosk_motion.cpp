#include "kiosk_motion.hpp"

#include <random>

namespace talkface::app {

std::uint32_t motion_seed(std::int64_t asked, bool on_display) {
  if (asked >= 0) return static_cast<std::uint32_t>(asked);
  return on_display ? std::random_device{}() : 1u;
}

KioskMotion::KioskMotion(double amount, std::uint32_t seed, const core::FaceMesh& mesh)
    : motion_({static_cast<float>(amount), seed, mesh.head_height}), mesh_(&mesh) {}

core::HeadTransform KioskMotion::frame(const KioskState& state, double now) {
  const std::size_t s = state.speaking_serial();
  const std::size_t n = s ? state.track().cues().size() : 0;
  if (s != serial_ || n != cues_) {
    if (s)
      motion_.speak(state.track(), now - state.utterance_time(now));
    else
      motion_.quiet(now);
    serial_ = s;
    cues_ = n;
  }
  if (!mesh_->has_head_rig()) return {};
  return core::head_transform(motion_.pose(now), mesh_->head_pivot);
}

}  // namespace talkface::app
