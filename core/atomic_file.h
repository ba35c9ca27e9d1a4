// Output files that appear complete or not at all.
//
// A writer gets a temporary path in the same directory as the destination (so the final
// rename stays on one file system and is atomic); commit() renames it into place. If the
// AtomicFile is destroyed without commit() — an exception, an interrupt — the temporary file
// is removed and whatever was at the destination before is untouched.
//
// Example:
//   AtomicFile out("die.vdb");          // throws UsageError if the directory is not writable
//   openvdb::io::File(out.tempPath()).write(grids);
//   out.commit();
#pragma once

#include <filesystem>

namespace sdfdem {

class AtomicFile {
  public:
    /// @param destination  the final path; its directory must exist and be writable
    explicit AtomicFile(std::filesystem::path destination);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::filesystem::path& tempPath() const { return temp_; }
    const std::filesystem::path& destination() const { return destination_; }

    /// Renames the temporary file onto the destination. Throws InputError on failure.
    void commit();

  private:
    std::filesystem::path destination_;
    std::filesystem::path temp_;
    bool committed_ = false;
};

/// Throws UsageError (naming `flag`) unless a file can be created at `path`'s directory.
void checkWritableDestination(const std::filesystem::path& path, const std::string& flag);

}  // namespace sdfdem
