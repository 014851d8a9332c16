#include "noise/units.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace visim {

double ResolveAlternatives(const std::string& path, const char* plain_key,
                           const std::optional<double>& plain_value,
                           std::initializer_list<AlternativeUnit> alternatives,
                           ConfigErrors* errors) {
  std::vector<std::string> given;
  if (plain_value.value_or(0.0) != 0.0) given.push_back(plain_key);
  double value = plain_value.value_or(0.0);
  for (const AlternativeUnit& alt : alternatives) {
    if (!alt.value->has_value()) continue;
    given.push_back(alt.key);
    value = **alt.value * alt.to_si;
  }
  if (given.size() > 1 && errors != nullptr) {
    errors->Add(path, absl::StrCat("the same parameter is given under several keys (",
                                   absl::StrJoin(given, ", "), "); give exactly one"));
  }
  return value;
}

}  // namespace visim
