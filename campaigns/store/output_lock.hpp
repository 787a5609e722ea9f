#pragma once
// One runner per output folder: `viaduct run` holds an exclusive flock on DIR/.lock for the whole run,
// so a second runner on the same folder is refused at once instead of interleaving its cases and
// exports with the first. The lock dies with the process (also on SIGKILL); the file stays.

#include <filesystem>

#include "campaigns/store/store.hpp"

namespace viaduct::campaigns {

// Another run holds the folder: bad usage (exit 2), as a folder of another campaign is.
struct OutputBusy : StoreConflict {
  using StoreConflict::StoreConflict;
};

class OutputLock {
 public:
  // Throws OutputBusy when another process holds DIR/.lock, StoreConflict when DIR/.lock is a symbolic
  // link, not a regular file or a file with other names (never written through), std::runtime_error when
  // the folder cannot be written (read-only, full). Then removes the temporaries a killed run left behind
  // (.cases.csv.viaduct-tmp-<pid>…, input/output_safety.hpp), nothing else.
  explicit OutputLock(const std::filesystem::path& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace viaduct::campaigns
