#include "cellplan/output_folder.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cellplan/error.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = ".cellplan-output";

/// Files any cellplan command writes into an output folder (older folders carry no marker).
const std::set<std::string> kKnownFiles = {"plan.json",       "check.json",     "trajectory.csv", "events.csv",    "report.html",   "report_data.js",
                                           "three.min.js",    "OrbitControls.js", "workspace.csv", "workspace.json",
                                           kMarker};

[[noreturn]] void fail(const std::string& what, int err) {
  throw InputError("", 0, "--out", what + ": " + std::strerror(err));
}

std::string temp_prefix(const fs::path& dir) { return "." + dir.filename().string() + ".cellplan-tmp-"; }

void write_all(int fd, const std::string& content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("cannot write " + path, err);
    }
    done += static_cast<std::size_t>(w);
  }
}

void write_new_file(const fs::path& path, const std::string& content) {
  // A fresh name in a fresh folder: O_EXCL | O_NOFOLLOW refuse anything planted there.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + path.string(), errno);
  write_all(fd, content, path.string());
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("cannot flush " + path.string(), err);
  }
  if (::close(fd) != 0) fail("cannot close " + path.string(), errno);
}

void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

OutputFolder::OutputFolder(std::string dir) {
  if (dir.empty()) throw InputError("", 0, "--out", "expected a folder");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec).lexically_normal();
  if (ec) throw InputError("", 0, "--out", "cannot resolve '" + dir + "': " + ec.message());
  if (p.filename().empty()) p = p.parent_path();  // a trailing slash
  if (p == p.root_path() || p.filename() == "." || p.filename() == "..") {
    throw InputError("", 0, "--out", "refusing to write into '" + dir + "': give a folder below the root");
  }
  const fs::file_status st = fs::symlink_status(p, ec);
  if (fs::exists(st)) {
    if (fs::is_symlink(st)) throw InputError("", 0, "--out", "'" + dir + "' is a symbolic link; give the folder itself");
    if (!fs::is_directory(st)) throw InputError("", 0, "--out", "'" + dir + "' exists and is not a folder");
    // Ours: every entry is a file cellplan wrote there, as the manifest of the last run
    // lists them (older folders carry no manifest: then only names cellplan writes). The
    // switch below replaces the whole folder, so anything else would be deleted: refused.
    std::set<std::string> written = kKnownFiles;
    const fs::path marker = p / kMarker;
    if (fs::is_regular_file(fs::symlink_status(marker, ec))) {
      written = {kMarker};
      std::ifstream in(marker);
      for (std::string name; std::getline(in, name);) {
        if (!name.empty()) written.insert(name);
      }
    }
    for (const auto& e : fs::directory_iterator(p, ec)) {
      const std::string name = e.path().filename().string();
      if (!written.count(name) || !fs::is_regular_file(fs::symlink_status(e.path(), ec))) {
        throw InputError("", 0, "--out",
                         "'" + dir + "' holds " + excerpt(name, 60) +
                             ", which cellplan did not write there (a re-plan replaces the whole folder): move it away or give "
                             "a new or empty folder; nothing written");
      }
    }
  }
  dir_ = p.string();
  // Temporary folders of runs that were killed: their process is gone.
  const fs::path parent = p.parent_path();
  const std::string prefix = temp_prefix(p);
  if (fs::is_directory(parent, ec)) {
    for (const auto& e : fs::directory_iterator(parent, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(prefix, 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
      if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
  }
}

const std::string* OutputFolder::content(const std::string& name) const {
  for (const auto& [n, c] : files_) {
    if (n == name) return &c;
  }
  return nullptr;
}

void OutputFolder::add(const std::string& name, std::string content) { files_.emplace_back(name, std::move(content)); }

void OutputFolder::copy(const std::string& name, const std::string& source) { copies_.emplace_back(name, source); }

void OutputFolder::commit() {
  const fs::path dir(dir_);
  const fs::path parent = dir.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError("", 0, "--out", "cannot create " + parent.string() + ": " + ec.message());
  static int counter = 0;
  const fs::path tmp = parent / (temp_prefix(dir) + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  if (::mkdir(tmp.c_str(), 0755) != 0) fail("cannot create " + tmp.string(), errno);
  try {
    std::ostringstream manifest;
    for (const auto& [name, content] : files_) {
      write_new_file(tmp / name, content);
      manifest << name << "\n";
    }
    for (const auto& [name, source] : copies_) {
      std::ifstream in(source, std::ios::binary);
      if (!in) throw InputError("", 0, "--out", "cannot read " + source);
      std::ostringstream data;
      data << in.rdbuf();
      write_new_file(tmp / name, data.str());
      manifest << name << "\n";
    }
    write_new_file(tmp / kMarker, manifest.str());  // last: the set is complete
    sync_folder(tmp);
    // The switch: an atomic exchange with the old folder, or a rename when there is none.
    if (!fs::exists(fs::symlink_status(dir, ec))) {
      if (::rename(tmp.c_str(), dir.c_str()) != 0) fail("cannot move the new outputs to " + dir_, errno);
    } else if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(tmp, ec);  // now the old set
    } else {
      // A file system without RENAME_EXCHANGE: old aside, new in, old removed.
      const fs::path old = parent / (temp_prefix(dir) + std::to_string(::getpid()) + "-old-" + std::to_string(counter++));
      if (::rename(dir.c_str(), old.c_str()) != 0) fail("cannot move the old outputs aside", errno);
      if (::rename(tmp.c_str(), dir.c_str()) != 0) {
        const int err = errno;
        ::rename(old.c_str(), dir.c_str());
        fail("cannot move the new outputs to " + dir_, err);
      }
      fs::remove_all(old, ec);
    }
    sync_folder(parent);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace cellplan
