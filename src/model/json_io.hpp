// Shared pieces of the JSON readers and writers (scenario_json.cpp, plan_json.cpp): parsing
// with an error that names the field and the line, typed field access that collects every
// problem instead of stopping at the first, and deterministic number formatting.
// Private to the library (not installed).
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "model/file_io.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::json_io {

// ordered_json keeps the keys in file order, so written files read like the spec's examples
// and verbatim-kept objects ("generator", "provenance") come back unchanged.
using Json = nlohmann::ordered_json;

// Beyond this many problems a reader stops listing and says how many more there were
// (a plan full of nulls would otherwise print thousands of lines).
constexpr std::size_t kMaxListedProblems = 50;

// Deepest nesting of arrays and objects a reader accepts. Our files nest 4 levels (a plan's
// trajectory point inside its array inside the document); a verbatim-kept field such as
// "generator" a few more. nlohmann copies and prints values recursively, so a document
// nested 100,000 levels would overflow the stack: it is refused before it is built.
constexpr std::size_t kMaxJsonDepth = 64;

// Short human text for a number: up to 12 significant digits, no trailing zeros.
inline std::string number_text(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  return buffer;
}

// Rounds to `digits` significant decimal digits. Values that went through a unit conversion
// (dBm, dB, Mbit) are written this way so that read -> write reproduces the same text.
inline double round_significant(double value, int digits = 12) {
  if (value == 0.0) return 0.0;  // also turns -0.0 into 0.0: no "-0.0" in files
  if (!std::isfinite(value)) return value;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, value);
  return std::strtod(buffer, nullptr);
}

// "got ..." text for a JSON value of the wrong kind.
inline std::string describe_value(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return value.get<bool>() ? "true" : "false";
    case Json::value_t::string: {
      std::string text = value.get<std::string>();
      if (text.size() > 40) text = text.substr(0, 40) + "...";
      return "string " + Json(text).dump();
    }
    case Json::value_t::array: return "an array of " + std::to_string(value.size());
    case Json::value_t::object: return "an object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "number " + value.dump();
    default: return "a value of an unsupported type";
  }
}

inline std::string member_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}
inline std::string index_path(const std::string& base, std::size_t index) {
  return base + "[" + std::to_string(index) + "]";
}

// "" when `text` (an id or a name) has no control character, else the problem: a NUL, a
// newline or an escape sequence in an id breaks the text reports and the CSV tables.
inline std::string control_character_problem(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "U+%04X", c);
      return std::string("must not contain control characters (") + code + " at byte " + std::to_string(i) + ")";
    }
  }
  return "";
}

// True if `path` is `prefix` or lies inside it ("devices[2].id" inside "devices[2]").
inline bool path_within(const std::string& path, const std::string& prefix) {
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  if (path.size() == prefix.size()) return true;
  const char next = path[prefix.size()];
  return next == '.' || next == '[';
}

