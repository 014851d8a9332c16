#ifndef VISIM_PLUGINS_PARAMS_H_
#define VISIM_PLUGINS_PARAMS_H_

// Strict, declarative reading of JSON into plain parameter structs.
//
// A params struct holds its defaults and lists its fields once, in a `Fields` template that both
// the reader and the writer walk:
//
//   struct PinholeParams {
//     double fx = 458.654;
//     std::vector<double> distortion;
//     template <typename V>
//     void Fields(V& v) {
//       v("fx", fx, Field().Positive().Doc("focal length [px]"));
//       v("distortion", distortion, Field().Size(4));
//     }
//     // Optional: checks that span several fields.
//     void Validate(const std::string& path, ConfigErrors* errors) const;
//   };
//
// `ReadParams` rejects unknown keys, wrong types, out-of-range values and missing required
// values, naming the JSON path of each, and collects all of them before returning.
// `WriteParams` gives the resolved config (every field, defaults filled in).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/echo.h"
#include "base/input_file.h"
#include "nlohmann/json.hpp"
#include "plugins/config_errors.h"

namespace visim {

// Constraints and documentation of one field. Bounds apply to numbers and to each element of a
// numeric array or matrix.
struct Field {
  bool required = false;
  std::optional<double> min;
  std::optional<double> max;
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::optional<size_t> min_size;
  std::optional<size_t> max_size;
  std::vector<std::string> one_of;
  // The only numbers allowed (empty: any within the bounds), e.g. 8 or 16 bits.
  std::vector<double> values;
  // A file the plugin reads (not one it writes): see ResolveInputPath.
  bool input_path = false;
  // The plugin reads `file.gz` in place of a missing `file` (InputPathOrGzip).
  bool gzip_fallback = false;
  // The files the plugin also reads because the input names them (InputPathNaming).
  std::vector<std::string> (*companions)(const std::string& file) = nullptr;
  std::string doc;

  Field& Required() {
    required = true;
    return *this;
  }
  Field& Min(double v) {
    min = v;
    min_exclusive = false;
    return *this;
  }
  Field& Above(double v) {
    min = v;
    min_exclusive = true;
    return *this;
  }
  Field& Max(double v) {
    max = v;
    max_exclusive = false;
    return *this;
  }
  Field& Below(double v) {
    max = v;
    max_exclusive = true;
    return *this;
  }
  Field& Range(double lo, double hi) { return Min(lo).Max(hi); }
  Field& Positive() { return Above(0.0); }
  Field& NonNegative() { return Min(0.0); }
  Field& Size(size_t n) {
    min_size = n;
    max_size = n;
    return *this;
  }
  Field& SizeRange(size_t lo, size_t hi) {
    min_size = lo;
    max_size = hi;
    return *this;
  }
  Field& MinSize(size_t n) {
    min_size = n;
    return *this;
  }
  Field& OneOf(std::vector<std::string> names) {
    one_of = std::move(names);
    return *this;
  }
  // A number that must be one of `allowed`: checked with the other field checks, so it is
  // reported in the same pass as a bad neighbour, not after it is fixed.
  Field& Values(std::vector<double> allowed) {
    values = std::move(allowed);
    return *this;
  }
  // Declares a string field as an input file, so every plugin's input paths follow one rule
  // (ResolveInputPath) and the resolved config names them so that a rerun from anywhere finds
  // them. Output names are plain strings and stay as given.
  Field& InputPath() {
    input_path = true;
    return *this;
  }
  // An input file that may also be given gzipped, as `file.gz` beside a missing `file` (a ground
  // truth written with "compression": "gzip", read back as poses).
  Field& InputPathOrGzip() {
    gzip_fallback = true;
    return InputPath();
  }
  // An input file that names more files the plugin reads (an OBJ's .mtl and textures), listed by
  // `companions` when an output folder is checked against the inputs (InputFileRef).
  Field& InputPathNaming(std::vector<std::string> (*list)(const std::string& file)) {
    companions = list;
    return InputPath();
  }
  Field& Doc(std::string text) {
    doc = std::move(text);
    return *this;
  }
};

// Checks the numeric bounds of `field`; reports a violation at `path`.
void CheckNumberBounds(double value, const Field& field, const std::string& path,
                       ConfigErrors* errors);
// Checks a container size against the field's size bounds.
void CheckSizeBounds(size_t size, const Field& field, const std::string& path,
                     ConfigErrors* errors);
// An input path as the resolved config holds it: a relative `path` is taken relative to
// `folder` (the folder of the scene file) and made absolute and normal; an absolute path, an
// empty one, or any path when `folder` is empty stays as given.
std::string ResolveInputPath(const std::string& path, const std::string& folder);
// A short name of a JSON value's type for messages ("string", "array", ...).
std::string JsonTypeName(const nlohmann::json& value);

template <typename T, typename Enable = void>
struct ParamCodec;  // Specialised below for each supported field type.

template <typename T, typename = void>
struct HasFields : std::false_type {};
template <typename T>
struct HasFields<
    T, std::void_t<decltype(std::declval<T&>().Fields(std::declval<struct FieldCounter&>()))>>
    : std::true_type {};

template <typename T, typename = void>
struct HasValidate : std::false_type {};
template <typename T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().Validate(
                          std::declval<const std::string&>(), std::declval<ConfigErrors*>()))>>
    : std::true_type {};

