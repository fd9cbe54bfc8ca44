#pragma once
// The JSON-lines protocol of `vantage session` (docs/session.md), apart from what the requests
// do: reading a bounded line, parsing a request into its fields, and writing a reply that is
// always one line of valid UTF-8 JSON. Nothing here throws but parseSessionRequest and
// parseState (InputError naming the field and the rule).

#include <cstddef>
#include <istream>
#include <string>

#include <nlohmann/json.hpp>

#include "mission/explorer.h"

namespace vantage::cli {

// The longest request line a session reads (1 MiB): longer lines get an error reply.
constexpr std::size_t kMaxSessionLineBytes = std::size_t{1} << 20;

// Reads the next line of `in` (without its '\n') into `line`; false at the end of input. A line
// longer than `max_bytes` is read to its end but only its first `max_bytes` are kept, and
// `too_long` is set.
bool readSessionLine(std::istream& in, std::string& line, bool& too_long,
                     std::size_t max_bytes = kMaxSessionLineBytes);

struct SessionRequest {
  enum class Type { Frame, Cloud, Next, Quit };
  Type type = Type::Quit;
  std::string depth_json, depth_png;  // frame: the depth frame's metadata and (optional) image
  std::string cloud_file;             // cloud: a .ply or .pcd file
  mission::VehicleState state;        // next
  int count = 1;                      // next: how many views
};

// A request line: a JSON object with a string "type" and the fields of that type. InputError
// naming the field and the rule (invalid JSON, unknown type, a missing or mistyped field).
SessionRequest parseSessionRequest(const std::string& line);

// {"position_m": [x,y,z], "elapsed_s": t, "direction_of_motion": [dx,dy,dz],
// "time_cost_active": b}; InputError naming `origin` and the field for a missing field, a wrong
// type or a non-finite number.
mission::VehicleState parseState(const nlohmann::json& j, const std::string& origin);

// One reply line (no newline): the JSON of `reply` with invalid UTF-8 replaced by U+FFFD and
// control characters escaped, so that a message echoing a file's bytes stays valid.
std::string replyLine(const nlohmann::json& reply);
// {"type":"error","message":...}.
nlohmann::json errorReply(const std::string& message);

}  // namespace vantage::cli
