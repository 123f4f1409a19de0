#pragma once
/// The walk's file formats: the CSV row layout (one header line, SI units and
/// radians) and the one-line JSON summary. The column list here is the contract the
/// README documents and the plotting scripts read.
#include <string>
#include <vector>

#include "hrom/io/output.hpp"
#include "hrom/sim/walk.hpp"

namespace hrom {

/// Column names in order: t, base pose and velocities, 19 columns per leg (FR, HR,
/// FL, HL), the four EDF forces and the EDF wrench in body axes.
const std::vector<std::string>& walk_csv_columns();

/// The values of one sample in the order of walk_csv_columns(); `out` is resized.
void walk_csv_values(const WalkSample& s, std::vector<double>& out);

/// Summary of a walk as one JSON object (keys documented in the README).
JsonLine walk_summary(const WalkResult& r, const std::string& controller);

}  // namespace hrom