// Only used to detect `Fields`.
struct FieldCounter {
  template <typename T>
  void operator()(const char*, T&, const Field& = Field()) {}
};

// Walks a params struct's fields, reading them from a JSON object.
class ParamReader {
 public:
  ParamReader(const nlohmann::json& object, std::string path, ConfigErrors* errors,
              std::set<std::string> ignored_keys = {})
      : object_(object), path_(std::move(path)), errors_(errors), seen_(std::move(ignored_keys)) {}

  template <typename T>
  void operator()(const char* key, T& value, const Field& field = Field()) {
    seen_.insert(key);
    const std::string path = JoinPath(path_, key);
    auto it = object_.find(key);
    if (it == object_.end()) {
      if (field.required) errors_->Add(path, "required value is missing");
      return;
    }
    ParamCodec<T>::Read(*it, path, field, &value, errors_);
  }

  // Reports every key of the object that no field claimed.
  void RejectUnknownKeys() const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (seen_.count(it.key())) continue;
      std::vector<std::string> known(seen_.begin(), seen_.end());
      errors_->Add(JoinPath(path_, it.key()),
                   absl::StrCat("unknown key (known keys: ", absl::StrJoin(known, ", "), ")"));
    }
  }

 private:
  const nlohmann::json& object_;
  std::string path_;
  ConfigErrors* errors_;
  std::set<std::string> seen_;
};

// Walks a params struct's fields, writing them into a JSON object.
class ParamWriter {
 public:
  explicit ParamWriter(nlohmann::json* object) : object_(object) {}
  template <typename T>
  void operator()(const char* key, const T& value, const Field& = Field()) {
    nlohmann::json j = ParamCodec<T>::Write(value);
    if (!j.is_null()) (*object_)[key] = std::move(j);
  }

 private:
  nlohmann::json* object_;
};

// Walks a params struct's fields, collecting the key and text of each documented one.
class FieldDocCollector {
 public:
  explicit FieldDocCollector(std::vector<std::pair<std::string, std::string>>* docs)
      : docs_(docs) {}
  template <typename T>
  void operator()(const char* key, T&, const Field& field = Field()) {
    if (!field.doc.empty()) docs_->emplace_back(key, field.doc);
  }

 private:
  std::vector<std::pair<std::string, std::string>>* docs_;
};

// (key, documentation) of every field of `P` that has a Doc(), in declaration order: what
// `--list_plugins` shows under a plugin.
template <typename P>
std::vector<std::pair<std::string, std::string>> FieldDocs() {
  std::vector<std::pair<std::string, std::string>> docs;
  FieldDocCollector collector(&docs);
  P params;
  params.Fields(collector);
  return docs;
}

