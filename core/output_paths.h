// The rule that keeps a program from destroying the user's files, in one place for all three
// programs: an output may not be one of the inputs, may not be another output, and must be a
// file that can be created (its directory exists and takes new files; if it exists it is a
// regular file, not a directory or a device such as /dev/null). Programs list their inputs
// and outputs with the flag that named each and check them all before any work, so that a run
// which could not write its results computes nothing.
//
// "The same file" is std::filesystem::equivalent for files that exist (so hard links,
// symbolic links and ./a.stl against a.stl are caught) and equal weakly canonical paths for
// the others.
//
// Example:
//   OutputPaths paths;
//   paths.addInput("die.stl", "the input mesh");
//   paths.addOutput("die.vdb", "-o");
//   paths.addOutput("die.json", "--report");
//   paths.check();   // UsageError: "--report die.stl: is the input mesh ..."
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sdfdem {

class OutputPaths {
  public:
    /// A file the program reads. @param what  how the user named it: "the input mesh", "--mesh"
    void addInput(const std::filesystem::path& path, std::string what);
    /// A file the program writes. @param flag  the flag that named it: "-o", "--report"
    void addOutput(const std::filesystem::path& path, std::string flag);
    /// Throws UsageError, naming the flag, for the first output that is an input, is another
    /// output, or cannot be created (checkWritableDestination).
    void check() const;
    /// Only the first two: for outputs in a directory the program has yet to create.
    void checkNoClashes() const;

  private:
    struct Named {
        std::filesystem::path path;
        std::string name;
    };
    std::vector<Named> inputs_, outputs_;
};

/// True if `a` and `b` name the same file (see the top of this file). Never throws.
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);

/// Throws UsageError (naming `flag`) unless `path` can be written as a file: its directory
/// exists, a file can be created in it (tried, not guessed from the permission bits), its name
/// is not too long, and it is not an existing directory, device or other non-regular file.
void checkWritableDestination(const std::filesystem::path& path, const std::string& flag);

/// The part of checkWritableDestination that needs no file created: the directory exists, the
/// name is not too long, and an existing `path` is a regular file. Throws UsageError.
void checkDestinationIsFile(const std::filesystem::path& path, const std::string& flag);

/// Throws UsageError (naming `flag`) unless `dir` is a directory that takes new files or can be
/// created as one: not an existing file, no name in it too long, its nearest existing ancestor
/// a directory in which a file can be created. Creates nothing.
void checkOutputDirectory(const std::filesystem::path& dir, const std::string& flag);

/// Creates `dir` and its parents as needed; throws UsageError naming `dir`, `flag` and the
/// reason (not std::filesystem::filesystem_error) when it cannot, or when `dir` exists and is
/// not a directory.
void createOutputDirectory(const std::filesystem::path& dir, const std::string& flag);

}  // namespace sdfdem
