// tsg report gallery: one picture of every example (examples/*.toml) halfway through its own
// run, rendered as `tsg render` draws it (overlay, fitted camera), and docs/gallery.md showing
// them with each scene's first comment line and what the picture shows.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/jobs.h"
#include "app/output.h"
#include "io/atomic_file.h"
#include "scene/scene.h"
#include "view/render.h"

namespace tsg {
namespace {

// The scene file's first comment, without its '#': what the example is.
std::string first_comment(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string text;
  for (std::string line; std::getline(in, line) && line.rfind("#", 0) == 0;) {
    const std::size_t start = line.find_first_not_of("# ");
    if (start == std::string::npos) break;
    if (line.find("./tsg ") != std::string::npos) continue;  // a command line, not a sentence
    text.append(text.empty() ? "" : " ").append(line.substr(start));
  }
  return text;
}

// A hands_KIND example is shown with its recording, examples/recordings/hand_KIND.hands, two
// seconds in (the hand on the filament).
std::string recording_of(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  if (stem.rfind("hands_", 0) != 0) return "";
  const auto r = file.parent_path() / "recordings" / ("hand_" + stem.substr(6) + ".hands");
  return std::filesystem::exists(r) ? r.string() : "";
}

void write_gallery(const std::filesystem::path& examples, const std::filesystem::path& dir,
                   int width, int height) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(examples))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  const std::filesystem::path pictures = dir / "gallery";
  std::filesystem::create_directories(pictures);
  std::ostringstream md;
  md << "# Gallery\n\nEvery example of `examples/`, pictured by `./tsg report gallery` (do not "
        "edit by hand) as `tsg render` draws it: halfway through the scene's own `[run]` (the "
        "hands examples two seconds into their recordings; molecules coloured by B-factor), with "
        "the fitted camera, the scale "
        "bar, the time and the colour legend. Run one with `./tsg view examples/NAME.toml`.\n";
  for (const auto& file : files) {
    const std::string name = file.stem().string();
    std::fprintf(stderr, "gallery: %s\n", name.c_str());
    const Scene scene = load_scene(file);
    RenderOptions o;
    o.out = (pictures / (name + ".png")).string();
    o.width = width, o.height = height;
    o.settings.hands = recording_of(file);
    if (o.settings.hands.empty()) {  // halfway: a fold folded, a bend bent, a pull pulling
      o.frames = 1;
      o.settings.cycles_per_frame = std::max<std::uint64_t>(scene.cycles / 2, 1);
    } else {
      o.settings.cycles_per_frame = scene.hands.cycles_per_frame;
      o.frames = std::uint64_t(2 * scene.hands.frame_rate_hz);
    }
    // Molecules by their B-factors (what a crystallographer's picture shows), the rest by object.
    for (const SceneObject& obj : scene.objects)
      if (obj.type == "molecule") o.colour = ColourBy::b_factor;
    const RenderResult r = render_scene(scene, o);
    md << "\n## " << name << "\n\n"
       << first_comment(file) << "\n\n![" << name << "](gallery/" << name << ".png)\n\n`examples/"
       << name << ".toml`: " << scene.system.nodes.size() << " nodes, "
       << scene.system.springs.size() << " springs; pictured after " << r.cycles << " cycles"
       << (o.settings.hands.empty() ? "" : " with its recorded hands") << ".\n";
  }
  write_file_atomically((dir / "gallery.md").string(), md.str());
}

}  // namespace

void add_gallery_command(CLI::App& report) {
  auto dir = std::make_shared<std::string>("out/report");
  CLI::App* gallery = report.add_subcommand(
      "gallery", "Render a picture of every example and write gallery.md showing them");
  add_out_option(gallery, *dir, "gallery.md and its pictures in gallery/ (the shipped ones: docs)");
  auto size = std::make_shared<std::string>("960x540");
  auto examples = std::make_shared<std::string>(TSG_EXAMPLES_DIR);
  gallery->add_option("--size", *size, "Picture size WIDTHxHEIGHT")->capture_default_str();
  gallery->add_option("--examples", *examples, "The folder of scenes pictured")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  gallery->callback([dir, size, examples] {
    int width = 0, height = 0;
    parse_size(*size, width, height);
    write_gallery(*examples, *dir, width, height);
    std::printf("wrote %s/gallery.md and its pictures in %s/gallery/\n", dir->c_str(),
                dir->c_str());
  });
}

}  // namespace tsg
