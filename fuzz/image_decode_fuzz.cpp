// decode_image on any bytes (PNG or JPEG by signature): an error or a whole image of the size
// its header gave, never a crash or a read outside the buffer.
#include <string>

#include "face/image_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::face;
  auto r = decode_image(talkface::fuzz::as_bytes(data, size), "fuzz.img");
  if (!r) {
    TALKFACE_FUZZ_CHECK(r.error().message.rfind("fuzz.img", 0) == 0);
    return 0;
  }
  const auto& img = r.value();
  TALKFACE_FUZZ_CHECK(img.width > 0 && img.height > 0 && img.width <= kMaxImageSide && img.height <= kMaxImageSide);
  TALKFACE_FUZZ_CHECK(img.pixels.size() == std::size_t(img.width) * std::size_t(img.height) * 4);
  return 0;
}
