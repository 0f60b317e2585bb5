// parse_labelme on any text: never throws, and problems come back as errors naming the file.
#include <string>
#include <vector>

#include "face/labelme.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::face;
  std::vector<FaceError> errors;
  auto doc = parse_labelme(talkface::fuzz::as_text(data, size), "AA.json", "AA", errors);
  for (const FaceError& e : errors) TALKFACE_FUZZ_CHECK(e.file == "AA.json");
  if (!doc) TALKFACE_FUZZ_CHECK(!errors.empty());
  return 0;
}
