#include "base/yaml_file.h"

#include <yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "base/echo.h"

namespace visim {
namespace {

// The text of a plain number without the '+' YAML allows in front, which std::from_chars does
// not take; false when nothing is left or a second sign follows.
bool UnsignedOrMinus(absl::string_view text, absl::string_view* out) {
  if (!text.empty() && text[0] == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text[0] == '-') return false;
  }
  if (text.empty() || text[0] == '+') return false;
  *out = text;
  return true;
}

}  // namespace

bool YamlNode::null() const {
  if (missing()) return true;
  return is_scalar() && !string_only_ && (text_.empty() || text_ == "~" || text_ == "null");
}

bool YamlNode::number(double* value) const {
  absl::string_view text;
  if (!is_scalar() || string_only_ || !UnsignedOrMinus(text_, &text)) return false;
  // Only decimal text: std::from_chars also reads "inf" and "nan", which are not numbers here.
  if (!std::all_of(text.begin(), text.end(), [](char c) {
        return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
      })) {
    return false;
  }
  double parsed = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(parsed)) {
    return false;
  }
  *value = parsed;
  return true;
}

bool YamlNode::integer(int* value) const {
  absl::string_view text;
  if (!is_scalar() || string_only_ || !UnsignedOrMinus(text_, &text)) return false;
  // "010" is 8 to YAML 1.1 readers (PyYAML, OpenCV) and 10 to others: neither is assumed.
  const size_t digits = text[0] == '-' ? 1 : 0;
  if (text.size() > digits + 1 && text[digits] == '0') return false;
  int parsed = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (error != std::errc() || end != text.data() + text.size()) return false;
  *value = parsed;
  return true;
}

const YamlNode& YamlNode::operator[](absl::string_view key) const {
  static const YamlNode kMissingNode;
  if (!is_mapping()) return kMissingNode;
  for (size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return items_[i];
  }
  return kMissingNode;
}

// Builds the tree from libyaml's events with an explicit stack of the nodes still open (no
// recursion, so the nesting limit is the only bound the input needs).
class YamlTreeBuilder {
 public:
  explicit YamlTreeBuilder(const std::string& source) : source_(source) {}

  absl::StatusOr<YamlNode> Build(absl::string_view text) {
    Parser parser(text);
    if (!parser.ok) return absl::ResourceExhaustedError(source_ + ": cannot start the YAML parser");
    int documents = 0;
    for (;;) {
      Event event;
      if (!yaml_parser_parse(&parser.parser, &event.event)) return SyntaxError(parser.parser, text);
      const int line = static_cast<int>(event.event.start_mark.line) + 1;
      switch (event.event.type) {
        case YAML_DOCUMENT_START_EVENT:
          if (++documents > 1) {
            return Error(line, "a second YAML document begins here; expected one document");
          }
          break;
        case YAML_SCALAR_EVENT: {
          YamlNode node;
          node.kind_ = YamlNode::Kind::kScalar;
          node.line_ = line;
          node.text_.assign(reinterpret_cast<const char*>(event.event.data.scalar.value),
                            event.event.data.scalar.length);
          // A quoted scalar is a string, and so is one tagged as anything but a number
          // (`!!str 9.81`, OpenCV's `!!opencv-matrix` on a scalar).
          const char* tag = reinterpret_cast<const char*>(event.event.data.scalar.tag);
          node.string_only_ = event.event.data.scalar.style != YAML_PLAIN_SCALAR_STYLE ||
                              (tag != nullptr && std::strcmp(tag, YAML_INT_TAG) != 0 &&
                               std::strcmp(tag, YAML_FLOAT_TAG) != 0);
          if (absl::Status s = Add(std::move(node)); !s.ok()) return s;
          break;
        }
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT: {
          if (!open_.empty() && open_.back().expecting_key()) {
            return Error(line, "a mapping's key must be a single value, not a list or a mapping");
          }
          if (open_.size() >= static_cast<size_t>(kMaxYamlDepth)) {
            return Error(line, absl::StrCat("nested deeper than ", kMaxYamlDepth, " levels"));
          }
          Open open;
          open.node.kind_ = event.event.type == YAML_MAPPING_START_EVENT
                                ? YamlNode::Kind::kMapping
                                : YamlNode::Kind::kSequence;
          open.node.line_ = line;
          open_.push_back(std::move(open));
          break;
        }
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT: {
          YamlNode node = std::move(open_.back().node);
          open_.pop_back();
          if (absl::Status s = Add(std::move(node)); !s.ok()) return s;
          break;
        }
        case YAML_ALIAS_EVENT:
          return Error(line, "aliases (*name) are not supported; write the value out");
        case YAML_STREAM_END_EVENT:
          return std::move(root_);
        default:  // stream start, document end
          break;
      }
    }
  }

