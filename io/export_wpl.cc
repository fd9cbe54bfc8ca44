#include "io/export_wpl.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mission_items.h"

namespace vantage::io {
namespace {

constexpr const char* kHeader = "QGC WPL 110";
constexpr const char* kEol = "\r\n";

std::string param(const std::optional<double>& p) { return formatFixed(p.value_or(0.0), 6); }

}  // namespace

std::string wplText(const mission::MissionPlan& plan, Firmware firmware) {
  const std::vector<MissionItem> items = missionItems(plan, firmware);
  const GeodeticPoint home = planFrame(plan).home();
  std::ostringstream out;
  out << kHeader << kEol;
  out << "0\t1\t0\t16\t0\t0\t0\t0\t" << formatFixed(home.latitude_deg, 8) << '\t'
      << formatFixed(home.longitude_deg, 8) << '\t' << formatFixed(home.altitude_amsl_m, 6) << "\t1"
      << kEol;
  int index = 1;
  for (const MissionItem& item : items) {
    out << index++ << "\t0\t" << item.frame << '\t' << item.command;
    for (int k = 0; k < 4; ++k) out << '\t' << param(item.params[k]);
    if (item.has_coordinate)
      out << '\t' << formatFixed(item.params[4].value_or(0.0), 8) << '\t'
          << formatFixed(item.params[5].value_or(0.0), 8) << '\t' << param(item.params[6]);
    else
      out << '\t' << param(item.params[4]) << '\t' << param(item.params[5]) << '\t'
          << param(item.params[6]);
    out << "\t1" << kEol;
  }
  return out.str();
}

void writeWpl(const mission::MissionPlan& plan, Firmware firmware, const std::string& path) {
  writeFileAtomic(path, wplText(plan, firmware));
}

std::vector<WplRow> parseWpl(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  std::vector<WplRow> rows;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != kHeader)
        throw InputError(origin + ":1: first line is \"" + line + "\", expected \"" + kHeader + "\"");
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> cols;
    std::size_t start = 0;
    for (;;) {
      const std::size_t tab = line.find('\t', start);
      cols.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    if (cols.size() != 12)
      throw InputError(origin + ":" + std::to_string(line_no) + ": has " +
                       std::to_string(cols.size()) + " TAB-separated columns, expected 12");
    double v[12];
    for (int k = 0; k < 12; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(cols[k].c_str(), &end);
      if (cols[k].empty() || end != cols[k].c_str() + cols[k].size() || !std::isfinite(v[k]))
        throw InputError(origin + ":" + std::to_string(line_no) + ": column " +
                         std::to_string(k + 1) + " \"" + cols[k] + "\" is not a finite number");
    }
    WplRow r;
    r.index = static_cast<int>(v[0]);
    r.current = static_cast<int>(v[1]);
    r.frame = static_cast<int>(v[2]);
    r.command = static_cast<int>(v[3]);
    for (int k = 0; k < 4; ++k) r.params[k] = v[4 + k];
    r.latitude_deg = v[8];
    r.longitude_deg = v[9];
    r.altitude_m = v[10];
    r.autocontinue = static_cast<int>(v[11]);
    rows.push_back(r);
  }
  if (line_no == 0) throw InputError(origin + ": empty file, expected \"" + std::string(kHeader) + "\"");
  return rows;
}

}  // namespace vantage::io
