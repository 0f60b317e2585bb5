#pragma once
/// \file output_check.hpp
/// Checks, before a slow start (EGL, a face, the speech data), that the files and folders a
/// command will write can be made, so that `render --out /no/such/dir/x.y4m` fails at once with
/// the path and the reason, not after rendering. Nothing is left behind and nothing existing is
/// changed: a new file or folder is probed by making one with a fresh name and removing it, an
/// existing file by opening it for writing without truncating it.
///
/// A check is a snapshot: the later write can still fail (the disk fills, the folder is
/// removed meanwhile), and its own error says so. Load-time only; not thread-safe against other
/// writers of the same folder beyond what O_EXCL gives.

#include <string>

#include "talkface/core/result.hpp"

namespace talkface::platform {

/// Whether `path` can be written as a whole file: an existing file opens for writing (not a
/// folder; a FIFO or device must be writable), or the folder it would be made in exists and a
/// file can be made there. Errors: "PATH: cannot create: folder DIR does not exist",
/// "PATH: cannot write: it is a folder", "PATH: cannot create in DIR: Permission denied", …
core::Status check_output_file(const std::string& path);

/// Whether files can be written into the folder `path`, which may not exist yet (then its
/// nearest existing parent must be a folder in which one can be made, as create_directories
/// will). Errors: "PATH: cannot write into: it is not a folder", "PATH: cannot create: PARENT
/// is not a folder", "PATH: cannot create in PARENT: Read-only file system", …
core::Status check_output_folder(const std::string& path);

}  // namespace talkface::platform
