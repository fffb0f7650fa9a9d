// Checks every loader applies to a parsed YAML document before reading it (issue 13): yaml-cpp
// keeps the first of two equal keys in a mapping and drops the second without a word, so a
// parameter written twice silently has the wrong value. ROS-free; yaml-cpp stays out of this
// header.
#pragma once

#include <string>

namespace YAML {
class Node;
}

namespace edgeloc {

/// Throws std::runtime_error "<file>: <key path>: duplicate key (line L, first at line M)" when a
/// mapping anywhere in the document holds a key twice, and "<file>: ..." for a document nested
/// deeper than 64 levels or with more than 10 million nodes (aliases expanded).
void rejectDuplicateKeys(const YAML::Node& root, const std::string& file);

/// YAML::Load of a file's text with the messages of the loaders ("<file>: not valid YAML (line L,
/// column C): ...") and rejectDuplicateKeys(); `what` names the kind of file in the open error
/// ("cannot open the <what> (...)").
YAML::Node loadYamlStrict(const std::string& path, const std::string& what);

}  // namespace edgeloc
