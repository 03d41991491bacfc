// A small JSON object writer for summary.json (flat keys, numbers, strings, null), written atomically.
#pragma once
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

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
  std::string text() const { return "{\n" + body_ + "\n}\n"; }

  // write, flush, rename: a reader never sees half a file
  bool writeAtomically(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp);
      out << text();
      out.flush();
      if (!out) return false;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0;
  }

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
