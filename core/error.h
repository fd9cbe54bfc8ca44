#pragma once
// The library's exceptions. The library never prints or exits: it throws one of these with a
// sentence the operator can act on, and cli/ catches it once and maps it to an exit code.

#include <stdexcept>
#include <string>

namespace vantage {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A configuration value breaks a rule (exit code 2). `field` is the dotted option path
// ("cost.turn_weight"), so a loader can point at the line that set it.
class ConfigError : public Error {
 public:
  ConfigError(std::string field, const std::string& message)
      : Error(message), field_(std::move(field)) {}
  explicit ConfigError(const std::string& message) : Error(message) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// A file is missing, unreadable or malformed, or input data breaks a rule (exit code 3).
class InputError : public Error {
 public:
  using Error::Error;
};

// Planning could not produce a result (exit code 4).
class PlanningError : public Error {
 public:
  using Error::Error;
};

}  // namespace vantage
