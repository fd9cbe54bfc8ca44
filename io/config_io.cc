#include "io/config_io.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "io/atomic_file.h"

namespace vantage::io {

namespace {

// Shortest decimal text that reads back as exactly `v`.
std::string formatDouble(double v) {
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a float in YAML
  return s;
}

std::string lineOf(const std::string& name, const YAML::Node& node) {
  return name + ":" + std::to_string(node.Mark().line + 1) + ": ";
}

// Reads one YAML value into a field, by the field's C++ type.
struct FieldReader {
  const std::string& source;
  const std::string& path;  // "cost.turn_weight_per_rad"
  YAML::Node node;

  [[noreturn]] void typeError(const char* expected) const {
    std::string text;
    try {
      text = node.IsScalar() ? "\"" + node.Scalar() + "\"" : node.IsSequence() ? "a list" : "a map";
    } catch (...) {
      text = "?";
    }
    throw ConfigError(path, lineOf(source, node) + path + " = " + text + ": must be " + expected);
  }
  void read(double& out) const {
    if (!node.IsScalar()) typeError("a number");
    try {
      out = node.as<double>();
    } catch (const YAML::Exception&) {
      typeError("a number");
    }
  }
  void read(int& out) const {
    if (!node.IsScalar()) typeError("a whole number");
    try {
      out = node.as<int>();
    } catch (const YAML::Exception&) {
      typeError("a whole number");
    }
  }
  void read(std::uint64_t& out) const {
    if (!node.IsScalar() || node.Scalar().find('-') != std::string::npos)
      typeError("a whole number >= 0");
    try {
      out = node.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      typeError("a whole number >= 0");
    }
  }
  void read(bool& out) const {
    if (!node.IsScalar()) typeError("true or false");
    try {
      out = node.as<bool>();
    } catch (const YAML::Exception&) {
      typeError("true or false");
    }
  }
  void read(std::string& out) const {
    if (!node.IsScalar()) typeError("a string");
    out = node.Scalar();
  }
  void read(Eigen::Vector3d& out) const {
    if (!node.IsSequence() || node.size() != 3) typeError("a list of three numbers [x, y, z]");
    for (int a = 0; a < 3; ++a) {
      try {
        out[a] = node[a].as<double>();
      } catch (const YAML::Exception&) {
        typeError("a list of three numbers [x, y, z]");
      }
    }
  }
};

// Key names of a section, for "unknown key" messages.
struct KeyLister {
  std::string keys;
  template <class T>
  void operator()(const char* key, T&, const char*) {
    keys += (keys.empty() ? "" : ", ") + std::string(key);
  }
};

struct FieldMatcher {
  const std::string& key;
  const std::string& source;
  const std::string& section;
  YAML::Node value;  // a handle: yaml-cpp's it->second is a temporary
  bool found = false;
  template <class T>
  void operator()(const char* name, T& field, const char*) {
    if (found || key != name) return;
    found = true;
    const std::string path = section + "." + key;
    FieldReader{source, path, value}.read(field);
  }
};

struct SectionMatcher {
  const std::string& key;
  const std::string& source;
  YAML::Node value;  // a handle: yaml-cpp's it->second is a temporary
  std::set<std::string>* set_keys;
  bool found = false;
  template <class Options>
  void operator()(const char* name, Options& options, const char*) {
    if (found || key != name) return;
    found = true;
    if (value.IsNull()) return;  // an empty section keeps its defaults
    if (!value.IsMap())
      throw ConfigError(key, lineOf(source, value) + "section '" + key + "' must be a map of keys");
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string field_key = it->first.Scalar();  // checkKeys: a name
      FieldMatcher matcher{field_key, source, key, it->second};
      options.fields(matcher);
      if (!matcher.found) {
        KeyLister lister;
        options.fields(lister);
        throw ConfigError(key + "." + field_key, lineOf(source, it->first) + "unknown key '" +
                                                     field_key + "' in section '" + key +
                                                     "' (valid: " + lister.keys + ")");
      }
      set_keys->insert(key + "." + field_key);
    }
  }
};

struct SectionLister {
  std::string names;
  template <class Options>
  void operator()(const char* name, Options&, const char*) {
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
};

// Counts the documents of a YAML text with yaml-cpp's event parser, noting where the second one
// starts. A document without a single node ends the count: yaml-cpp 0.7's LoadAll (and a plain
// HandleNextDocument loop) never returns on some inputs as small as "," (jbeder/yaml-cpp#1040,
// fixed upstream by #1319 the same way); real second documents always hold a node.
class DocumentCounter : public YAML::EventHandler {
 public:
  int documents = 0, nodes_in_document = 0;
  YAML::Mark second;  // the first node of the second document
  void OnDocumentStart(const YAML::Mark&) override {
    ++documents;
    nodes_in_document = 0;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (documents == 2 && nodes_in_document == 0) second = m;
    ++nodes_in_document;
  }
};

// The one YAML document of `text` (Null when there is none). yaml-cpp's Load would read the first
// of several documents and drop the rest silently.
YAML::Node parseYaml(const std::string& text, const std::string& name) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (counter.documents < 2 && parser.HandleNextDocument(counter) && counter.nodes_in_document > 0) {
    }
    if (counter.documents >= 2 && counter.nodes_in_document > 0) {
      const bool marker = text.find("---") != std::string::npos || text.find("...") != std::string::npos;
      throw ConfigError(name + ":" + std::to_string(counter.second.line + 1) +
                        (marker ? ": a second YAML document (after '---'): a mission file is one document"
                                : ": invalid YAML: the parser reads a second document here (a stray ',', ']' "
                                  "or '}'?): a mission file is one document"));
    }
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
}

std::string kindOf(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return node.IsNull() ? "empty" : "a scalar";
}

// ConfigError "FILE:LINE: duplicate key" for a key given twice in one map, at any depth (yaml-cpp
// 0.7 keeps both: iteration sees both, node[key] finds the first), and for a key that is not a
// name. A node reached again through an alias (same position in the text) is walked once, so that
// aliases cannot loop or multiply the walk.
void checkKeys(const YAML::Node& node, const std::string& path, const std::string& name,
               std::set<std::size_t>& walked) {
  if (!node.IsMap() && !node.IsSequence()) return;
  if (!walked.insert(node.Mark().pos).second) return;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      checkKeys(node[i], path + "[" + std::to_string(i) + "]", name, walked);
    return;
  }
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(path, lineOf(name, it->first.IsNull() ? it->second : it->first) + "a key " +
                                  (path.empty() ? "" : "in \"" + path + "\" ") + "is " +
                                  kindOf(it->first) + ": keys must be names");
    const std::string key = it->first.Scalar();
    const std::string full = path.empty() ? key : path + "." + key;
    const int line = it->first.Mark().line + 1;
    const auto [first, inserted] = first_line.emplace(key, line);
    if (!inserted)
      throw ConfigError(full, lineOf(name, it->first) + "duplicate key \"" + full +
                                  "\" (first set on line " + std::to_string(first->second) + ")");
    checkKeys(it->second, full, name, walked);
  }
}

