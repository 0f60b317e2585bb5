/// \file driver_pin.hpp
/// Keeps Mesa's DRI driver mapped until the process ends, in sanitizer builds only.
#pragma once

namespace talkface::platform::gl {

/// Called after eglInitialize. In a TALKFACE_SANITIZE build, marks every loaded `*_dri.so`
/// RTLD_NODELETE so that eglTerminate cannot unmap it: Mesa 22.3 leaves a few blocks behind
/// when the driver unloads (8 x 56 bytes, no project frame), and once the driver is gone their
/// stacks point at unmapped code that no LeakSanitizer suppression can name. Kept mapped, those
/// blocks stay reachable from the driver's globals and LeakSanitizer checks everything else.
/// In other builds it does nothing: the product unloads the driver normally.
void pin_gl_driver_for_leak_checks();

}  // namespace talkface::platform::gl
