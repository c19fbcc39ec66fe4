// A minimal streaming JSON writer (objects, arrays, strings, numbers, booleans), enough for the
// run summary and the report's plot data. Doubles are written with 17 significant digits only
// when needed to round-trip, so equal values print equally.
#ifndef BIOFORAGE_JSON_WRITER_H_
#define BIOFORAGE_JSON_WRITER_H_

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace bioforage {

class JsonWriter {
 public:
  JsonWriter& BeginObject() {
    Prefix();
    out_ += '{';
    stack_.push_back(true);
    return *this;
  }
  JsonWriter& EndObject() {
    Close('}');
    return *this;
  }
  JsonWriter& BeginArray() {
    Prefix();
    out_ += '[';
    stack_.push_back(true);
    return *this;
  }
  JsonWriter& EndArray() {
    Close(']');
    return *this;
  }
  JsonWriter& Key(const std::string& key) {
    Prefix();
    String(key);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }
  JsonWriter& Value(const std::string& v) {
    Prefix();
    String(v);
    return *this;
  }
  JsonWriter& Value(const char* v) { return Value(std::string(v)); }
  JsonWriter& Value(bool v) {
    Prefix();
    out_ += v ? "true" : "false";
    return *this;
  }
  JsonWriter& Value(int v) { return Value(static_cast<int64_t>(v)); }
  JsonWriter& Value(int64_t v) {
    Prefix();
    out_ += std::to_string(v);
    return *this;
  }
  JsonWriter& Value(uint64_t v) {
    Prefix();
    out_ += std::to_string(v);
    return *this;
  }
  JsonWriter& Value(double v) {
    Prefix();
    if (!std::isfinite(v)) {
      out_ += "null";
      return *this;
    }
    char buf[40];
    for (int precision = 6; precision <= 17; ++precision) {
      std::snprintf(buf, sizeof buf, "%.*g", precision, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    out_ += buf;
    return *this;
  }
  JsonWriter& Null() {
    Prefix();
    out_ += "null";
    return *this;
  }
  template <typename T>
  JsonWriter& Array(const std::vector<T>& values) {
    BeginArray();
    for (const T& v : values) Value(v);
    return EndArray();
  }
  template <typename T>
  JsonWriter& Field(const std::string& key, const T& value) {
    Key(key);
    return Value(value);
  }
  const std::string& str() const { return out_; }

 private:
  void Prefix() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!stack_.empty()) {
      if (!stack_.back()) out_ += ',';
      stack_.back() = false;
      out_ += '\n';
      out_.append(stack_.size() * 2, ' ');
    }
  }
  void Close(char c) {
    const bool empty = stack_.back();
    stack_.pop_back();
    if (!empty) {
      out_ += '\n';
      out_.append(stack_.size() * 2, ' ');
    }
    out_ += c;
  }
  void String(const std::string& s) {
    out_ += '"';
    for (unsigned char ch : s) {
      switch (ch) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\r':
          out_ += "\\r";
          break;
        case '\t':
          out_ += "\\t";
          break;
        default:
          if (ch < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", ch);
            out_ += buf;
          } else {
            out_ += static_cast<char>(ch);
          }
      }
    }
    out_ += '"';
  }
  std::string out_;
  std::vector<bool> stack_;  // per open container: still empty
  bool after_key_ = false;
};

}  // namespace bioforage

#endif  // BIOFORAGE_JSON_WRITER_H_