// Reads `object` into `params` (which holds the defaults), adding every problem to `errors`.
// Keys in `ignored_keys` (e.g. "type") are allowed and skipped.
template <typename P>
void ReadParamsInto(const nlohmann::json& object, const std::string& path, P* params,
                    ConfigErrors* errors, std::set<std::string> ignored_keys = {}) {
  if (!object.is_object()) {
    errors->Add(path, absl::StrCat("expected an object, got ", JsonTypeName(object)));
    return;
  }
  const size_t errors_before = errors->size();
  ParamReader reader(object, path, errors, std::move(ignored_keys));
  params->Fields(reader);
  reader.RejectUnknownKeys();
  if constexpr (HasValidate<P>::value) {
    // Cross-field checks only make sense once every field read cleanly.
    if (errors->size() == errors_before) params->Validate(path, errors);
  }
}

// Checks that every input file a params struct declares (Field().InputPath(), in nested params
// too) is a readable file, adding CheckInputFile's message at the field's JSON path, so a missing
// pose file is reported as `trajectory.file` and not by its name alone. The registry runs it when
// it creates a plugin, not when a config is read: scenes are read and resolved without their
// files (an import's check, a stored batch's scene).
class InputFileChecker {
 public:
  InputFileChecker(std::string path, ConfigErrors* errors)
      : path_(std::move(path)), errors_(errors) {}

  template <typename T>
  void operator()(const char* key, T& value, const Field& field = Field()) {
    if constexpr (std::is_same_v<T, std::string>) {
      if (!field.input_path) return;
      if (value.empty()) {
        // An optional file may be left out; a required one given as "" names no file.
        if (field.required) errors_->Add(JoinPath(path_, key), "is empty: name a file");
        return;
      }
      const absl::Status readable = CheckInputFile(value);
      if (readable.ok() || (field.gzip_fallback && CheckInputFile(value + ".gz").ok())) return;
      errors_->Add(JoinPath(path_, key),
                   field.gzip_fallback ? absl::StrCat(readable.message(), " (nor ", value, ".gz)")
                                       : std::string(readable.message()));
    } else if constexpr (HasFields<T>::value) {
      InputFileChecker nested(JoinPath(path_, key), errors_);
      value.Fields(nested);
    }
  }

 private:
  std::string path_;
  ConfigErrors* errors_;
};

template <typename P>
void CheckInputFiles(P* params, const std::string& path, ConfigErrors* errors) {
  InputFileChecker checker(path, errors);
  params->Fields(checker);
}

// Reads a whole params struct; all problems are reported together in one InvalidArgument.
template <typename P>
absl::StatusOr<P> ReadParams(const nlohmann::json& object, const std::string& path = "",
                             absl::string_view context = "config") {
  P params;
  ConfigErrors errors;
  ReadParamsInto(object, path, &params, &errors);
  if (!errors.empty()) return errors.ToStatus(context);
  return params;
}

// The resolved config of `params`: every field with its current value.
template <typename P>
nlohmann::json WriteParams(const P& params) {
  nlohmann::json object = nlohmann::json::object();
  ParamWriter writer(&object);
  P copy = params;  // Fields() is non-const so one declaration serves reading and writing.
  copy.Fields(writer);
  return object;
}

// ---- codecs for the supported field types ----

template <>
struct ParamCodec<bool> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field&, bool* out,
                   ConfigErrors* errors) {
    if (!j.is_boolean()) {
      errors->Add(path, absl::StrCat("expected a boolean, got ", JsonTypeName(j)));
      return;
    }
    *out = j.get<bool>();
  }
  static nlohmann::json Write(bool v) { return v; }
};

