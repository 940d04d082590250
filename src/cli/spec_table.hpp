// The table of the paper's direct-entrainment statements (SPEC 8.2) beside a run's numbers.
//
// Each row is one statement of SPEC 8.2 about mobilisation, heights or speeds, the paper's
// value, ours, and whether ours agrees ("pass"), disagrees ("miss") or cannot be judged from
// this run ("n/a": a diameter or an output time the statement needs is not in the run, or the
// run ended before the time the statement is about: "run shorter than 3 s").
#pragma once

#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/run.hpp"

namespace dustwake::cli {

struct SpecStatement {
  std::string statement;  ///< what the paper says
  std::string paper;      ///< the paper's number or ordering
  std::string ours;       ///< this run's
  std::string verdict;    ///< "pass", "miss" or "n/a"
};

/// The statements, judged on `dust` (a run of the Bo105 case with some of the diameters 1, 10,
/// 50, 100, 500, 1000 um and output times 2 s and 3 s).
std::vector<SpecStatement> direct_entrainment_statements(const Case& c, const DustResult& dust);

/// The statements as a Markdown table, with a heading naming the case.
std::string spec_table_markdown(const Case& c, const std::vector<SpecStatement>& rows);

}  // namespace dustwake::cli
