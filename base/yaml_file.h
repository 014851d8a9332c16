#ifndef VISIM_BASE_YAML_FILE_H_
#define VISIM_BASE_YAML_FILE_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace visim {

// Deepest nesting of mappings and sequences a YAML input may have; deeper input is refused while
// it is read, so nothing walks (or frees) a tree recursively deeper than this.
inline constexpr int kMaxYamlDepth = 64;

// One node of a YAML document: a scalar, a sequence or a mapping, with the line it starts on.
// Lookups never fail: a key that is absent, or asked of a node that is not a mapping, gives a
// node of kind kMissing, so a reader checks the kind of what it got instead of guarding each step.
class YamlNode {
 public:
  enum class Kind { kMissing, kScalar, kSequence, kMapping };

  YamlNode() = default;

  Kind kind() const { return kind_; }
  bool missing() const { return kind_ == Kind::kMissing; }
  bool is_scalar() const { return kind_ == Kind::kScalar; }
  bool is_sequence() const { return kind_ == Kind::kSequence; }
  bool is_mapping() const { return kind_ == Kind::kMapping; }
  // 1-based; 0 for a missing node. A block mapping starts at its first key.
  int line() const { return line_; }
  // The line of the key this node is the value of (`cam0:` for the block below it); 0 for the
  // root, a sequence's item and a missing node.
  int key_line() const { return key_line_; }

  // A scalar's text, as YAML reads it (an inline comment is not part of it); empty otherwise.
  const std::string& text() const { return text_; }
  // Whether the scalar is a string whatever its text: written in quotes, or tagged as anything
  // but a number (`!!str 9.81`). Such a scalar is never a number or null.
  bool string_only() const { return string_only_; }
  // Missing, or a plain scalar YAML reads as null: empty (`key:`), `~` or `null`.
  bool null() const;
  // A plain scalar that is a finite number (decimal, optional sign, fraction and exponent).
  bool number(double* value) const;
  // A plain scalar that is a whole number within the range of an int.
  bool integer(int* value) const;

  // A mapping's value for `key`, or a missing node.
  const YamlNode& operator[](absl::string_view key) const;
  // A sequence's items, or a mapping's values in file order; empty for other kinds.
  const std::vector<YamlNode>& items() const { return items_; }
  // A mapping's keys, in file order (items()[i] is the value of keys()[i]).
  const std::vector<std::string>& keys() const { return keys_; }

 private:
  friend class YamlTreeBuilder;

  Kind kind_ = Kind::kMissing;
  int line_ = 0;
  int key_line_ = 0;
  bool string_only_ = false;
  std::string text_;
  std::vector<std::string> keys_;
  std::vector<YamlNode> items_;
};

// Parses one YAML document with libyaml (the parser PyYAML's CLoader uses). Every problem is an
// InvalidArgument naming `source` and the line: a syntax error (with libyaml's own description),
// a key given twice in one mapping (both lines are named), a key that is not a scalar, an alias
// (`*name`; refused rather than expanded), nesting deeper than kMaxYamlDepth, a second document.
// Text with no document (empty, or comments only) gives a missing root.
absl::StatusOr<YamlNode> ParseYaml(absl::string_view text, const std::string& source);

}  // namespace visim

#endif  // VISIM_BASE_YAML_FILE_H_
