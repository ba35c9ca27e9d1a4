// Output files that appear complete or not at all.
//
// A writer gets a temporary path in the same directory as the destination (so the final
// rename stays on one file system and is atomic); commit() renames it into place. If the
// AtomicFile is destroyed without commit() — an exception, an interrupt — the temporary file
// is removed and whatever was at the destination before is untouched.
//
// A write that fails (a full disk, a file size limit, an I/O error) must never be renamed into
// place: write() checks every byte it writes, a writer that wrote tempPath() through a library
// checks that library's result and calls fail(), and commit() flushes the file to the disk
// (fsync) before it renames, and refuses after any failure. The destination then keeps its
// previous contents.
//
// Several outputs of one run appear together or not at all: commitAll() flushes every file
// first and renames only when all have been flushed.
//
// Example:
//   AtomicFile out("die.json");         // throws UsageError if the directory is not writable
//   out.write(report.dump(2));          // throws FileError on a full disk
//   out.commit();
//
//   AtomicFile csv("sweep.csv");
//   csv.writeStream([&](std::ostream& os) { os << header << rows; });   // checked when closed
//   AtomicFile grid("die.vdb");
//   if (!writeTheGrid(grid.tempPath())) grid.fail("the grid was cut short");   // throws
//   AtomicFile::commitAll({&csv, &grid});   // both or neither
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace sdfdem {

class AtomicFile {
  public:
    /// @param destination  the final path; its directory must exist and be writable, and an
    ///                     existing file there must be a regular file (UsageError otherwise)
    explicit AtomicFile(std::filesystem::path destination);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::filesystem::path& tempPath() const { return temp_; }
    const std::filesystem::path& destination() const { return destination_; }

    /// Makes `bytes` the temporary file's contents. Throws FileError naming the destination
    /// and the system's reason if any write fails; commit() refuses afterwards.
    void write(std::string_view bytes);

    /// Opens the temporary file as a binary stream for `writer` and checks the stream once it
    /// is closed: throws FileError if any write failed; commit() refuses afterwards.
    void writeStream(const std::function<void(std::ostream&)>& writer);

    /// For a writer that wrote tempPath() itself and found it failed: throws FileError naming
    /// the destination and `reason`; commit() refuses afterwards.
    [[noreturn]] void fail(const std::string& reason);

    /// Flushes the temporary file to the disk (fsync), then renames it onto the destination.
    /// Throws FileError, and renames nothing, if a write failed or the flush fails.
    void commit();

    /// Commits every file of `files` or none: all are flushed before the first is renamed.
    /// (A rename that fails after others succeeded cannot restore what they replaced; that
    /// needs a failure of the file system itself, as renames in a checked directory do not
    /// otherwise fail.)
    static void commitAll(const std::vector<AtomicFile*>& files);

  private:
    void sync();
    void rename();

    std::filesystem::path destination_;
    std::filesystem::path temp_;
    bool failed_ = false;
    bool synced_ = false;
    bool committed_ = false;
};

}  // namespace sdfdem