template <typename T>
struct ParamCodec<T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>>> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field, T* out,
                   ConfigErrors* errors) {
    // Integral values written as 400.0 are accepted; 400.5 is not.
    if (!j.is_number() || (j.is_number_float() && std::trunc(j.get<double>()) != j.get<double>())) {
      errors->Add(path, absl::StrCat("expected an integer, got ",
                                     j.is_number() ? j.dump() : JsonTypeName(j)));
      return;
    }
    const double as_double = j.get<double>();
    if (!FitsIn(j, as_double)) {
      // A whole number past 64 bits arrives as a double: written out in digits (2^64 as
      // 18446744073709551616, not 1.8446744073709552e+19), as far as digits stay readable.
      const std::string text = j.is_number_float() && std::abs(as_double) < 1e30
                                   ? absl::StrFormat("%.0f", as_double)
                                   : j.dump();
      errors->Add(path, absl::StrCat("integer ", text, " does not fit (", RangeText(), ")"));
      return;
    }
    const size_t before = errors->size();
    CheckNumberBounds(as_double, field, path, errors);
    if (errors->size() == before)
      *out = j.is_number_float() ? static_cast<T>(as_double) : j.get<T>();
  }
  static nlohmann::json Write(T v) { return v; }

 private:
  // Compared exactly: as doubles, 2^64 - 1 rounds up to 2^64, so 2^64 itself passed a check
  // against the double of the maximum and then wrapped to 0 in the cast.
  static bool FitsIn(const nlohmann::json& j, double as_double) {
    using Limits = std::numeric_limits<T>;
    if (j.is_number_unsigned()) return j.get<uint64_t>() <= static_cast<uint64_t>(Limits::max());
    if (j.is_number_integer()) {
      const int64_t v = j.get<int64_t>();
      if (v < 0) return std::is_signed_v<T> && v >= static_cast<int64_t>(Limits::lowest());
      return static_cast<uint64_t>(v) <= static_cast<uint64_t>(Limits::max());
    }
    // A float: within [lowest, 2^digits), both exact doubles.
    return as_double >= static_cast<double>(Limits::lowest()) &&
           as_double < std::ldexp(1.0, Limits::digits);
  }
  static std::string RangeText() {
    return absl::StrCat(std::numeric_limits<T>::lowest(), " to ", std::numeric_limits<T>::max());
  }
};

template <>
struct ParamCodec<double> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field,
                   double* out, ConfigErrors* errors) {
    if (!j.is_number()) {
      errors->Add(path, absl::StrCat("expected a number, got ", JsonTypeName(j)));
      return;
    }
    const double v = j.get<double>();
    const size_t before = errors->size();
    CheckNumberBounds(v, field, path, errors);
    if (errors->size() == before) *out = v;
  }
  static nlohmann::json Write(double v) { return v; }
};

template <>
struct ParamCodec<std::string> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field,
                   std::string* out, ConfigErrors* errors) {
    if (!j.is_string()) {
      errors->Add(path, absl::StrCat("expected a string, got ", JsonTypeName(j)));
      return;
    }
    std::string v = j.get<std::string>();
    if (field.input_path) {
      v = ResolveInputPath(v, errors->input_folder());
      if (!v.empty()) {
        errors->AddInput({path, v, field.companions});
        if (field.gzip_fallback) errors->AddInput({path, v + ".gz"});
      }
    }
    if (!field.one_of.empty() &&
        std::find(field.one_of.begin(), field.one_of.end(), v) == field.one_of.end()) {
      errors->Add(path, absl::StrCat("\"", EchoValue(v),
                                     "\" is not one of: ", absl::StrJoin(field.one_of, ", ")));
      return;
    }
    *out = std::move(v);
  }
  static nlohmann::json Write(const std::string& v) { return v; }
};

// Raw JSON: taken as it is (the owner validates it, e.g. a nested plugin list).
template <>
struct ParamCodec<nlohmann::json> {
  static void Read(const nlohmann::json& j, const std::string&, const Field&, nlohmann::json* out,
                   ConfigErrors*) {
    *out = j;
  }
  static nlohmann::json Write(const nlohmann::json& v) { return v; }
};

template <typename T>
struct ParamCodec<std::optional<T>> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field,
                   std::optional<T>* out, ConfigErrors* errors) {
    if (j.is_null()) {
      out->reset();
      return;
    }
    T value = out->has_value() ? **out : T();
    const size_t before = errors->size();
    ParamCodec<T>::Read(j, path, field, &value, errors);
    if (errors->size() == before) *out = std::move(value);
  }
  static nlohmann::json Write(const std::optional<T>& v) {
    return v.has_value() ? ParamCodec<T>::Write(*v) : nlohmann::json();
  }
};

