#include "sim/session/output_folder.h"

#include "sim/session/folder_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

namespace perigran {

namespace fs = std::filesystem;

bool matches_own(const OwnOutputs& outputs, const std::string& name) {
  for (const std::string& p : outputs.patterns) {
    const auto star = p.find('*');
    if (star == std::string::npos) {
      if (name == p) return true;
      continue;
    }
    // "run-*", "frame_*.png": what comes before and after the star.
    const std::string head = p.substr(0, star), tail = p.substr(star + 1);
    if (name.size() >= head.size() + tail.size() && name.compare(0, head.size(), head) == 0 &&
        name.compare(name.size() - tail.size(), tail.size(), tail) == 0)
      return true;
  }
  return false;
}

namespace {

std::string listing(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i)
    s += (i ? ", " : "") + names[i];
  if (names.size() > 3) s += " and " + std::to_string(names.size() - 3) + " more";
  return s;
}

// The system's reason why nothing can be created in `folder`, or "" when a file can be.
std::string why_not_writable(const fs::path& folder) {
  const fs::path probe = folder / (".perigran-write-test-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) return errno == EEXIST ? "" : std::strerror(errno); // EEXIST: another shard's probe
  ::close(fd);
  ::unlink(probe.c_str());
  return "";
}

} // namespace

FolderCheck prepare_output_folder(const std::string& path, const OwnOutputs& outputs, bool force,
                                  const std::string& option, std::ostream* messages) {
  std::ostream& say = messages ? *messages : std::cerr;
  FolderCheck check;
  const std::string who = "perigran " + outputs.command + ": " + option + " " + path + ": ";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) {
      say << who << "exists and is not a folder (expected a folder, new or holding earlier "
          << outputs.command << " outputs)\n";
      return check;
    }
    check.existed = true;
    // One writer a folder (sim/session/folder_lock.h), whatever the command and --force.
    std::string holder;
    if (FolderLock::held_elsewhere(path, &holder)) {
      say << who << "being written by " << holder
          << "; a second writer is refused (--force included): wait for it to end, or "
             "stop it\n";
      return check;
    }
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name == kLockName) continue; // the lock file: every writer's, never removed
      (matches_own(outputs, name) ? check.own : check.other).push_back(name);
    }
    if (ec) {
      say << who << "cannot list the folder: " << ec.message() << "\n";
      return check;
    }
    std::sort(check.own.begin(), check.own.end());
    std::sort(check.other.begin(), check.other.end());
    if (!check.other.empty() && !force) {
      say << who << "holds " << check.other.size() << " entr"
          << (check.other.size() == 1 ? "y" : "ies") << " that perigran " << outputs.command
          << " did not write (" << listing(check.other)
          << "); choose another folder, or pass --force to write beside them (they are left "
             "alone)\n";
      return check;
    }
  } else {
    fs::create_directories(path, ec);
    if (ec) {
      say << who << "cannot create the folder: " << ec.message() << "\n";
      return check;
    }
  }
  const std::string reason = why_not_writable(path);
  if (!reason.empty()) {
    say << who << "cannot write into the folder: " << reason << "\n";
    return check;
  }
  check.ok = true;
  return check;
}

bool remove_stale(const std::string& folder, const std::vector<std::string>& earlier,
                  const std::vector<std::string>& written, const std::string& command) {
  std::vector<std::string> stale;
  for (const std::string& name : earlier)
    if (std::find(written.begin(), written.end(), name) == written.end()) stale.push_back(name);
  if (stale.empty()) return true;
  if (!remove_entries(folder, stale)) return false;
  std::cerr << "perigran " << command << ": removed " << stale.size() << " output(s) of an earlier "
            << command << " from " << folder << "\n";
  return true;
}

bool remove_entries(const std::string& folder, const std::vector<std::string>& entries,
                    std::ostream* messages) {
  std::ostream& say = messages ? *messages : std::cerr;
  for (const std::string& name : entries) {
    std::error_code ec;
    fs::remove_all(fs::path(folder) / name, ec);
    if (ec) {
      say << "perigran: cannot remove " << (fs::path(folder) / name).string() << ": "
          << ec.message() << "\n";
      return false;
    }
  }
  return true;
}

} // namespace perigran
