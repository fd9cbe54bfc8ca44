#pragma once
// YAML <-> mission::Config. Strict: an empty or comment-only file, a top level that is not a map,
// a second document, a duplicate key (at any depth), an unknown key and a wrong type are errors
// that carry file:line; values that break a rule (options' validate(): finite, within bounds)
// carry the line of the key that set them.

#include <set>
#include <string>

#include "core/error.h"
#include "mission/config.h"

namespace vantage::io {

// Reads `path` ("-" reads standard input) over the defaults and validates the result.
// Throws ConfigError "FILE:LINE: message" (InputError when the file cannot be read).
mission::Config loadConfig(const std::string& path);
// Same, from text; `name` is used in messages.
mission::Config parseConfig(const std::string& text, const std::string& name);
// Overlays `text` on `base` without validating (the caller validates after command-line overrides).
// Returns the keys the text set, as "section.key" (e.g. "mission.box_min_m"). ConfigError for the
// file rules above (an empty text included).
std::set<std::string> overlayConfig(mission::Config& base, const std::string& text, const std::string& name);

// ConfigError "FILE: no home: ..." (or "FILE:LINE: home: lacks ...") unless the keys a mission
// file set (`set_keys`, from overlayConfig on `source_text`) give home.latitude_deg,
// home.longitude_deg and home.altitude_amsl_m. For commands whose output is geo-referenced: the
// example home must not stand in silently. `use` completes "a mission ... must give home" ("for
// plan"); an empty `source_name` means no mission file was given ("no mission file: ...").
void requireHome(const std::set<std::string>& set_keys, const std::string& source_text,
                 const std::string& source_name, const std::string& use);

// The whole configuration as YAML; with comments it is the annotated mission file. The keys in
// `unset` ("mission.box_min_m") are written commented out ("# box_min_m: ..."): a file read
// back leaves them unset (the mission box then comes from a prior or a flight area).
std::string configToYaml(const mission::Config& config, bool comments = true,
                         const std::set<std::string>& unset = {});

// Writes `config` to `path` atomically (temporary file, then rename).
void writeConfig(const mission::Config& config, const std::string& path);

// `e` with "NAME:LINE: " in front when the mission file `source_name` (text `source_text`) sets
// the field it names (or, for a rule between fields, the first field its message names); else `e`.
ConfigError locateConfigError(const ConfigError& e, const std::string& source_name,
                              const std::string& source_text);
// Validates `config`, prefixing a ConfigError with the file and line of the offending key when
// the configuration was read from `source_name` (empty: no prefix).
void validateConfig(const mission::Config& config, const std::string& source_name = "",
                    const std::string& source_text = "");

}  // namespace vantage::io
