// Board variants: the scenario's edits land in a copy of the board, and a typo in an edit's
// path is an error, not a silently unchanged board.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>
#include <string>

#include "board/board.hpp"
#include "harness/board_variant.hpp"

using ius::harness::BoardEdit;

namespace {
std::string scratch(const char* what) {
  return "/tmp/ius-harness-variant-" + std::to_string(getpid()) + "-" + what;
}
}  // namespace

TEST_CASE("board variant: a set field is what the loader reads", "[harness]") {
  BoardEdit edit;
  edit.path = "limits.force.contact_limit_n";
  edit.value = "2.5";
  BoardEdit list;
  list.path = "drives.0.node_id";
  list.value = "1";
  const std::string dir = scratch("set");
  ius::harness::writeBoardVariant(std::string(IUS_BOARDS_DIR) + "/sim", {edit, list}, dir);
  const ius::board::Board board = ius::board::loadBoard(dir);
  CHECK(board.limits.force.contact_limit_n == Approx(2.5));
  CHECK(board.limits.force.total_limit_n == Approx(5.0));  // the rest as it was
  std::filesystem::remove_all(dir);
}

TEST_CASE("board variant: a text replacement and a bad path", "[harness]") {
  BoardEdit replace;
  replace.kind = BoardEdit::Kind::kReplaceText;
  replace.from = "rt_priority: 80";
  replace.value = "rt_priority: 010";
  const std::string dir = scratch("replace");
  ius::harness::writeBoardVariant(std::string(IUS_BOARDS_DIR) + "/sim", {replace}, dir);
  CHECK_THROWS_WITH(ius::board::loadBoard(dir), Catch::Contains("rt_priority"));
  BoardEdit typo;
  typo.path = "limitz.force.contact_limit_n";
  typo.value = "1";
  CHECK_THROWS_WITH(
      ius::harness::writeBoardVariant(std::string(IUS_BOARDS_DIR) + "/sim", {typo}, dir),
      Catch::Contains("limitz"));
  BoardEdit absent = replace;
  absent.from = "no such text";
  CHECK_THROWS_WITH(
      ius::harness::writeBoardVariant(std::string(IUS_BOARDS_DIR) + "/sim", {absent}, dir),
      Catch::Contains("no such text"));
  std::filesystem::remove_all(dir);
}