 private:
  // libyaml's parser and event, freed however the loop ends.
  struct Parser {
    explicit Parser(absl::string_view text) {
      ok = yaml_parser_initialize(&parser) != 0;
      if (ok) {
        yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                                     text.size());
      }
    }
    ~Parser() {
      if (ok) yaml_parser_delete(&parser);
    }
    yaml_parser_t parser;
    bool ok = false;
  };
  struct Event {
    ~Event() { yaml_event_delete(&event); }
    yaml_event_t event{};
  };
  // A mapping or sequence whose end has not been read yet.
  struct Open {
    YamlNode node;
    // A mapping's key waiting for its value, and where each key was first given.
    bool has_key = false;
    std::string key;
    int key_line = 0;
    std::map<std::string, int> key_lines;
    bool expecting_key() const { return node.is_mapping() && !has_key; }
  };

  absl::Status Add(YamlNode node) {
    if (open_.empty()) {
      root_ = std::move(node);
      return absl::OkStatus();
    }
    Open& parent = open_.back();
    if (parent.node.is_sequence()) {
      parent.node.items_.push_back(std::move(node));
    } else if (parent.expecting_key()) {
      const auto [it, inserted] = parent.key_lines.emplace(node.text_, node.line_);
      if (!inserted) {
        return Error(node.line_, absl::StrCat(EchoValue(node.text_),
                                              " is given twice (first at line ", it->second, ")"));
      }
      parent.key = std::move(node.text_);
      parent.key_line = node.line_;
      parent.has_key = true;
    } else {
      node.key_line_ = parent.key_line;
      parent.node.keys_.push_back(std::move(parent.key));
      parent.node.items_.push_back(std::move(node));
      parent.has_key = false;
    }
    return absl::OkStatus();
  }

  absl::Status Error(int line, absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", line, ": ", what));
  }

  // libyaml's description of a syntax or encoding error, at the place it names.
  absl::Status SyntaxError(const yaml_parser_t& parser, absl::string_view text) const {
    if (parser.error == YAML_MEMORY_ERROR) {
      return absl::ResourceExhaustedError(source_ + ": out of memory reading YAML");
    }
    const std::string problem =
        EchoValue(parser.problem != nullptr ? parser.problem : "unknown error", kMaxEchoedMessage);
    if (parser.error == YAML_READER_ERROR) {
      // An encoding error gives a byte offset, not a line: count the breaks before it ("\n",
      // "\r\n" or a lone "\r", as libyaml counts them in ASCII text).
      const size_t offset = std::min(parser.problem_offset, text.size());
      int line = 1;
      for (size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) {
          ++line;
        }
      }
      return Error(line, absl::StrCat("not valid YAML: ", problem));
    }
    std::string context;
    if (parser.context != nullptr) {
      context = absl::StrCat(" (", parser.context, " at line ", parser.context_mark.line + 1, ")");
    }
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", parser.problem_mark.line + 1, ":",
                                                   parser.problem_mark.column + 1,
                                                   ": not valid YAML: ", problem, context));
  }

  const std::string& source_;
  std::vector<Open> open_;
  YamlNode root_;
};

absl::StatusOr<YamlNode> ParseYaml(absl::string_view text, const std::string& source) {
  return YamlTreeBuilder(source).Build(text);
}

}  // namespace visim
