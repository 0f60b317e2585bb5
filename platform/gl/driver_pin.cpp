/// \file driver_pin.cpp
/// See driver_pin.hpp: why sanitizer builds keep the DRI driver loaded.

#include "gl/driver_pin.hpp"

#if defined(TALKFACE_SANITIZE_BUILD)
#include <dlfcn.h>
#include <link.h>

#include <string>
#include <string_view>
#include <vector>
#endif

namespace talkface::platform::gl {

void pin_gl_driver_for_leak_checks() {
#if defined(TALKFACE_SANITIZE_BUILD)
  std::vector<std::string> drivers;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) -> int {
        const std::string_view name = info->dlpi_name != nullptr ? info->dlpi_name : "";
        if (name.ends_with("_dri.so"))
          static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
      },
      &drivers);
  // Outside the iteration: dlopen takes the loader's locks. The handle is kept on purpose.
  for (const std::string& d : drivers)
    (void)dlopen(d.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

}  // namespace talkface::platform::gl
