// "Did you mean" suggestions for misspelt names in problem files and on the command line.
#pragma once

#include <string>
#include <vector>

namespace apps {

// Edit distance: insertions, deletions, substitutions and swaps of neighbours (case-sensitive).
int EditDistance(const std::string& a, const std::string& b);

// " (did you mean 'x'?)" for the closest candidate within a small edit distance (one edit per
// three characters, at least one; a case-only difference always counts), else "".
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);

// "'a', 'b', 'c'" for messages that list what is allowed.
std::string QuotedList(const std::vector<std::string>& names);

}  // namespace apps
