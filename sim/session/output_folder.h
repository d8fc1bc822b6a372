// The one contract every writing command keeps with its --out folder (docs/outputs.md, "Output
// folders"):
//   - a path that exists and is not a folder is refused (exit 2);
//   - a folder holding anything the command did not write itself is refused unless --force is
//     given (then the foreign entries are left alone and only the command's own are replaced);
//   - the command's own earlier outputs are its business: resumed (ensemble, sweep), refused
//     without --force (run, whose continuation is --resume), or replaced (render, accuracy);
//   - a folder that cannot be created or written is refused with the system's reason.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace perigran {

// What one command writes into its folder: entry names, where a trailing '*' matches any rest
// ("run-*", "frame_*.png").
struct OwnOutputs {
  std::string command; // for messages: "ensemble", "render", ...
  std::vector<std::string> patterns;
};

struct FolderCheck {
  bool ok = false;                // false: refused; the message has been printed on stderr
  bool existed = false;           // the folder was there before
  std::vector<std::string> own;   // entries of the folder that the command wrote before
  std::vector<std::string> other; // entries it did not write (only with --force)
};

bool matches_own(const OwnOutputs& outputs, const std::string& name);

// Checks `path` against the contract, creates it if needed and checks that it is writable.
// `option` names the option in messages ("--out").
// A refusal's message goes to `messages` (std::cerr when null), one line ending in '\n'.
FolderCheck prepare_output_folder(const std::string& path, const OwnOutputs& outputs, bool force,
                                  const std::string& option = "--out",
                                  std::ostream* messages = nullptr);

// Removes the entries of an earlier run of `command` (`earlier`, from FolderCheck::own) that this
// one did not write (`written`, entry names), and says how many on stderr: left in place, they
// would be read as this run's outputs. Returns false (reason printed) if one cannot be removed.
bool remove_stale(const std::string& folder, const std::vector<std::string>& earlier,
                  const std::vector<std::string>& written, const std::string& command);

// Removes the given entries of `folder` (files or folders); returns false and prints the reason
// for the first that cannot be removed (to `messages`, std::cerr when null).
bool remove_entries(const std::string& folder, const std::vector<std::string>& entries,
                    std::ostream* messages = nullptr);

} // namespace perigran
