// The safety filter and the word lists for answers, greetings and instructions.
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

bool looks_like_instruction(std::string_view chat) {
  // Requests by their form: polite, indirect, addressed ("please", "could you", "I'd love it if").
  static const std::vector<std::vector<std::string>> kRequest = {
      {"please"}, {"pls"}, {"plz"}, {"kindly"}, {"can", "you"}, {"could", "you"}, {"would", "you"},
      {"will", "you"}, {"id", "like"}, {"id", "love"}, {"id", "want"}, {"i", "would", "like"},
      {"i", "want", "you"}, {"i", "need", "you"}, {"i", "wish", "you"}, {"lets"}, {"let", "us"},
      {"you", "should"}, {"you", "must"}, {"try", "to"}, {"go", "and"}, {"i", "want", "to", "see", "you"}};
  // Words an imperative does not start with: pronouns, determiners, question words, auxiliaries,
  // interjections, conjunctions.
  static const std::set<std::string> kNotVerb = {
      "i", "im", "ive", "id", "you", "youre", "he", "hes", "she", "shes", "it", "its", "we", "were", "they",
      "theyre", "me", "my", "mine", "your", "yours", "his", "her", "our", "their", "this", "that", "thats",
      "these", "those", "the", "a", "an", "some", "any", "no", "every", "each", "all", "what", "whats", "who",
      "whos", "where", "wheres", "when", "why", "how", "hows", "which", "whose", "is", "isnt", "are", "arent",
      "was", "wasnt", "were", "am", "do", "does", "doesnt", "did", "didnt", "has", "have", "had", "there",
      "theres", "here", "heres", "yes", "yeah", "yep", "nope", "nah", "thanks", "thank", "lol", "haha", "ok",
      "okay", "wow", "oh", "hmm", "um", "uh", "well", "and", "but", "or", "so", "because", "if", "not",
      "maybe", "sorry", "cool", "nice", "great", "good", "awesome", "hello", "hi", "hey", "bye", "can",
      "could", "would", "will", "should", "shall", "may", "might", "must", "cant", "wont", "dont", "one",
      "two", "three", "very", "really", "just", "also", "too", "again", "now", "today", "yesterday", "tomorrow"};
  std::string_view body = chat;
  // An address before the command ("bot, ...", "hey robot, ..."): at most two words then a comma.
  if (auto comma = body.find(','); comma != std::string_view::npos && normalise_tokens(body.substr(0, comma)).size() <= 2)
    body.remove_prefix(comma + 1);
  auto toks = normalise_tokens(body);
  if (toks.empty()) return false;
  for (const auto& r : kRequest)
    for (std::size_t i = 0; i + r.size() <= toks.size(); ++i)
      if (std::equal(r.begin(), r.end(), toks.begin() + static_cast<std::ptrdiff_t>(i))) return true;
  // A question is no instruction ("is it red?"), unless it was a request above.
  auto last = chat.find_last_not_of(" \t\r\n");
  if (last != std::string_view::npos && chat[last] == '?') return false;
  // "do a dance" is a command, "do you see it" a question (caught above by the '?' or below).
  if (toks[0] == "do" && toks.size() > 1 && (toks[1] == "a" || toks[1] == "the" || toks[1] == "that" || toks[1] == "some"))
    return true;
  return !kNotVerb.count(toks[0]) && (toks[0].empty() || !std::isdigit(static_cast<unsigned char>(toks[0][0])));
}

}  // namespace droidlet::dialogue
