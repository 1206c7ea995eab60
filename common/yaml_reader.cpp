#include "common/yaml_reader.h"

#include <yaml-cpp/depthguard.h>

#include <utility>

namespace ecpd {
namespace {

[[noreturn]] void failAt(const std::string& source, const YAML::Mark& mark,
                         const std::string& what) {
  if (mark.line >= 0)
    throw InputError(
        fmt::format("{}: line {}: {}", printableForMessage(source), mark.line + 1, what));
  throw InputError(fmt::format("{}: {}", printableForMessage(source), what));
}

// Walks the tree without recursion (a deep file must not exhaust the stack) and counts the
// nodes it visits, aliases expanded, so that an alias bomb is refused rather than walked.
void checkTree(const YAML::Node& root, const std::string& source) {
  std::vector<std::pair<YAML::Node, int>> stack{{root, 0}};
  std::size_t visited = 0;
  while (!stack.empty()) {
    auto [node, depth] = std::move(stack.back());
    stack.pop_back();
    if (++visited > kMaxYamlNodes)
      failAt(source, YAML::Mark::null_mark(),
             fmt::format("more than {} YAML nodes (aliases expanded); expected a smaller file",
                         kMaxYamlNodes));
    if (depth > kMaxYamlDepth)
      failAt(source, node.Mark(), fmt::format("nested more than {} levels deep", kMaxYamlDepth));
    if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar())
          failAt(source, kv.first.Mark(), "a mapping key is a list or a mapping; expected a name");
        const std::string& key = kv.first.Scalar();
        if (!isValidUtf8(key)) failAt(source, kv.first.Mark(), "a key is not UTF-8 text");
        if (!keys.insert(key).second)
          failAt(source, kv.first.Mark(),
                 fmt::format("the key '{}' appears twice in one mapping; expected each once",
                             printableForMessage(key, 80)));
        stack.emplace_back(kv.second, depth + 1);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) stack.emplace_back(item, depth + 1);
    }
  }
}

}  // namespace

YAML::Node loadYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    failAt(source, e.mark,
           fmt::format("nested too deep for the YAML parser; expected at most {} levels",
                       kMaxYamlDepth));
  } catch (const YAML::Exception& e) {
    failAt(source, e.mark, "not valid YAML: " + printableForMessage(e.msg, 200));
  }
  checkTree(root, source);
  return root;
}

YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  return loadYaml(readInputFile(path, what, kMaxYamlBytes), path);
}

}  // namespace ecpd
