// The safety filter and the word lists for answers and greetings.
#include "droidlet/dialogue/safety.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "droidlet/dialogue/word_lists.hpp"

namespace droidlet::dialogue {

std::vector<std::string> normalise_tokens(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c >= 0x80) {
      cur.push_back(static_cast<char>(std::tolower(c)));
    } else if (c == '\'' || c == '*') {
      // "don't" → "dont"; a masked "f*ck" stays one token
      if (c == '*') cur.push_back('*');
    } else if (!cur.empty()) {
      out.push_back(std::move(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

SafetyFilter::SafetyFilter(const std::vector<std::string>& phrases) {
  for (const auto& p : phrases) {
    auto t = normalise_tokens(p);
    if (!t.empty()) phrases_.push_back(std::move(t));
  }
}

const std::vector<std::string>& SafetyFilter::default_phrases() {
  // Common English profanities, insults and slurs (droidlet's internal list is not public).
  static const std::vector<std::string> kPhrases = {
      "fuck", "fucking", "fucker", "fucked", "motherfucker", "f*ck", "shit", "shitty", "bullshit",
      "bitch", "bitches", "bastard", "asshole", "arsehole", "ass hole", "dickhead", "dick", "cock",
      "cunt", "pussy", "twat", "wanker", "prick", "slut", "whore", "piss off", "pissed off",
      "son of a bitch", "go to hell", "shut up", "damn you", "goddamn", "screw you", "suck my",
      "kill yourself", "kys", "retard", "retarded", "moron", "idiot", "stupid bot", "dumb bot",
      "nigger", "nigga", "faggot", "fag", "dyke", "tranny", "spic", "chink", "kike", "wetback",
      "douchebag", "jackass", "dumbass", "fatass", "blowjob", "dildo", "porn", "rape", "nazi"};
  return kPhrases;
}

std::string SafetyFilter::find(std::string_view text) const {
  auto toks = normalise_tokens(text);
  for (const auto& p : phrases_) {
    if (p.size() > toks.size()) continue;
    for (std::size_t i = 0; i + p.size() <= toks.size(); ++i) {
      if (std::equal(p.begin(), p.end(), toks.begin() + static_cast<std::ptrdiff_t>(i))) {
        std::string s;
        for (const auto& w : p) s += (s.empty() ? "" : " ") + w;
        return s;
      }
    }
  }
  return "";
}

YesNo classify_yes_no(std::string_view answer) {
  static const std::set<std::string> kYes = {"yes", "yeah", "yep", "yup", "ya", "yea", "sure", "ok",
                                             "okay", "correct", "right", "true", "affirmative",
                                             "absolutely", "definitely", "certainly", "indeed", "y"};
  static const std::set<std::string> kNo = {"no", "nope", "nah", "not", "dont", "don", "false",
                                            "wrong", "negative", "never", "n", "cancel", "stop"};
  auto toks = normalise_tokens(answer);
  if (toks.empty()) return YesNo::kUnknown;
  // The first decisive word wins: "yes please", "no thanks", "not that one".
  for (const auto& t : toks) {
    if (kNo.count(t)) return YesNo::kNo;
    if (kYes.count(t)) return YesNo::kYes;
    if (t == "go" || t == "do" || t == "please") continue;
    break;
  }
  std::string joined;
  for (const auto& t : toks) joined += (joined.empty() ? "" : " ") + t;
  if (joined == "i agree" || joined == "go ahead" || joined == "do it" || joined == "of course")
    return YesNo::kYes;
  return YesNo::kUnknown;
}

Greeting classify_greeting(std::string_view chat) {
  static const std::set<std::string> kHello = {"hi", "hello", "hey", "hi there", "hello there",
                                               "hey there", "hiya", "howdy", "greetings",
                                               "good morning", "good afternoon", "good evening",
                                               "hi bot", "hello bot", "hey bot", "yo"};
  static const std::set<std::string> kBye = {"bye", "goodbye", "bye bye", "see you", "see you later",
                                             "see ya", "good night", "farewell", "later"};
  std::string joined;
  for (const auto& t : normalise_tokens(chat)) joined += (joined.empty() ? "" : " ") + t;
  if (kHello.count(joined)) return Greeting::kHello;
  if (kBye.count(joined)) return Greeting::kGoodbye;
  return Greeting::kNone;
}

}  // namespace droidlet::dialogue
