# talkface::platform_* — files, display, input. Everything that touches the OS lives here.
