// The command line's one convention for what a job writes (docs/architecture.md, "The command
// line"): `--json FILE` is the job's result as JSON, and FILE "-" puts it on stdout, which then
// carries only the JSON (all the job's text goes to stderr); `--out DIR` is a folder for the
// job's files, created when missing.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "scene/scene.h"

namespace tsg {

// Adds --json FILE to a job ("Write <what> as JSON to this file ..."). With "-", stdout is
// pointed at stderr once the command line is parsed, before the job runs.
void add_json_option(CLI::App* cmd, std::string& file, const std::string& what);

// Writes the document where --json said: FILE (atomically), the real stdout for "-", nowhere
// when --json was not given.
void write_json(const std::string& file, const nlohmann::json& doc);

// Adds --out DIR to a job ("Folder for <what> (created)"), with its default shown.
CLI::Option* add_out_option(CLI::App* cmd, std::string& dir, const std::string& what);

// What building a scene tells the user (calibrations, k-means): a line each on stderr when it is
// a terminal, nothing otherwise.
SceneProgress terminal_progress();

// The path of the file `name` in the output folder `dir`, which is created when missing.
std::filesystem::path output_file(const std::string& dir, const std::string& name);

// --size "WxH" -> width, height; throws std::runtime_error naming the option otherwise.
void parse_size(const std::string& text, int& width, int& height);

}  // namespace tsg