template <typename T>
struct ParamCodec<std::vector<T>> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field,
                   std::vector<T>* out, ConfigErrors* errors) {
    if (!j.is_array()) {
      errors->Add(path, absl::StrCat("expected an array, got ", JsonTypeName(j)));
      return;
    }
    const size_t before = errors->size();
    CheckSizeBounds(j.size(), field, path, errors);
    std::vector<T> values(j.size());
    for (size_t i = 0; i < j.size(); ++i) {
      ParamCodec<T>::Read(j[i], IndexPath(path, i), ElementField(field), &values[i], errors);
    }
    if (errors->size() == before) *out = std::move(values);
  }
  static nlohmann::json Write(const std::vector<T>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const T& e : v) a.push_back(ParamCodec<T>::Write(e));
    return a;
  }
  // Bounds and choices apply to the elements; size bounds to the array itself.
  static Field ElementField(const Field& field) {
    Field element = field;
    element.required = false;
    element.min_size.reset();
    element.max_size.reset();
    return element;
  }
};

template <typename T, size_t N>
struct ParamCodec<std::array<T, N>> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field,
                   std::array<T, N>* out, ConfigErrors* errors) {
    Field sized = field;
    sized.Size(N);
    std::vector<T> values(out->begin(), out->end());
    const size_t before = errors->size();
    ParamCodec<std::vector<T>>::Read(j, path, sized, &values, errors);
    if (errors->size() == before) std::copy(values.begin(), values.end(), out->begin());
  }
  static nlohmann::json Write(const std::array<T, N>& v) {
    return ParamCodec<std::vector<T>>::Write(std::vector<T>(v.begin(), v.end()));
  }
};

// Fixed-size Eigen vectors are flat arrays; matrices are arrays of rows.
template <int R, int C, int O, int MR, int MC>
struct ParamCodec<Eigen::Matrix<double, R, C, O, MR, MC>, std::enable_if_t<(R > 0 && C > 0)>> {
  using M = Eigen::Matrix<double, R, C, O, MR, MC>;
  static void Read(const nlohmann::json& j, const std::string& path, const Field& field, M* out,
                   ConfigErrors* errors) {
    M m;
    const size_t before = errors->size();
    if (C == 1) {
      std::array<double, R> values{};
      ParamCodec<std::array<double, R>>::Read(j, path, field, &values, errors);
      for (int r = 0; r < R; ++r) m(r, 0) = values[r];
    } else {
      if (!j.is_array() || j.size() != static_cast<size_t>(R)) {
        errors->Add(path, absl::StrCat(
                              "expected a ", R, "x", C, " matrix as an array of ", R, " rows, got ",
                              j.is_array() ? absl::StrCat(j.size(), " rows") : JsonTypeName(j)));
        return;
      }
      for (int r = 0; r < R; ++r) {
        std::array<double, C> row{};
        ParamCodec<std::array<double, C>>::Read(j[r], IndexPath(path, r), field, &row, errors);
        for (int c = 0; c < C; ++c) m(r, c) = row[c];
      }
    }
    if (errors->size() == before) *out = m;
  }
  static nlohmann::json Write(const M& m) {
    nlohmann::json a = nlohmann::json::array();
    for (int r = 0; r < R; ++r) {
      if (C == 1) {
        a.push_back(m(r, 0));
      } else {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < C; ++c) row.push_back(m(r, c));
        a.push_back(std::move(row));
      }
    }
    return a;
  }
};

// Nested params structs.
template <typename T>
struct ParamCodec<T, std::enable_if_t<HasFields<T>::value>> {
  static void Read(const nlohmann::json& j, const std::string& path, const Field&, T* out,
                   ConfigErrors* errors) {
    ReadParamsInto(j, path, out, errors);
  }
  static nlohmann::json Write(const T& v) { return WriteParams(v); }
};

}  // namespace visim

#endif  // VISIM_PLUGINS_PARAMS_H_
