// Atomic file writes: the data goes to a temporary file in the same directory, is fsync'ed
// and then renamed over the target, so a crash or a full disk never leaves a half-written
// calibration or fiducial file behind. The old file stays intact until the rename. And the
// check every reader of a user's file makes first.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace shaderlamps {

// Writes `contents` to `path` atomically. Throws InputError naming `path` on failure.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// For libraries that write to a path themselves (libpng, OpenEXR): calls `write(temp_path)`
// and then fsyncs and renames temp_path to `path`. If `write` throws, the temporary file is
// removed and the exception propagates; `path` is untouched.
void WriteFileAtomicallyWith(const std::string& path,
                             const std::function<void(const std::string& temp_path)>& write);

// What is wrong with `path` as a file to read, or "" where it names a regular file (after
// symbolic links): "cannot open: no such file", "is a directory, expected <expected>", or,
// for a pipe, device or socket, "is not a regular file ..., expected <expected>" (reading a
// pipe would wait for a writer that may never come). `expected` says what the caller reads:
// "a PNG file".
std::string RegularFileProblem(const std::string& path, std::string_view expected);

// Throws InputError naming `path` with RegularFileProblem's text where it is not "".
void CheckRegularFile(const std::string& path, std::string_view expected);

// Reads a whole regular file (CheckRegularFile). Throws InputError naming `path` if it cannot
// be read.
std::string ReadFileToString(const std::string& path);

}  // namespace shaderlamps
