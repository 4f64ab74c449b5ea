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

}  // namespace plc
