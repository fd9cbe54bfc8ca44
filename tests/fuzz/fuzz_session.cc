// libFuzzer target: `vantage session` request lines (cli/session_protocol.h). The input is a
// stream of lines; each line is read with the bounded reader, parsed as a request, and answered
// with the reply the session would write. Properties checked beyond "no crash": parsing throws
// nothing but vantage::Error, and every reply line is valid UTF-8 JSON with one "type".
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/session_protocol.h"
#include "core/error.h"

namespace {

void checkReply(const nlohmann::json& reply) {
  const std::string line = vantage::cli::replyLine(reply);
  if (line.find('\n') != std::string::npos) std::abort();  // one reply, one line
  const nlohmann::json back = nlohmann::json::parse(line);  // throws (a finding) on invalid UTF-8
  if (!back.is_object() || !back.contains("type")) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  bool too_long = false;
  while (vantage::cli::readSessionLine(in, line, too_long, 4096)) {
    if (too_long) {
      checkReply(vantage::cli::errorReply("request line too long"));
      continue;
    }
    try {
      const vantage::cli::SessionRequest r = vantage::cli::parseSessionRequest(line);
      nlohmann::json ack = {{"type", "ack"}, {"file", r.depth_json + r.depth_png + r.cloud_file}};
      checkReply(ack);  // file names a request carries, echoed back
    } catch (const vantage::Error& e) {
      checkReply(vantage::cli::errorReply(e.what()));
    }
  }
  return 0;
}
