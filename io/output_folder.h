#pragma once
// A folder of outputs replaced as a set (plan, next --out, simulate): the files are written into
// a temporary folder beside it, `<dir>.tmp.<pid>`, and commit() puts that folder in place of
// `<dir>` by one atomic exchange (renameat2 RENAME_EXCHANGE; on a file system without it, two
// renames). Whatever the moment of a kill or a write error, `<dir>` holds the previous complete
// set or the new one. The set's files are listed in `<dir>/.vantage_outputs`; the old folder's
// other files (the operator's own notes, say) are carried over by hard link before the exchange,
// the old set's outputs are not (a new plan never sits beside a file of the previous one). Without commit() (an
// exception on the way) the temporary folder is removed; a dead writer's temporary folder is
// removed by the next writer of the same folder.

#include <string>

namespace vantage::io {

class OutputFolder {
 public:
  // Creates the temporary folder (and the parents of `dir`); InputError when it cannot, or when
  // `dir` exists and is not a folder.
  explicit OutputFolder(std::string dir);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();

  // Where to write the new set.
  const std::string& path() const { return tmp_; }
  // The folder the set will be in after commit().
  const std::string& finalPath() const { return dir_; }
  // Moves the new set into place; InputError on failure (then `<dir>` is as it was).
  void commit();

 private:
  std::string dir_, tmp_;
  bool committed_ = false;
};

namespace testing {
// Makes commit() take the two-rename path of file systems without RENAME_EXCHANGE.
void forceTwoRenames(bool on);
}  // namespace testing

}  // namespace vantage::io
