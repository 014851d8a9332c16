#ifndef VISIM_IO_TEST_TO_CHARS_REFERENCE_H_
#define VISIM_IO_TEST_TO_CHARS_REFERENCE_H_

#include <string>

namespace visim {

// Empty when WriteShortestDouble(value) writes exactly what libstdc++'s
// std::to_chars(first, last, value) writes; else both texts and the value's bits. Also fails when
// WriteShortestDouble touches a byte before `out` or past its scratch bytes, or writes more than
// kShortestDoubleMaxChars.
std::string MismatchWithToChars(double value);

}  // namespace visim

#endif  // VISIM_IO_TEST_TO_CHARS_REFERENCE_H_
