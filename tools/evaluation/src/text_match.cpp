// Word matching for ground-truth step texts: forgiving about inflection
// ("pick" matches "picks", "picked", "picking"; "carry" matches "carries"),
// strict about words ("go" does not match "gold").
#include <cctype>
#include <string>
#include <vector>

#include "comuros/evaluation/metrics.h"

namespace comuros::evaluation {

namespace {

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::string word;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) != 0) {
      word.push_back(static_cast<char>(std::tolower(u)));
    } else if (!word.empty()) {
      out.push_back(word);
      word.clear();
    }
  }
  if (!word.empty()) out.push_back(word);
  return out;
}

bool word_matches(const std::string& word, const std::string& stem) {
  if (word == stem) return true;
  if (word.size() <= stem.size()) return false;
  if (word.compare(0, stem.size(), stem) == 0) {
    std::string suffix = word.substr(stem.size());
    // A doubled final consonant: drop -> dropped, dropping.
    if (suffix.size() > 1 && suffix.front() == stem.back()) suffix = suffix.substr(1);
    for (const char* allowed : {"s", "es", "ed", "d", "ing", "er", "ers", "ion", "ions", "y", "ies"}) {
      if (suffix == allowed) return true;
    }
    return false;
  }
  // move -> moving, mover
  if (stem.size() > 2 && stem.back() == 'e') {
    const std::string base = stem.substr(0, stem.size() - 1);
    if (word == base + "ing" || word == base + "ion") return true;
  }
  // carry -> carries, carried
  if (stem.size() > 2 && stem.back() == 'y') {
    const std::string base = stem.substr(0, stem.size() - 1);
    return word == base + "ies" || word == base + "ied";
  }
  return false;
}

bool contains(const std::vector<std::string>& text, const std::vector<std::string>& phrase) {
  if (phrase.empty() || phrase.size() > text.size()) return false;
  for (size_t start = 0; start + phrase.size() <= text.size(); ++start) {
    bool all = true;
    for (size_t i = 0; i < phrase.size() && all; ++i) all = word_matches(text[start + i], phrase[i]);
    if (all) return true;
  }
  return false;
}

}  // namespace

bool text_matches(const std::vector<std::vector<std::string>>& match, const std::string& text) {
  const std::vector<std::string> tokens = words(text);
  for (const std::vector<std::string>& group : match) {
    bool any = false;
    for (const std::string& alternative : group) any = any || contains(tokens, words(alternative));
    if (!any) return false;
  }
  return true;
}

}  // namespace comuros::evaluation
