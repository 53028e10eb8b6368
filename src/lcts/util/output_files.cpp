#include "lcts/util/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "lcts/scene/error.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;

// Temporaries are named ".STEM.tmpPID_N.EXT" beside their target: hidden,
// with the writing process's id so that a later run can tell a dead one's.
constexpr std::string_view kTmpTag = ".tmp";

fs::path directory_of(const fs::path& target) {
    return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

fs::path temporary_for(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    return directory_of(target) /
           ("." + target.stem().string() + std::string(kTmpTag) +
            std::to_string(::getpid()) + "_" + std::to_string(counter++) +
            target.extension().string());
}

[[noreturn]] void fail(const fs::path& target, int error) {
    throw std::runtime_error("cannot write " + target.string() + ": " +
                             std::strerror(error));
}

// Creates the directory of `target` when missing.
void make_directory(const fs::path& target) {
    std::error_code ec;
    fs::create_directories(directory_of(target), ec);
    if (ec) fail(target, ec.value());
}

// Writes all of `bytes` to a new file `tmp` and syncs it; errors name `target`.
void write_synced(const fs::path& tmp, const fs::path& target, std::string_view bytes) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) fail(target, errno);
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    int error = 0;
    while (left > 0 && error == 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno != EINTR) error = errno;
            continue;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    if (error == 0 && ::fsync(fd) != 0) error = errno;
    if (::close(fd) != 0 && error == 0) error = errno;
    if (error != 0) {
        ::unlink(tmp.c_str());
        fail(target, error);
    }
}

void sync_directory(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

// The process id in a temporary's name ".STEM.tmpPID_N.EXT", or -1.
long temporary_owner(const std::string& name) {
    if (name.empty() || name[0] != '.') return -1;
    const std::size_t tag = name.rfind(kTmpTag);
    if (tag == std::string::npos) return -1;
    std::size_t i = tag + kTmpTag.size();
    const std::size_t digits = i;
    long pid = 0;
    while (i < name.size() && name[i] >= '0' && name[i] <= '9' && pid < (1L << 40))
        pid = 10 * pid + (name[i++] - '0');
    if (i == digits || i >= name.size() || name[i] != '_') return -1;
    const std::size_t count = ++i;
    while (i < name.size() && name[i] >= '0' && name[i] <= '9') ++i;
    if (i == count || (i < name.size() && name[i] != '.')) return -1;
    return pid;
}

// Removes temporaries in `dir` whose writing process no longer runs.
void remove_stale_temporaries(const fs::path& dir) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const long pid = temporary_owner(it->path().filename().string());
        if (pid <= 0 || pid == ::getpid()) continue;
        if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
        std::error_code ignored;
        fs::remove(it->path(), ignored);
    }
}

}  // namespace

OutputFiles::~OutputFiles() {
    discard();
}

void OutputFiles::discard() noexcept {
    for (const Staged& s : m_staged) ::unlink(s.tmp.c_str());
    m_staged.clear();
}

void OutputFiles::stage(const fs::path& target, std::string_view bytes) {
    try {
        make_directory(target);
        const fs::path tmp = temporary_for(target);
        write_synced(tmp, target, bytes);
        m_staged.push_back({target, tmp});
    } catch (...) {
        discard();
        throw;
    }
}

void OutputFiles::commit() {
    for (std::size_t i = 0; i < m_staged.size(); ++i) {
        const Staged& s = m_staged[i];
        if (::rename(s.tmp.c_str(), s.target.c_str()) != 0) {
            const int error = errno;
            m_staged.erase(m_staged.begin(),
                           m_staged.begin() + static_cast<std::ptrdiff_t>(i));
            discard();
            fail(s.target, error);
        }
        sync_directory(directory_of(s.target));
    }
    m_staged.clear();
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
    OutputFiles out;
    out.stage(target, bytes);
    out.commit();
}

void check_output_paths(const std::vector<OutputPath>& outputs,
                        const std::vector<fs::path>& inputs) {
    auto same = [](const fs::path& a, const fs::path& b) {
        std::error_code ea, eb;
        const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
        return (!ea && !eb) ? ca == cb : a.lexically_normal() == b.lexically_normal();
    };
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const OutputPath& o = outputs[i];
        if (o.path.empty())
            throw InputError("", 0, o.option + ": the output path is empty");
        for (const fs::path& in : inputs)
            if (same(o.path, in))
                throw InputError(o.path.string(), 0,
                                 o.option + " would overwrite an input of this run");
        for (std::size_t j = 0; j < i; ++j)
            if (same(o.path, outputs[j].path))
                throw InputError(
                    o.path.string(), 0,
                    o.option + " names the same file as " + outputs[j].option);
        std::error_code ec;
        if (fs::is_directory(o.path, ec))
            throw InputError(o.path.string(), 0, o.option + " names a directory");
    }
    for (const OutputPath& o : outputs) {
        const fs::path dir = directory_of(o.path);
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec)
            throw InputError(dir.string(), 0,
                             "cannot create the output directory: " + ec.message());
        if (::access(dir.c_str(), W_OK | X_OK) != 0)
            throw InputError(dir.string(), 0,
                             std::string("cannot write in the output directory: ") +
                                 std::strerror(errno));
        remove_stale_temporaries(dir);
    }
}

}  // namespace lcts
