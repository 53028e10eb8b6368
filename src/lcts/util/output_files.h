#pragma once
// Writing output files so that a failure never leaves a half-written or
// clobbered file and never passes unnoticed: every file is first written to
// a temporary sibling with each write checked and the data synced to disk,
// and renamed over its target only when every file of the run was written.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lcts {

/// The output files of one run, committed together.
class OutputFiles {
  public:
    OutputFiles() = default;
    /// Removes the temporaries of files staged but not committed.
    ~OutputFiles();
    OutputFiles(const OutputFiles&) = delete;
    OutputFiles& operator=(const OutputFiles&) = delete;

    /// Writes `bytes` to a temporary sibling of `target` (its directory is
    /// created when missing) and syncs it. On any failure (directory not
    /// creatable, disk full, I/O error) throws std::runtime_error
    /// "cannot write TARGET: REASON" after removing every temporary staged so
    /// far; no target is touched.
    void stage(const std::filesystem::path& target, std::string_view bytes);

    /// Renames every staged temporary over its target, in staging order, and
    /// syncs the directories. Throws std::runtime_error naming the file when
    /// a rename fails (the temporaries not yet renamed are removed).
    void commit();

  private:
    struct Staged {
        std::filesystem::path target, tmp;
    };
    void discard() noexcept;

    std::vector<Staged> m_staged;
};

/// One output file, written as OutputFiles does.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

/// A role and path of an output, for check_output_paths (e.g. {"-o", "out.vtp"}).
struct OutputPath {
    std::string option;
    std::filesystem::path path;
};

/// Checks a run's output paths before any work starts, throwing
/// lcts::InputError (naming the path) for an empty path, a path given twice,
/// a path that names one of `inputs`, or a directory that cannot be created or
/// written (the reason from the OS). Creates missing output directories and
/// removes stale temporaries that an earlier, killed run of this program left
/// in them.
void check_output_paths(const std::vector<OutputPath>& outputs,
                        const std::vector<std::filesystem::path>& inputs);

}  // namespace lcts