std::string sectionNames(mission::Config& config) {
  SectionLister lister;
  config.sections(lister);
  return lister.names;
}

// The line of the key that set `field` ("cost.turn_weight_per_rad" or a prefix such as
// "mission.box"), or 0 when the file did not set it.
int lineOfField(const YAML::Node& root, const std::string& field) {
  const auto dot = field.find('.');
  if (dot == std::string::npos || !root.IsMap()) return 0;
  const std::string section = field.substr(0, dot), key = field.substr(dot + 1);
  const YAML::Node s = root[section];
  if (!s || !s.IsMap()) return 0;
  for (int pass = 0; pass < 2; ++pass) {  // the exact key first, then a key the field names
    for (auto it = s.begin(); it != s.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (pass == 0 ? k == key : k.rfind(key + "_", 0) == 0) return it->first.Mark().line + 1;
    }
  }
  return 0;
}

// The line of the key, among those the file set, that `message` names first ("area.max_height_m
// = 30: must be > area.min_height_m (40)" when the file set only min_height_m), or 0.
int lineOfNamedField(const YAML::Node& root, const std::string& message) {
  if (!root.IsMap()) return 0;
  std::size_t first = std::string::npos;
  int line = 0;
  for (auto s = root.begin(); s != root.end(); ++s) {
    if (!s->second.IsMap()) continue;
    for (auto k = s->second.begin(); k != s->second.end(); ++k) {
      const auto at = message.find(s->first.Scalar() + "." + k->first.Scalar());
      if (at < first) {
        first = at;
        line = k->first.Mark().line + 1;
      }
    }
  }
  return line;
}

struct YamlWriter {
  std::ostringstream& out;
  bool comments;
  const std::set<std::string>& unset;  // "section.key" written commented out
  std::string section;
  void value(double v) { out << formatDouble(v); }
  void value(int v) { out << v; }
  void value(std::uint64_t v) { out << v; }
  void value(bool v) { out << (v ? "true" : "false"); }
  void value(const std::string& v) {
    YAML::Emitter e;
    e << YAML::DoubleQuoted << v;
    out << e.c_str();
  }
  void value(const Eigen::Vector3d& v) {
    out << "[" << formatDouble(v.x()) << ", " << formatDouble(v.y()) << ", " << formatDouble(v.z())
        << "]";
  }
  template <class T>
  void operator()(const char* key, T& field, const char* comment) {
    out << (unset.count(section + "." + key) ? "  # " : "  ") << key << ": ";
    value(field);
    if (comments && comment && *comment) out << "  # " << comment;
    out << "\n";
  }
};

