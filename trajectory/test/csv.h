#ifndef VISIM_TRAJECTORY_TEST_CSV_H_
#define VISIM_TRAJECTORY_TEST_CSV_H_

#include <string>
#include <vector>

namespace visim::testing {

// A numeric CSV with one header line: the rows as doubles (strtod, so %.17g values are exact).
struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const;  // -1 if absent
};

// Aborts the test binary with a message if the file cannot be read.
NumericCsv ReadNumericCsv(const std::string& path);

}  // namespace visim::testing

#endif  // VISIM_TRAJECTORY_TEST_CSV_H_
