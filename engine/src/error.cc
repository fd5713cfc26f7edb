// SPDX-License-Identifier: MIT
// formwork::Error: one-line messages "<where>: <problem>".
#include "formwork/error.h"

namespace formwork {

namespace {
std::string JoinMessage(const std::string& where, const std::string& problem) {
  std::string message = where.empty() ? problem : where + ": " + problem;
  // The contract is one line: fold any newline a caller or a library let through.
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return message;
}
}  // namespace

Error::Error(std::string where, std::string problem)
    : std::runtime_error(JoinMessage(where, problem)),
      where_(std::move(where)),
      problem_(std::move(problem)) {}

std::string SourceLocation(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

}  // namespace formwork
