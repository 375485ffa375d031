#include "view/events.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tsg {

namespace {

// A word as an error message shows it: at most 40 characters (a file of junk may hold one
// megabytes long).
std::string shown(const std::string& word) {
  return word.size() > 40 ? word.substr(0, 40) + "..." : word;
}

}  // namespace

std::vector<InputEvent> parse_events(const std::string& text, const std::string& name) {
  std::vector<InputEvent> events;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    auto fail = [&](const std::string& what) {
      throw std::runtime_error(name + ":" + std::to_string(number) + ": " + what);
    };
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type;
    InputEvent e;
    std::string frame;
    if (!(words >> frame)) continue;  // a blank line
    // The frame: digits only (a stream reads "-1" into an unsigned number as 2^64 - 1).
    if (frame.find_first_not_of("0123456789") != std::string::npos || frame.size() > 18)
      fail("expected a frame number (0, 1, 2, ...) first, got '" + shown(frame) + "'");
    e.frame = std::stoull(frame);
    if (!(words >> type)) fail("expected an event after the frame number");
    auto pixel = [&] {
      if (!(words >> e.x >> e.y)) fail("'" + shown(type) + "' needs two pixel coordinates");
    };
    if (type == "press") {
      e.type = InputType::press;
      pixel();
      std::string button;
      if (words >> button) {
        if (button == "right")
          e.button = MouseButton::right;
        else if (button != "left")
          fail("unknown button '" + shown(button) + "' (left or right)");
      }
    } else if (type == "move") {
      e.type = InputType::move;
      pixel();
    } else if (type == "release") {
      e.type = InputType::release;
    } else if (type == "scroll") {
      e.type = InputType::scroll;
      if (!(words >> e.x)) fail("'scroll' needs a number of steps");
    } else if (type == "key") {
      e.type = InputType::key;
      std::string key;
      if (!(words >> key)) fail("'key' needs a key");
      if (key == "space")
        e.key = ' ';
      else if (key.size() == 1 && std::isalnum(static_cast<unsigned char>(key[0])))
        e.key = char(std::tolower(static_cast<unsigned char>(key[0])));
      else
        fail("unknown key '" + shown(key) + "' (a letter, a digit or space)");
    } else {
      fail("unknown event '" + shown(type) + "' (press, move, release, scroll, key)");
    }
    std::string extra;
    if (words >> extra) fail("unexpected '" + shown(extra) + "' after the event");
    if (!events.empty() && e.frame < events.back().frame)
      fail("frame " + std::to_string(e.frame) + " comes after frame " +
           std::to_string(events.back().frame));
    events.push_back(e);
  }
  return events;
}

std::vector<InputEvent> read_events(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the event file " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_events(text.str(), path);
}

}  // namespace tsg
