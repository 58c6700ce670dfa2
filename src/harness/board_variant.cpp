#include "harness/board_variant.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace ius::harness {

namespace {

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

bool isIndex(const std::string& part) {
  return !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
}

// The node the edit's path names below `root` (its parent's child), creating the last key for
// a set. yaml-cpp nodes are handles: assigning through them edits the document.
void applyEdit(YAML::Node root, const BoardEdit& edit) {
  const std::vector<std::string> parts = splitPath(edit.path);
  if (parts.empty()) throw std::runtime_error("board edit: an empty field path");
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = isIndex(parts[i]) && node.IsSequence()
                          ? node[static_cast<std::size_t>(std::stoul(parts[i]))]
                          : node[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      throw std::runtime_error("board edit: " + edit.path + ": no field '" + parts[i] + "'");
    }
    node.reset(next);
  }
  const std::string& last = parts.back();
  if (edit.kind == BoardEdit::Kind::kRemove) {
    const bool removed = isIndex(last) && node.IsSequence()
                             ? node.remove(static_cast<std::size_t>(std::stoul(last)))
                             : node.remove(last);
    if (!removed) throw std::runtime_error("board edit: " + edit.path + ": nothing to remove");
    return;
  }
  const YAML::Node value = YAML::Load(edit.value);
  if (isIndex(last) && node.IsSequence()) {
    node[static_cast<std::size_t>(std::stoul(last))] = value;
  } else {
    node[last] = value;
  }
}

}  // namespace

void writeBoardVariant(const std::filesystem::path& board_dir, const std::vector<BoardEdit>& edits,
                       const std::filesystem::path& out_dir) {
  std::filesystem::create_directories(out_dir);
  for (const auto& entry : std::filesystem::directory_iterator(board_dir)) {
    if (entry.is_regular_file()) {
      std::filesystem::copy_file(entry.path(), out_dir / entry.path().filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    }
  }
  const std::filesystem::path yaml = out_dir / "board.yaml";
  std::stringstream raw;
  raw << std::ifstream(yaml).rdbuf();
  std::string text = raw.str();
  bool structural = false;
  for (const BoardEdit& edit : edits) {
    if (edit.kind != BoardEdit::Kind::kReplaceText) {
      structural = true;
      continue;
    }
    const std::size_t at = text.find(edit.from);
    if (at == std::string::npos) {
      throw std::runtime_error("board edit: the text '" + edit.from + "' does not occur in " +
                               (board_dir / "board.yaml").string());
    }
    text.replace(at, edit.from.size(), edit.value);
  }
  if (structural) {
    YAML::Node root = YAML::Load(text);
    for (const BoardEdit& edit : edits) {
      if (edit.kind != BoardEdit::Kind::kReplaceText) applyEdit(root, edit);
    }
    YAML::Emitter emitter;
    emitter << root;
    text = emitter.c_str();
  }
  std::ofstream(yaml) << text << "\n";
}

}  // namespace ius::harness