struct SectionWriter {
  std::ostringstream& out;
  bool comments;
  const std::set<std::string>& unset;
  template <class Options>
  void operator()(const char* name, Options& options, const char* comment) {
    if (comments) out << "\n# " << comment << "\n";
    out << name << ":\n";
    YamlWriter writer{out, comments, unset, name};
    options.fields(writer);
  }
};

}  // namespace

std::set<std::string> overlayConfig(mission::Config& config, const std::string& text,
                                    const std::string& name) {
  std::set<std::string> set_keys;
  const YAML::Node root = parseYaml(text, name);
  if (root.IsNull())  // nothing, blanks, comments, '---' or a bare null: a wrong or cut file
    throw ConfigError(name +
                      ": the mission file is empty (no keys): it must be a map of sections (" +
                      sectionNames(config) + "); 'vantage config --print-defaults' prints one");
  if (!root.IsMap())
    throw ConfigError(lineOf(name, root) + "the mission file's top level is " + kindOf(root) +
                      ": it must be a map of sections (" + sectionNames(config) + ")");
  std::set<std::size_t> walked;
  checkKeys(root, "", name, walked);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    SectionMatcher matcher{key, name, it->second, &set_keys};
    config.sections(matcher);
    if (!matcher.found)
      throw ConfigError(key, lineOf(name, it->first) + "unknown section '" + key +
                                 "' (valid: " + sectionNames(config) + ")");
  }
  return set_keys;
}

ConfigError locateConfigError(const ConfigError& e, const std::string& source_name,
                              const std::string& source_text) {
  if (source_name.empty() || std::string(e.what()).rfind(source_name + ":", 0) == 0) return e;  // located already
  int line = 0;
  try {
    const YAML::Node root = YAML::Load(source_text);
    line = lineOfField(root, e.field());
    if (line == 0) line = lineOfNamedField(root, e.what());  // a rule between two fields
  } catch (const YAML::Exception&) {
  }
  if (line == 0) return e;
  return ConfigError(e.field(), source_name + ":" + std::to_string(line) + ": " + e.what());
}

void validateConfig(const mission::Config& config, const std::string& source_name,
                    const std::string& source_text) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    throw locateConfigError(e, source_name, source_text);
  }
}

void requireHome(const std::set<std::string>& set_keys, const std::string& source_text,
                 const std::string& source_name, const std::string& use) {
  std::string missing;
  int given = 0;
  for (const char* key : {"latitude_deg", "longitude_deg", "altitude_amsl_m"}) {
    if (set_keys.count(std::string("home.") + key))
      ++given;
    else
      missing += (missing.empty() ? "" : ", ") + std::string(key);
  }
  if (missing.empty()) return;
  const std::string rule = "a mission " + use +
                           " must give home: {latitude_deg, longitude_deg, altitude_amsl_m} (the "
                           "start point's WGS84 position); the example home near Bonn is not used";
  if (source_name.empty()) throw ConfigError("home", "no mission file: " + rule);
  if (given == 0) throw ConfigError("home", source_name + ": no home: " + rule);
  int line = 0;
  try {
    const YAML::Node root = YAML::Load(source_text);
    for (auto it = root.begin(); it != root.end() && line == 0; ++it)
      if (it->first.Scalar() == "home") line = it->first.Mark().line + 1;
  } catch (const YAML::Exception&) {
  }
  throw ConfigError("home", source_name + ":" + std::to_string(line) + ": home: lacks " + missing +
                                ": " + rule);
}

mission::Config parseConfig(const std::string& text, const std::string& name) {
  mission::Config config;
  overlayConfig(config, text, name);
  validateConfig(config, name, text);
  return config;
}

mission::Config loadConfig(const std::string& path) {
  const std::string name = path == "-" ? "<stdin>" : path;
  return parseConfig(readFile(path), name);
}

std::string configToYaml(const mission::Config& config, bool comments,
                         const std::set<std::string>& unset) {
  std::ostringstream out;
  if (comments)
    out << "# Vantage mission configuration. Units are in the key names (_m metres, _s seconds,\n"
           "# _deg degrees, _rad radians, _mps metres per second). Positions are local ENU metres\n"
           "# (x east, y north, z up, z = 0 the ground) around the home point below.\n";
  mission::Config copy = config;
  SectionWriter writer{out, comments, unset};
  copy.sections(writer);
  return out.str();
}

void writeConfig(const mission::Config& config, const std::string& path) {
  writeFileAtomic(path, configToYaml(config, true));
}

}  // namespace vantage::io
