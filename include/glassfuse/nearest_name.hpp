#pragma once
// "Did you mean ...?" for a mistyped name (a parameter, a subcommand, an option): the known name
// nearest in edit distance, if it is near enough to be a typo rather than another word.
#include <string>
#include <vector>

namespace glassfuse {

// Optimal string alignment distance (insert, delete, substitute, swap two neighbours: 1 each).
size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `given`, or empty when none is within a third of its length (at least 2
// edits for short names) and none starts with it. Ties go to the first candidate.
std::string nearest_name(const std::string& given, const std::vector<std::string>& candidates);

// "; did you mean 'speckle.r_in'?", or empty when nearest_name finds nothing.
std::string did_you_mean(const std::string& given, const std::vector<std::string>& candidates);

}  // namespace glassfuse
