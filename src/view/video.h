// A video from numbered pictures: Debian's ffmpeg run as a subprocess (H.264 through libx264
// when the build has it, else MPEG-4 part 2; yuv420p, dimensions padded to even), written under
// a temporary name and renamed. Without ffmpeg there is no video and a message says what to
// install; the pictures stay.
#pragma once

#include <cstdint>
#include <string>

namespace tsg {

struct VideoResult {
  std::string file;     // the video; empty: none made
  std::string message;  // why none was made (empty when one was)
};

// `program` on the PATH, or in /usr/bin; empty when neither has it. A name with a '/' is taken
// as a path and returned when it is executable.
std::string find_program(const std::string& program);

// Pictures `pattern` (printf style, "%04d" for the number 1 ... count) at `fps` frames per
// second into `video`. `ffmpeg` names the program (empty: "ffmpeg"). Never throws for a missing
// or failing ffmpeg: the message says what happened.
VideoResult make_video(const std::string& pattern, std::uint64_t count, const std::string& video,
                       double fps, const std::string& ffmpeg = "");

}  // namespace tsg