namespace detail {

// Follows the parse event by event to say *where* (as a field path) a parse error happened:
// nlohmann only gives a byte offset. Runs only after a failed parse.
class PathTracker : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return value_done(); }
  bool boolean(bool) override { return value_done(); }
  bool number_integer(number_integer_t) override { return value_done(); }
  bool number_unsigned(number_unsigned_t) override { return value_done(); }
  bool number_float(number_float_t, const string_t&) override { return value_done(); }
  bool string(string_t&) override { return value_done(); }
  bool binary(binary_t&) override { return value_done(); }
  bool start_object(std::size_t) override {
    frames_.push_back({false, "", 0, false});
    return true;
  }
  bool key(string_t& key) override {
    frames_.back().key = key;
    frames_.back().value_read = false;
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    return value_done();
  }
  bool start_array(std::size_t) override {
    frames_.push_back({true, "", 0, false});
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    return value_done();
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& error) override {
    position_ = position;
    last_token_ = last_token;
    what_ = error.what();
    is_overflow_ = error.id == 406;
    error_path_ = current_path();
    after_value_ = !frames_.empty() && !frames_.back().is_array && frames_.back().value_read;
    return false;
  }

  std::size_t position() const { return position_; }
  // Open arrays and objects, and the path of the value being read through the first `levels`.
  std::size_t depth() const { return frames_.size(); }
  std::string path(std::size_t levels) const { return current_path(levels); }
  const std::string& last_token() const { return last_token_; }
  const std::string& what() const { return what_; }
  bool is_overflow() const { return is_overflow_; }
  const std::string& error_path() const { return error_path_; }
  // The error came after error_path()'s value was complete (e.g. a missing comma after it).
  bool after_value() const { return after_value_; }

 private:
  struct Frame {
    bool is_array;
    std::string key;          // object: the key being read
    std::size_t index;        // array: the element being read
    bool value_read = false;  // object: the value of `key` is complete
  };
  bool value_done() {
    if (frames_.empty()) return true;
    if (frames_.back().is_array)
      ++frames_.back().index;
    else
      frames_.back().value_read = true;
    return true;
  }
  std::string current_path(std::size_t levels = SIZE_MAX) const {
    std::string path;
    for (std::size_t i = 0; i < frames_.size() && i < levels; ++i) {
      const Frame& frame = frames_[i];
      if (frame.is_array)
        path = index_path(path, frame.index);
      else if (!frame.key.empty())
        path = member_path(path, frame.key);
    }
    return path;
  }

  std::vector<Frame> frames_;
  std::size_t position_ = 0;
  std::string last_token_;
  std::string what_;
  bool is_overflow_ = false;
  bool after_value_ = false;
  std::string error_path_;
};

// "line L, column C" of the byte just before `position` (the character that failed).
inline std::string line_column(const std::string& text, std::size_t position) {
  const std::size_t end = std::min(position > 0 ? position - 1 : 0, text.size());
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < end; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return "line " + std::to_string(line) + ", column " + std::to_string(end - line_start + 1);
}

// True if the word of letters at the failing character (text[position - 1]) is a spelling
// of NaN or Infinity, which JSON does not have.
inline bool looks_like_non_finite(const std::string& text, std::size_t position) {
  if (position == 0 || position > text.size()) return false;
  auto is_letter = [&text](std::size_t i) { return std::isalpha(static_cast<unsigned char>(text[i])) != 0; };
  std::size_t begin = position - 1, end = position - 1;
  if (!is_letter(begin)) return false;
  while (begin > 0 && is_letter(begin - 1)) --begin;
  while (end < text.size() && is_letter(end)) ++end;
  std::string word = text.substr(begin, end - begin);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return word == "nan" || word == "inf" || word == "infinity";
}

}  // namespace detail

namespace detail {

// Follows the parse like PathTracker (nlohmann's SAX parser keeps its own stack, it does not
// recurse) and stops at the first array or object deeper than kMaxJsonDepth, noting where.
class DepthGuard : public PathTracker {
 public:
  bool start_object(std::size_t size) override { return PathTracker::start_object(size) && shallow_enough(); }
  bool start_array(std::size_t size) override { return PathTracker::start_array(size) && shallow_enough(); }

  bool too_deep() const { return too_deep_; }
  // The field holding the too-deep value, to at most three levels ("" = the document).
  const std::string& field() const { return field_; }

