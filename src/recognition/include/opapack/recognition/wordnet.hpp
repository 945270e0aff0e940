#pragma once
/// @file
/// WordNet 3.0 noun lookups (Debian wordnet-base, through its C library): senses, glosses and
/// hypernym chains. The C library keeps global state, so every call is serialised here.

#include <string>
#include <unordered_map>
#include <vector>

namespace opapack::recognition {

struct NounSense {
  std::vector<std::string> synonyms;   ///< the synset's words, '_' turned into spaces
  std::string gloss;                   ///< the definition and examples
  std::string parent_gloss;            ///< the nearest hypernym's gloss ("needle": "... (usually steel)")
  /// Hypernyms from the nearest up to the root ("edge tool", "cutter", "cutting implement", ...,
  /// "entity"), following the first hypernym (or instance hypernym) at each level; each entry is
  /// a synset's first word.
  std::vector<std::string> hypernyms;
  /// How often the sense was tagged in WordNet's semantic concordance (cntlist): the evidence
  /// for how common the sense is; 0 for untagged senses.
  int tag_count = 0;
};

class WordNet {
 public:
  /// Opens the database (WNHOME or the Debian default, /usr/share/wordnet).
  /// @throws Error(kInput) naming the folder when the database cannot be opened.
  static const WordNet& instance();

  /// Whether the database is installed (false instead of throwing, for tests that skip).
  static bool available();

  /// The base form of a noun ("knives" -> "knife"), or the word itself when WordNet has no
  /// morphological entry; empty when WordNet does not know the noun at all.
  std::string base_form(const std::string& noun) const;

  /// Whether WordNet knows the word as any part of speech, inflected forms included ("salted",
  /// "knives"); false for names it lacks ("duplo").
  bool knows(const std::string& word) const;

  /// Every sense of a noun in the database's order (its index lists tagged-frequent senses
  /// first); empty when unknown. Inflected forms are looked up by their base form ("grapes").
  /// Multi-word nouns use spaces.
  std::vector<NounSense> senses(const std::string& noun) const;

 private:
  WordNet();
  // Answers already read: WordNet's C library seeks and reads its files on every lookup, and a
  // batch of names repeats the same words. Guarded by the library's mutex.
  mutable std::unordered_map<std::string, std::vector<NounSense>> senses_;
  mutable std::unordered_map<std::string, bool> known_;
};

}  // namespace opapack::recognition
