#include "opapack/recognition/wordnet.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

extern "C" {
#include <wn.h>
}

#include "opapack/core/error.hpp"

namespace opapack::recognition {
namespace {

std::mutex& library_mutex() {
  static std::mutex m;
  return m;
}

std::string database_folder() {
  if (const char* home = std::getenv("WNHOME"); home != nullptr && *home != '\0') return std::string(home) + "/dict";
  return "/usr/share/wordnet";
}

std::string to_words(const char* s) {
  std::string out(s);
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

// WordNet wraps glosses in parentheses.
std::string unwrapped_gloss(const char* defn) {
  std::string gloss(defn);
  if (!gloss.empty() && gloss.front() == '(') gloss.erase(0, 1);
  if (!gloss.empty() && gloss.back() == ')') gloss.pop_back();
  return gloss;
}

std::string to_key(const std::string& s) {
  std::string out = s;
  std::replace(out.begin(), out.end(), ' ', '_');
  return out;
}

}  // namespace

bool WordNet::available() {
  const std::string folder = database_folder();
  return std::filesystem::exists(folder + "/data.noun") || std::filesystem::exists(folder + "/dict/data.noun");
}

WordNet::WordNet() {
  std::lock_guard<std::mutex> lock(library_mutex());
  if (wninit() != 0) throw_input(database_folder(), "cannot open the WordNet database (install wordnet-base)");
}

const WordNet& WordNet::instance() {
  static const WordNet wordnet;
  return wordnet;
}

std::string WordNet::base_form(const std::string& noun) const {
  std::lock_guard<std::mutex> lock(library_mutex());
  std::string key = to_key(noun);
  if (char* base = morphstr(key.data(), NOUN); base != nullptr) return to_words(base);
  return in_wn(key.data(), NOUN) != 0 ? noun : std::string();
}

bool WordNet::knows(const std::string& word) const {
  std::lock_guard<std::mutex> lock(library_mutex());
  if (const auto it = known_.find(word); it != known_.end()) return it->second;
  std::string key = to_key(word);
  bool known = false;
  for (int pos = NOUN; pos <= ADV && !known; ++pos) known = in_wn(key.data(), pos) != 0 || morphstr(key.data(), pos) != nullptr;
  known_.emplace(word, known);
  return known;
}

std::vector<NounSense> WordNet::senses(const std::string& noun) const {
  std::lock_guard<std::mutex> lock(library_mutex());
  if (const auto it = senses_.find(noun); it != senses_.end()) return it->second;
  std::vector<NounSense> out;
  std::string key = to_key(noun);
  SynsetPtr result = findtheinfo_ds(key.data(), NOUN, HYPERPTR, ALLSENSES);
  if (result == nullptr) {
    // An inflected form ("grapes", "knives"): look up its base form.
    if (char* base = morphstr(key.data(), NOUN); base != nullptr) {
      key = base;
      result = findtheinfo_ds(key.data(), NOUN, HYPERPTR, ALLSENSES);
    }
  }
  IndexPtr index = index_lookup(key.data(), NOUN);
  int sense_number = 0;
  for (SynsetPtr sense = result; sense != nullptr; sense = sense->nextss) {
    NounSense s;
    ++sense_number;
    if (index != nullptr) s.tag_count = GetTagcnt(index, sense_number);
    for (int w = 0; w < sense->wcount; ++w) s.synonyms.push_back(to_words(sense->words[w]));
    if (sense->defn != nullptr) s.gloss = unwrapped_gloss(sense->defn);
    // Climb the first hypernym of each synset to the root (at most 32 levels).
    SynsetPtr current = read_synset(NOUN, sense->hereiam, nullptr);
    for (int depth = 0; current != nullptr && depth < 32; ++depth) {
      long up = -1;
      for (int p = 0; p < current->ptrcount; ++p) {
        if (current->ptrtyp[p] == HYPERPTR || current->ptrtyp[p] == INSTANCE) {
          up = current->ptroff[p];
          break;
        }
      }
      free_synset(current);
      current = nullptr;
      if (up < 0) break;
      current = read_synset(NOUN, up, nullptr);
      if (current != nullptr && current->wcount > 0) s.hypernyms.push_back(to_words(current->words[0]));
      if (current != nullptr && depth == 0 && current->defn != nullptr) s.parent_gloss = unwrapped_gloss(current->defn);
    }
    if (current != nullptr) free_synset(current);
    out.push_back(std::move(s));
  }
  if (index != nullptr) free_index(index);
  if (result != nullptr) free_syns(result);
  senses_.emplace(noun, out);
  return out;
}

}  // namespace opapack::recognition
