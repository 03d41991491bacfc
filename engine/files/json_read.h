// Reading back the flat JSON objects the engine writes (summary.json): key -> number, string or null.
// Arrays and nested objects are skipped. Returns false on malformed text.
#pragma once
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

namespace thicket {

struct JsonValue {
  bool isString = false, isNull = false;
  double number = NAN;
  std::string text;
};

inline bool parseFlatJson(const std::string& s, std::map<std::string, JsonValue>* out) {
  size_t i = 0;
  auto ws = [&] { while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i; };
  auto str = [&](std::string* v) {
    if (i >= s.size() || s[i] != '"') return false;
    for (++i; i < s.size() && s[i] != '"'; ++i) {
      if (s[i] == '\\' && i + 1 < s.size()) {
        ++i;
        *v += s[i] == 'n' ? '\n' : s[i];
      } else {
        *v += s[i];
      }
    }
    return i++ < s.size();
  };
  auto skip = [&] {  // an array or object, by bracket depth (strings inside are skipped whole)
    int depth = 0;
    do {
      if (i >= s.size()) return false;
      if (s[i] == '"') {
        std::string ignored;
        if (!str(&ignored)) return false;
        continue;
      }
      if (s[i] == '[' || s[i] == '{') ++depth;
      if (s[i] == ']' || s[i] == '}') --depth;
      ++i;
    } while (depth > 0);
    return true;
  };
  ws();
  if (i >= s.size() || s[i++] != '{') return false;
  while (true) {
    ws();
    if (i < s.size() && s[i] == '}') return true;
    std::string key;
    if (!str(&key)) return false;
    ws();
    if (i >= s.size() || s[i++] != ':') return false;
    ws();
    JsonValue v;
    if (i < s.size() && s[i] == '"') {
      v.isString = true;
      if (!str(&v.text)) return false;
    } else if (i < s.size() && (s[i] == '[' || s[i] == '{')) {
      if (!skip()) return false;
      v.isNull = true;
    } else if (s.compare(i, 4, "null") == 0) {
      v.isNull = true;
      i += 4;
    } else if (s.compare(i, 4, "true") == 0 || s.compare(i, 5, "false") == 0) {
      v.number = s[i] == 't' ? 1 : 0;
      i += s[i] == 't' ? 4 : 5;
    } else {
      char* end = nullptr;
      v.number = std::strtod(s.c_str() + i, &end);
      if (end == s.c_str() + i) return false;
      i = end - s.c_str();
    }
    (*out)[key] = v;
    ws();
    if (i < s.size() && s[i] == ',') { ++i; continue; }
    ws();
    return i < s.size() && s[i] == '}';
  }
}

}  // namespace thicket
