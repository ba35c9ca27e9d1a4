#include "solver/output/build_attributes.h"

#include "core/build_info.h"

namespace sdfdem {

BuildRecord thisBuild() {
    return BuildRecord{true, buildVersion(), buildCommit(), SDFDEM_SIMD_LEVEL};
}

void writeBuildAttributes(Hdf5File& file, const BuildRecord& b) {
    if (!b.recorded) return;  // a build that does not know itself records nothing
    file.writeAttribute("/", "sdfdem_version", b.version);
    file.writeAttribute("/", "sdfdem_commit", b.commit);
    file.writeAttribute("/", "sdfdem_simd", b.simd);
}

BuildRecord readBuildAttributes(const Hdf5File& file) {
    BuildRecord b;
    if (!file.hasAttribute("/", "sdfdem_commit")) return b;
    b.recorded = true;
    b.version = file.readAttributeString("/", "sdfdem_version");
    b.commit = file.readAttributeString("/", "sdfdem_commit");
    b.simd = file.readAttributeString("/", "sdfdem_simd");
    return b;
}

nlohmann::json buildJson() {
    const BuildRecord b = thisBuild();
    return {{"program", "sdfdem"}, {"version", b.version}, {"commit", b.commit}, {"simd", b.simd}};
}

}  // namespace sdfdem
