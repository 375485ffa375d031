// Input events for the viewer, as a person makes them: mouse presses, motions, releases, wheel
// steps and key presses. They come from the window or from an event file (docs/viewer.md):
//
//   # frame  event    arguments            (pixels from the window's top-left corner)
//   10       press    320 240 [left|right] a button goes down
//   11       move     360 240              the mouse moves there
//   30       release                       the button comes up
//   40       scroll   2                    wheel steps (> 0 zooms in)
//   50       key      a                    a key (docs/viewer.md lists them)
//
// Events of frame N are handled before frame N is drawn, in file order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tsg {

enum class InputType { press, move, release, scroll, key };
enum class MouseButton { left, right };

struct InputEvent {
  std::uint64_t frame = 0;
  InputType type = InputType::move;
  double x = 0, y = 0;  // press, move: pixel; scroll: steps in x
  MouseButton button = MouseButton::left;
  char key = 0;  // key: the character ('a'...'z', '0'...'9', ' ' for "space")
};

// Throws std::runtime_error "file:line: message" for an unknown event, a missing or bad
// argument, or frames that go backwards.
std::vector<InputEvent> parse_events(const std::string& text, const std::string& name);
std::vector<InputEvent> read_events(const std::string& path);

}  // namespace tsg
