// The output directory of one run: summary.json, history.csv, groundwash.csv,
// radial_velocity.csv and (with output.wake_snapshot) wake.vtp.
//
// Every file is replaced atomically, so a reader never sees a half-written one, also when a
// run is interrupted while its outputs are written.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "dustwake/case.hpp"
#include "dustwake/run.hpp"

namespace dustwake::io {

/// Writes all outputs of `result` into `dir` (created if needed). Throws std::runtime_error
/// naming the file that could not be written.
void write_run(const std::filesystem::path& dir, const Case& c, const RunResult& result);

/// The summary.json document (exposed for tests and for tools that embed the summary): its
/// objects keep the order in which their keys were written.
nlohmann::ordered_json run_summary(const Case& c, const RunResult& result);

/// summary.json's text: `summary` indented by 2 spaces, with a final newline. A non-finite
/// number is written as null (JSON has none); integers stay integers (a 64-bit unsigned one
/// exact), doubles are written in the shortest form that reads back to the same double, with
/// ".0" on integral ones; bytes of a string that are not UTF-8 become U+FFFD.
std::string summary_text(const nlohmann::ordered_json& summary);

/// radial_velocity.csv: z_over_R, then one column Vr_over_vh_r<r/R, 2 decimals> per station.
std::string radial_velocity_csv(const RunResult& result);

}  // namespace dustwake::io
