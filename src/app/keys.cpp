// tsg keys: every key a scene file may hold, with its unit, valid values, default and meaning,
// from the parameter tables (the same tables docs/scenes.md shows).
#include <cstdio>

#include "app/jobs.h"
#include "scene/key_docs.h"

namespace tsg {

void add_keys_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "keys", "Every scene-file key: unit, valid values, default, meaning (Markdown tables)");
  cmd->callback([] { std::fputs(scene_key_tables().c_str(), stdout); });
}

}  // namespace tsg
