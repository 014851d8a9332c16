#ifndef VISIM_TESTS_TOOL_RUNNER_H_
#define VISIM_TESTS_TOOL_RUNNER_H_

#include <set>
#include <string>

namespace visim::testing {

struct ToolResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `command` through the shell from the test's runfiles folder (where data dependencies such
// as `tools/simulate` live) and captures its output and exit code.
ToolResult RunTool(const std::string& command);

// A fresh, empty folder under the test's temporary directory.
std::string MakeTempDir(const std::string& name);

// Writes `content` to `path`.
void WriteTextFile(const std::string& path, const std::string& content);

// The whole file as a string ("" when missing).
std::string ReadTextFile(const std::string& path);

// The names of the entries of folder `dir` (not recursive), e.g. to show that a failed run left
// nothing beside its output folder.
std::set<std::string> Listing(const std::string& dir);

}  // namespace visim::testing

#endif  // VISIM_TESTS_TOOL_RUNNER_H_
