#include "glassfuse/nearest_name.hpp"

#include <algorithm>

namespace glassfuse {

size_t edit_distance(const std::string& a, const std::string& b) {
  // Three rows suffice: row i-2 for the swap of two neighbours.
  std::vector<size_t> two_back(b.size() + 1), back(b.size() + 1), row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) back[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({back[j] + 1, row[j - 1] + 1, back[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) row[j] = std::min(row[j], two_back[j - 2] + 1);
    }
    std::swap(two_back, back);
    std::swap(back, row);
  }
  return back[b.size()];
}

std::string nearest_name(const std::string& given, const std::vector<std::string>& candidates) {
  if (given.empty()) return "";
  const size_t allowed = std::max<size_t>(2, given.size() / 3);
  std::string best;
  size_t best_distance = allowed + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(given, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  if (!best.empty()) return best;
  // A cut-off name ("speckle.r" for speckle.r_in) is further than a typo but plainly meant one.
  for (const auto& c : candidates) {
    if (given.size() >= 3 && c.size() > given.size() && c.compare(0, given.size(), given) == 0) return c;
  }
  return "";
}

std::string did_you_mean(const std::string& given, const std::vector<std::string>& candidates) {
  const std::string near = nearest_name(given, candidates);
  return near.empty() ? "" : "; did you mean '" + near + "'?";
}

}  // namespace glassfuse
