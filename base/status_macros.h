#ifndef VISIM_BASE_STATUS_MACROS_H_
#define VISIM_BASE_STATUS_MACROS_H_

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// Returns from the enclosing function when `expr` (an absl::Status) is not OK.
#define VISIM_RETURN_IF_ERROR(expr)                \
  do {                                             \
    const ::absl::Status visim_status_ = (expr);   \
    if (!visim_status_.ok()) return visim_status_; \
  } while (false)

#define VISIM_STATUS_CONCAT_INNER_(a, b) a##b
#define VISIM_STATUS_CONCAT_(a, b) VISIM_STATUS_CONCAT_INNER_(a, b)

// `VISIM_ASSIGN_OR_RETURN(auto x, MakeX());` assigns the value of an absl::StatusOr or returns
// its error from the enclosing function.
#define VISIM_ASSIGN_OR_RETURN(lhs, expr) \
  VISIM_ASSIGN_OR_RETURN_IMPL_(VISIM_STATUS_CONCAT_(visim_statusor_, __LINE__), lhs, expr)
#define VISIM_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                 \
  if (!tmp.ok()) return tmp.status();                \
  lhs = std::move(tmp).value()

namespace visim::internal {

// Streams a message and aborts when destroyed: the failure path of VISIM_CHECK. Internal
// invariants only; anything a user can cause is an absl::Status instead.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition) {
    stream_ << file << ":" << line << ": check failed: " << condition << " ";
  }
  [[noreturn]] ~CheckFailure() {
    std::fprintf(stderr, "%s\n", stream_.str().c_str());
    std::fflush(stderr);
    std::abort();
  }
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

}  // namespace visim::internal

// Aborts with a message when an internal invariant does not hold:
//   VISIM_CHECK(n > 0) << "needs at least one knot";
#define VISIM_CHECK(condition) \
  if (condition) {             \
  } else                       \
    ::visim::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()

#endif  // VISIM_BASE_STATUS_MACROS_H_
