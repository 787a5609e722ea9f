#include "campaigns/store/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "input/output_safety.hpp"

namespace viaduct::campaigns {

OutputLock::OutputLock(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / ".lock";
  // Never through a link (a symlinked .lock had its target truncated): O_NOFOLLOW, and O_NONBLOCK so that
  // a FIFO in its place cannot hang the open; then it must be a regular file with no other name (a hard
  // link to a user's file would be truncated as well).
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw StoreConflict(file.string() +
                        " is a symbolic link: viaduct never writes through one (it would overwrite the "
                        "file it points to); remove it or use another output folder");
  if (fd_ < 0)
    throw std::runtime_error("cannot write to " + dir.string() + " (" + file.string() + ": " + std::strerror(errno) +
                             "): nothing was run or changed");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
    const bool regular = S_ISREG(st.st_mode);
    ::close(fd_);
    fd_ = -1;
    throw StoreConflict(file.string() +
                        (regular ? " has other names (hard links): it may be another file's" : " is not a regular file") +
                        ", and viaduct writes its process id into it; remove it or use another output folder");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw OutputBusy(dir.string() + " is in use by another viaduct run" +
                       (n > 0 ? " (pid " + printable(std::string(pid, static_cast<std::size_t>(n))) + ")" : std::string()) +
                       ": wait for it to finish or use another output folder, runs are never interleaved");
    throw std::runtime_error("cannot lock " + file.string() + ": " + std::strerror(err));
  }
  // For the message of a second runner; a failed write (disk full) does not matter for the lock.
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
  // Temporaries of exports (input/output_safety.hpp: .NAME.viaduct-tmp-<pid>) left by a killed run — only
  // those, never a file of the user's (`*.tmp<digits>` used to go), and never a live process's.
  remove_stale_temporaries(dir);
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace viaduct::campaigns
