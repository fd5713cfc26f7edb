// SPDX-License-Identifier: MIT
// The one exception type the engine throws for bad input and failed operations. Its message is a
// single line that names where the problem is (file and line, constraint, parameter) and what it
// is, so the CLI can print it as is and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace formwork {

/// Error raised for invalid input or a failed operation.
/// `what()` is one line: "<where>: <problem>", e.g. "bunny.off:12: face 3 references vertex 99,
/// but the file has 40 vertices". `where()` and `problem()` give the two parts separately.
class Error : public std::runtime_error {
 public:
  Error(std::string where, std::string problem);
  const std::string& where() const { return where_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string where_;
  std::string problem_;
};

/// Formats a location "file:line" (line > 0) or "file" (line <= 0).
std::string SourceLocation(const std::string& file, int line);

}  // namespace formwork
