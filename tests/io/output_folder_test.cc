// An output folder replaced as a set: the previous complete set or the new one, never a mix.
#include "io/output_folder.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "temp_dir_test.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public test_support::TempDirTest {
 protected:
  // The files under `dir` and their contents.
  static std::map<std::string, std::string> contents(const fs::path& dir) {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readFile(e.path().string());
    return out;
  }
  int siblings() const {  // entries beside the output folder other than it
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.path().filename() != "out";
    return n;
  }
  // Writes a set of outputs {name: content} as one OutputFolder.
  void writeSet(const std::map<std::string, std::string>& files) const {
    OutputFolder out((dir_ / "out").string());
    for (const auto& [name, text] : files) {
      makeDirectories(folderOf(out.path() + "/" + name));
      writeFileAtomic(out.path() + "/" + name, text);
    }
    out.commit();
  }
};

TEST_F(OutputFolderTest, ANewFolderAppearsWhole) {
  writeSet({{"plan.json", "1"}, {"mission/a.plan", "2"}});
  const auto c = contents(dir_ / "out");
  EXPECT_EQ(c.at("plan.json"), "1");
  EXPECT_EQ(c.at("mission/a.plan"), "2");
  EXPECT_EQ(c.at(".vantage_outputs"), "mission/a.plan\nplan.json\n");
  EXPECT_EQ(siblings(), 0);  // no temporary left
}

TEST_F(OutputFolderTest, TheNewSetReplacesTheOldOneAndKeepsTheOperatorsFiles) {
  writeSet({{"plan.json", "old"}, {"mission.kmz", "old"}, {"mission/a.plan", "old"}});
  std::ofstream(dir_ / "out" / "notes.txt") << "mine";
  std::ofstream(dir_ / "out" / "mission" / "photo.jpg") << "mine too";
  writeSet({{"plan.json", "new"}, {"mission/a.plan", "new"}});
  const auto c = contents(dir_ / "out");
  EXPECT_EQ(c.at("plan.json"), "new");
  EXPECT_EQ(c.at("mission/a.plan"), "new");
  EXPECT_EQ(c.count("mission.kmz"), 0u);  // an output of the old set only: gone with it
  EXPECT_EQ(c.at("notes.txt"), "mine");
  EXPECT_EQ(c.at("mission/photo.jpg"), "mine too");
  EXPECT_EQ(c.at(".vantage_outputs"), "mission/a.plan\nplan.json\n");
  EXPECT_EQ(siblings(), 0);
}

TEST_F(OutputFolderTest, AFailureOnTheWayLeavesTheOldSet) {
  writeSet({{"plan.json", "old"}, {"mission.kmz", "old"}});
  const auto before = contents(dir_ / "out");
  try {
    OutputFolder out((dir_ / "out").string());
    writeFileAtomic(out.path() + "/plan.json", "new");
    throw std::runtime_error("a write error");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(contents(dir_ / "out"), before);
  EXPECT_EQ(siblings(), 0);
}

TEST_F(OutputFolderTest, AKilledWriterLeavesTheOldSetAndItsTemporaryIsCleanedUp) {
  writeSet({{"plan.json", "old"}});
  const auto before = contents(dir_ / "out");
  const pid_t pid = ::fork();
  if (pid == 0) {
    OutputFolder* out = new OutputFolder((dir_ / "out").string());  // never destroyed
    writeFileAtomic(out->path() + "/plan.json", "new");
    ::_exit(0);
  }
  ::waitpid(pid, nullptr, 0);
  EXPECT_EQ(contents(dir_ / "out"), before);
  EXPECT_EQ(siblings(), 1);  // the dead writer's out.tmp.<pid>
  writeSet({{"plan.json", "newer"}});
  EXPECT_EQ(contents(dir_ / "out").at("plan.json"), "newer");
  EXPECT_EQ(siblings(), 0);
}

TEST_F(OutputFolderTest, AFileInTheWayIsNamed) {
  std::ofstream(dir_ / "out") << "x";
  try {
    OutputFolder out((dir_ / "out").string());
    ADD_FAILURE() << "expected an InputError";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "out").string() + ": exists and is not a folder (an output folder is needed)");
  }
}

TEST_F(OutputFolderTest, WithoutAnExchangeTwoRenamesDoAndACutBetweenThemIsRepaired) {
  // File systems without RENAME_EXCHANGE: DIR -> DIR.old.<pid>, then DIR.tmp.<pid> -> DIR.
  testing::forceTwoRenames(true);
  writeSet({{"plan.json", "old"}});
  writeSet({{"plan.json", "new"}});
  EXPECT_EQ(contents(dir_ / "out").at("plan.json"), "new");
  EXPECT_EQ(siblings(), 0);
  testing::forceTwoRenames(false);
  // A writer killed between the two renames left no DIR but DIR.old.<its pid> (the previous
  // set) and DIR.tmp.<its pid>: the next writer puts the previous set back first.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  fs::rename(dir_ / "out", dir_ / ("out.old." + std::to_string(dead)));
  fs::create_directories(dir_ / ("out.tmp." + std::to_string(dead)));
  {
    OutputFolder out((dir_ / "out").string());
    EXPECT_EQ(contents(dir_ / "out").at("plan.json"), "new");  // restored before any writing
  }
  EXPECT_EQ(siblings(), 0);
}

}  // namespace
}  // namespace vantage::io
