#pragma once
// "Did you mean": the known word nearest to a misspelt one, for every list a user
// types from (commands, options, metric and let names, status names).

#include <string>
#include <vector>

namespace proofline {

/// The Levenshtein distance between `a` and `b` (insertions, deletions, substitutions).
int edit_distance(const std::string& a, const std::string& b);

/// The word of `known` nearest to `word` by edit_distance, ignoring case; empty when
/// none is within a third of the word's length (at least 2 edits) and fewer edits than
/// the word has characters. The first of equally near words wins.
std::string nearest_word(const std::string& word, const std::vector<std::string>& known);

/// "; did you mean 'X'?" for nearest_word(word, known), or "" when there is none.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& known);

}  // namespace proofline
