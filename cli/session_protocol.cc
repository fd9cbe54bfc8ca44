#include "cli/session_protocol.h"

#include <cmath>

#include "core/error.h"

namespace vantage::cli {

bool readSessionLine(std::istream& in, std::string& line, bool& too_long, std::size_t max_bytes) {
  line.clear();
  too_long = false;
  std::streambuf* buf = in.rdbuf();
  bool any = false;
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return any;
    }
    any = true;
    if (c == '\n') return true;
    if (line.size() < max_bytes)
      line.push_back(static_cast<char>(c));
    else
      too_long = true;
  }
}

namespace {

std::string stringField(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.contains(key) || !j.at(key).is_string())
    throw InputError(std::string("request field \"") + key + "\" must be a string (" + what + ")");
  return j.at(key).get<std::string>();
}

}  // namespace

SessionRequest parseSessionRequest(const std::string& line) {
  nlohmann::json req;
  try {
    req = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("request is not valid JSON: ") + e.what());
  }
  if (!req.is_object() || !req.contains("type") || !req.at("type").is_string())
    throw InputError("request must be a JSON object with a string \"type\"");
  const std::string type = req.at("type").get<std::string>();
  SessionRequest r;
  if (type == "quit") {
    r.type = SessionRequest::Type::Quit;
  } else if (type == "frame") {
    r.type = SessionRequest::Type::Frame;
    r.depth_json = stringField(req, "depth_json", "a file path");
    if (req.contains("depth_png")) r.depth_png = stringField(req, "depth_png", "a file path");
  } else if (type == "cloud") {
    r.type = SessionRequest::Type::Cloud;
    r.cloud_file = req.contains("pcd") ? stringField(req, "pcd", "a file path")
                                       : stringField(req, "ply", "a file path; or give \"pcd\"");
  } else if (type == "next") {
    r.type = SessionRequest::Type::Next;
    if (!req.contains("state")) throw InputError("a \"next\" request needs a \"state\" object");
    r.state = parseState(req.at("state"), "request state");
    if (req.contains("count")) {
      const nlohmann::json& c = req.at("count");
      if (!c.is_number_integer() || c.get<std::int64_t>() < 1 || c.get<std::int64_t>() > 1000)
        throw InputError("request field \"count\" must be an integer from 1 to 1000 (got " + c.dump() + ")");
      r.count = c.get<int>();
    }
  } else {
    throw InputError("unknown request type \"" + type + "\" (frame, cloud, next, quit)");
  }
  return r;
}

mission::VehicleState parseState(const nlohmann::json& j, const std::string& origin) {
  if (!j.is_object()) throw InputError(origin + ": the state must be a JSON object");
  auto vec = [&](const char* key, bool required, const Eigen::Vector3d& fallback) {
    if (!j.contains(key)) {
      if (required) throw InputError(origin + ": field \"" + key + "\" is missing");
      return fallback;
    }
    const auto& v = j.at(key);
    if (!v.is_array() || v.size() != 3)
      throw InputError(origin + ": field \"" + key + "\" must be a list of three numbers");
    Eigen::Vector3d out;
    for (int a = 0; a < 3; ++a) {
      if (!v[a].is_number())  // NaN is written as null by JSON writers
        throw InputError(origin + ": field \"" + key + "\" must hold three finite numbers (got " +
                         v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + ")");
      out[a] = v[a].get<double>();
    }
    if (!out.allFinite())
      throw InputError(origin + ": field \"" + key + "\" must hold three finite numbers");
    return out;
  };
  mission::VehicleState s;
  s.position_m = vec("position_m", true, Eigen::Vector3d::Zero());
  s.direction_of_motion = vec("direction_of_motion", false, Eigen::Vector3d::Zero());
  if (!j.contains("elapsed_s")) throw InputError(origin + ": field \"elapsed_s\" is missing");
  const auto& e = j.at("elapsed_s");
  if (!e.is_number() || !std::isfinite(e.get<double>()) || e.get<double>() < 0)
    throw InputError(origin + ": field \"elapsed_s\" must be a finite number >= 0 (got " +
                     e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + ")");
  s.elapsed_s = e.get<double>();
  if (j.contains("time_cost_active")) {
    if (!j.at("time_cost_active").is_boolean())
      throw InputError(origin + ": field \"time_cost_active\" must be true or false (got " +
                       j.at("time_cost_active").dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                       ")");
    s.time_cost_latched = j.at("time_cost_active").get<bool>();
  }
  return s;
}

std::string replyLine(const nlohmann::json& reply) {
  try {
    return reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const std::exception& e) {  // not expected: the replace handler does not throw
    return R"({"type":"error","message":"cannot encode the reply"})";
  }
}

nlohmann::json errorReply(const std::string& message) { return {{"type", "error"}, {"message", message}}; }

}  // namespace vantage::cli
