#pragma once
// Helpers for options validate(): each throws ConfigError "<field> = <value>: <rule>".

#include <sstream>
#include <string>

#include <Eigen/Core>

#include "core/error.h"

namespace vantage {

inline std::string formatValue(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
inline std::string formatValue(const std::string& v) { return "\"" + v + "\""; }
inline std::string formatValue(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

template <class T>
[[noreturn]] void failOption(const std::string& field, const T& value, const std::string& rule) {
  throw ConfigError(field, field + " = " + formatValue(value) + ": " + rule);
}

inline void requireFinite(const std::string& field, double v) {
  if (!(v == v) || v - v != 0) failOption(field, v, "must be a finite number");
}
inline void requirePositive(const std::string& field, double v) {
  requireFinite(field, v);
  if (!(v > 0)) failOption(field, v, "must be > 0");
}
inline void requireNonNegative(const std::string& field, double v) {
  requireFinite(field, v);
  if (!(v >= 0)) failOption(field, v, "must be >= 0");
}
// An upper bound: `unit` follows it in the message ("must be <= 86400 s (24 h)").
inline void requireAtMost(const std::string& field, double v, double hi, const std::string& unit) {
  requireFinite(field, v);
  if (!(v <= hi))
    failOption(field, v, "must be <= " + formatValue(hi) + (unit.empty() ? "" : " " + unit));
}
inline void requireRange(const std::string& field, double v, double lo, double hi) {
  requireFinite(field, v);
  if (!(v >= lo && v <= hi))
    failOption(field, v, "must be in [" + formatValue(lo) + ", " + formatValue(hi) + "]");
}
inline void requireOpenRange(const std::string& field, double v, double lo, double hi) {
  requireFinite(field, v);
  if (!(v > lo && v < hi))
    failOption(field, v, "must be in (" + formatValue(lo) + ", " + formatValue(hi) + ")");
}
inline void requireFinite(const std::string& field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) failOption(field, v, "must be three finite numbers");
}

}  // namespace vantage
