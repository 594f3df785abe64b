// An output folder never mixes two runs. A run's files are written into a fresh folder
// beside DIR (created with O_EXCL | O_NOFOLLOW, flushed), a marker `.cellplan-output`
// listing them is written last, and the new folder is switched into place in one atomic
// step (renameat2 RENAME_EXCHANGE with the old DIR, which is then removed). A reader sees
// the old set or the new set, never a mixture; a run killed at any point leaves DIR as
// it was (its temporary folder is removed by the next run). On an error nothing in DIR
// changes.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cellplan {

class OutputFolder {
 public:
  /// Checks DIR (throws InputError naming --out): not the file-system root, not a file,
  /// and absent, empty, or a cellplan output folder (it holds `.cellplan-output`, or only
  /// files cellplan writes). Removes temporary folders left by killed runs.
  explicit OutputFolder(std::string dir);

  /// A file of this run (a name inside DIR, no path separators).
  void add(const std::string& name, std::string content);
  /// The content of a file added to this run, or nullptr.
  const std::string* content(const std::string& name) const;
  /// A file copied from `source` (read when committed).
  void copy(const std::string& name, const std::string& source);

  /// Writes every file, then switches DIR to the new set. Throws InputError naming --out
  /// and the file on any I/O error; DIR is then unchanged.
  void commit();

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;   // name, content
  std::vector<std::pair<std::string, std::string>> copies_;  // name, source path
};

}  // namespace cellplan
