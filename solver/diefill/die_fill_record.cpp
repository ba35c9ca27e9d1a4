#include "solver/diefill/die_fill_record.h"

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "solver/output/build_attributes.h"
#include "solver/output/hdf5_file.h"

namespace sdfdem {

namespace {

void writeField(Hdf5File& f, const std::string& path, const Field2& field) {
    f.writeDoubles(path, field.value.data(),
                   {static_cast<std::uint64_t>(field.nv), static_cast<std::uint64_t>(field.nu)});
    f.writeAttribute(path, "u0", field.u0);
    f.writeAttribute(path, "v0", field.v0);
    f.writeAttribute(path, "du", field.du);
    f.writeAttribute(path, "dv", field.dv);
}

Field2 readField(const Hdf5File& f, const std::string& path) {
    Field2 field;
    Hdf5Shape shape;
    field.value = f.readDoubles(path, &shape);
    field.nv = static_cast<int>(shape.at(0));
    field.nu = static_cast<int>(shape.at(1));
    field.u0 = f.readAttributeDouble(path, "u0");
    field.v0 = f.readAttributeDouble(path, "v0");
    field.du = f.readAttributeDouble(path, "du");
    field.dv = f.readAttributeDouble(path, "dv");
    return field;
}

std::string frame(std::size_t k) {
    return fmt::format("{:06d}", k);
}

}  // namespace

void DieFillRecord::write(const std::filesystem::path& path) const {
    AtomicFile out(path);
    {
        Hdf5File f = Hdf5File::create(out.tempPath());
        writeBuildAttributes(f);
        f.writeAttribute("/", "coarse_grain", coarseGrain_);
        std::vector<double> t, fill, mass, area, x;
        for (const DieFillSample& s : samples_) {
            t.push_back(s.time);
            fill.push_back(s.fillRatio);
            mass.push_back(s.dieMass);
            area.push_back(s.projectedArea);
            x.push_back(s.shoeX);
        }
        const Hdf5Shape n = {samples_.size()};
        f.writeDoubles("/series/time", t.data(), n);
        f.writeDoubles("/series/fill_ratio", fill.data(), n);
        f.writeDoubles("/series/die_mass", mass.data(), n);
        f.writeDoubles("/series/projected_area", area.data(), n);
        f.writeDoubles("/series/shoe_x", x.data(), n);
        for (std::size_t k = 0; k < samples_.size(); ++k) {
            const DieFillSample& s = samples_[k];
            const std::string piv = "/piv/" + frame(k);
            writeField(f, piv + "/u", s.velocity.u);
            writeField(f, piv + "/w", s.velocity.w);
            writeField(f, piv + "/count", s.velocity.count);
            f.writeAttribute(piv, "time", s.time);
            if (!s.profile.value.empty()) {
                writeField(f, "/profile/" + frame(k) + "/height", s.profile);
                f.writeAttribute("/profile/" + frame(k), "time", s.time);
            }
        }
        if (maps_) {
            writeField(f, "/fill_map/top", maps_->top);
            writeField(f, "/fill_map/cut", maps_->cut);
            writeField(f, "/floor_load", maps_->floorLoad);
        }
        f.close();
    }
    out.commit();
}

DieFillRecord DieFillRecord::read(const std::filesystem::path& path, double upTo) {
    DieFillRecord r;
    if (!std::filesystem::exists(path)) return r;
    const Hdf5File f = Hdf5File::openReadOnly(path);
    const auto t = f.readDoubles("/series/time");
    const auto fill = f.readDoubles("/series/fill_ratio");
    const auto mass = f.readDoubles("/series/die_mass");
    const auto area = f.readDoubles("/series/projected_area");
    const auto x = f.readDoubles("/series/shoe_x");
    for (std::size_t k = 0; k < t.size() && t[k] <= upTo; ++k) {
        DieFillSample s;
        s.time = t[k];
        s.fillRatio = fill.at(k);
        s.dieMass = mass.at(k);
        s.projectedArea = area.at(k);
        s.shoeX = x.at(k);
        const std::string piv = "/piv/" + frame(k);
        s.velocity.time = t[k];
        s.velocity.u = readField(f, piv + "/u");
        s.velocity.w = readField(f, piv + "/w");
        s.velocity.count = readField(f, piv + "/count");
        if (f.exists("/profile/" + frame(k) + "/height"))
            s.profile = readField(f, "/profile/" + frame(k) + "/height");
        r.samples_.push_back(std::move(s));
    }
    return r;
}

}  // namespace sdfdem
