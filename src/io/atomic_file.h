// Results are written to a temporary file beside the target and renamed over it, so a crash
// never leaves a half-written result.
#pragma once

#include <string>
#include <string_view>

namespace tsg {

// Throws std::runtime_error naming the file and the reason.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace tsg