 private:
  bool shallow_enough() {
    if (depth() <= kMaxJsonDepth) return true;
    too_deep_ = true;
    field_ = path(3);
    return false;
  }
  bool too_deep_ = false;
  std::string field_;
};

// Deepest bracket nesting of `text`, counted outside strings: a cheap scan that decides
// whether the (slower) DepthGuard pass is needed.
inline std::size_t bracket_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// Follows the parse like PathTracker and stops at the first key that an object already has,
// noting its path. Runs only after the parse saw a duplicate key.
class DuplicateKeyFinder : public PathTracker {
 public:
  bool start_object(std::size_t size) override {
    keys_.emplace_back();
    return PathTracker::start_object(size);
  }
  bool end_object() override {
    keys_.pop_back();
    return PathTracker::end_object();
  }
  bool key(string_t& key) override {
    PathTracker::key(key);
    if (keys_.back().insert(key).second) return true;
    found_ = path(SIZE_MAX);
    return false;
  }
  // The path of the repeated key ("devices[2].id"); "" when none was found.
  const std::string& found() const { return found_; }

 private:
  std::vector<std::set<std::string>> keys_;
  std::string found_;
};

// Thrown by the parse callback of parse_json_text at a repeated key.
struct DuplicateKey {};

}  // namespace detail

// Throws InputError naming the top-level field when `text` nests arrays and objects deeper
// than kMaxJsonDepth.
inline void check_json_depth(const std::string& text, const std::string& source) {
  if (detail::bracket_depth(text) <= kMaxJsonDepth) return;
  detail::DepthGuard guard;
  Json::sax_parse(text, &guard);
  if (!guard.too_deep()) return;  // the scan was fooled by invalid text: the parser reports it
  throw InputError({{guard.field(), "nested deeper than " + std::to_string(kMaxJsonDepth) +
                                        " levels of arrays and objects" +
                                        (source.empty() ? std::string() : " in " + source) +
                                        " (the most a uavrelay file may nest)"}});
}

// Parses `text` as JSON. On failure throws InputError with the field path where it failed,
// line and column, and `source` (a file name, or empty for in-memory text) in the message.
inline Json parse_json_text(const std::string& text, const std::string& source) {
  check_json_depth(text, source);
  // A key given twice in one object is refused: nlohmann keeps the last, silently, and which
  // of the two the writer meant is a guess. The callback keeps the keys of the open objects.
  std::vector<std::set<std::string>> open_keys;
  const auto refuse_duplicate_keys = [&open_keys](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) {
      open_keys.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      if (!open_keys.empty()) open_keys.pop_back();
    } else if (event == Json::parse_event_t::key && !open_keys.empty()) {
      if (!open_keys.back().insert(parsed.get<std::string>()).second) throw detail::DuplicateKey{};
    }
    return true;
  };
  Json root;
  try {
    root = Json::parse(text, refuse_duplicate_keys, /*allow_exceptions=*/false);
  } catch (const detail::DuplicateKey&) {
    detail::DuplicateKeyFinder finder;
    Json::sax_parse(text, &finder);
    throw InputError({{finder.found(), "the same key appears twice in one object" +
                                           (source.empty() ? std::string() : " in " + source) +
                                           " (which one was meant would be a guess; give it once)"}});
  }
  if (!root.is_discarded()) return root;

  detail::PathTracker tracker;
  Json::sax_parse(text, &tracker);
  const std::string where = (source.empty() ? std::string() : " in " + source) + " at " +
                            detail::line_column(text, tracker.position()) +
                            (tracker.after_value() ? " (after this field's value)" : "");
  std::string reason;
  if (tracker.is_overflow()) {
    reason = "number " + tracker.last_token() + " is out of range (beyond about 1.8e308, the largest double)";
  } else {
    // nlohmann: "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ...";
    // keep only the part after the position, which we state ourselves.
    reason = tracker.what();
    const std::size_t colon = reason.find(": ");
    if (reason.rfind("[json.exception", 0) == 0 && colon != std::string::npos) reason = reason.substr(colon + 2);
    if (detail::looks_like_non_finite(text, tracker.position()))
      reason += " (NaN and Infinity are not valid JSON numbers; every number must be finite)";
    else if (tracker.position() >= text.size())
      reason += " (the text ends too early: truncated file?)";
  }
  throw InputError({{tracker.error_path(), "not valid JSON" + where + ": " + reason}});
}

