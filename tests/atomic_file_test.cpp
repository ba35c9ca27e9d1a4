// Atomic output files: nothing under the destination's name unless the whole file was written,
// and a failed write (a full disk: /dev/full under the temporary's name) never renamed into
// place, alone or among the outputs committed together.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <ostream>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;

std::string textOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t fileCount(const fs::path& dir) {
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    return files;
}

// Points the temporary at /dev/full, where every write fails with ENOSPC.
void fillTheDisk(const AtomicFile& f) {
    fs::remove(f.tempPath());
    fs::create_symlink("/dev/full", f.tempPath());
}

TEST(AtomicFile, LeavesNothingUnlessCommittedAndKeepsTheOldFile) {
    const auto dir = test::freshDirectory("atomic");
    std::ofstream(dir / "out.txt") << "old";
    {
        AtomicFile f(dir / "out.txt");
        std::ofstream(f.tempPath()) << "half-written";
    }  // no commit: as if an exception had left the scope
    std::ifstream in(dir / "out.txt");
    std::string text;
    in >> text;
    EXPECT_EQ(text, "old");
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1u);
    {
        AtomicFile f(dir / "out.txt");
        std::ofstream(f.tempPath()) << "new";
        f.commit();
    }
    std::ifstream again(dir / "out.txt");
    again >> text;
    EXPECT_EQ(text, "new");
    EXPECT_THROW(AtomicFile(dir / "no" / "such" / "dir.txt"), UsageError);
}

TEST(AtomicFile, WriteCommitsTheBytesWithTheUsualPermissions) {
    const auto dir = test::freshDirectory("atomic_write");
    {
        AtomicFile f(dir / "a.json");
        f.write(std::string(100000, 'x') + "\n");
        f.commit();
    }
    EXPECT_EQ(textOf(dir / "a.json"), std::string(100000, 'x') + "\n");
    // mkstemp's 0600 is not what a user expects of an output: 0666 less the umask.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    EXPECT_EQ(static_cast<unsigned>(fs::status(dir / "a.json").permissions()),
              0666u & ~static_cast<unsigned>(mask));
    EXPECT_EQ(fileCount(dir), 1u);
}

TEST(AtomicFile, AFailedWriteThrowsAndIsNeverRenamedIntoPlace) {
    const auto dir = test::freshDirectory("atomic_full");
    std::ofstream(dir / "out.txt") << "old";
    {
        AtomicFile f(dir / "out.txt");
        fillTheDisk(f);
        try {
            f.write("new");
            ADD_FAILURE() << "a write to a full disk succeeded";
        } catch (const FileError& e) {
            EXPECT_NE(std::string(e.what()).find("out.txt"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
        }
        EXPECT_THROW(f.commit(), FileError);  // refuses, though the caller went on
    }
    EXPECT_EQ(textOf(dir / "out.txt"), "old");
    EXPECT_EQ(fileCount(dir), 1u) << "a temporary was left";
}

TEST(AtomicFile, AFailedStreamIsCaughtWhenItCloses) {
    const auto dir = test::freshDirectory("atomic_stream");
    {
        AtomicFile f(dir / "out.csv");
        fillTheDisk(f);
        // Less than a stream's buffer: only the flush at close can fail.
        EXPECT_THROW(f.writeStream([](std::ostream& os) { os << "a,b\n1,2\n"; }), FileError);
        EXPECT_THROW(f.commit(), FileError);
    }
    EXPECT_FALSE(fs::exists(dir / "out.csv"));
    {
        AtomicFile f(dir / "out.csv");
        f.writeStream([](std::ostream& os) { os << "a,b\n1,2\n"; });
        f.commit();
    }
    EXPECT_EQ(textOf(dir / "out.csv"), "a,b\n1,2\n");
}

TEST(AtomicFile, AWriterThatReportsAFailureBlocksTheCommit) {
    const auto dir = test::freshDirectory("atomic_fail");
    AtomicFile f(dir / "g.vdb");
    std::ofstream(f.tempPath()) << "cut sh";
    EXPECT_THROW(f.fail("the stream failed"), FileError);
    EXPECT_THROW(f.commit(), FileError);
    EXPECT_FALSE(fs::exists(dir / "g.vdb"));
}

TEST(AtomicFile, CommitAllRenamesNothingWhenOneOutputFailed) {
    const auto dir = test::freshDirectory("atomic_all");
    std::ofstream(dir / "report.json") << "old report";
    {
        AtomicFile grid(dir / "g.vdb"), report(dir / "report.json");
        grid.write("grid");
        fillTheDisk(report);
        EXPECT_THROW(report.write("new report"), FileError);
        EXPECT_THROW(AtomicFile::commitAll({&grid, &report}), FileError);
    }
    EXPECT_FALSE(fs::exists(dir / "g.vdb")) << "the grid appeared without its report";
    EXPECT_EQ(textOf(dir / "report.json"), "old report");
    EXPECT_EQ(fileCount(dir), 1u);
    {
        AtomicFile grid(dir / "g.vdb"), report(dir / "report.json");
        grid.write("grid");
        report.write("new report");
        AtomicFile::commitAll({&grid, &report});
    }
    EXPECT_EQ(textOf(dir / "g.vdb"), "grid");
    EXPECT_EQ(textOf(dir / "report.json"), "new report");
}

TEST(AtomicFile, RefusesADestinationThatIsNotARegularFile) {
    const auto dir = test::freshDirectory("atomic_device");
    // Renaming onto /dev/null would replace the device (as root) with a file.
    EXPECT_THROW(AtomicFile("/dev/null"), UsageError);
    fs::create_directories(dir / "sub");
    EXPECT_THROW(AtomicFile(dir / "sub"), UsageError);
    EXPECT_TRUE(fs::is_directory(dir / "sub"));
}

}  // namespace
}  // namespace sdfdem
