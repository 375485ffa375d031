// What the scene tests share: the examples' folder, a file's text, and the error a scene text
// gives (empty when it builds).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scene/scene.h"

namespace tsg::test {

inline const std::filesystem::path examples = TSG_EXAMPLES_DIR;

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tsg::test
