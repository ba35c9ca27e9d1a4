#include "solver/output/snapshot_contacts.h"

#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/output/hdf5_file.h"

namespace sdfdem {

namespace {

/// Per contact, from its force F and unit normal n (3 values each): F · n, positive when it
/// pushes the two apart, and |F − (F · n) n|.
void splitForces(const std::vector<double>& force, const std::vector<double>& normal,
                 std::vector<double>& normalPart, std::vector<double>& tangentialPart) {
    const std::size_t n = force.size() / 3;
    normalPart.resize(n);
    tangentialPart.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double* f = &force[3 * k];
        const double* u = &normal[3 * k];
        const double fn = f[0] * u[0] + f[1] * u[1] + f[2] * u[2];
        const double tx = f[0] - fn * u[0], ty = f[1] - fn * u[1], tz = f[2] - fn * u[2];
        normalPart[k] = fn;
        tangentialPart[k] = std::sqrt(tx * tx + ty * ty + tz * tz);
    }
}

std::string dataItem(const std::string& dims, const char* type, int precision,
                     const std::string& ref) {
    return fmt::format(
        "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
        "Format=\"HDF\">{}</DataItem>",
        dims, type, precision, ref);
}

std::string cellOrNodeAttribute(const char* name, const char* center, bool vector,
                                std::uint64_t count, const char* type, int precision,
                                const std::string& ref) {
    return fmt::format(
        "          <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n"
        "            {}\n"
        "          </Attribute>\n",
        name, vector ? "Vector" : "Scalar", center,
        dataItem(vector ? fmt::format("{} 3", count) : std::to_string(count), type, precision,
                 ref));
}

}  // namespace

void writeSnapshotContacts(Hdf5File& f, const SnapshotContacts& c,
                           const std::vector<std::uint64_t>& ids) {
    const std::size_t pairs = c.pairCount(), walls = c.wallContactCount();
    SDFDEM_ASSERT(c.pairRows.size() == 2 * pairs && c.pairForce.size() == 3 * pairs &&
                      c.pairNormal.size() == 3 * pairs,
                  "snapshot contacts: a pair needs 2 rows, 3 force and 3 normal values");
    SDFDEM_ASSERT(c.wallRow.size() == walls && c.wallIndex.size() == walls &&
                      c.wallForce.size() == 3 * walls && c.wallPoint.size() == 3 * walls &&
                      c.wallNormal.size() == 3 * walls,
                  "snapshot contacts: a wall contact needs a row, a wall and 3 × 3 values");
    std::vector<double> normalPart, tangentialPart;

    std::vector<std::uint64_t> pairIds(2 * pairs);
    for (std::size_t k = 0; k < 2 * pairs; ++k) pairIds[k] = ids.at(c.pairRows[k]);
    f.writeUInt32s("/contacts/pairs/particles", c.pairRows.data(), {pairs, 2});
    f.writeUInt64s("/contacts/pairs/id", pairIds.data(), {pairs, 2});
    f.writeDoubles("/contacts/pairs/force", c.pairForce.data(), {pairs, 3});
    f.writeDoubles("/contacts/pairs/normal", c.pairNormal.data(), {pairs, 3});
    splitForces(c.pairForce, c.pairNormal, normalPart, tangentialPart);
    f.writeDoubles("/contacts/pairs/normal_force", normalPart.data(), {pairs});
    f.writeDoubles("/contacts/pairs/tangential_force", tangentialPart.data(), {pairs});
    f.writeDoubles("/contacts/pairs/overlap", c.pairOverlap.data(), {pairs});

    std::vector<std::uint64_t> wallIds(walls);
    for (std::size_t k = 0; k < walls; ++k) wallIds[k] = ids.at(c.wallRow[k]);
    std::vector<std::uint32_t> connectivity(walls);
    std::iota(connectivity.begin(), connectivity.end(), 0u);
    f.writeUInt32s("/contacts/walls/particle", c.wallRow.data(), {walls});
    f.writeUInt64s("/contacts/walls/id", wallIds.data(), {walls});
    f.writeUInt32s("/contacts/walls/wall", c.wallIndex.data(), {walls});
    f.writeStrings("/contacts/walls/wall_names", c.wallNames);
    f.writeDoubles("/contacts/walls/force", c.wallForce.data(), {walls, 3});
    f.writeDoubles("/contacts/walls/point", c.wallPoint.data(), {walls, 3});
    f.writeDoubles("/contacts/walls/normal", c.wallNormal.data(), {walls, 3});
    splitForces(c.wallForce, c.wallNormal, normalPart, tangentialPart);
    f.writeDoubles("/contacts/walls/normal_force", normalPart.data(), {walls});
    f.writeDoubles("/contacts/walls/tangential_force", tangentialPart.data(), {walls});
    f.writeDoubles("/contacts/walls/overlap", c.wallOverlap.data(), {walls});
    f.writeUInt32s("/contacts/walls/connectivity", connectivity.data(), {walls});
}

std::string xdmfContactGrids(const std::string& file, std::uint64_t particles, std::uint64_t pairs,
                             std::uint64_t wallContacts) {
    // A grid's opening: its topology (`elements` cells of `nodes` points each, from
    // `connectivity`) and its points.
    auto opening = [](const char* name, const char* topology, std::uint64_t elements, int nodes,
                      const std::string& connectivity, const std::string& points) {
        return fmt::format(
            "        <Grid Name=\"{}\" GridType=\"Uniform\">\n"
            "          <Topology TopologyType=\"{}\" NumberOfElements=\"{}\" "
            "NodesPerElement=\"{}\">\n"
            "            {}\n"
            "          </Topology>\n"
            "          <Geometry GeometryType=\"XYZ\">\n"
            "            {}\n"
            "          </Geometry>\n",
            name, topology, elements, nodes, connectivity, points);
    };
    // The arrays both kinds have, one value (or vector) per contact.
    auto forceArrays = [](const char* center, std::uint64_t count, const std::string& group) {
        std::string a =
            cellOrNodeAttribute("force", center, true, count, "Float", 8, group + "force");
        for (const char* name : {"normal_force", "tangential_force", "overlap"})
            a += cellOrNodeAttribute(name, center, false, count, "Float", 8, group + name);
        return a;
    };
    std::string x;
    const std::string p = file + ":/contacts/pairs/", w = file + ":/contacts/walls/";
    if (pairs > 0) {
        // Each pair a line cell between its two particles' centres: the particle positions
        // are the points, the pair rows the connectivity.
        x += opening("contacts", "Polyline", pairs, 2,
                     dataItem(fmt::format("{} 2", pairs), "UInt", 4, p + "particles"),
                     dataItem(fmt::format("{} 3", particles), "Float", 8, file + ":/position"));
        x += forceArrays("Cell", pairs, p);
        x += "        </Grid>\n";
    }
    if (wallContacts > 0) {
        x += opening("wall_contacts", "Polyvertex", wallContacts, 1,
                     dataItem(std::to_string(wallContacts), "UInt", 4, w + "connectivity"),
                     dataItem(fmt::format("{} 3", wallContacts), "Float", 8, w + "point"));
        x += forceArrays("Node", wallContacts, w);
        x += cellOrNodeAttribute("wall", "Node", false, wallContacts, "UInt", 4, w + "wall");
        x += "        </Grid>\n";
    }
    return x;
}

}  // namespace sdfdem
