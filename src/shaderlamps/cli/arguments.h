// Checks of command-line values shared by the subcommands; each throws InputError naming the
// flag, as main() prints it ("error: --out: ...", exit code 1).
#pragma once

#include <string>

namespace shaderlamps {

// A file or directory a flag names: not empty (an empty --out would write into the working
// directory under a message that names none).
void CheckPathGiven(const std::string& flag, const std::string& path);

// A height, distance or coordinate in metres: finite and within scene/project.h's
// kMaxWorldDistance of the origin, as project files have their positions.
void CheckWorldCoordinate(const std::string& flag, double metres);

}  // namespace shaderlamps
