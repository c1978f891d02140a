// "did you mean ...?" for a misspelt name: the closest of the names that exist, by edit
// distance (insertions, deletions, substitutions and swaps of neighbours, each 1).
#pragma once

#include <string>
#include <vector>

namespace hpsim {

// Optimal-string-alignment distance between `a` and `b`, case-insensitive.
int edit_distance(const std::string& a, const std::string& b);

// " (did you mean 'x'?)" for the candidate closest to `word`, if it is within a third of
// the word's length (at least 1, at most 3 edits) and no other candidate is as close;
// "" otherwise.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace hpsim
