#pragma once
/// \file data_paths.hpp
/// Where talkface finds its data (lexicon, letter-to-sound model, default face): --data-dir,
/// else $TALKFACE_DATA_DIR, else the build tree's assets/ next to the binary, else the
/// installed data folder (/usr/share/talkface).

#include <string>

namespace talkface::app {

/// The data folder to use. `override_dir` is --data-dir (empty when not given).
std::string data_dir(const std::string& override_dir);

}  // namespace talkface::app
