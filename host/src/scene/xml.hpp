// Phase 1 of scene loading: XML text -> a tree of nodes that remember file, line and column.
// Includes are expanded, 0.x files are upgraded to 3.x names, defaults and $name substituted.
#pragma once

#include "util/error.hpp"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gilab {

struct XmlNode {
    std::string tag;
    std::vector<std::pair<std::string, std::string>> attrs;
    std::vector<XmlNode> children;
    SourceLoc loc;
    mutable std::vector<bool> attr_used; // whitelisting: every attribute must be read

    const std::string* find_attr(const std::string& name) const;
    // Attribute that must be present; marks it used.
    const std::string& attr(const std::string& name) const;
    // Optional attribute; marks it used when present.
    std::string attr_or(const std::string& name, const std::string& fallback) const;
    // Error for the first attribute nobody read.
    void check_attrs_used() const;
};

struct XmlOptions {
    std::map<std::string, std::string> defines; // -D name=value, override <default>
    bool drop_integrator = false; // --integrator replaces the scene's: its $names need no value
};

struct XmlScene {
    XmlNode root;                         // <scene> with includes merged
    std::vector<std::string> search_dirs; // from <path>, then the scene's own directory
    std::string version;                  // of the top file
    std::vector<std::string> files;       // the scene file and its includes
};

XmlScene load_xml_scene(const std::string& path, const XmlOptions& options);
// Same, from a string (tests); `virtual_path` names it in messages and resolves relative files.
XmlScene load_xml_scene_string(const std::string& text, const std::string& virtual_path,
                               const XmlOptions& options);

// camelCase -> snake_case as Mitsuba 3 upgrades 0.x names (toWorld -> to_world).
std::string camel_to_snake(const std::string& name);

} // namespace gilab
