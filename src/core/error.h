#pragma once
// Host-side error type: what() is one line naming the file and the problem.
#include <stdexcept>
#include <string>

namespace plc {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline Error fileError(const std::string& path, const std::string& problem) {
  return Error(path + ": " + problem);
}

// A library's message, which may span lines, as one line: line breaks become spaces and
// trailing spaces go.
inline std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace plc
