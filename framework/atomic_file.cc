#include <blockwork/framework/atomic_file.h>

#include <blockwork/framework/types.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace blockwork {

namespace fs = std::filesystem;

namespace {
std::string Reason(int err) { return std::string(" (") + std::strerror(err) + ")"; }
}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text, const std::string& who) {
  const std::string head = who + ": cannot write '" + path + "': ";
  if (path.empty()) throw Error(who + ": empty path");
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // The pid and a random number name it; O_EXCL makes sure no other writer
  // has the same one (else try another), and the mode 0666 lets the umask
  // decide as for any new file.
  std::random_device random;
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    tmp = (folder / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(random())))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) throw Error(head + "cannot create a file in folder '" + folder.string() + "'" + Reason(errno));
  auto fail = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw Error(head + what + Reason(err));
  };
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("writing '" + tmp + "' failed", n < 0 ? errno : EIO);
    done += static_cast<size_t>(n);
  }
  const int closed = ::close(fd);
  fd = -1;  // closed either way
  if (closed != 0) fail("writing '" + tmp + "' failed", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename from '" + tmp + "' failed", errno);
}

}  // namespace blockwork
