// The Dear ImGui panel and overlay of the viewer window. The panel's widgets change the idle
// simulation through ViewSession and session/live_parameters.h, so that a change lands between
// two cycles.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "session/live_parameters.h"
#include "view/view_session.h"

namespace tsg {

class Panel {
 public:
  // Between ViewSession::begin_frame and end_frame, inside an ImGui frame.
  void draw(ViewSession& session);
  // Frame time, cycles per second, counts; the scale bar in real units, the colour legend, the
  // clamps and loads (view/annotations.h).
  void draw_overlay(ViewSession& session, double frame_seconds, int width, int height);
  // Set by the screenshot button; the window takes the picture and clears it.
  bool screenshot_requested = false;
  std::string message;  // the last error or output file, shown in the panel

  // Where the panel was drawn last (window pixels) and how far its content scrolls: nothing is
  // cut off at the side when scroll_max_x is 0 (text wraps at the panel's edge).
  struct Layout {
    float x = 0, y = 0, width = 0, height = 0, scroll_max_x = 0, scroll_max_y = 0;
  };
  const Layout& layout() const { return layout_; }
  static constexpr float panel_width = 380;

 private:
  struct Pending {  // a change that would cross the stability limit, awaiting confirmation
    std::size_t object;
    const ObjectParameter* parameter;
    double value;
    ObjectPrediction prediction;
  };
  void warnings(ViewSession& session);
  void reset(ViewSession& session);
  void environment(ViewSession& session);
  void hands(ViewSession& session);
  void object(ViewSession& session);
  const ObjectPrediction& prediction(const ViewSession& session, std::size_t object);
  void apply(ViewSession& session, std::size_t object, const ObjectParameter& parameter,
             double value);

  struct Cached {
    TensegrityParams params;  // what the prediction is for
    ObjectPrediction prediction;
  };
  std::map<std::size_t, Cached> predictions_;  // per object
  std::optional<Pending> pending_;
  // A change applies to every object of the selected one's name (off by default).
  bool all_copies_ = false;
  Layout layout_;
};

}  // namespace tsg
