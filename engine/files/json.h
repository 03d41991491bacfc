// A small JSON object writer (summary.json, fit.json, thicket rigidity): numbers, strings, null, arrays of
// numbers and nested objects, written atomically.
#pragma once
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/files/atomic_file.h"

namespace thicket {

class JsonObject {
 public:
  JsonObject& number(const std::string& key, double v) {
    std::ostringstream o;
    o.precision(12);
    if (std::isfinite(v)) o << v; else o << "null";
    return raw(key, o.str());
  }
  JsonObject& integer(const std::string& key, long v) { return raw(key, std::to_string(v)); }
  JsonObject& null(const std::string& key) { return raw(key, "null"); }
  JsonObject& string(const std::string& key, const std::string& v) { return raw(key, quote(v)); }
  template <typename T>
  JsonObject& numbers(const std::string& key, const std::vector<T>& v) {
    std::string o = "[";
    for (size_t k = 0; k < v.size(); ++k) {
      std::ostringstream x;
      x.precision(12);
      if (std::isfinite(static_cast<double>(v[k]))) x << v[k]; else x << "null";
      o += (k ? ", " : "") + x.str();
    }
    return raw(key, o + "]");
  }
  JsonObject& object(const std::string& key, const JsonObject& inner) {
    std::string t = inner.text();
    t.pop_back();  // the final newline
    std::string indented;
    for (char c : t) indented += c == '\n' ? std::string("\n  ") : std::string(1, c);
    return raw(key, indented);
  }
  std::string text() const { return "{\n" + body_ + "\n}\n"; }

  // engine/files/atomic_file.h: a reader never sees half a file. Throws std::runtime_error naming path.
  void writeAtomically(const std::string& path) const { writeFileAtomically(path, text()); }

 private:
  JsonObject& raw(const std::string& key, const std::string& v) {
    body_ += (body_.empty() ? "  " : ",\n  ") + quote(key) + ": " + v;
    return *this;
  }
  static std::string quote(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') { o += '\\'; o += c; }
      else if (c == '\n') o += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); o += b; }
      else o += c;
    }
    return o + "\"";
  }
  std::string body_;
};

}  // namespace thicket