inline std::string read_text_file(const std::string& path) { return file_io::read_text_file(path); }

inline void write_text_file(const std::string& path, const std::string& text) {
  file_io::write_file_atomic(path, text);
}

// Typed access to the fields of a parsed document. Every accessor records a problem (and
// returns nullopt) instead of throwing, so that a reader reports all it finds at once.
class FieldReader {
 public:
  void add(const std::string& path, const std::string& message) {
    ++count_;
    paths_.insert(path);
    if (problems_.size() < kMaxListedProblems) problems_.push_back({path, message});
  }
  // Adds `problem` unless a problem about the same field is already recorded (a knock-on of
  // a field that could not be read, e.g. validate()'s "start_slot: must be >= 1" for a device
  // that was not an object).
  void add_unless_covered(const InputProblem& problem) {
    if (!covers(problem.path)) add(problem.path, problem.message);
  }
  bool has_problems() const { return count_ > 0; }
  const std::vector<InputProblem>& problems() const { return problems_; }
  // True if some recorded problem (listed or not) is about the same field as `path`: at it,
  // around it (its parent object failed) or inside it (one coordinate of a position failed).
  bool covers(const std::string& path) const {
    // Around it or at it: some prefix of `path` ending at a field boundary was recorded.
    for (std::size_t end = 1; end <= path.size(); ++end) {
      if (end < path.size() && path[end] != '.' && path[end] != '[') continue;
      if (paths_.count(path.substr(0, end))) return true;
    }
    // Inside it: the recorded paths that sort just after `path` start with it.
    for (auto it = paths_.lower_bound(path); it != paths_.end() && it->compare(0, path.size(), path) == 0; ++it)
      if (path_within(*it, path)) return true;
    return false;
  }
  // Every problem listed (with a count of those left out), ready to throw.
  std::vector<InputProblem> listed_problems() const {
    std::vector<InputProblem> all = problems_;
    if (count_ > problems_.size())
      all.push_back({"", "... and " + std::to_string(count_ - problems_.size()) + " more problems"});
    return all;
  }

  // The member `key` of object `object` (at `object_path`), or nullptr if absent (a problem
  // when `required`).
  const Json* member(const Json& object, const std::string& object_path, const char* key, bool required) {
    const auto it = object.find(key);
    if (it != object.end()) return &*it;
    if (required) add(member_path(object_path, key), "missing (required field)");
    return nullptr;
  }

  bool expect_object(const Json& value, const std::string& path) {
    if (value.is_object()) return true;
    add(path, "expected an object, got " + describe_value(value));
    return false;
  }
  bool expect_array(const Json& value, const std::string& path) {
    if (value.is_array()) return true;
    add(path, "expected an array, got " + describe_value(value));
    return false;
  }

  std::optional<double> number(const Json& value, const std::string& path) {
    if (!value.is_number()) {
      add(path, "expected a number, got " + describe_value(value));
      return std::nullopt;
    }
    return value.get<double>();
  }

