// The YAML value helpers under the model-file loader.

#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "node_params.hpp"
#include "yaml_values.hpp"

namespace nefsim::frontend::yaml {
namespace {

// Locating a field for an error message walks the document without changing it: yaml-cpp's
// Node::operator= would make the node walked from refer to the child, rewriting the document.
TEST(YamlValues, LocatingAFieldLeavesTheDocumentAlone) {
  const std::string file = "model.yaml";
  const YAML::Node root = YAML::Load("a: [1, {b: 2}]\nc: 3\n");
  const Value v{root, &file, root.Mark(), "", ""};
  const Value at = locate(v, "a[1].b");
  EXPECT_EQ(at.node.as<int>(), 2);
  EXPECT_EQ(at.path, "a[1].b");
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root["c"].as<int>(), 3);
  EXPECT_EQ(root["a"][0].as<int>(), 1);
  EXPECT_EQ(root["a"][1]["b"].as<int>(), 2);
}

}  // namespace
}  // namespace nefsim::frontend::yaml
