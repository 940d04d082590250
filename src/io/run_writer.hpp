// The output directory of one run: summary.json, history.csv, groundwash.csv,
// radial_velocity.csv and (with output.wake_snapshot) wake.vtp.
//
// Every file is replaced atomically, so a reader never sees a half-written one, also when a
// run is interrupted while its outputs are written.
#pragma once

#include <filesystem>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/run.hpp"
#include "io/json_writer.hpp"

namespace dustwake::io {

/// Writes all outputs of `result` into `dir` (created if needed). Throws std::runtime_error
/// naming the file that could not be written.
void write_run(const std::filesystem::path& dir, const Case& c, const RunResult& result);

/// The summary.json document (exposed for tests and for tools that embed the summary).
JsonValue run_summary(const Case& c, const RunResult& result);

/// radial_velocity.csv: z_over_R, then one column Vr_over_vh_r<r/R, 2 decimals> per station.
std::string radial_velocity_csv(const RunResult& result);

}  // namespace dustwake::io
