#include "sim/hdf5/h5_error.h"

#include <hdf5.h>

#include <cerrno>
#include <cstring>

namespace perigran::h5 {

namespace {

struct Reasons {
  std::string system, deepest; // the failed system call's message; the innermost description
};

herr_t find_reason(unsigned, const H5E_error2_t* error, void* out) {
  auto* found = static_cast<Reasons*>(out);
  if (error->desc == nullptr) return 0;
  const std::string desc = error->desc;
  found->deepest = desc;
  std::string* reason = &found->system;
  if (!reason->empty()) return 0;
  const std::string key = "error message = '";
  const auto at = desc.find(key);
  if (at == std::string::npos) return 0;
  const auto end = desc.find('\'', at + key.size());
  *reason = desc.substr(at + key.size(),
                        end == std::string::npos ? std::string::npos : end - at - key.size());
  return 0;
}

} // namespace

std::string system_reason() {
  Reasons found;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_reason, &found);
  return found.system.empty() ? found.deepest : found.system;
}

std::string failure(const std::string& what) {
  const std::string reason = system_reason();
  return what + " failed" + (reason.empty() ? std::string() : " (" + reason + ")");
}

void no_cleanup_at_exit() {
  H5dont_atexit();
}

} // namespace perigran::h5
