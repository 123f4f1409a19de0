#pragma once
/// "Did you mean": the valid key nearest to a mistyped one (internal).
#include <string>

namespace hrom::io_detail {

/// Edit distance (insertions, deletions, substitutions) between a and b.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The schema key or section nearest to `input`, or "" when none is close enough
/// (distance at most max(2, size/3)). A bare name ("stiffness") is also compared with
/// the last part of each key, so it finds "ground.stiffness".
std::string nearest_key(const std::string& input);

}  // namespace hrom::io_detail
