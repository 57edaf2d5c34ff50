// A small JSON value with a parser and a printer, enough for summary.json: objects keep their keys in insertion
// order (so the file reads in the order it was written), numbers are doubles, and a non-finite number prints as
// null (JSON has no NaN; an unknown figure is null).
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace neuroloco::analysis {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Member = std::pair<std::string, Json>;

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  Json(double d) : type_(Type::Number), number_(d) {}
  Json(int i) : type_(Type::Number), number_(i) {}
  Json(long i) : type_(Type::Number), number_(static_cast<double>(i)) {}
  Json(unsigned long i) : type_(Type::Number), number_(static_cast<double>(i)) {}
  Json(const char* s) : type_(Type::String), string_(s) {}
  Json(std::string s) : type_(Type::String), string_(std::move(s)) {}

  static Json array() { Json j; j.type_ = Type::Array; return j; }
  static Json object() { Json j; j.type_ = Type::Object; return j; }
  static Json parse(const std::string& text);  // throws JsonError with the offset

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  bool is_object() const { return type_ == Type::Object; }
  bool as_bool() const;
  double as_number() const;  // null reads as NaN
  const std::string& as_string() const;

  // Arrays
  Json& push_back(Json v);
  std::size_t size() const;
  const Json& at(std::size_t i) const;
  // Objects: set() replaces a key in place or appends it; operator[] inserts null if absent.
  Json& set(const std::string& key, Json v);
  Json& operator[](const std::string& key);
  const Json* find(const std::string& key) const;  // nullptr if absent
  const Json& at(const std::string& key) const;    // throws JsonError if absent
  const std::vector<Member>& members() const { return members_; }

  // Pretty-printed with `indent` spaces per level (0: one line). Numbers with 6 significant digits
  // (integers exactly): enough for every figure of a run, and readable.
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int level) const;
  void require(Type t, const char* what) const;

  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<Member> members_;
};

}  // namespace neuroloco::analysis
