#include "core/length_spec.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace sdfdem {

TEST(LengthSpec, ConvertsUnitsToMetres) {
    EXPECT_DOUBLE_EQ(parseLength("1.5mm", "--band").value, 1.5e-3);
    EXPECT_DOUBLE_EQ(parseLength("2 cm", "--band").value, 2e-2);
    EXPECT_DOUBLE_EQ(parseLength("0.5in", "--band").value, 0.0127);
    EXPECT_DOUBLE_EQ(parseLength("3e-4m", "--band").value, 3e-4);
    EXPECT_FALSE(parseLength("1mm", "--band").inVoxels);
}

TEST(LengthSpec, VoxelLengthsResolveAgainstTheVoxelSize) {
    const LengthSpec s = parseLength("4vox", "--band");
    EXPECT_TRUE(s.inVoxels);
    EXPECT_DOUBLE_EQ(s.resolve(0.25e-3), 1e-3);
    EXPECT_DOUBLE_EQ(parseLength("3", "--band", "vox").resolve(2.0), 6.0);
}

TEST(LengthSpec, RejectsWhatIsNotALength) {
    EXPECT_THROW(parseLength("abc", "--band"), UsageError);
    EXPECT_THROW(parseLength("1.5", "--band"), UsageError);  // no unit, no default
    EXPECT_THROW(parseLength("1.5parsec", "--band"), UsageError);
    try {
        parseLength("2 furlong", "--voxel");
        FAIL();
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("--voxel"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("furlong"), std::string::npos);
        EXPECT_EQ(e.exitCode(), 2);
    }
}

}  // namespace sdfdem
