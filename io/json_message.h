#pragma once
// Internal to io/: a JSON value as error messages show it. dump() recurses, so a value nested a
// few ten thousand levels deep (a few hundred kB of brackets) would overflow the stack: values
// that hold arrays or objects are named by their kind instead.

#include <string>

#include <nlohmann/json.hpp>

namespace vantage::io::detail {

inline std::string jsonForMessage(const nlohmann::json& v) {
  if (v.is_structured())
    for (const auto& e : v)
      if (e.is_structured()) return v.is_array() ? "an array of arrays or objects" : "an object";
  return v.dump();
}

}  // namespace vantage::io::detail
