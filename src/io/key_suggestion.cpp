/// Nearest valid key by edit distance (see key_suggestion.hpp).
#include "key_suggestion.hpp"

#include <algorithm>
#include <vector>

#include "config_schema.hpp"

namespace hrom::io_detail {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // One row of the Wagner-Fischer table at a time.
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest_key(const std::string& input) {
  const Schema& s = schema();
  std::vector<std::string> candidates;
  for (const KeySpec& k : s.keys) candidates.push_back(k.key);
  for (const auto& sec : s.sections)
    if (!sec.first.empty()) candidates.push_back(sec.first);
  const bool bare = input.find('.') == std::string::npos;
  std::string best;
  std::size_t best_score = static_cast<std::size_t>(-1);
  for (const std::string& c : candidates) {
    std::size_t score = edit_distance(input, c);
    const std::size_t dot = c.rfind('.');
    if (bare && dot != std::string::npos) score = std::min(score, edit_distance(input, c.substr(dot + 1)) + 1);
    if (score < best_score) {
      best_score = score;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, input.size() / 3);
  return best_score <= limit ? best : "";
}

}  // namespace hrom::io_detail