  // Integers may be written 70 or 70.0, not 70.5.
  std::optional<long long> integer(const Json& value, const std::string& path) {
    if (value.is_number_integer()) {
      const bool in_range = value.is_number_unsigned()
                                ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT32_MAX)
                                : value.get<std::int64_t>() >= INT32_MIN && value.get<std::int64_t>() <= INT32_MAX;
      if (!in_range) {
        add(path, "integer out of range, got " + value.dump());
        return std::nullopt;
      }
      return value.get<long long>();
    }
    if (value.is_number_float()) {
      const double x = value.get<double>();
      if (std::floor(x) == x && std::fabs(x) <= INT32_MAX) return static_cast<long long>(x);
      add(path, "expected an integer, got number " + value.dump());
      return std::nullopt;
    }
    add(path, "expected an integer, got " + describe_value(value));
    return std::nullopt;
  }

  std::optional<std::string> string(const Json& value, const std::string& path) {
    if (value.is_string()) return value.get<std::string>();
    add(path, "expected a string, got " + describe_value(value));
    return std::nullopt;
  }

  std::optional<bool> boolean(const Json& value, const std::string& path) {
    if (value.is_boolean()) return value.get<bool>();
    add(path, "expected true or false, got " + describe_value(value));
    return std::nullopt;
  }

  // A ground position: an array of exactly 2 numbers [x, y].
  std::optional<Vec2> position(const Json& value, const std::string& path) {
    if (!value.is_array() || value.size() != 2) {
      add(path, "expected a position [x, y] (an array of 2 numbers), got " + describe_value(value));
      return std::nullopt;
    }
    const auto x = number(value[0], index_path(path, 0));
    const auto y = number(value[1], index_path(path, 1));
    if (!x || !y) return std::nullopt;
    return Vec2{*x, *y};
  }

  // Convenience: member + number/integer/string in one step.
  std::optional<double> number_member(const Json& object, const std::string& object_path, const char* key,
                                      bool required) {
    const Json* value = member(object, object_path, key, required);
    return value ? number(*value, member_path(object_path, key)) : std::nullopt;
  }
  std::optional<long long> integer_member(const Json& object, const std::string& object_path, const char* key,
                                          bool required) {
    const Json* value = member(object, object_path, key, required);
    return value ? integer(*value, member_path(object_path, key)) : std::nullopt;
  }
  std::optional<std::string> string_member(const Json& object, const std::string& object_path, const char* key,
                                           bool required) {
    const Json* value = member(object, object_path, key, required);
    return value ? string(*value, member_path(object_path, key)) : std::nullopt;
  }
  std::optional<Vec2> position_member(const Json& object, const std::string& object_path, const char* key,
                                      bool required) {
    const Json* value = member(object, object_path, key, required);
    return value ? position(*value, member_path(object_path, key)) : std::nullopt;
  }

  // The "format" tag: required, and exactly `expected`.
  void check_format(const Json& root, const std::string& expected) {
    const Json* value = member(root, "", "format", false);
    if (!value) {
      add("format", "missing (required field); expected \"" + expected + "\"");
      return;
    }
    const auto tag = string(*value, "format");
    if (tag && *tag != expected) add("format", "must be \"" + expected + "\", got " + Json(*tag).dump());
  }

 private:
  std::vector<InputProblem> problems_;
  std::set<std::string> paths_;  // of every problem, listed or not
  std::size_t count_ = 0;
};

// Pretty text with 1-space indentation like nlohmann's dump(1), except that an array whose
// elements are all scalars is written on one line ([1.0, 2.0, 3.0]): plans hold long series
// that would otherwise take one line per number. Numbers are formatted by nlohmann itself.
inline std::string scalar_text(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);  // invalid UTF-8 never throws
}

inline void write_compact_arrays(const Json& value, int depth, std::string& out) {
  const std::string indent(static_cast<std::size_t>(depth) + 1, ' ');
  const std::string closing_indent(static_cast<std::size_t>(depth), ' ');
  if (value.is_object()) {
    if (value.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (const auto& item : value.items()) {
      if (!first) out += ",\n";
      first = false;
      out += indent + scalar_text(Json(item.key())) + ": ";
      write_compact_arrays(item.value(), depth + 1, out);
    }
    out += "\n" + closing_indent + "}";
  } else if (value.is_array()) {
    bool all_scalars = true;
    for (const auto& element : value)
      if (element.is_structured()) all_scalars = false;
    if (all_scalars) {
      out += "[";
      for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + scalar_text(value[i]);
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (i) out += ",\n";
      out += indent;
      write_compact_arrays(value[i], depth + 1, out);
    }
    out += "\n" + closing_indent + "]";
  } else {
    out += scalar_text(value);
  }
}

}  // namespace uavrelay::json_io
